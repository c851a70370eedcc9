# A 3v3 fleet on one LAN: a sim host running the bridge (in place of the vehicles' drivers
# and the motion capture), a base station (recorder, `swarm alive`, red's command center:
# red is PFSM-DRL, its P comes from there), and one vehicle per agent. Each host runs
#   swarm launch --host NAME deploy/fleets/lan-3v3.yaml
# (deploy/systemd/ starts it on boot). tests/deploy/lan/ builds this very LAN in network namespaces.
name: lan-3v3
manifest: manifests/3v3-pfsm.yaml   # the match: red pfsm-drl (model) vs blue fsm
backend: cyclone                      # one vendor for the whole fleet (security needs it)
domain: 42
network:
  interface: eth0                     # default for every host; a host may name its own
  discovery: multicast                # or peers: unicast to every host's address (Wi-Fi)
  max_participants_per_host: 16
partitions: {red: red, blue: blue}
security: none                        # or the folder of `swarm security init`
hosts:
  - {name: sim,   address: 10.42.0.2,  run: [bridge]}
  - {name: base,  address: 10.42.0.3,  run: [record, monitor, center red]}
  - {name: red1,  address: 10.42.0.11, run: [agent 1]}
  - {name: red2,  address: 10.42.0.12, run: [agent 2]}
  - {name: red3,  address: 10.42.0.13, run: [agent 3]}
  - {name: blue1, address: 10.42.0.21, run: [agent 4]}
  - {name: blue2, address: 10.42.0.22, run: [agent 5]}
  - {name: blue3, address: 10.42.0.23, run: [agent 6]}
