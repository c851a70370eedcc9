#!/usr/bin/env bash
# Through DDS: the bridge in lockstep (Cyclone DDS) with scripted vehicles in another
# process (Fast DDS) plays the same matches, bit for bit, as the in-process core with the
# same inputs: the world hashes must be equal. Usage: lockstep_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
domain=141
seed=7
"$bin/swarm-scripted" --seed $seed --backend fast --domain $domain --duration 60 &
scripted=$!
at_exit() { kill $scripted 2>/dev/null; wait $scripted 2>/dev/null; }
dds=$(timeout 60 "$bin/swarm-bridge" --lockstep --seed $seed --matches 3 --backend cyclone --domain $domain \
      --log-level warn | awk '/^match/ {print $2, $10}')
local=$("$bin/swarm-sim" --script wander --seed $seed --matches 3 --log-level warn |
        awk '/^match/ {for (i = 1; i <= NF; i++) if ($i == "hash") h = $(i + 1); sub(",", "", h); print $2, h}')
echo "over DDS:   $(echo $dds)"
echo "in process: $(echo $local)"
[[ -n "$dds" && "$dds" == "$local" ]]
check "the lockstep matches over DDS have the in-process world hashes" $?

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
