# tests/deploy/: the fleet reader, the security documents and the launch plan (unit: no
# sockets, no processes), and the LAN of network namespaces (lan/).
swarm_test(fleet_test SOURCES fleet_test.cpp LIBS swarm::security)
swarm_test(plan_test SOURCES plan_test.cpp LIBS swarm::launch)
swarm_test(results_test SOURCES results_test.cpp LIBS swarm::launch)
add_subdirectory(lan)
