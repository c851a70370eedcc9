# command_center/: the compound network and PPO (libtorch, confined to this folder), the
# in-process trainer and evaluator, and the node that serves P (command_center/README.md).
find_package(Torch REQUIRED)

add_library(swarm_cc STATIC src/config.cpp src/network.cpp src/ppo.cpp src/reward.cpp src/trainer.cpp src/evaluate.cpp)
target_include_directories(swarm_cc PUBLIC include)
target_link_libraries(swarm_cc PUBLIC swarm_agent swarm_sim torch PRIVATE fmt::fmt yaml-cpp)
target_include_directories(swarm_cc PUBLIC ${PROJECT_SOURCE_DIR}/idl/include)
swarm_warnings(swarm_cc)

swarm_command(train SOURCES node/train_main.cpp LIBS swarm_cc swarm_cli spdlog::spdlog fmt::fmt)
swarm_command(center SOURCES node/center_main.cpp LIBS swarm_cc swarm_cli spdlog::spdlog fmt::fmt)
swarm_command(eval SOURCES node/eval_main.cpp LIBS swarm_cc swarm_cli spdlog::spdlog fmt::fmt)
foreach(t swarm-train swarm-center swarm-eval)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/sim_bridge/node)
  target_compile_definitions(${t} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
