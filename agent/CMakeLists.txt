# agent/: one vehicle's decision making as pure libraries (agent/README.md), and later the
# agent node around them.

# The Dynamic Window Approach motion planner (issue #4, item 3): pure, allocation-free.
add_library(swarm_dwa STATIC src/dwa.cpp)
target_include_directories(swarm_dwa PUBLIC include)
target_link_libraries(swarm_dwa PUBLIC swarm_sim)
swarm_warnings(swarm_dwa)
if(SWARM_BUILD_BENCH)
  swarm_command(dwa-bench SOURCES bench/dwa_bench.cpp LIBS swarm_dwa)
  target_compile_definitions(swarm-dwa-bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The decision core: PFSM, mask, rule template, the four deciders, state actions, metrics,
# the agent core and the in-process match runner. Pure: no DDS, no clock.
add_library(swarm_agent STATIC src/pfsm.cpp src/conditions.cpp src/decider.cpp src/actions.cpp src/metrics.cpp src/pose_fusion.cpp
                               src/agent.cpp src/observation.cpp src/match.cpp)
target_include_directories(swarm_agent PUBLIC include)
target_link_libraries(swarm_agent PUBLIC swarm_dwa swarm_sim PRIVATE fmt::fmt)
target_include_directories(swarm_agent PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)
swarm_warnings(swarm_agent)

# The agent node: one vehicle on DDS.
swarm_command(agent SOURCES node/agent_main.cpp LIBS swarm_agent swarm_cli spdlog::spdlog fmt::fmt)
target_include_directories(swarm-agent PRIVATE ${PROJECT_SOURCE_DIR}/sim_bridge/node)
target_compile_definitions(swarm-agent PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# swarm play: matches between deciders in process.
swarm_command(play SOURCES node/play_main.cpp LIBS swarm_agent swarm_cli spdlog::spdlog fmt::fmt)
target_include_directories(swarm-play PRIVATE ${PROJECT_SOURCE_DIR}/sim_bridge/node)
target_compile_definitions(swarm-play PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
