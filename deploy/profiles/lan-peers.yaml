# A LAN where multicast is unreliable (Wi-Fi): unicast discovery to a list of hosts.
# Use: swarm <command> --network lan-peers (edit `interface` and `peers` for your fleet).
kind: lan
interface: wlan0
discovery: peers
peers: [192.168.10.1, 192.168.10.11, 192.168.10.12, 192.168.10.13]
max_participants_per_host: 128
