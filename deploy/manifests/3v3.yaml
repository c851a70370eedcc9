# A 3v3 match set on one machine: the sim bridge and one process per agent, all on DDS
# (loopback). `swarm launch deploy/manifests/3v3.yaml` runs it and prints the results.
name: 3v3
scenario: scenarios/paper-3v3.yaml
team_size: 3
matches: 3
seed: 1
lockstep: true          # false: real time
backend: cyclone        # every process's DDS vendor (fast or cyclone)
decision_period_s: 0.2
red: {decider: fsm}
blue: {decider: ifelse}
record: false           # true: swarm record -a into the run folder
