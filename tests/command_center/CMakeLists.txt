# tests/command_center/: the network, PPO, the trainer, the serving node.
find_package(Torch REQUIRED)  # its imported targets are local to each folder
swarm_test(network_test SOURCES network_test.cpp LIBS swarm::cc)
swarm_test(ppo_test SOURCES ppo_test.cpp LIBS swarm::cc)
swarm_script_test(center_test TIMEOUT 300)
