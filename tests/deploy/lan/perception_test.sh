#!/usr/bin/env bash
# Camera localisation in a fleet (issue #18): the 3v3 dropout match (deploy/manifests/3v3-dropout.yaml:
# motion capture out from 5 s to 15 s of sim time) across the namespaced LAN (netns.sh), with
# `swarm perception` placed on the base station by the fleet file (`perception topic`: the
# bridge's synthetic overhead camera on the sim host), with DDS Security on: perception has
# its own certificate, whose permissions let it publish only the camera poses. The match
# ends normally; every agent alive at the dropout switches to the camera poses that travel
# from the base station, and those alive at its end switch back; perception ran in the base
# station's namespace with its certificate and published poses from good frames.
# Usage: perception_test.sh BIN_DIR SOURCE_DIR        (exit 77: skipped, no root or no netns)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
LAN_BIN=$bin
source tests/deploy/lan/netns.sh
at_exit() { lan_down; }

fleet=$run/fleet.yaml
sed "s|^manifest: .*|manifest: deploy/manifests/3v3-dropout.yaml|; s|, center red|, perception topic|" \
  deploy/fleets/lan-3v3.yaml > "$fleet.plain"
timeout 60 "$LAN_BIN/swarm-security" init "$fleet.plain" --out "$run/sec" > "$run/sec.out" 2>&1
check "swarm security init makes the fleet's material, perception's too" $?
[[ -f $run/sec/perception/permissions.xml ]] && ! grep -q "swarm/cmd/" "$run/sec/perception/permissions.xml"
check "perception's permissions name no command topic" $?
sed "s|^security: none|security: $run/sec|" "$fleet.plain" > "$fleet"
lan_up "$fleet" || { echo "FAIL: could not build the namespaced LAN"; exit 1; }

for h in base red1 red2 red3 blue1 blue2 blue3; do
  lan_start "$h" "$fleet" --run-dir "$run/$h" --log-level info --timeout 220
done
lan_start sim "$fleet" --run-dir "$run/sim" --log-level info --timeout 200 > "$run/sim.out" 2>&1
wait "${LAN_PID[sim]}"
check "the sim host's launch exits 0" $?
LAN_PID[sim]=
lan_stop base red1 red2 red3 blue1 blue2 blue3
match=$(grep "^match" "$run/sim/bridge.log")
echo "$match" | cut -c1-120
grep -qE "outcome OUTCOME_(RED_WIN|BLUE_WIN|DRAW)" <<<"$match"
check "the match ends normally" $?
ticks=$(awk '{for (i = 1; i < NF; i++) if ($i == "ticks") print $(i + 1)}' <<<"$match")
[[ -n "$ticks" && "$ticks" -gt 150 ]]
check "the match outlasts the dropout (${ticks:-?} ticks)" $?

grep -h "pose source" "$run"/*/agent-*.log | sed 's/^\[[^]]*\] //'
kill_tick() { grep -oE "tick [0-9]+: vehicle $1 destroyed" "$run/sim/bridge.log" | awk '{print $2 + 0}'; }
hosts=(red1 red2 red3 blue1 blue2 blue3)
back=0
for i in 1 2 3 4 5 6; do
  log=$(ls "$run/${hosts[$((i - 1))]}"/agent-0$i.log)
  k=$(kill_tick $i)
  # "Alive at" with a second's margin: a vehicle destroyed on the very tick the source
  # changes never decides on the new one.
  if [[ -z "$k" || "$k" -ge 60 ]]; then  # alive at 6 s (the dropout starts at 5 s)
    grep -q "agent $i: pose source mocap -> camera at 5\.[0-9] s" "$log"
    check "agent $i (on ${hosts[$((i - 1))]}) switches to the base station's camera poses at the dropout" $?
  fi
  if [[ -z "$k" || "$k" -ge 160 ]]; then  # alive at 16 s (the dropout ends at 15 s)
    grep -q "agent $i: pose source camera -> mocap at 15\.[0-9] s" "$log"
    check "agent $i (alive at 16 s) switches back to mocap" $?
    back=$((back + 1))
  fi
done
[[ $back -ge 1 ]]
check "some agent outlives the dropout ($back)" $?

p=$(grep "^perception frames" "$run/base/perception.log")
echo "$p"
grep -qE "^perception frames [0-9]+ bad 0 poses [1-9][0-9]+ " <<<"$p"
check "perception on the base station published poses from good frames" $?
grep -q "security $run/sec/perception" "$run/base/perception.log"
check "perception ran with its own certificate and permissions" $?
grep -qE "[^0-9]${LAN_ADDR[base]//./\\.}[^0-9]" "$run/base/perception.log"
check "perception used the base station's eth0 address ${LAN_ADDR[base]}" $?

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
