# The scenario description (arena, obstacles, teams, limits, weapons; read-only during a
# match), its geometry, the random generator and the per-step command types: what the
# world stepper, the agent's decision core, the renderer and the tools share.
swarm_library(scenario SHARED SOURCES src/geometry.cpp src/scenario.cpp)
target_link_libraries(swarm_scenario PUBLIC swarm::core PRIVATE yaml-cpp fmt::fmt)
