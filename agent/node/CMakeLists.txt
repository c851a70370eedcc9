# The agent node (swarm::agent::AgentNode: one vehicle on DDS) and the agent's commands:
# `swarm agent` (the node), `swarm relay` (the team relay) and `swarm play` (matches in process).
swarm_library(agent_node SOURCES agent_node.cpp team_relay.cpp)
target_link_libraries(swarm_agent_node PUBLIC swarm::agent swarm::dds PRIVATE spdlog::spdlog fmt::fmt)

swarm_command(agent SOURCES agent_main.cpp LIBS swarm::agent_node swarm::cli spdlog::spdlog fmt::fmt)
swarm_command(relay SOURCES relay_main.cpp LIBS swarm::agent_node swarm::cli spdlog::spdlog fmt::fmt)
# `swarm play`'s command (play.cpp), for both builds: the full build's swarm-play
# (command_center/node/play_main.cpp) gives it the command center's in-process networks; a
# build without libtorch has this folder's, which runs no network.
swarm_library(play SOURCES play.cpp)
target_link_libraries(swarm_play PUBLIC swarm::match PRIVATE swarm::cli spdlog::spdlog fmt::fmt)
if(NOT SWARM_WITH_TORCH)
  swarm_command(play SOURCES play_main.cpp LIBS swarm::play)
endif()
