# A LAN whose discovery goes through a Fast DDS discovery server (Fast DDS only): every
# participant is a client of the server at `server` (port `server_port`, default 11811);
# `swarm discovery-server --backend fast --network lan-server` on that host is the server.
# No multicast, no peer probing. A fleet says `network: {discovery: server, server: HOST}`.
kind: lan
interface: eth0
discovery: server
server: 10.42.0.2
server_port: 11811
max_participants_per_host: 16
