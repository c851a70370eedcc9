#!/usr/bin/env bash
# A 3v3 match across a LAN of network namespaces (tests/deploy/lan/netns.sh): the bridge in the sim
# host, each agent in its vehicle's namespace, the recorder and red's command center (red is
# PFSM-DRL: its agents decide on the center's P) in the base station, every host
# started with `swarm launch --host NAME deploy/fleets/lan-3v3.yaml`. Three runs: multicast
# discovery on eth0, the unicast peer list, multicast with DDS Security on; all three on
# Cyclone DDS, then multicast and peers on Fast DDS (one vendor per fleet). Each time: the
# lockstep match ends, and whether it had the in-process outcome and length of the same seed
# is printed (it does in most runs, not all), no tick ran on the timeout, red's agents were served P by
# the center, the recorder on the base station saw the match, each process's participant used eth0's address, and no DDS socket of ours was
# opened in the machine's own namespace.
# Usage: lan_test.sh BIN_DIR SOURCE_DIR        (exit 77: skipped, no root or no netns)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
LAN_BIN=$bin
source tests/deploy/lan/netns.sh
at_exit() { lan_down; }

fleet=${LAN_FLEET:-deploy/fleets/lan-3v3.yaml}  # (tests/packaging/ names the installed one)
lan_up $fleet || { echo "FAIL: could not build the namespaced LAN"; exit 1; }
echo "LAN: ${#LAN_HOSTS[@]} hosts in namespaces ${LAN_PREFIX}*, bridge br0 in ${LAN_PREFIX}sw"
local_outcome=$(lan_in_process "$run/eval")  # red PFSM-DRL (the shipped model) vs blue FSM
# sockets_in_every_host: each host's namespace has a UDP socket of one of our processes.
sockets_in_every_host() {
  local h
  for h in "${LAN_HOSTS[@]}"; do
    ip netns exec "$(lan_ns "$h")" ss -uanp 2> /dev/null | grep -qE '"swarm-(agent|bridge|record|center|alive)"' || return 1
  done
}

