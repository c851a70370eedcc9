# command_center/: the compound network and PPO (libtorch, confined to this folder), the
# in-process trainer and evaluator, and the node that serves P (command_center/README.md).
find_package(Torch REQUIRED)

swarm_library(cc SOURCES src/config.cpp src/network.cpp src/ppo.cpp src/reward.cpp src/trainer.cpp src/evaluate.cpp
                       src/player.cpp
                       src/rollout.cpp)
target_link_libraries(swarm_cc PUBLIC swarm::match swarm::msg torch PRIVATE swarm::core fmt::fmt yaml-cpp)

# Distributed training: rollout workers over the DDS layer (swarm train --workers, swarm rollout),
# data-parallel learners over c10d/Gloo (swarm train --learners; Gloo headers: libgloo-dev).
swarm_library(cc_dist SOURCES src/distributed.cpp src/learners.cpp)
target_link_libraries(swarm_cc_dist PUBLIC swarm::cc swarm::dds PRIVATE swarm::core spdlog::spdlog fmt::fmt)

swarm_command(train COMPONENT center SOURCES node/train_main.cpp LIBS swarm::cc swarm::cc_dist swarm::cli spdlog::spdlog fmt::fmt)
swarm_command(rollout COMPONENT center SOURCES node/rollout_main.cpp LIBS swarm::cc swarm::cc_dist swarm::cli spdlog::spdlog fmt::fmt)
swarm_command(center COMPONENT center SOURCES node/center_main.cpp LIBS swarm::cc swarm::cli spdlog::spdlog fmt::fmt)
swarm_command(eval COMPONENT center SOURCES node/eval_main.cpp LIBS swarm::cc swarm::cli swarm::launch spdlog::spdlog fmt::fmt)
# `swarm play` (agent/node/play.cpp) with this folder's in-process networks (a build without
# libtorch makes its swarm-play in agent/node/, without them).
swarm_command(play COMPONENT center SOURCES node/play_main.cpp LIBS swarm::cc swarm::play)
