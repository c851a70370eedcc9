# tests/agent/: the agent's pure libraries, driven through the real sim core, and the agent
# node in matches over DDS.
swarm_test(dwa_test SOURCES dwa_test.cpp LIBS swarm::dwa swarm::sim)
if(SWARM_SANITIZE)
  # Its counting operator new/delete, inlined into gtest under the sanitizers, looks
  # mismatched to GCC 12 (malloc/free on both sides: a false positive).
  target_compile_options(dwa_test PRIVATE -Wno-mismatched-new-delete)
endif()
swarm_test(decider_test SOURCES decider_test.cpp LIBS swarm::match)
swarm_test(actions_test SOURCES actions_test.cpp LIBS swarm::match)
swarm_test(pose_fusion_test SOURCES pose_fusion_test.cpp LIBS swarm::agent)
swarm_test(stats_test SOURCES stats_test.cpp LIBS swarm::stats)
swarm_test(player_test SOURCES player_test.cpp LIBS swarm::agent)
swarm_script_test(launch_test)
swarm_script_test(dropout_test)
swarm_script_test(onboard_dropout_test SCRIPT dropout_test ARGS deploy/manifests/3v3-onboard.yaml 153)
swarm_test(teammate_reports_test SOURCES teammate_reports_test.cpp LIBS swarm::agent)
swarm_test(agent_node_test SOURCES agent_node_test.cpp LIBS swarm::agent_node swarm::match swarm::bridge spdlog::spdlog)
swarm_test(mirror_test SOURCES mirror_test.cpp LIBS swarm::match fmt::fmt)
# Decider plugins: test libraries built as a user's would be (the interface header alone).
foreach(kind stay=1 invalid=2 v99=3 decline=4)
  string(REPLACE "=" ";" kv ${kind})
  list(GET kv 0 name)
  list(GET kv 1 number)
  add_library(swarm_test_plugin_${name} MODULE plugins/test_plugins.cpp)
  target_include_directories(swarm_test_plugin_${name} PRIVATE ${PROJECT_SOURCE_DIR}/agent/include)
  target_compile_definitions(swarm_test_plugin_${name} PRIVATE PLUGIN_KIND=${number})
  set_target_properties(swarm_test_plugin_${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                                                            LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/test_plugins)
  list(APPEND test_plugins swarm_test_plugin_${name})
endforeach()
swarm_test(plugin_test SOURCES plugin_test.cpp LIBS swarm::match)
target_compile_definitions(plugin_test PRIVATE SWARM_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib/test_plugins")
add_dependencies(plugin_test ${test_plugins})
