# tests/cc/: the command center: the network, PPO, the trainer, the serving node.
find_package(Torch REQUIRED)  # its imported targets are local to each folder
swarm_test(network_test SOURCES network_test.cpp LIBS swarm_cc)
swarm_test(ppo_test SOURCES ppo_test.cpp LIBS swarm_cc)
add_test(NAME center_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/center_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(center_test PROPERTIES LABELS integration TIMEOUT 300)
