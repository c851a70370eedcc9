# tests/agent/: the agent's pure libraries, driven through the real sim core.
swarm_test(dwa_test SOURCES dwa_test.cpp LIBS swarm_dwa)
swarm_test(decider_test SOURCES decider_test.cpp LIBS swarm_agent)
swarm_test(actions_test SOURCES actions_test.cpp LIBS swarm_agent)
swarm_test(pose_fusion_test SOURCES pose_fusion_test.cpp LIBS swarm_agent)
add_test(NAME launch_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launch_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(launch_test PROPERTIES LABELS integration TIMEOUT 240)
add_test(NAME dropout_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dropout_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(dropout_test PROPERTIES LABELS integration TIMEOUT 240)
