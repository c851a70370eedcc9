#!/usr/bin/env bash
# Distributed training across the namespaced LAN (tests/deploy/lan/netns.sh): the learner
# (`swarm train --workers 2`) on "base", a rollout worker (`swarm rollout`) on each of "w1" and
# "w2", multicast discovery on eth0 of each. Checked: both workers' samples are used; kill -9
# of w1 while it plays an order does not stop training (the learner takes it for dead and
# gives its matches to w2); a restarted worker rejoins and is used; kill -9 of the learner,
# restarted with --resume, continues from its checkpoint and the workers follow the new run;
# the run ends with every episode trained, the workers exit with the learner, and the final
# model loads in `swarm eval`. Then two data-parallel learners (`--learners 2`, c10d over
# Gloo) on base and w2 train with a worker on w1; and the shipped training fleet file
# (deploy/fleets/lan-train.yaml) runs by `swarm launch --host` on each host.
# Usage: training_test.sh BIN_DIR SOURCE_DIR [BACKEND]   (exit 77: skipped)
set -u
source "$2/tests/support/checks.sh"
test_init "$@"
LAN_BIN=$bin
source tests/deploy/lan/netns.sh
declare -A PID
at_exit() {
  local p
  for p in "${PID[@]}"; do kill -KILL "$p" 2> /dev/null; done
  lan_down
}
backend=${3:-cyclone}
CHECK_VERBOSE=1
fleet=$run/fleet.yaml
cat > "$fleet" << 'EOF'
name: lan-train
hosts:
  - {name: base, address: 10.43.0.3}
  - {name: w1, address: 10.43.0.11}
  - {name: w2, address: 10.43.0.12}
EOF
lan_up "$fleet" || { echo "FAIL: could not build the namespaced LAN"; exit 1; }
printf 'kind: lan\ninterface: eth0\ndiscovery: multicast\nmax_participants_per_host: 16\n' > "$run/net.yaml"
# A small network and many short matches: episodes of a few seconds, so that a kill lands in one.
cat > "$run/train.yaml" << 'EOF'
seed: 7
episodes: 9
matches_per_episode: 12
team_sizes: [5]
rollout_threads: 1
network: {stream_hidden: 16, hidden: 64}
ppo: {minibatch: 128, epochs: 2}
EOF
dds=(--network "$run/net.yaml" --domain 43 --backend "$backend")
common=(--config "$run/train.yaml" --max-steps 200 --log-level info)
worker() {  # worker HOST NAME: a rollout worker in HOST's namespace
  ip netns exec "$(lan_ns "$1")" "$bin/swarm-rollout" "${common[@]}" "${dds[@]}" --name "$2" --exit-with-learner \
    --duration 300 > "$run/$2.log" 2>&1 &
  PID[$2]=$!
}
learner() {  # learner NAME [FLAGS...]: the learner on base
  local name=$1
  shift
  ip netns exec "$(lan_ns base)" "$bin/swarm-train" "${common[@]}" "${dds[@]}" --workers 2 --worker-timeout 2 --wait 60 \
    -o "$run/model.pt" --export-model "$run/final.pt" "$@" > "$run/$name.log" 2>&1 &
  PID[$name]=$!
}
episodes_done() { [[ -f $run/model.csv ]] && echo $(($(wc -l < "$run/model.csv") - 1)) || echo 0; }
at_least() { [[ $(episodes_done) -ge $1 ]]; }
# used WORKER LOG: the decisions of WORKER's trajectories the learner used (its last episode line)
used() { tr '\r' '\n' < "$2" | grep -oE "$1 [0-9]+/s used [0-9]+" | tail -1 | awk '{print $4 + 0}'; }

worker w1 w1
worker w2 w2
learner learner1
wait_for 120 "two episodes" -- at_least 2
check "training runs on the two workers (2 episodes in $SECONDS s)" $?
[[ $(used w1 "$run/learner1.log") -gt 0 && $(used w2 "$run/learner1.log") -gt 0 ]]
check "samples from both workers are used (w1: $(used w1 "$run/learner1.log"), w2: $(used w2 "$run/learner1.log") decisions)" $?

