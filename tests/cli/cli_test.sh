#!/usr/bin/env bash
# The `swarm` commands as a user runs them: help, exit codes, and clear errors for bad input.
# Usage: cli_test.sh BIN_DIR SOURCE_DIR
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
expect 0 "usage: swarm <command>" -- "$bin/swarm" --help
expect 2 "usage: swarm <command>" -- "$bin/swarm"
expect 2 "'launch-rockets' is not a swarm command" -- "$bin/swarm" launch-rockets
for c in topics echo demo bench record replay info render bridge sim scripted agent play launch security alive discovery-server perception train center eval; do
  expect 0 "Usage" -- "$bin/swarm" $c --help
done
expect 0 "swarm_idl::VehiclePose" -- "$bin/swarm" topics
expect 2 "--network loopback: the profile has no 'discovery: server'" -- "$bin/swarm" discovery-server
expect 2 "the discovery server is a Fast DDS participant (--backend fast)" -- "$bin/swarm" discovery-server --backend cyclone
expect 0 "@final struct Motion2D" -- "$bin/swarm" topics swarm/mocap/pose --idl
expect 2 "unknown topic 'swarm/nope'" -- "$bin/swarm" topics swarm/nope
expect 2 "unknown topic 'swarm/nope'" -- "$bin/swarm" echo swarm/nope
expect 2 "unknown backend 'opendds'" -- "$bin/swarm" echo swarm/mocap/pose --backend opendds
expect 2 "--domain: 999 is out of range [0, 230]" -- "$bin/swarm" echo swarm/mocap/pose --domain 999
expect 2 "refused: a vendor's default configuration" -- "$bin/swarm" echo swarm/mocap/pose --network vendor-default
printf 'kind: lan\ninterface: eth0\ndiscovery: [multicast\n' > "$run/bad.yaml"
expect 2 "$run/bad.yaml:4:1: malformed YAML" -- "$bin/swarm" echo swarm/mocap/pose --network "$run/bad.yaml"
printf 'kind: lan\ninterface: nope0\ndiscovery: multicast\n' > "$run/nope.yaml"
expect 2 "interface 'nope0' does not exist" -- "$bin/swarm" echo swarm/mocap/pose --network "$run/nope.yaml"
expect 1 "got 0 of 1 samples" -- "$bin/swarm" echo swarm/decision/transition --backend inproc --count 1 --timeout 0.2  # every team
expect 2 "--log-level: unknown level 'loud'" -- "$bin/swarm" echo swarm/mocap/pose --log-level loud
expect 1 "got 0 of 1 samples" -- "$bin/swarm" echo swarm/mocap/pose --backend inproc --count 1 --timeout 0.2
expect 2 "unknown decider 'mcts'" -- "$bin/swarm" play --red mcts
expect 2 "--team: expected red or blue" -- "$bin/swarm" agent --id 1 --team green
expect 2 "--id 9: team red has ids 1..3" -- "$bin/swarm" agent --id 9 --team red
expect 2 "nope.pt: no such model file" -- "$bin/swarm" center --team red --model nope.pt
expect 2 "--team: expected red or blue" -- "$bin/swarm" center --team green --model nope.pt
expect 2 "--model nope.pt: nope.pt: no such model file" -- "$bin/swarm" eval --model nope.pt
expect 2 "unknown decider 'chess'" -- "$bin/swarm" eval --deciders chess --no-plots -o "$run/ev"
expect 2 "--sides: 'green': expected red, blue or both" -- "$bin/swarm" eval --sides green --no-plots -o "$run/ev"
expect 2 "--sides both: with --dds the tested player takes one side per run" -- "$bin/swarm" eval --dds --sides both --no-plots -o "$run/ev"
expect 2 "--enemy-model x.pt: the enemy's decider is fsm; only pfsm-drl runs a network" -- "$bin/swarm" eval --enemy-model x.pt --no-plots -o "$run/ev"
expect 2 "--enemy: 'ifelse:x.pt': ifelse takes no file" -- "$bin/swarm" eval --enemy ifelse:x.pt --no-plots -o "$run/ev"
expect 2 "--enemy-model nope.pt: nope.pt: no such model file" -- "$bin/swarm" eval --enemy pfsm-drl --enemy-model nope.pt --no-plots -o "$run/ev"
expect 2 "--compare: 'fsm:x.pt': fsm takes no file" -- "$bin/swarm" eval --compare fsm:x.pt fsm --no-plots -o "$run/ev"
expect 2 "--deciders excludes --compare" -- "$bin/swarm" eval --compare fsm ifelse --deciders fsm --no-plots -o "$run/ev"
expect 2 "--compare: At least 2 required" -- "$bin/swarm" eval --compare fsm --no-plots -o "$run/ev"
expect 2 "--red-model x.pt: red's decider is fsm; only pfsm-drl runs a network" -- "$bin/swarm" play --red fsm --red-model x.pt
expect 2 "--blue-policy p.txt: blue's decider is pfsm-drl; only pfsm-rl runs a linear policy" -- "$bin/swarm" play --blue pfsm-drl --blue-policy p.txt
expect 2 "--red pfsm-rl:nope.txt: policy nope.txt: cannot open the file" -- "$bin/swarm" play --red pfsm-rl:nope.txt
printf 'ppo:\n  clip: 0.2\n  gama: 0.9\n' > "$run/t.yaml"
expect 2 "$run/t.yaml:3:3: field 'ppo.gama': unknown field" -- "$bin/swarm" train --config "$run/t.yaml" -o "$run/t.pt"
expect 2 "manifest nope.yaml: cannot open the file" -- "$bin/swarm" launch nope.yaml
printf 'name: x\nteam_size: 3\nred: {decider: chess}\n' > "$run/m.yaml"
expect 2 "field 'red.decider': unknown decider 'chess'" -- "$bin/swarm" launch "$run/m.yaml"
# Fleets (LAN) and DDS Security: bad input is refused before anything runs.
expect 2 "--host nope: no such host in deploy/fleets/lan-3v3.yaml (hosts: sim, base" -- "$bin/swarm" launch --host nope deploy/fleets/lan-3v3.yaml
expect 0 "--network runs/" -- "$bin/swarm" launch --host red1 deploy/fleets/lan-3v3.yaml --dry-run
expect 0 "discovery: multicast" -- "$bin/swarm" launch --host red1 deploy/fleets/lan-3v3.yaml --dry-run
expect 0 "/share/swarm/models/pfsm-drl.pt --backend cyclone --domain 42" -- "$bin/swarm" launch --host base deploy/fleets/lan-3v3.yaml --dry-run
sed 's|^manifest: .*|manifest: deploy/manifests/3v3.yaml|' deploy/fleets/lan-3v3.yaml > "$run/f3.yaml"
expect 2 "host base runs 'center red', but manifest deploy/manifests/3v3.yaml gives team red no model (decider fsm)" -- \
  "$bin/swarm" launch --host red1 "$run/f3.yaml" --dry-run