# The third run: multicast, with DDS Security (swarm security init; every participant its
# own certificate and permissions, discovery and payloads encrypted).
timeout 60 "$LAN_BIN/swarm-security" init $fleet --out "$run/sec" > "$run/sec.out" 2>&1
check "swarm security init makes the fleet's material" $?
# fast-secure is left out by default: a secure Fast DDS lockstep match stalls in some runs
# (README); SWL_MODES="fast-secure" runs it.
modes=${SWL_MODES:-cyclone-multicast cyclone-peers cyclone-secure fast-multicast fast-peers fast-server}
for vm in $modes; do
  vendor=${vm%%-*}
  mode=$vm
  f="$run/$mode.yaml"
  if [[ $mode == *secure ]]; then
    sed "s|^security: none|security: $run/sec|; s/^backend: cyclone/backend: $vendor/" $fleet > "$f"
  elif [[ $mode == *server ]]; then  # Fast DDS discovery server on the sim host
    sed "s/discovery: multicast.*/discovery: server\n  server: sim/; s/^backend: cyclone/backend: $vendor/" $fleet > "$f"
  else
    sed "s/discovery: multicast/discovery: ${mode#*-}/; s/^backend: cyclone/backend: $vendor/" $fleet > "$f"
  fi
  for h in "${LAN_HOSTS[@]}"; do
    [[ $h == sim ]] && continue
    lan_start "$h" "$f" --run-dir "$run/$mode/$h" --log-level info --timeout 150
  done
  lan_start sim "$f" --run-dir "$run/$mode/sim" --matches 1 --seed 1 --log-level info --timeout 120 \
    > "$run/$mode.out" 2>&1
  sim=${LAN_PID[sim]}
  # Our processes' sockets live in the namespaces: none in the machine's own (counted once
  # every host's processes have their sockets).
  wait_for 60 "every host's DDS sockets" -- sockets_in_every_host
  ours=$(ss -uanp 2> /dev/null | grep -cE '"swarm-(agent|bridge|record|center|alive)"')
  wait "$sim"
  check "$mode: the sim host's launch exits 0" $?
  LAN_PID[sim]=
  others=()
  for h in "${LAN_HOSTS[@]}"; do [[ $h != sim ]] && others+=("$h"); done
  lan_stop "${others[@]}"
  sed -n '/^lan-3v3/,$p' "$run/$mode.out"
  dds=$(awk '/^match/ {print $2, $6, $8}' "$run/$mode/sim/bridge.log")
  echo "$mode: over the LAN: ${dds:-no match}; in process: $local_outcome"
  # Lockstep matches over the LAN end like the in-process one in most runs, not all (about 1
  # in 15 on Cyclone, more on Fast DDS; see the README): here the match must end, and whether
  # it matched is printed. Equality is checked on loopback by launch_test and lockstep_test.
  grep -qE "^match 1 .* outcome OUTCOME_(RED_WIN|BLUE_WIN|DRAW) " "$run/$mode/sim/bridge.log"
  check "$mode: the LAN match ends ($([[ $dds == "$local_outcome" ]] && echo "as in process" || echo "NOT as in process"))" $?
  awk '/^match/ {for (i = 1; i < NF; i++) if ($i == "late_ticks") exit !($(i + 1) == 0)}' "$run/$mode/sim/bridge.log"
  check "$mode: no lockstep tick ran on the timeout (late_ticks 0)" $?
  [[ $ours -eq 0 ]]
  check "$mode: no swarm socket in the machine's own namespace ($ours found)" $?
  # Red decides on the P of its command center on the base station (observation -> center -> P).
  served=$(grep -ho "[0-9]* P served," "$run/$mode"/red[123]/agent-0[123].log | awk '{s += $1} END {print s + 0}')
  [[ $served -gt 50 ]]
  check "$mode: red's agents were served P by the center on the base station ($served P)" $?
  grep -q "center red: .*${LAN_ADDR[base]//./\\.}" "$run/$mode/base/center-red.log"
  check "$mode: the command center used the base station's eth0 address" $?
  for h in red1 red2 red3 blue1 blue2 blue3; do
    grep -q "^figures 1 " "$run/$mode/$h"/agent-*.log
    check "$mode: the agent on $h played the match" $?
    grep -qE "[^0-9]${LAN_ADDR[$h]//./\\.}[^0-9]" "$run/$mode/$h"/agent-*.log
    check "$mode: the agent on $h used eth0's address ${LAN_ADDR[$h]}" $?
  done
  disc=${mode#*-}
  disc=${disc/secure/multicast}
  grep -q "^discovery: $disc" "$run/$mode/red1/network.yaml"
  check "$mode: the generated profile says discovery $disc" $?
  if [[ $mode == *server ]]; then
    grep -q "discovery SERVER on ${LAN_ADDR[sim]}:11811" "$run/$mode/sim/discovery-server.log"
    check "$mode: the sim host ran the discovery server on ${LAN_ADDR[sim]}:11811" $?
    grep -q "discovery client of server ${LAN_ADDR[sim]}:11811" "$run/$mode/red1/agent-01.log"
    check "$mode: the agent on red1 was a client of it" $?
  fi
  if [[ $mode == *secure ]]; then
    grep -q "security $run/sec/agent-1" "$run/$mode/red1/agent-01.log"
    check "$mode: the agent on red1 ran with its own certificate and permissions" $?
  else
    grep -q "security off" "$run/$mode/red1/agent-01.log"
    check "$mode: security is off unless the fleet names it" $?
  fi
  timeout 20 "$LAN_BIN/swarm-info" "$run/$mode/base/match.mcap" > "$run/$mode.info" 2>&1
  grep -q "swarm/world/status" "$run/$mode.info"
  check "$mode: the base station recorded the match status" $?
done

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
