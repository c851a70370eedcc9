# tests/dds/: the DDS layer: the topic table, the contract every backend keeps, the two
# vendors talking to each other and to idlc's generated code, network profiles, scale.
swarm_test(topics_test SOURCES topics_test.cpp LIBS swarm::dds)
swarm_test(contract_test INTEGRATION SOURCES contract_test.cpp LIBS swarm::dds)
# The in-process instance is a unit test (no sockets); the vendor instances are integration.
add_test(NAME contract_inproc COMMAND contract_test --gtest_filter=*/Contract.*/inproc)
set_tests_properties(contract_inproc PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(contract_test PROPERTIES ENVIRONMENT "GTEST_FILTER=-*/Contract.*/inproc" RESOURCE_LOCK contract_domains)
# The same contract on the shm profile, both vendors (the same domains: never beside contract_test).
add_test(NAME contract_shm COMMAND contract_test)
set_tests_properties(contract_shm PROPERTIES LABELS integration TIMEOUT 240 RESOURCE_LOCK contract_domains
                                             ENVIRONMENT "GTEST_FILTER=-*/Contract.*/inproc;SWARM_TEST_NETWORK=shm")
# The shm profile on one host: Fast DDS's shared memory in use, nothing off loopback, a new run
# right after a kill -9 mid-write.
swarm_script_test(shm_test)

if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS)
  swarm_test(interop_test INTEGRATION SOURCES interop_test.cpp LIBS swarm::dds swarm_idl_cyclone_gen)
  swarm_test(scale_test INTEGRATION SOURCES scale_test.cpp LIBS swarm::dds)
endif()
swarm_test(profile_test INTEGRATION SOURCES profile_test.cpp LIBS swarm::dds)
# Version checks on the wire: USER_DATA announcements, another IDL's samples refused.
swarm_test(version_test INTEGRATION SOURCES version_test.cpp LIBS swarm::dds)
# A participant of "another build" (a changed IDL hash) flooding a running match with clocks
# and commands: named in the log, ignored, the match ends as in process.
add_executable(idl_probe idl_probe.cpp)
target_link_libraries(idl_probe PRIVATE swarm::cli spdlog::spdlog)
swarm_warnings(idl_probe)
swarm_script_test(idl_mismatch_test)