sed 's|, center red||' deploy/fleets/lan-3v3.yaml > "$run/f4.yaml"
expect 2 "gives team red a model (P from a command center), but no host runs 'center red'" -- \
  "$bin/swarm" launch --host red1 "$run/f4.yaml" --dry-run
printf 'name: x\nhosts:\n  - {name: a, address: 10.0.0.1, run: [bridge, agent 0]}\n' > "$run/f.yaml"
expect 2 "f.yaml:3:48: field 'hosts[0].run[1]': 'agent N' needs a vehicle id N >= 1" -- "$bin/swarm" launch --host a "$run/f.yaml"
expect 2 "not a folder (make one with \`swarm security init\`)" -- "$bin/swarm" echo swarm/mocap/pose --security /nonexistent
mkdir -p "$run/p" && touch "$run/p/"{identity_ca.pem,cert.pem,key.pem,permissions_ca.pem,governance.p7s,permissions.p7s}
expect 2 "in-process backend has no DDS Security" -- "$bin/swarm" echo swarm/mocap/pose --backend inproc --security "$run/p"
rm "$run/p/governance.p7s"
expect 2 "governance.p7s is missing" -- "$bin/swarm" echo swarm/mocap/pose --security "$run/p"
expect 2 "A subcommand is required" -- "$bin/swarm" security
printf 'name: x\nmanifest: missing.yaml\nhosts:\n  - {name: a, address: 10.0.0.1, run: [bridge]}\n' > "$run/f2.yaml"
expect 2 "manifest missing.yaml: cannot open the file" -- "$bin/swarm" security init "$run/f2.yaml" --out "$run/sec"
# One range per value, whether a file or a flag sets it (swarm/core/limits.hpp, issue #17):
# the same words, exit 2, the flag or the field named; nothing runs, nothing is created.
expect 2 "--team-size: 0 is out of range [1, 500]" -- "$bin/swarm" launch deploy/manifests/3v3.yaml --team-size 0 --dry-run
printf 'name: x\nteam_size: 0\n' > "$run/m0.yaml"
expect 2 "$run/m0.yaml:2:12: field 'team_size': 0 is out of range [1, 500]" -- "$bin/swarm" launch "$run/m0.yaml" --dry-run
expect 2 "--team-size: 10000 is out of range [1, 500]" -- "$bin/swarm" launch deploy/manifests/3v3.yaml --team-size 10000
expect 2 "team size 100: 201 processes on this host, more than the 120 DDS participants" -- \
  "$bin/swarm" launch deploy/manifests/3v3.yaml --team-size 100 --dry-run
