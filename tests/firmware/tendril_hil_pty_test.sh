#!/usr/bin/env bash
# tendril-hil on a pseudo-terminal, driven by the tendril CLI exactly as the board on
# /dev/ttyACM0 would be: status, the Mega's settings, calibrate, a move to completion.
# Usage: tendril_hil_pty_test.sh TENDRIL_HIL TENDRIL
set -euo pipefail
hil="$1"
cli="$2"
tmp="$(mktemp -d)"
pid=""
cleanup() {
  if [ -n "$pid" ]; then kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

"$hil" --quiet --link "$tmp/mega" > "$tmp/hil.out" 2> "$tmp/hil.err" &
pid=$!
for _ in $(seq 100); do [ -e "$tmp/mega" ] && break; sleep 0.1; done
[ -e "$tmp/mega" ] || { echo "tendril-hil made no pty link"; cat "$tmp/hil.err"; exit 1; }

port=(--port "$tmp/mega")
"$cli" status "${port[@]}" > "$tmp/status"
grep -q 'uncalibrated' "$tmp/status" || { echo "status:"; cat "$tmp/status"; exit 1; }
for s in "loop_hz 100" "pid1_kp 7" "pid2_kp 7" "pid3_kp 7" "pid1_ki 10" "pid2_ki 10" "pid3_ki 10"; do
  "$cli" send "set $s" "${port[@]}" > /dev/null
done
"$cli" calibrate "${port[@]}" > "$tmp/calibrate"
grep -q 'idle (calibrated)' "$tmp/calibrate" || { cat "$tmp/calibrate"; exit 1; }
"$cli" move 475 40 600 "${port[@]}" > "$tmp/move"
grep -q 'motion complete' "$tmp/move" || { echo "move:"; cat "$tmp/move"; exit 1; }
cat "$tmp/move"
