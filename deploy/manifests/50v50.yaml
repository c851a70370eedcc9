# A 50v50 match on one machine in real time: the sim bridge, one process per agent (101 DDS
# participants, near the ~120 one host holds in a domain) and the team relay, which gathers
# each team's agent states into one sample for every teammate (n datagrams a decision
# instead of n(n-1): without it the team states alone fill two cores). On Cyclone DDS
# (loopback). `swarm launch deploy/manifests/50v50.yaml` runs it and prints the results.
name: 50v50
scenario: scenarios/paper-3v3.yaml
team_size: 50
matches: 1
seed: 1
lockstep: false         # real time (lockstep works too, slower)
backend: cyclone        # Fast DDS 2.9 does not discover 101 participants on one host (README)
decision_period_s: 0.1
red: {decider: fsm}
blue: {decider: ifelse}
team_relay: true        # swarm relay beside the match
record: false           # true: swarm record -a into the run folder
