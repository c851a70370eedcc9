#!/usr/bin/env bash
# A lockstep 3v3 match with motion capture out from 5 s to 15 s (deploy/manifests/3v3-dropout.yaml:
# the bridge renders the overhead camera, `swarm perception` localises the vehicles' tags; or
# deploy/manifests/3v3-onboard.yaml: each vehicle's onboard camera, `swarm perception --vehicle N`
# localises it from the wall tags), and
#  - every agent switches to the camera at the dropout, and the ones still alive switch back
#    at its end (the log shows each switch with the sources' disagreement);
#  - the agents keep deciding meanwhile: no lockstep tick runs without every command;
#  - the match ends normally, perception saw no bad frame, no process is left behind.
# Usage: dropout_test.sh BIN_DIR SOURCE_DIR [MANIFEST DOMAIN]
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
manifest=${3:-deploy/manifests/3v3-dropout.yaml}
d=${4:-147}
out=$(timeout 200 "$bin/swarm-launch" "$manifest" --run-dir "$run/a" --domain $d --log-level info 2>&1)
check "launch exits 0" $?
echo "$out" | tail -4
grep -h "pose source" "$run"/a/agent-*.log | sed 's/^\[[^]]*\] //'
match=$(grep "^match" "$run/a/bridge.log")
echo "$match"
grep -qE "outcome OUTCOME_(RED_WIN|BLUE_WIN|DRAW)" <<<"$match"
check "the match ends normally" $?
late=$(awk '{for (i = 1; i < NF; i++) if ($i == "late_ticks") print $(i + 1)}' <<<"$match")
[[ -n "$late" && "$late" -eq 0 ]]
check "no tick ran without every live agent's command (late ticks: ${late:-?})" $?
ticks=$(awk '{for (i = 1; i < NF; i++) if ($i == "ticks") print $(i + 1)}' <<<"$match")
[[ -n "$ticks" && "$ticks" -gt 150 ]]
check "the match outlasts the dropout (${ticks:-?} ticks)" $?
kill_tick() { grep -oE "tick [0-9]+: vehicle $1 destroyed" "$run/a/bridge.log" | awk '{print $2 + 0}'; }
# Those alive at 5.4 s (tick 54) have switched to the camera by then.
for i in 1 2 3 4 5 6; do
  k=$(kill_tick $i)
  [[ -n "$k" && "$k" -lt 54 ]] && continue
  grep -q "agent $i: pose source mocap -> camera at 5\.[0-9] s" "$run/a/agent-0$i.log"
  check "agent $i switches to the camera at the dropout" $?
done
# Those not destroyed before 15 s (tick 150) switch back when mocap returns.
back=0
for i in 1 2 3 4 5 6; do
  k=$(kill_tick $i)
  if [[ -z "$k" || "$k" -ge 150 ]]; then
    grep -q "agent $i: pose source camera -> mocap at 15\.[0-9] s" "$run/a/agent-0$i.log"
    check "agent $i (alive at 15 s) switches back to mocap" $?
    back=$((back + 1))
  fi
done
[[ $back -ge 1 ]]
check "some agent outlives the dropout ($back)" $?
grep -h "switches/min" "$run"/a/agent-*.log | grep -qE "[12] pose source switches"
check "the agents count their switches" $?
for log in "$run"/a/perception*.log; do
  p=$(grep "^perception frames" "$log")
  echo "$(basename "$log"): $p"
  grep -qE "^perception frames [0-9]+ bad 0 poses [1-9][0-9]+ " <<<"$p"
  check "$(basename "$log" .log) published poses from good frames" $?
  # a pose from most frames (an onboard camera facing a bare wall or corner has none)
  awk '{for (i = 1; i < NF; i++) { if ($i == "frames") f = $(i + 1); if ($i == "poses") p = $(i + 1) }} END { exit !(p >= 0.8 * f) }' <<<"$p"
  check "$(basename "$log" .log): poses from at least 80% of its frames" $?
done
pgrep -f -- "--domain $d( |$)" > /dev/null
[[ $? -ne 0 ]]
check "no process left after the match" $?
echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