# kill -9 of w1 while it plays an order
playing() { [[ $(grep -c ": playing" "$run/w1.log") -gt $(grep -c " played in " "$run/w1.log") ]]; }
wait_for 60 "w1 to be playing an order" -- playing
before=$(episodes_done)
kill -KILL "${PID[w1]}"
wait "${PID[w1]}" 2> /dev/null
unset 'PID[w1]'
echo "w1 killed while playing ($(grep ': playing' "$run/w1.log" | tail -1 | sed 's/.*order/order/'))"
wait_for 30 "the learner to take w1 for dead" -- log_has "$run/learner1.log" "worker w1 .* taken for dead"
check "the learner notices the killed worker (heartbeat missing)" $?
wait_for 60 "an episode after the kill" -- at_least $((before + 1))
check "training goes on without w1 (episode $((before + 1)) done)" $?
log_has "$run/learner1.log" "order [0-9]+ of worker .*given to the others"
check "w1's unfinished order went to the others" $?

# a restarted worker rejoins
worker w1 w1-again
wait_for 30 "w1-again to join" -- log_has "$run/learner1.log" "worker w1-again .* joined"
check "the restarted worker joins" $?
rejoined() { [[ $(used w1-again "$run/learner1.log") -gt 0 ]]; }
wait_for 60 "w1-again's samples to be used" -- rejoined
check "the restarted worker's samples are used ($(used w1-again "$run/learner1.log") decisions)" $?

# kill -9 of the learner; restarted with --resume
at_kill=$(episodes_done)
kill -KILL "${PID[learner1]}"
wait "${PID[learner1]}" 2> /dev/null
unset 'PID[learner1]'
echo "learner killed after $at_kill episodes"
learner learner2 --resume
wait "${PID[learner2]}"
rc=$?
unset 'PID[learner2]'
[[ $rc -eq 0 ]]
check "the restarted learner finishes (exit $rc)" $?
[[ $(episodes_done) -eq 9 ]]
check "every episode was trained ($(episodes_done) of 9 in the log)" $?
log_has "$run/learner2.log" "worker w2 .* joined" && log_has "$run/learner2.log" "worker w1-again .* joined"
check "the workers follow the restarted learner" $?
tr '\r' '\n' < "$run/learner2.log" | grep -q "^\[.*episode $at_kill: "
check "the restarted learner resumed at episode $at_kill (its checkpoint)" $?
for w in w2 w1-again; do
  wait_for 20 "$w to exit with the learner" -- eval '! kill -0 "${PID[$w]}" 2> /dev/null'
  wait "${PID[$w]}"
  rc=$?
  unset "PID[$w]"
  [[ $rc -eq 0 ]] && log_has "$run/$w.log" "the learner says the run is over"
  check "$w exits 0 with the learner (exit $rc)" $?
done

timeout 120 "$bin/swarm-eval" --deciders pfsm-drl --model "$run/final.pt" --sizes 3 --games 2 --seed 1 -o "$run/eval" \
  --no-plots --log-level warn > "$run/eval.log" 2>&1
check "the final model loads in swarm eval" $?

# Two data-parallel learners on two hosts (rank 0 on base serves the rendezvous store; rank 1 on
# w2; the gradients over eth0) with a worker on w1.
worker w1 w1-for-two
ip netns exec "$(lan_ns w2)" "$bin/swarm-train" "${common[@]}" --episodes 2 --learners 2 --rank 1 \
  --store 10.43.0.3:29500 --learner-interface eth0 --wait 60 -o "$run/rank1.pt" > "$run/rank1.log" 2>&1 &
PID[rank1]=$!
ip netns exec "$(lan_ns base)" timeout 120 "$bin/swarm-train" "${common[@]}" "${dds[@]}" --episodes 2 --workers 1 \
  --learners 2 --rank 0 --store 10.43.0.3:29500 --learner-interface eth0 --wait 60 -o "$run/two.pt" > "$run/rank0.log" 2>&1
