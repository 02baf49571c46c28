#!/usr/bin/env bash
# A long fuzzing campaign, outside CI: the targets in turn, CHUNK seconds each, at the lowest
# priority (nice 19) and one process at a time, until HOURS have passed. Each chunk runs with
# its own seed on the corpus the chunks before it grew (<build>/fuzz/corpus/<target>) and
# appends one row to <build>/fuzz/campaign.tsv (its wall time, executions, libFuzzer's exec/s,
# the corpus size, the result); the totals per target are printed at the end
# (and by `fuzz/campaign.sh totals`). A target that finds a failing input (kept as
# <build>/fuzz/<target>-crash-*, -timeout-*, ...) is left out of its later chunks. Running the
# script again continues the campaign.
# Usage: fuzz/campaign.sh [HOURS [CHUNK_SECONDS [TARGET...]]]   (defaults: 8 h, 1800 s, all)
#        fuzz/campaign.sh totals
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${TENDRIL_BUILD_DIR:-$here/build}/fuzz"
log="$work/campaign.tsv"
mkdir -p "$work"
[ -f "$log" ] || printf 'date\ttarget\tseed\tseconds\truns\texec_per_s\tcorpus\tresult\n' >"$log"

totals() {
  awk -F'\t' 'NR > 1 {
      runs[$2] += $5; secs[$2] += $4; chunks[$2]++; if ($8 != "ok") bad[$2]++
      if (!($2 in seen)) { seen[$2] = 1; order[++n] = $2 }
      corpus[$2] = $7; all += $5
    }
    END {
      printf "%-22s %8s %10s %14s %8s %8s %s\n", "target", "chunks", "wall h", "executions",
             "exec/s", "corpus", "failures"
      for (i = 1; i <= n; i++) {
        t = order[i]
        printf "%-22s %8d %10.2f %14d %8.0f %8d %d\n", t, chunks[t], secs[t] / 3600, runs[t],
               (secs[t] > 0 ? runs[t] / secs[t] : 0), corpus[t], bad[t]
      }
      printf "total executions: %d\n", all
    }' "$log"
}

if [ "${1:-}" = totals ]; then
  totals
  exit 0
fi

hours="${1:-8}"
chunk="${2:-1800}"
[ $# -gt 0 ] && shift
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] ||
  targets=(worm_session lingxtend_session worm_controller lingxtend_controller)
end=$(($(date +%s) + $(awk -v h="$hours" 'BEGIN { printf "%d", h * 3600 }')))
declare -A failed=()

while [ "$(date +%s)" -lt "$end" ]; do
  ran=0
  for t in "${targets[@]}"; do
    [ -z "${failed[$t]:-}" ] || continue
    [ "$(date +%s)" -lt "$end" ] || break
    ran=1
    seed=$(wc -l <"$log")
    out="$work/campaign-$t.out"
    result=ok
    start=$(date +%s)
    nice -n 19 cmake -DCLANGXX=clang++ -DSOURCE_DIR="$here" -DWORK_DIR="$work" \
      -DFUZZ_TARGET="$t" -DSECONDS="$chunk" -DSEED="$seed" -P "$here/fuzz/run_fuzzer.cmake" \
      >"$out" 2>&1 || result=failed
    secs=$(($(date +%s) - start))
    # The summary run_fuzzer.cmake prints, or libFuzzer's final statistics after a failure.
    summary=$(grep -o '[0-9]* runs, [0-9]* exec/s' "$out" | tail -1 || true)
    if [ -n "$summary" ]; then
      runs=${summary%% runs*}
      rate=${summary#*runs, }
      rate=${rate%% exec/s}
    else
      runs=$(grep -o 'number_of_executed_units: *[0-9]*' "$out" | grep -o '[0-9]*$' || true)
      rate=$(grep -o 'average_exec_per_sec: *[0-9]*' "$out" | grep -o '[0-9]*$' || true)
    fi
    corpus=$(find "$work/corpus/$t" -type f | wc -l)
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$t" "$seed" "$secs" \
      "${runs:-0}" "${rate:-0}" "$corpus" "$result" >>"$log"
    if [ "$result" != ok ]; then
      failed[$t]=1
      cp "$out" "$work/campaign-$t-failure-seed$seed.out"
      echo "campaign: $t found a failing input (seed $seed):" \
        "$work/campaign-$t-failure-seed$seed.out" >&2
    fi
  done
  [ "$ran" -eq 1 ] || break
done
totals
