# tests/deploy/: the fleet reader and the security documents (unit: no sockets), and the
# LAN of network namespaces (lan/).
swarm_test(fleet_test SOURCES fleet_test.cpp LIBS swarm::security)
add_subdirectory(lan)
