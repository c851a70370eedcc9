# sim_bridge/: the pure world stepper (swarm::sim: world, dynamics, sensing, weapons,
# referee; no DDS, no clock, no files), the scenario description it steps (scenario/, added
# from the top level: lower layers use it too), and the bridge node that stands in for the
# hardware (node/).
swarm_library(sim SOURCES src/world.cpp src/script.cpp)
target_link_libraries(swarm_sim PUBLIC swarm::scenario swarm::msg PRIVATE fmt::fmt)

add_subdirectory(node)