rc0=$?
wait "${PID[rank1]}"
rc1=$?
unset 'PID[rank1]'
[[ $rc0 -eq 0 && $rc1 -eq 0 ]] && log_has "$run/rank1.log" "rank 1: episode 1 updated" && [[ ! -e $run/rank1.pt ]]
check "two learners on two hosts train together (exit $rc0 and $rc1; rank 1 writes no checkpoint)" $?
log_has "$run/w1-for-two.log" "order [0-9]+ .*played in"
check "the lead learner's worker played its matches" $?

# The fleet phases run once, on the shipped fleet's vendor (Cyclone): training_test_fast
# covers the commands above on Fast DDS.
if [[ $backend != cyclone ]]; then
  echo "$passes passed, $failures failed"
  exit $((failures > 0))
fi

# The shipped training fleet (deploy/fleets/lan-train.yaml: the learner on base, a worker on w1
# and on w2, the same addresses), with the test's small config: `swarm launch --host` on each.
fleet_start() {  # fleet_start FLEET PREFIX: `swarm launch --host` of every host, run folders PREFIX-HOST
  local h
  for h in w1 w2 base; do
    lan_start "$h" "$1" --run-dir "$run/$2-$h" --log-level info --timeout 150
  done
}
fleet_wait() {  # fleet_wait WHAT: every host's launch exits 0
  local h rc
  for h in base w1 w2; do
    wait "${LAN_PID[$h]}"
    rc=$?
    LAN_PID[$h]=
    [[ $rc -eq 0 ]]
    check "$1: host $h's launch exits 0 (exit $rc)" $?
  done
}
# listen OUT SECONDS: a participant without a certificate on base reads one trajectory (exit 0) or none
listen() {
  ip netns exec "$(lan_ns base)" timeout $(($2 + 10)) "$bin/swarm-echo" swarm/train/trajectory --count 1 --timeout "$2" \
    --network "$run/net.yaml" --domain 43 > "$1" 2>&1
}
sed -e "s|^  config: .*|  config: $run/train.yaml|" -e "s|^  checkpoint: .*|  checkpoint: $run/fleet.pt\n  episodes: 2|" \
  deploy/fleets/lan-train.yaml > "$run/train-fleet.yaml"
fleet_start "$run/train-fleet.yaml" fleet
listen "$run/listen.out" 30  # the positive control of the eavesdropper below
listen=$?
fleet_wait "the training fleet"
[[ -f $run/fleet.pt ]] && log_has "$run/fleet-base/train.log" "episode 1: .*w1/rollout [0-9]+/s used [1-9]"
check "the fleet's learner trained 2 episodes with both hosts' workers" $?
[[ $listen -eq 0 ]] && grep -q "^decisions:" "$run/listen.out"
check "without security any participant reads the trajectories (swarm echo exit $listen)" $?

# The same fleet with DDS Security (`swarm security init`: the learner's and the workers' own
# permissions); a participant without a certificate reads no trajectory meanwhile.
sed -e "s|^  checkpoint: .*|  checkpoint: $run/secure.pt|" "$run/train-fleet.yaml" > "$run/plain.yaml"
timeout 60 "$bin/swarm-security" init "$run/plain.yaml" --out "$run/sec" > "$run/sec.out" 2>&1
[[ -f $run/sec/train/permissions.xml && -f $run/sec/rollout/permissions.xml ]]
check "swarm security init makes the learner's and the workers' material" $?
sed "s|^hosts:|security: $run/sec\nhosts:|" "$run/plain.yaml" > "$run/secure.yaml"
fleet_start "$run/secure.yaml" secure
listen "$run/eavesdrop.out" 15
eavesdrop=$?
fleet_wait "the secure training fleet"
[[ -f $run/secure.pt ]] && log_has "$run/secure-base/train.log" "episode 1: .*w2/rollout [0-9]+/s used [1-9]" &&
  log_has "$run/secure-base/train.log" "security on|security .*sec/train"
check "the secure fleet trained with both workers (their participants authenticated)" $?
[[ $eavesdrop -ne 0 ]] && ! grep -q "^decisions:" "$run/eavesdrop.out"
check "a participant without a certificate read no trajectory (swarm echo exit $eavesdrop)" $?
[[ -n ${SWL_VERBOSE:-} ]] && tail -5 "$run"/*.log
echo "$passes passed, $failures failed"
exit $((failures > 0))
