# The agent node (swarm::agent::AgentNode: one vehicle on DDS) and the agent's commands:
# `swarm agent` (the node) and `swarm play` (matches in process).
swarm_library(agent_node SOURCES agent_node.cpp)
target_link_libraries(swarm_agent_node PUBLIC swarm::agent swarm::dds PRIVATE spdlog::spdlog fmt::fmt)

swarm_command(agent SOURCES agent_main.cpp LIBS swarm::agent_node swarm::cli spdlog::spdlog fmt::fmt)
swarm_command(play SOURCES play_main.cpp LIBS swarm::match swarm::cli spdlog::spdlog fmt::fmt)
