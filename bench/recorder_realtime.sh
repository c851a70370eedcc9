#!/usr/bin/env bash
# Benchmark (prints figures) of recording and replay in real matches (issue #6):
# 1. A real-time 10v10 match (one process per agent, 10 Hz, nobody destroyed) recorded by
#    `swarm launch --record`: the recorder's CPU share of one core over a 10 s window, and
#    per topic the samples every process published (its writers' counts, printed at exit)
#    against what the recorder wrote (and what it says DDS lost).
# 2. A real-time 3v3 match recorded, then replayed (`swarm replay`) into a second recorder:
#    the two recordings compared (`swarm bench replay-compare`): the same sample stream?
#    timing error distribution of the replay, and the player's own lateness. Four times:
#    the player's default timing (sleep, then a short spin), sleep only (--spin 0), the
#    default at nice -10 and at real-time priority (chrt; these two need root).
# 3. The 10v10 file read by a second, independent reader (bench/mcap_check.mjs), if installed.
# Usage: bench/recorder_realtime.sh [BIN_DIR]   (from the repository root; DDS on loopback:
# run it in a network namespace of your own when others use the machine)
set -u
bin=${1:-build/bin}
hz=$(getconf CLK_TCK)
ticks() { for p in "$@"; do awk '{print $14 + $15}' "/proc/$p/stat" 2>/dev/null; done | awk '{s += $1} END {print s + 0}'; }
wait_first_tick() {
  for _ in $(seq 600); do
    grep -q "real time from now\|starting anyway" "$1/bridge.log" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}

echo "== 1. recording a real-time 10v10 match (load $(cut -d' ' -f1-3 /proc/loadavg))"
run=$(mktemp -d)
"$bin/swarm-launch" deploy/manifests/3v3.yaml --realtime --team-size 10 --decision-period 0.1 --matches 1 \
  --scenario tests/agent/no-hits.yaml --max-steps 200 --record --domain 181 --run-dir "$run" --log-level info \
  --timeout 120 > "$run/launch.out" 2>&1 &
launch=$!
wait_first_tick "$run" || echo "the match did not start"
sleep 2
rec=$(awk '$1 == "record" {print $2}' "$run/pids.txt")
agents=$(awk '$1 ~ /^agent/ {print $2}' "$run/pids.txt")
r0=$(ticks $rec); a0=$(ticks $agents); sleep 10; r1=$(ticks $rec); a1=$(ticks $agents)
rss=$(awk '/^Pss:/ {printf "%.1f MB", $2 / 1024}' "/proc/$rec/smaps_rollup" 2>/dev/null)
wait $launch
echo "launch exit $?; $(grep '^match ' "$run/bridge.log" | head -1)"
awk -v a="$r0" -v b="$r1" -v c="$a0" -v d="$a1" -v hz="$hz" -v pss="$rss" 'BEGIN {
  printf "recorder: %.2f%% of one core over 10 s (all 20 agents: %.1f%%), PSS %s\n", 100 * (b - a) / hz / 10,
         100 * (d - c) / hz / 10, pss}'
# published: "published NAME topic n topic n ..." lines of the bridge and the agents;
# recorded: the recorder's table "topic partition received written dropped lost".
cat "$run"/bridge.log "$run"/agent-*.log | awk '$1 == "published" {for (i = 3; i < NF; i += 2) pub[$i] += $(i + 1)}
  END {for (t in pub) print "pub", t, pub[t]}' > "$run/published.txt"
awk '$1 ~ /^swarm\// && NF == 6 {print "rec", $1, $4, $5, $6}' "$run/record.log" > "$run/recorded.txt"
cat "$run/published.txt" "$run/recorded.txt" | awk '
  $1 == "pub" {pub[$2] = $3; seen[$2] = 1}
  $1 == "rec" {rec[$2] += $3; drop[$2] += $4; lost[$2] = $5; seen[$2] = 1}
  END {
    printf "%-28s %10s %10s %8s %8s %8s\n", "topic", "published", "recorded", "missing", "dropped", "lost"
    for (t in seen) if (pub[t] + rec[t] > 0) {
      printf "%-28s %10d %10d %8d %8d %8d\n", t, pub[t], rec[t], pub[t] - rec[t], drop[t], lost[t]
      P += pub[t]; R += rec[t]
    }
    printf "%-28s %10d %10d %8d\n", "all", P, R, P - R
  }'
# A second, independent reader (Foxglove's TypeScript MCAP and omgidl/CDR libraries), when
# installed for tooling (see bench/mcap_check.mjs).
if [ -d build/npm/node_modules/@mcap/core ] && command -v node > /dev/null; then
  node bench/mcap_check.mjs "$run/match.mcap" | grep -v "^  swarm/"
else
  echo "(no second reader: npm install --prefix build/npm ... as bench/mcap_check.mjs says)"
fi
rm -rf "$run"

# Player variants: its default timing; sleep only; the default at a higher priority (nice
# -10), and with real-time scheduling (chrt -f 10: then the player's own timing is exact,
# but the recorder that measures it, at normal priority, waits for the cores).
for variant in default spin0 nice chrt; do
  echo
  echo "== 2. a real-time 3v3 match recorded, then replayed and recorded again (player: $variant; load $(cut -d' ' -f1-3 /proc/loadavg))"
  run=$(mktemp -d)
  "$bin/swarm-launch" deploy/manifests/3v3.yaml --realtime --matches 1 --max-steps 150 --record --domain 182 \
    --run-dir "$run" --log-level warn --timeout 120 > "$run/launch.out" 2>&1
  echo "launch exit $?; $(grep '^match ' "$run/bridge.log" | head -1)"
  "$bin/swarm-record" -a -o "$run/replayed.mcap" --domain 183 --log-level warn > "$run/record2.log" 2>&1 &
  rec=$!
  sleep 2
  extra=() prio=()
  [ "$variant" = spin0 ] && extra=(--spin 0)
  [ "$variant" = nice ] && prio=(nice -n -10)
  [ "$variant" = chrt ] && prio=(chrt -f 10)
  "${prio[@]}" "$bin/swarm-replay" "$run/match.mcap" --domain 183 --log-level warn "${extra[@]}" > "$run/replay.log" 2>&1
  echo "replay exit $?; player's own $(grep '^timing:' "$run/replay.log")"
  sleep 1
  kill -INT $rec; wait $rec
  "$bin/swarm-bench" replay-compare "$run/match.mcap" "$run/replayed.mcap"
  echo "compare exit $?"
  rm -rf "$run"
done
