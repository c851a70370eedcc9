# tests/command_center/: the network, PPO, the trainer, the evaluator, the serving node, `swarm eval`.
find_package(Torch REQUIRED)  # its imported targets are local to each folder
swarm_test(network_test SOURCES network_test.cpp LIBS swarm::cc)
swarm_test(ppo_test SOURCES ppo_test.cpp LIBS swarm::cc)
swarm_test(evaluate_test SOURCES evaluate_test.cpp LIBS swarm::cc)
swarm_script_test(center_test TIMEOUT 300)
swarm_script_test(eval_test TIMEOUT 240)
swarm_test(rollout_test SOURCES rollout_test.cpp LIBS swarm::cc)
swarm_test(distributed_test INTEGRATION SOURCES distributed_test.cpp LIBS swarm::cc_dist)
