#!/usr/bin/env bash
# DDS Security across the namespaced LAN (tests/deploy/lan/netns.sh), on each vendor in turn (one
# vendor per secure fleet). `swarm security init` makes the material of
# deploy/fleets/lan-3v3.yaml; a secure bridge runs in the sim host (real time, no agents:
# it publishes poses and match status). Then, each with its positive control:
#  - a participant without a certificate discovers and reads nothing (status, poses);
#  - red's agent certificate may not read blue's team topics;
#  - a participant with a valid blue agent certificate cannot write red's P or red's
#    velocity commands: its writes never reach red's agent (nor the bridge), while red's
#    command center (P) and red's agent (commands) do get through;
#  - an agent certificate may not publish poses (only the bridge may);
#  - a tampered permissions file is refused (participant not created; verify fails).
# Usage: security_test.sh BIN_DIR SOURCE_DIR [VENDORS]   (exit 77: skipped)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
LAN_BIN=$bin
source tests/deploy/lan/netns.sh
at_exit() { lan_down; }
vendors=${3:-cyclone fast}
command -v openssl > /dev/null || lan_skip "openssl is not installed"
fleet=deploy/fleets/lan-3v3.yaml
lan_up $fleet || { echo "FAIL: could not build the namespaced LAN"; exit 1; }
timeout 60 "$LAN_BIN/swarm-security" init $fleet --out "$run/sec" > "$run/init.out" 2>&1
check "swarm security init" $?
sec=$run/sec
printf 'kind: lan\ninterface: eth0\ndiscovery: multicast\nmax_participants_per_host: 16\n' > "$run/net.yaml"
on() { local h=$1; shift; ip netns exec "$(lan_ns "$h")" timeout 30 "$@"; }

# Tampered permissions: one partition changed inside the signed document.
cp -r "$sec/agent-1" "$run/tampered"
sed -i 's|<partition>red</partition>|<partition>blue</partition>|' "$run/tampered/permissions.p7s"
"$LAN_BIN/swarm-security" verify "$run/tampered" > "$run/verify.out" 2>&1
[[ $? -eq 1 ]] && grep -q "FAIL  permissions signed" "$run/verify.out"
check "swarm security verify finds the tampered permissions" $?
"$LAN_BIN/swarm-security" verify "$sec/agent-1" > /dev/null 2>&1
check "swarm security verify accepts agent-1's folder" $?

for vendor in $vendors; do
  dds=(--network "$run/net.yaml" --domain 42 --backend "$vendor" --log-level error)
  echo_on() {  # echo_on HOST CERT TOPIC PARTITION TIMEOUT: exit code of swarm echo --count 1
    local cert=()
    [[ -n $2 ]] && cert=(--security "$2")
    on "$1" "$LAN_BIN/swarm-echo" "$3" --partition "$4" --count 1 --timeout "$5" "${dds[@]}" "${cert[@]}" > "$run/echo.out" 2>&1
  }
  probe_on() {  # probe_on HOST CERT TOPIC PARTITION: background writer for 5 s
    on "$1" "$LAN_BIN/security_probe" "$3" --partition "$4" --duration 5 "${dds[@]}" --security "$2" > "$run/probe.out" 2>&1 &
    probe=$!
  }
  ip netns exec "$(lan_ns sim)" timeout 120 "$LAN_BIN/swarm-bridge" --speed 1 --matches 1 "${dds[@]}" \
    --security "$sec/bridge" > "$run/bridge-$vendor.log" 2>&1 &
  bridge=$!
  # The recorder's certificate reading the match status (bounded: 10 s) shows the bridge up.
  echo_on base "$sec/record" swarm/world/status "" 10
  status_read=$?
  kill -0 $bridge 2>/dev/null
  check "$vendor: the secure bridge starts" $?
  check "$vendor: the recorder's certificate reads the match status" $status_read
  echo_on base "" swarm/world/status "" 5
  [[ $? -eq 1 ]]
  check "$vendor: no certificate: the match status is not read" $?
  echo_on base "" swarm/mocap/pose "" 3
  [[ $? -eq 1 ]]
  check "$vendor: no certificate: no pose is read" $?
  echo_on red1 "$sec/agent-1" swarm/agent/state blue 3
  [[ $? -ne 0 ]]
  check "$vendor: red's agent may not read blue's agent states" $?

  probe_on base "$sec/center-red" swarm/decision/transition red
  echo_on red1 "$sec/agent-1" swarm/decision/transition red 8
  check "$vendor: red's command center's P reaches red's agent" $?
  wait $probe
  probe_on blue1 "$sec/agent-4" swarm/decision/transition red
  echo_on red1 "$sec/agent-1" swarm/decision/transition red 6
  [[ $? -eq 1 ]]
  check "$vendor: a blue certificate's P never reaches red's agent" $?
  wait $probe
  grep -qE "^(wrote|writer refused)" "$run/probe.out"
  check "$vendor: blue's P writer ran ($(grep -E "^(wrote|writer refused)" "$run/probe.out" | cut -c1-90))" $?

  probe_on red1 "$sec/agent-1" swarm/cmd/velocity red
  echo_on sim "$sec/bridge" swarm/cmd/velocity red 8
  check "$vendor: red's agent's velocity command reaches the bridge" $?
  wait $probe
  probe_on blue1 "$sec/agent-4" swarm/cmd/velocity red
  echo_on sim "$sec/bridge" swarm/cmd/velocity red 6
  [[ $? -eq 1 ]]
  check "$vendor: a blue certificate's command in red's partition never reaches the bridge" $?
  wait $probe
  grep -qE "^(wrote|writer refused)" "$run/probe.out"
  check "$vendor: blue's command writer ran ($(grep -E "^(wrote|writer refused)" "$run/probe.out" | cut -c1-90))" $?

  probe_on red1 "$sec/agent-1" swarm/mocap/pose ""
  wait $probe
  grep -qE "writer refused|, 0 readers matched" "$run/probe.out"
  check "$vendor: an agent may not publish poses ($(grep -E "^(wrote|writer refused)" "$run/probe.out" | cut -c1-90))" $?

  echo_on red1 "$run/tampered" swarm/world/status "" 3
  rc=$?
  [[ $rc -eq 2 ]] && grep -q "could not create a participant" "$run/echo.out"
  check "$vendor: a tampered permissions file is refused (exit $rc)" $?

  kill -INT $bridge 2>/dev/null
  wait $bridge
done

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
