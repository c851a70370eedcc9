# tests/dds/: the DDS layer: the topic table, the contract every backend keeps, the two
# vendors talking to each other and to idlc's generated code, network profiles, scale.
swarm_test(topics_test SOURCES topics_test.cpp LIBS swarm::dds)
swarm_test(contract_test INTEGRATION SOURCES contract_test.cpp LIBS swarm::dds)
# The in-process instance is a unit test (no sockets); the vendor instances are integration.
add_test(NAME contract_inproc COMMAND contract_test --gtest_filter=*/Contract.*/inproc)
set_tests_properties(contract_inproc PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(contract_test PROPERTIES ENVIRONMENT "GTEST_FILTER=-*/Contract.*/inproc")

if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS)
  swarm_test(interop_test INTEGRATION SOURCES interop_test.cpp LIBS swarm::dds swarm_idl_cyclone_gen)
  swarm_test(scale_test INTEGRATION SOURCES scale_test.cpp LIBS swarm::dds)
endif()
swarm_test(profile_test INTEGRATION SOURCES profile_test.cpp LIBS swarm::dds)
