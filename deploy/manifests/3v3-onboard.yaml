# 3v3 with motion capture out mid-match (5-15 s) and no overhead camera: each vehicle's
# onboard camera sees the tags on the walls and obstacles (the bridge renders its frames),
# `swarm perception --vehicle N` localises it from them, and the agents switch to those
# poses and back.
name: 3v3-onboard
scenario: scenarios/onboard-3v3.yaml
team_size: 3
matches: 1
seed: 9
lockstep: true
backend: cyclone        # the camera frames (300 KB) need Cyclone DDS's delivery over loopback
decision_period_s: 0.2
red: {decider: pfsm-drl}
blue: {decider: fsm}
record: false
onboard_perception: [1, 2, 3, 4, 5, 6]   # swarm perception --vehicle N on each vehicle's camera
