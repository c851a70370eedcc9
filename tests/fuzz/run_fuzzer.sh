#!/usr/bin/env bash
# Runs one libFuzzer target on its seeds (ctest's fuzz_NAME in the fuzz preset) and prints one
# line of figures: executions, executions per second, coverage (edges) and features, corpus
# size. BUDGET is a number of runs (with a fixed -seed: close to the same inputs every time,
# not exactly) or Ns, seconds (longer runs by hand). A crash, leak, timeout
# or sanitizer report fails it; the input that did it is kept under ARTIFACT_DIR.
# Usage: run_fuzzer.sh FUZZER BUDGET ARTIFACT_DIR SEED...
set -u
fuzzer=$1 budget=$2 artifacts=$3
shift 3
corpus=$(mktemp -d "${TMPDIR:-/tmp}/swarm-fuzz-corpus-XXXXXX")
trap 'rm -rf "$corpus"' EXIT
mkdir -p "$artifacts"
log="$artifacts/last-run.log"
# Seeds may be files: libFuzzer takes folders, so single files are copied into the corpus.
dirs=()
for s in "$@"; do
  if [[ -d $s ]]; then dirs+=("$s"); else cp "$s" "$corpus/"; fi
done
if [[ $budget == *s ]]; then
  limit=(-max_total_time="${budget%s}")
else
  limit=(-runs="$budget" -seed=1 -max_total_time=240)
fi
"$fuzzer" "${limit[@]}" -timeout=20 -rss_limit_mb=3072 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$corpus" "${dirs[@]}" > "$log" 2>&1
rc=$?
done_line=$(grep -E "^#[0-9]+.*(DONE|pulse)" "$log" | tail -1)
execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log")
rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+)/\1/p' "$log")
cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$done_line")
ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$done_line")
corp=$(sed -nE 's/.* corp: ([0-9]+).*/\1/p' <<<"$done_line")
echo "$(basename "$fuzzer"): budget $budget, ${execs:-?} executions (${rate:-?}/s), cov ${cov:-?} ft ${ft:-?}, corpus ${corp:-?}, exit $rc"
if [[ $rc -ne 0 ]]; then
  tail -40 "$log"
  echo "finding kept in $artifacts (log: $log)"
fi
exit $rc
