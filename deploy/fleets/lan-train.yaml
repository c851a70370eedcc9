# Training across a LAN (issue #19): the learner on the base station, a rollout worker on each
# of two other hosts. Each host runs
#   swarm launch --host NAME deploy/fleets/lan-train.yaml
# The learner waits for every worker, trains (resuming from its checkpoint when restarted) and
# tells the workers when the run is over. `train 1`, `train 2` ... on more hosts would add
# data-parallel learners (they meet at the base station's address, port training.store_port).
# tests/deploy/lan/training_test.sh builds this LAN in network namespaces.
name: lan-train
backend: cyclone
domain: 43
network:
  interface: eth0
  discovery: multicast
training:
  config: train/ppo.yaml     # the same for the learner and every worker (checked by hash)
  checkpoint: model.pt       # in the learner's run folder (or an absolute path)
hosts:
  - {name: base, address: 10.43.0.3,  run: [train]}
  - {name: w1,   address: 10.43.0.11, run: [rollout]}
  - {name: w2,   address: 10.43.0.12, run: [rollout]}
