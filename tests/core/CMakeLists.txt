# tests/core/: the YAML reader (unit: no sockets).
swarm_test(yaml_test SOURCES yaml_test.cpp LIBS swarm::core)
