# Learning without the rules' head start (issue #14, target 3): the network does not start at
# P^t (template_weight 0, the head's last layer at libtorch's random init), and the evolution
# strategy moves every weight of the direct path (its inputs include P^t, as the paper's
# network's do: what it has to find is how much to trust it, and where not to), in 5v5
# against the FSM. docs/training.md, "Learning from scratch".
#   swarm train --config deploy/train/scratch.yaml -o runs/train/scratch.pt --export-model runs/train/scratch-model.pt
seed: 1
episodes: 80
matches_per_episode: 8
team_sizes: [5]
enemy: fsm
decision_period_s: 0.2
threads: 1
rollout_threads: 2
network:
  template_weight: 0       # P^t is an input, not a prior
  head_init: random
  direct: true
es:
  population: 16
  sigma: 1.0
  lr: 0.3
  perturb: all
  switches: 0.2
