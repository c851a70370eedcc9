#!/usr/bin/env bash
# A rebooted vehicle rejoins the running match: the 3v3 fleet across the namespaced LAN
# (tests/deploy/lan/netns.sh) in real time (speed 2, a scenario where missiles never hit, so the
# vehicle is there to be looked at). Mid-match the agent on red2 is killed (kill -9): its
# host's `swarm launch --host red2` exits 1 (what makes systemd's Restart=on-failure start
# it again, deploy/systemd/), the bridge runs on, and the base station sees vehicle 2's
# states stop (`swarm alive` there reports it down, later up again). The test then starts
# red2's launch again, as systemd would: the new agent joins the running match (its shots
# and kills restored from the transient-local combat events), decides again (new agent
# states and velocity commands of vehicle 2 after the restart, seen from the base station),
# and plays to the end of the match.
# Usage: rejoin_test.sh BIN_DIR SOURCE_DIR [BACKEND]   (exit 77: skipped)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
LAN_BIN=$bin
source tests/deploy/lan/netns.sh
at_exit() { lan_down; }
backend=${3:-cyclone}
CHECK_VERBOSE=1
fleet=$run/fleet.yaml
sed "s|^manifest: .*|manifest: tests/agent/braking.yaml|; s|, center red||; s/^backend: cyclone/backend: $backend/" \
  deploy/fleets/lan-3v3.yaml > "$fleet"
lan_up "$fleet" || { echo "FAIL: could not build the namespaced LAN"; exit 1; }
printf 'kind: lan\ninterface: eth0\ndiscovery: multicast\nmax_participants_per_host: 16\n' > "$run/net.yaml"
# states: the highest tick of vehicle 2's agent states the base station reads in 3 s, and of
# vehicle 1's (what shows that the read saw states at all): "TICK2 TICK1"
states() {
  ip netns exec "$(lan_ns base)" timeout 10 "$LAN_BIN/swarm-echo" swarm/agent/state --partition red --timeout 3 \
    --network "$run/net.yaml" --domain 42 --backend "$backend" 2> /dev/null |
    awk '/^vehicle_id:/ {id = $2} /^tick:/ {if (id == 2 && $2 > m) m = $2; if (id == 1 && $2 > o) o = $2}
         END {print m + 0, o + 0}'
}
# states_after TICK: vehicle 2's states go past TICK (its highest in $t2)
states_after() {
  read -r t2 _ < <(states)
  [[ $t2 -gt $1 ]]
}

for h in base red1 red2 red3 blue1 blue2 blue3; do  # base: the recorder and `swarm alive`
  lan_start "$h" "$fleet" --run-dir "$run/$h" --log-level info --timeout 100
done
lan_start sim "$fleet" --run-dir "$run/sim" --realtime --speed 2 --matches 1 --seed 1 --log-level info --timeout 90 \
  > "$run/sim.out" 2>&1
sim=${LAN_PID[sim]}
wait_for 60 "vehicle 2's states at the base station" -- states_after 0
check "the base station sees vehicle 2's states" $?
t_before=$t2
echo "vehicle 2's last state before the kill: tick $t_before"
victim=$(pid_of "$run/red2" agent-02)
kill -9 "$victim"
wait "${LAN_PID[red2]}"
rc=$?
LAN_PID[red2]=
[[ $rc -eq 1 ]]
check "red2's launch exits 1 when its agent dies (systemd restarts it)" $?
# That no state comes can only be watched for a while: two reads of 3 s, in which vehicle 1's
# states go on (the positive control: the reads did see states).
read -r t_dead t1_dead < <(states)
read -r t_dead2 t1_dead2 < <(states)
echo "while dead: last state tick $t_dead, then $t_dead2 (vehicle 1: $t1_dead, then $t1_dead2)"
[[ $t_dead2 -eq $t_dead && $t1_dead2 -gt $t1_dead ]]
check "vehicle 2's states stop while its agent is dead (vehicle 1's go on)" $?
kill -0 "$sim" 2> /dev/null
check "the match runs on without vehicle 2's agent" $?
wait_for 30 "swarm alive to report vehicle 2 down" -- log_has "$run/base/alive.log" "^vehicle 2 team TEAM_RED status down"
check "the base station's swarm alive reports vehicle 2 down" $?
down_lines=$(wc -l < "$run/base/alive.log")

lan_start red2 "$fleet" --run-dir "$run/red2-again" --log-level info --timeout 100
wait_for 60 "vehicle 2's states after tick $t_before" -- states_after "$t_before"
check "the restarted agent decides again (states after tick $t_before, the last before the kill)" $?
echo "after the restart: vehicle 2's states up to tick $t2"
up_again() { tail -n +"$down_lines" "$run/base/alive.log" | grep -q "^vehicle 2 team TEAM_RED status up"; }
wait_for 30 "swarm alive to report vehicle 2 up" -- up_again
check "the base station's swarm alive reports vehicle 2 up again" $?
grep -q "joined match 1 at tick" "$run/red2-again/agent-02.log"
check "the restarted agent joined the running match ($(grep -o 'joined match.*' "$run/red2-again/agent-02.log" | head -1))" $?
ip netns exec "$(lan_ns base)" timeout 10 "$LAN_BIN/swarm-echo" swarm/cmd/velocity --partition red --count 30 --timeout 4 \
  --network "$run/net.yaml" --domain 42 --backend "$backend" 2> /dev/null | grep -q "^vehicle_id: 2$"
check "vehicle 2's velocity commands flow again" $?

wait "$sim"
check "the match ends and the sim host's launch exits 0" $?
LAN_PID[sim]=
lan_stop base red1 red3 blue1 blue2 blue3 red2
grep -qE "^match 1 .* outcome OUTCOME_" "$run/sim/bridge.log"
check "the bridge finished the match ($(awk '/^match/ {print $6, "after", $8, "ticks"}' "$run/sim/bridge.log"))" $?
grep -q "^figures 1 id 2 " "$run/red2-again/agent-02.log"
check "the restarted agent played the match to its end" $?

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
