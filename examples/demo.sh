#!/usr/bin/env bash
# The main job on the built-in arms. The worm-drive arm: what the model is, where the canonical
# posture puts the endpoint, how a target is solved down to encoder counts, what the motors
# must deliver to move and hold it, the paper's circle study, and the XY circle tracked by the
# virtual arm against the paper's PD. Then a jerk-limited profile,
# and the LingXtend arm's solution family and one of its signature motions. Called by
# `./run demo` with the build directory.
set -euo pipefail
build="${1:?usage: demo.sh BUILD_DIR}"
tendril="$build/apps/tendril/tendril"

step() { printf '\n\033[1m$ %s\033[0m\n' "$*"; }
run() { step "tendril $*"; "$tendril" "$@"; }

run info
run fk 0 90 -90
run ik 475 100 550
run ik 475 100 550 --all
run jacobian 0 90 -90 --velocity 0 0 470 --force 0 0 9.80665
run analyze circle --samples 200 --out "$build/analysis"
run experiment circle --quick --out "$build/experiments"   # the XY circle on the virtual arm
step "tendril ik 200 400 600   # outside the base's +-45 deg: refused, naming the joint"
"$tendril" ik 200 400 600 || true
run profile --axis pf=1,vmax=1,amax=2,jmax=10 --axis p0=0.5,v0=-0.2,pf=-0.25,vmax=1,amax=2,jmax=10
run ik --arm lingxtend 500 300 450
run plan hold-pose --arm lingxtend --from 300,675,60,30,0,0 --base-speed 100
step "examples"
"$build/examples/example_01_forward_inverse"
"$build/examples/example_02_jacobian_statics"
