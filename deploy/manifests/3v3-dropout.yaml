# 3v3 with motion capture out mid-match (5-15 s): the bridge renders the overhead camera,
# `swarm perception` localises the tags, the agents switch to the camera poses and back.
name: 3v3-dropout
scenario: scenarios/dropout-3v3.yaml
team_size: 3
matches: 1
seed: 9                 # a long match (a draw at the limit in process), so the dropout is lived through
lockstep: true
backend: cyclone
decision_period_s: 0.2
red: {decider: pfsm-drl}
blue: {decider: fsm}
record: false
perception: true        # swarm perception --camera topic, on the scenario's camera
