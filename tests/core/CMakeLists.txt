# tests/core/: the YAML reader and the data search (unit: no sockets).
swarm_test(yaml_test SOURCES yaml_test.cpp LIBS swarm::core)
swarm_test(data_test SOURCES data_test.cpp LIBS swarm::core)
