#!/usr/bin/env bash
# The 3v3 LAN match of lan_test.sh (multicast discovery; red's P from the command center on
# the base station) with 10% of the packets every host
# receives dropped at random (iptables' statistic match inside each namespace; tc netem is
# not in this kernel, so no added delay). In lockstep and in real time (speed 4): each match
# completes with a final outcome, and the figures are printed: decision round trip (clock to
# command, at the bridge, per live vehicle and tick; and on red's decision ticks, with the P hop), commands slower than a tick, ticks
# that ran on the lockstep timeout, clocks said again, velocity-command deadline misses the
# vendor reports (these include destroyed vehicles, which stop sending), packets dropped. Lockstep without loss is run first as
# the baseline of the same figures.
# Usage: lan_loss_test.sh BIN_DIR SOURCE_DIR [LOSS_PERCENT]   (exit 77: skipped)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
LAN_BIN=$bin
source tests/deploy/lan/netns.sh
at_exit() { lan_down; }
loss=${3:-10}
command -v iptables > /dev/null || lan_skip "iptables is not installed (deploy/packages.txt; apt-get install iptables)"
fleet=deploy/fleets/lan-3v3.yaml
lan_up $fleet || { echo "FAIL: could not build the namespaced LAN"; exit 1; }
local_outcome=$(lan_in_process "$run/eval")  # red PFSM-DRL (the shipped model) vs blue FSM

# field KEY FILE: the value after KEY on the bridge's match line
field() { awk -v k="$1" '/^match/ {for (i = 1; i < NF; i++) if ($i == k) print $(i + 1)}' "$2"; }

play() {  # play NAME SIM-LAUNCH-ARGS...
  local name=$1 h
  shift
  for h in "${LAN_HOSTS[@]}"; do
    [[ $h == sim ]] && continue  # the base station: red's command center (and the recorder)
    lan_start "$h" $fleet --run-dir "$run/$name/$h" --log-level warn --timeout 200
  done
  lan_start sim $fleet --run-dir "$run/$name/sim" --matches 1 --seed 1 --log-level warn --timeout 150 "$@" \
    > "$run/$name.out" 2>&1
  wait "${LAN_PID[sim]}"
  local rc=$?
  LAN_PID[sim]=
  lan_stop red1 red2 red3 blue1 blue2 blue3 base
  return $rc
}

report() {  # report NAME LABEL: one line of figures
  local b="$run/$1/sim/bridge.log"
  shift
  printf "%-22s %-9s round trip p50 %6s ms p99 %7s ms max %7s ms; with P (red decisions) p50 %6s ms p99 %7s ms; commands %4s, over a tick %3s; late ticks %2s; clocks again %3s; deadline misses %3s\n" \
    "$1" "$(field outcome "$b" | sed 's/OUTCOME_//')" "$(field rtt_p50_ms "$b")" "$(field rtt_p99_ms "$b")" \
    "$(field rtt_max_ms "$b")" "$(field red_decision_rtt_p50_ms "$b")" "$(field red_decision_rtt_p99_ms "$b")" \
    "$(field commands "$b")" "$(field slow_commands "$b")" "$(field late_ticks "$b")" \
    "$(field clock_resends "$b")" "$(field deadline_missed "$b")"
}

play baseline
check "no loss: the match completes" $?
report baseline "lockstep, no loss"

lan_loss "$loss" || { echo "FAIL: could not add the packet loss"; exit 1; }
d0=$(lan_dropped)
play lockstep
check "${loss}% loss, lockstep: the sim host's launch exits 0" $?
grep -qE "^match .* outcome OUTCOME_(RED_WIN|BLUE_WIN|DRAW) " "$run/lockstep/sim/bridge.log"
check "${loss}% loss, lockstep: the match ends with a final outcome" $?
d1=$(lan_dropped)
report lockstep "lockstep, ${loss}% loss"
dds=$(awk '/^match/ {print $2, $6, $8}' "$run/lockstep/sim/bridge.log")
echo "  outcome over the lossy LAN: ${dds:-none}; in process: $local_outcome" \
  "($([[ $dds == "$local_outcome" ]] && echo same || echo "differs: lost sensor samples change decisions"))"
[[ $((d1 - d0)) -gt 0 ]]
check "packets were dropped during the match ($((d1 - d0)))" $?

play realtime --realtime --speed 4
check "${loss}% loss, real time: the sim host's launch exits 0" $?
grep -qE "^match .* outcome OUTCOME_(RED_WIN|BLUE_WIN|DRAW) " "$run/realtime/sim/bridge.log"
check "${loss}% loss, real time: the match ends with a final outcome" $?
report realtime "real time x4, ${loss}% loss"
echo "packets dropped: $((d1 - d0)) in the lockstep match, $(($(lan_dropped) - d1)) in the real-time match"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
