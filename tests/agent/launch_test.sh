#!/usr/bin/env bash
# Whole matches as processes: `swarm launch` of a 3v3 manifest over DDS.
#  1. In lockstep, every match has the outcome and length of the in-process run of the same
#     seed and deciders (`swarm play`); the world hashes are printed (they are equal in most
#     runs, see the README); a match ends with a winner; no process is left behind.
#  2. In real time, `kill -9` of one agent mid-match: the match goes on, that vehicle brakes
#     to a stop; Ctrl-C (SIGINT) then stops everything, with no orphans.
#  3. With --record --keep-going, `kill -9` of the recorder: the match goes on, the run fails.
# Usage: launch_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
at_exit() { [[ -n ${launch:-} ]] && kill -INT "$launch" 2>/dev/null; }

d1=143
out=$(timeout 150 "$bin/swarm-launch" tests/agent/pfsm-template.yaml --matches 3 --seed 1 --run-dir "$run/a" \
      --results "$run/a.json" --domain $d1 --log-level warn 2>&1)
check "launch exits 0" $?
echo "$out" | tail -6
dds=$(awk '/^match/ {print $2, $6, $8}' "$run/a/bridge.log" | tr '\n' ' ')
local=$("$bin/swarm-play" --red pfsm-drl --blue fsm --matches 3 --seed 1 | awk '/^match/ {print $2, $6, $8}' | tr '\n' ' ')
echo "over DDS:   $dds (hashes $(awk '/^match/ {print $10}' "$run/a/bridge.log" | tr '\n' ' '))"
echo "in process: $local (hashes $("$bin/swarm-play" --red pfsm-drl --blue fsm --matches 3 --seed 1 | awk '/^match/ {print $10}' | tr '\n' ' '))"
[[ -n "$dds" && "$dds" == "$local" ]]
check "lockstep DDS matches have the in-process outcomes and lengths" $?
grep -qE "OUTCOME_(RED|BLUE)_WIN" <<<"$out"
check "a match ends with a winner" $?
json=$(python3 - "$run/a.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(" ".join(f"{m['match']} {m['outcome']} {m['ticks']} {len(m['agents'])}" for m in r["matches"]))
PY
)
table=$(awk '/^match/ {o = $6 == "OUTCOME_RED_WIN" ? "red_win" : $6 == "OUTCOME_BLUE_WIN" ? "blue_win" : "draw"; printf "%s %s %s 6 ", $2, o, $8}' "$run/a/bridge.log")
echo "--results: $json"
[[ -n "$json" && "$json " == "$table" ]]
check "--results has every match's outcome and length, and the figures of its 6 agents" $?
expect 2 "--results $run/nowhere/r.json: folder $run/nowhere does not exist" -- \
  "$bin/swarm-launch" tests/agent/pfsm-template.yaml --results "$run/nowhere/r.json"

leftovers $d1
check "no process left after the matches" $?

d2=144
# (a scenario where missiles never hit, so the vehicle is still there to be looked at)
"$bin/swarm-launch" tests/agent/braking.yaml --realtime --speed 2 --keep-going --matches 1 --seed 1 \
  --run-dir "$run/b" --domain $d2 --log-level warn > "$run/b.out" 2>&1 &
launch=$!
# speed_of_2: vehicle 2's speed (m/s) in the last of 60 poses read now (empty: none read)
speed_of_2() {
  speed=$(timeout 10 "$bin/swarm-echo" swarm/mocap/pose --domain $d2 --count 60 --timeout 5 2>/dev/null |
    awk '/^vehicle_id:/ {id = $2} /^  vx_mps:/ {vx = $2} /^  vy_mps:/ {if (id == 2) s = sqrt(vx * vx + $2 * $2)} END {print s}')
  [[ -n "$speed" ]]
}
moving() { speed_of_2 && awk -v s="$speed" 'BEGIN {exit !(s > 0.1)}'; }
at_rest() { speed_of_2 && awk -v s="$speed" 'BEGIN {exit !(s < 0.01)}'; }
# Mid-match: vehicle 2 moves on its agent's commands.
victim=$(pid_of "$run/b" agent-02)
bridge=$(pid_of "$run/b" bridge)
wait_for 60 "vehicle 2 to move" -- moving
check "vehicle 2 moves before its agent is killed (${speed:-no pose} m/s)" $?
kill -9 "$victim"
wait_for 20 "launch to report the dead agent" -- log_has "$run/b.out" "agent-02 \(pid $victim\) died unexpectedly"
wait_for 30 "vehicle 2 to come to rest" -- at_rest
braked=$?
echo "vehicle 2 speed after its agent died: ${speed:-no pose} m/s"
kill -0 "$bridge" 2>/dev/null
check "the bridge runs on after an agent's kill -9" $?
check "the orphaned vehicle braked to a stop" $braked
grep -q "agent-02 (pid $victim) died unexpectedly" "$run/b.out"
check "launch reports the dead agent" $?
kill -INT $launch
wait $launch
launch=""
leftovers $d2
check "Ctrl-C stops every process" $?

# 3. --record --keep-going, kill -9 of the recorder: the match goes on, but the run fails (exit
# 1) and says why in launch's own output.
d3=149
"$bin/swarm-launch" tests/agent/braking.yaml --realtime --speed 4 --keep-going --record --matches 1 --seed 1 \
  --max-steps 300 --run-dir "$run/c" --domain $d3 --log-level warn > "$run/c.out" 2>&1 &
launch=$!
recorder=$(pid_of "$run/c" record)
wait_for 20 "the recording to grow" -- test -s "$run/c/match.mcap"
kill -9 "$recorder"
wait $launch
rc=$?
launch=""
[[ $rc -eq 1 ]] && grep -q "the run fails: the recording stopped; the matches go on" "$run/c.out" &&
  grep -qE "^1 +OUTCOME_" "$run/c.out"
check "a dead recorder fails the run (exit $rc), the match is played and its result printed" $?
leftovers $d3
check "no process left after the failed recording" $?

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
