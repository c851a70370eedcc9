# A LAN where multicast works (wired Ethernet): SPDP multicast discovery on one interface.
# Use: swarm <command> --network lan-multicast (edit `interface` for your host).
kind: lan
interface: eth0
discovery: multicast
max_participants_per_host: 128
