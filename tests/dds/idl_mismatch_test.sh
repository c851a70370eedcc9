#!/usr/bin/env bash
# A fleet mixing builds (issue #15): a participant announcing another IDL hash (idl_probe)
# floods a lockstep 3v3 match with forged sim clocks (tick 999999) and full-speed velocity
# commands for every vehicle, in every partition, from before the match starts to after it
# ends. Read, they wreck it (the control run: the probe on this build's hash); refused, the match ends with the outcome and length of the
# in-process run of the same seed (`swarm play`). The processes name the probe (its name,
# host and both hashes) in their logs, once each; `swarm topics --peers` lists it
# as another IDL and exits 1. On Cyclone DDS and Fast DDS.
# Usage: idl_mismatch_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
at_exit() { [[ -n ${probe:-} ]] && kill "$probe" 2> /dev/null && wait "$probe" 2> /dev/null; }

local=$("$bin/swarm-play" --red fsm --blue ifelse --matches 1 --seed 1 | awk '/^match/ {print $2, $6, $8}')
for vendor in cyclone fast; do
  d=228
  [[ $vendor == fast ]] && d=229
  sed "s/^backend: cyclone/backend: $vendor/" deploy/manifests/3v3.yaml > "$run/$vendor.yaml"
  "$bin/idl_probe" --backend $vendor --domain $d --duration 120 > "$run/probe-$vendor.out" 2>&1 &
  probe=$!
  expect 1 "OTHER IDL: its samples are not read" -- "$bin/swarm-topics" --peers --backend $vendor --domain $d --wait 2
  out=$(timeout 150 "$bin/swarm-launch" "$run/$vendor.yaml" --matches 1 --seed 1 --run-dir "$run/$vendor" --domain $d \
        --log-level info 2>&1)
  check "$vendor: the match runs to its end beside the probe" $?
  kill "$probe" 2> /dev/null
  wait "$probe" 2> /dev/null
  probe=
  dds=$(awk '/^match/ {print $2, $6, $8}' "$run/$vendor/bridge.log")
  echo "$vendor: over DDS with the probe: ${dds:-no match}; in process: $local"
  [[ -n $dds && $dds == "$local" ]]
  check "$vendor: the forged clocks and commands changed nothing (the in-process outcome and length)" $?
  # Each process that discovers the probe names it once (a short lockstep match on Fast DDS
  # may end before the bridge has discovered it at all).
  named=0 twice=0
  for log in "$run/$vendor"/agent-0*.log "$run/$vendor/bridge.log"; do
    n=$(grep -c "participant idl-probe on host .* has IDL hash 0123456789abcdef, this one .*: its samples are not read" "$log")
    ((n >= 1)) && named=$((named + 1))
    ((n > 1)) && twice=$((twice + 1))
  done
  [[ $named -ge 1 && $twice -eq 0 ]]
  check "$vendor: the processes name the probe, each once ($named of 7 named it, $twice more than once)" $?
  grep -q "samples written" "$run/probe-$vendor.out" || grep -q "idl-probe: announcing" "$run/probe-$vendor.out"
  check "$vendor: the probe was writing" $?
done

# The control: the same probe announcing this build's IDL is read, and its forged traffic
# wrecks the match (it does not end as in process within 20 s).
"$bin/idl_probe" --backend cyclone --domain 228 --duration 60 --idl "$("$bin/swarm" --version | sed 's/.*IDL \([0-9a-f]*\).*/\1/')" \
  > "$run/probe-same.out" 2>&1 &
probe=$!
timeout 60 "$bin/swarm-launch" deploy/manifests/3v3.yaml --matches 1 --seed 1 --run-dir "$run/same" --domain 228 \
  --timeout 20 --log-level warn > "$run/same.out" 2>&1
kill "$probe" 2> /dev/null
wait "$probe" 2> /dev/null
probe=
dds=$(awk '/^match/ {print $2, $6, $8}' "$run/same/bridge.log" 2> /dev/null)
echo "control (the probe on this build's IDL): ${dds:-no match finished}"
[[ $dds != "$local" ]]
check "control: read, the same forged traffic wrecks the match" $?

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
