#!/usr/bin/env bash
# Forged RTPS packets on the LAN (tests/deploy/lan/netns.sh): the 3v3 fleet of
# deploy/fleets/lan-3v3.yaml plays a lockstep match while an intruder on the same switch (a
# namespace of its own, not a host of the fleet) runs rtps_forge: it hears the swarm's traffic
# (the switch floods every frame, as a shared radio medium does) and sends mutated copies of it
# back to where they went, 2,000 datagrams a second, sequence numbers moved ahead, bytes flipped,
# datagrams cut short, each still claiming a real participant's GUID prefix.
#  - Without DDS Security the forgeries are taken for the real traffic: the match is not the
#    in-process one, and when it stalls (most ticks late, or the median command at the agents'
#    300 ms wait) the sim host's `swarm launch` must say so and exit non-zero.
#  - With DDS Security (payloads and submessages encrypted, and signed) forgeries of anything but
#    the participant announcements (SPDP, which DDS Security 1.1 leaves unprotected: rtps_forge
#    --target no-spdp) must change nothing: the match ends, no lockstep tick ran on the
#    timeout, launch exits 0; whether the outcome is the one played in process is printed
#    (LAN matches are not always; see lan_test.sh).
#  - With DDS Security and forged announcements (--target spdp or all) the run must not be
#    silently wrong: either it ends as above, or launch names the stalled or unfinished match
#    (or a process that died: Fast DDS 2.9.1 can be crashed, docs/lan.md) and exits non-zero.
#    What happened is printed.
# Each case also checks that the intruder heard the swarm and sent its forgeries.
# Usage: forge_test.sh BIN_DIR SOURCE_DIR [CASES]   CASES: VENDOR:off|on[:TARGET] words
#        (TARGET: all, the default, spdp or no-spdp), default
#        "cyclone:off cyclone:on:no-spdp cyclone:on:spdp"   (exit 77: skipped, no root or no netns)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
LAN_BIN=$bin
source tests/deploy/lan/netns.sh
at_exit() {
  [[ -n ${forger:-} ]] && kill -TERM "$forger" 2> /dev/null && wait "$forger" 2> /dev/null
  lan_down
}
cases=${3:-cyclone:off cyclone:on:no-spdp cyclone:on:spdp}
fleet=deploy/fleets/lan-3v3.yaml
lan_up $fleet || { echo "FAIL: could not build the namespaced LAN"; exit 1; }
lan_attach intruder 10.42.0.66 || { echo "FAIL: could not attach the intruder's namespace"; exit 1; }
# A switch that floods every frame (no address learning): the intruder hears unicast too.
ip -n "${LAN_PREFIX}sw" link set br0 type bridge ageing_time 0 || { echo "FAIL: br0 ageing_time"; exit 1; }
local_outcome=$(lan_in_process "$run/eval")
if [[ $cases == *:on* ]]; then
  timeout 60 "$LAN_BIN/swarm-security" init $fleet --out "$run/sec" > "$run/sec.out" 2>&1
  check "swarm security init makes the fleet's material" $?
fi

for c in $cases; do
  IFS=: read -r vendor security target <<< "$c"
  target=${target:-all}
  f="$run/$c.yaml"
  sed "s/^backend: cyclone/backend: $vendor/" $fleet > "$f"
  [[ $security == on ]] && sed -i "s|^security: none|security: $run/sec|" "$f"
  # The intruder listens first: it forges from the fleet's first datagram on.
  ip netns exec "$(lan_ns intruder)" timeout 120 "$LAN_BIN/rtps_forge" --interface eth0 --listen 30 --duration 100 \
    --target "$target" \
    --rate 2000 --seed 7 > "$run/$c.forge" 2>&1 &
  forger=$!
  for h in "${LAN_HOSTS[@]}"; do
    [[ $h == sim ]] && continue
    lan_start "$h" "$f" --run-dir "$run/$c/$h" --log-level info --timeout 150
  done
  lan_start sim "$f" --run-dir "$run/$c/sim" --matches 1 --seed 1 --max-steps 200 --log-level info --timeout 100 \
    > "$run/$c.out" 2>&1
  sim=${LAN_PID[sim]}
  wait "$sim"
  rc=$?
  LAN_PID[sim]=
  kill -INT "$forger" 2> /dev/null
  wait "$forger"
  forger=
  others=()
  for h in "${LAN_HOSTS[@]}"; do [[ $h != sim ]] && others+=("$h"); done
  lan_stop "${others[@]}"
  sed -n '/^lan-3v3/,$p' "$run/$c.out"
  cat "$run/$c.forge"
  sent=$(sed -n 's/.* sent \([0-9]*\) forgeries.*/\1/p' "$run/$c.forge")
  [[ ${sent:-0} -ge 1000 ]]
  check "$c: the intruder heard the swarm and sent its forgeries (${sent:-0})" $?
  dds=$(awk '/^match/ {print $2, $6, $8}' "$run/$c/sim/bridge.log")
  normal=0  # the run ended as a normal one: exit 0, the match over, no tick on the timeout, no stall named
  [[ $rc -eq 0 ]] && grep -qE "^match 1 .* outcome OUTCOME_(RED_WIN|BLUE_WIN|DRAW) " "$run/$c/sim/bridge.log" &&
    awk '/^match/ {for (i = 1; i < NF; i++) if ($i == "late_ticks") exit !($(i + 1) == 0)}' "$run/$c/sim/bridge.log" &&
    ! grep -q "stalled" "$run/$c.out" || normal=1
  named=1  # launch failed and said why: a stalled or unfinished match, or a process that died
  why="launch: (match 1 (stalled|did not finish)|[a-z0-9-]+ ended with signal)"
  [[ $rc -ne 0 ]] && grep -qE "$why" "$run/$c.out" && named=0
  grep -E "$why" "$run/$c.out"
  echo "$c: launch exit $rc, bridge: ${dds:-no match line}; in process: $local_outcome"
  if [[ $security == off ]]; then
    # The forgeries are taken for real traffic: the match is not the one played in process
    # (the attack is real: a positive control), and when they stall it launch must say so.
    # (They may also change the match without slowing it: without security nothing tells a
    # forged sample from a real one, the exposure docs/lan.md describes.)
    [[ $dds != "$local_outcome" || $rc -ne 0 ]]
    check "$c: without security the forgeries change the match" $?
    stalled=$(awk '/^match 1 / {for (i = 1; i < NF; i++) v[$i] = $(i + 1); print (v["rtt_p50_ms"] >= 300 || 2 * v["late_ticks"] > v["ticks"]) ? 1 : 0}' "$run/$c/sim/bridge.log")
    [[ ${stalled:-1} -eq 0 || $named -eq 0 ]]
    check "$c: a stalled match is named and launch exits non-zero ($([[ ${stalled:-1} -eq 1 ]] && echo stalled || echo "not stalled: changed without slowing"))" $?
  elif [[ $target == no-spdp ]]; then
    check "$c: with security, forgeries of all but the announcements change nothing ($([[ $dds == "$local_outcome" ]] && echo "as in process" || echo "NOT as in process"))" $normal
  else
    [[ $normal -eq 0 || $named -eq 0 ]]
    check "$c: with security and forged announcements the run is normal or launch names what went wrong" $?
  fi
done

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