expect 2 "--matches: 0 is out of range [1, 10000000]" -- "$bin/swarm" launch deploy/manifests/3v3.yaml --matches 0
expect 2 "--seed: must be at least 0, got -1" -- "$bin/swarm" launch deploy/manifests/3v3.yaml --seed -1
expect 2 "--timeout: -1 is out of range [0, 10000000]" -- "$bin/swarm" launch deploy/manifests/3v3.yaml --timeout -1
expect 2 "--decision-period: 'nan' is not a finite number" -- "$bin/swarm" play --decision-period nan
expect 2 "--decision-period: 0 is out of range [0.01, 60]" -- "$bin/swarm" launch deploy/manifests/3v3.yaml --decision-period 0
printf 'name: x\ndecision_period_s: .nan\n' > "$run/m1.yaml"
expect 2 "field 'decision_period_s': nan is out of range [0.01, 60]" -- "$bin/swarm" launch "$run/m1.yaml" --dry-run
expect 2 "--games: -1 is out of range [1, 10000000]" -- "$bin/swarm" eval --games -1 --no-plots -o "$run/ev"
expect 2 "--sizes: -3 is out of range [1, 500]" -- "$bin/swarm" eval --sizes 3,-3 --no-plots -o "$run/ev"
expect 2 "--episodes: 0 is out of range [1, 10000000]" -- "$bin/swarm" train --episodes 0 -o "$run/t0.pt"
expect 2 "--threads: 0 is out of range [1, 64]" -- "$bin/swarm" center --team red --threads 0 --model deploy/models/pfsm-drl.pt
expect 2 "--samples: -1 is out of range [1, 100000000]" -- "$bin/swarm" bench latency --samples -1
expect 2 "--matches: 0 is out of range [1, 10000000]" -- "$bin/swarm" bridge --matches 0
expect 2 "--seed: must be at least 0, got -1" -- "$bin/swarm" bridge --seed -1
expect 2 "--start-timeout: -1 is out of range [0, 10000000]" -- "$bin/swarm" bridge --start-timeout -1
expect 2 "--matches: -2 is out of range [1, 10000000]" -- "$bin/swarm" sim --matches -2
expect 2 "--count: -1 is out of range [0, 1000000000]" -- "$bin/swarm" echo swarm/mocap/pose --count -1
expect 2 "--timeout: -0.5 is out of range [0, 10000000]" -- "$bin/swarm" echo swarm/mocap/pose --timeout -0.5
expect 2 "--fusion-blend: -1 is out of range [0, 3600]" -- "$bin/swarm" agent --id 1 --team red --fusion-blend -1
expect 2 "--matrix-wait: 70000 is out of range [0, 60000]" -- "$bin/swarm" agent --id 1 --team red --matrix-wait 70000
expect 2 "--pose-timeout: 'nan' is not a finite number" -- "$bin/swarm" agent --id 1 --team red --pose-timeout nan
expect 2 "--duration: -1 is out of range [0, 10000000]" -- "$bin/swarm" agent --id 1 --team red --duration -1
expect 2 "--reload-period: 0 is out of range [0.01, 3600]" -- \
  "$bin/swarm" center --team red --reload-period 0 --model deploy/models/pfsm-drl.pt
expect 2 "--batch-window: -1 is out of range [0, 60000]" -- \
  "$bin/swarm" center --team red --batch-window -1 --model deploy/models/pfsm-drl.pt
