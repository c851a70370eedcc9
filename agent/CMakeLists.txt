# agent/: one vehicle's decision making (agent/README.md). The decision core and the DWA
# are pure and see the scenario description, not the world stepper; swarm::match is the
# in-process match runner (it steps the world); node/ holds the DDS agent node and the commands.

# The Dynamic Window Approach motion planner: pure, allocation-free.
swarm_library(dwa SHARED SOURCES src/dwa.cpp)
target_link_libraries(swarm_dwa PUBLIC swarm::scenario)
if(SWARM_BUILD_BENCH)
  swarm_command(dwa-bench NO_INSTALL SOURCES bench/dwa_bench.cpp LIBS swarm::dwa)
  target_compile_definitions(swarm-dwa-bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The decision core: PFSM, mask, rule template, the four deciders, the players' spec, state
# actions, metrics, pose fusion, observations, the agent core, teammates' reports and the
# per-tick step that the node and the in-process runner share. Pure: no DDS, no clock, no
# world stepper.
swarm_library(agent SHARED SOURCES src/pfsm.cpp src/conditions.cpp src/decider.cpp src/actions.cpp src/metrics.cpp
                            src/pose_fusion.cpp src/agent.cpp src/observation.cpp src/teammate_reports.cpp
                            src/agent_step.cpp src/player.cpp src/plugin.cpp)
target_link_libraries(swarm_agent PUBLIC swarm::dwa swarm::scenario swarm::msg PRIVATE fmt::fmt ${CMAKE_DL_LIBS})

# The statistics of the match tools (win-rate intervals, paired comparisons): pure functions.
swarm_library(stats SOURCES src/stats.cpp)

# A whole match in process: the world stepper and one agent core per vehicle.
swarm_library(match SOURCES src/match.cpp)
target_link_libraries(swarm_match PUBLIC swarm::agent swarm::sim swarm::stats)

add_subdirectory(node)
