#!/usr/bin/env bash
# Distributed training on this machine (issue #19): the rollout's decisions per second with the
# matches in process and on 1, 2 and 3 `swarm rollout` workers (loopback DDS), the learner's
# PPO update time alone and with 2 data-parallel learners (`--learners 2`), per episode. Prints
# a table (medians over the episodes after the first) and the inputs of docs/training.md's
# scaling model. Bounded: EPISODES episodes per case; every process it starts is stopped.
#
#   bench/training_scaling.sh [--episodes N] [--matches M] [--size S] [--bin DIR] [--backend B]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
episodes=6 matches=16 size=5 bin="$here/build/bin" backend=cyclone domain=178
while [[ $# -gt 0 ]]; do
  case "$1" in
    --episodes) episodes=$2; shift 2 ;;
    --matches) matches=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --backend) backend=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "training_scaling.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x "$bin/swarm-train" && -x "$bin/swarm-rollout" ]] || { echo "training_scaling.sh: no swarm-train/rollout in $bin" >&2; exit 2; }
dir=$(mktemp -d)
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  rm -rf "$dir"
}
trap cleanup EXIT
# The shipped config with one thread stepping each process's matches (so that N processes use
# N threads: what is measured is the processes, not threads within one).
sed 's/^rollout_threads: .*/rollout_threads: 1/' "$here/deploy/train/ppo.yaml" > "$dir/train.yaml"
common=(--config "$dir/train.yaml" --episodes "$episodes" --matches "$matches" --sizes "$size" --log-level warn)
dds=(--domain "$domain" --backend "$backend")

# median of column NAME of a training CSV, over the episodes after the first
median() {
  awk -F, -v name="$2" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == name) c = i; next} NR > 2 {print $c}' "$1" |
    sort -g | awk '{v[NR] = $1} END {if (NR == 0) print "nan"; else print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2)}'
}
row() {  # row CASE CSV
  printf '| %s | %s | %.3f | %.3f | %.0f |\n' "$1" "$(median "$2" samples)" "$(median "$2" rollout_seconds)" \
    "$(median "$2" update_seconds)" "$(median "$2" decisions_per_s)"
}
echo "training_scaling: $episodes episodes of $matches matches ${size}v$size each (the first not counted), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
echo
echo "| case | decisions per episode | rollout s | update s | rollout decisions/s |"
echo "| --- | --- | --- | --- | --- |"
"$bin/swarm-train" "${common[@]}" -o "$dir/inproc.pt" 2> /dev/null
row "in process (1 thread)" "$dir/inproc.csv"
for n in 1 2 3; do
  pids=()
  for ((k = 1; k <= n; k++)); do
    "$bin/swarm-rollout" --config "$dir/train.yaml" "${dds[@]}" --name "w$k" --exit-with-learner --duration 600 \
      --log-level warn > "$dir/w$n-$k.log" 2>&1 &
    pids+=($!)
  done
  "$bin/swarm-train" "${common[@]}" "${dds[@]}" --workers "$n" -o "$dir/w$n.pt" 2> "$dir/learner$n.log"
  for p in "${pids[@]}"; do wait "$p" || true; done
  pids=()
  row "$n worker(s)" "$dir/w$n.csv"
done
# Two data-parallel learners on this host, matches in process on rank 0.
"$bin/swarm-train" "${common[@]}" --learners 2 --rank 1 --store 127.0.0.1:29577 -o "$dir/rank1.pt" 2> "$dir/rank1.log" &
pids=($!)
"$bin/swarm-train" "${common[@]}" --learners 2 --rank 0 --store 127.0.0.1:29577 -o "$dir/l2.pt" 2> "$dir/rank0.log"
wait "${pids[0]}" || true
pids=()
row "2 learners, in process" "$dir/l2.csv"