expect 2 "--period: 0 is out of range [0.01, 3600]" -- "$bin/swarm" alive --period 0
expect 2 "--stale: 'nan' is not a finite number" -- "$bin/swarm" alive --stale nan
expect 2 "--duration: -1 is out of range [0, 10000000]" -- "$bin/swarm" discovery-server --duration -1
expect 2 "--domain: 999 is out of range [0, 230]" -- "$bin/swarm" eval --dds --domain 999 --no-plots -o "$run/ev"
expect 2 "--domain: 225 is out of range [0, 218]" -- "$bin/swarm" bench latency --domain 225
expect 2 "--domain: -1 is out of range [0, 230]" -- "$bin/swarm" bench perception --domain -1
expect 2 "--folder-rate: 0 is out of range [0.01, 10000]" -- "$bin/swarm" perception --folder-rate 0
expect 2 "--count: 0 is out of range [1, 100000000]" -- "$bin/swarm" demo --count 0
expect 2 "--rate: 0 is out of range [0.01, 10000]" -- "$bin/swarm" demo talk --rate 0
expect 2 "--settle: -1 is out of range [0, 10000000]" -- "$bin/swarm" replay "$run/none.mcap" --settle -1
expect 2 "--rate: 0 is out of range [0.01, 1000]" -- "$bin/swarm" replay "$run/none.mcap" --rate 0
expect 2 "--timeout: -1 is out of range [0, 10000000]" -- "$bin/swarm" perception --timeout -1
expect 2 "--count: -5 is out of range [0, 1000000000]" -- "$bin/swarm" perception --count -5
expect 2 "-o $run/no/such/x: the folder $run/no/such does not exist" -- "$bin/swarm" eval -o "$run/no/such/x" --no-plots
[[ ! -e $run/no ]]
check "a refused output folder creates nothing" $?
(cd "$run" && "$bin/swarm" eval -o out/deep/er --games 1 --sizes 3 --deciders fsm --no-plots --log-level warn > /dev/null 2>&1) &&
  [[ -f $run/out/deep/er/results.md ]]
check "under the working directory missing folders are made (eval -o out/deep/er)" $?
expect 2 "--out /proc/swarm-x: No such file or directory" -- "$bin/swarm" security init deploy/fleets/lan-3v3.yaml --out /proc/swarm-x
# What a child would refuse at its start, launch refuses first, with the reason in its own output.
printf 'name: x\nred: {decider: pfsm-drl, model: %s/nope.pt}\n' "$run" > "$run/mm.yaml"
expect 2 "--model of center-red: $run/nope.pt: no such file" -- "$bin/swarm" launch "$run/mm.yaml"
printf 'name: x\nred: {decider: pfsm-rl, policy: %s/nope.txt}\n' "$run" > "$run/mp.yaml"
expect 2 "--policy of agent-01: $run/nope.txt: no such file" -- "$bin/swarm" launch "$run/mp.yaml"
printf 'name: x\nscenario: %s/no-scenario.yaml\n' "$run" > "$run/ms.yaml"
expect 2 "scenario $run/no-scenario.yaml: cannot open the file" -- "$bin/swarm" launch "$run/ms.yaml"
expect 2 "--domain: 999 is out of range [0, 230]" -- "$bin/swarm" launch deploy/manifests/3v3.yaml --domain 999
# An agent waiting at start for its teammates (10 s) answers SIGTERM at once (#17): it must be
# gone within 3 s, and exit 0 (it is killed afterwards if it is not).
"$bin/swarm-agent" --id 1 --team red --domain 152 --log-level info > "$run/agent.log" 2>&1 &
agent=$!
wait_for 10 "the agent's participant" -- log_has "$run/agent.log" "agent 1 \(red, fsm\): Cyclone DDS"
kill -TERM $agent
gone() { ! kill -0 "$agent" 2> /dev/null; }
wait_for 3 "the agent to stop on SIGTERM" -- gone
stopped=$?
kill -KILL $agent 2> /dev/null
wait $agent
rc=$?
[[ $stopped -eq 0 && $rc -eq 0 ]]
check "an agent waiting for its teammates stops on SIGTERM within 3 s (exit $rc)" $?
# Two processes, two vendors: echo on one prints what the demo talker on the other writes.
expect 0 "received 3 samples from the fast talker" -- "$bin/swarm" demo --count 3 --talker fast --listener cyclone
expect 0 "received 3 samples from the cyclone talker" -- "$bin/swarm" demo --count 3 --talker cyclone --listener fast

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
