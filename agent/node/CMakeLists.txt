# The agent's commands: `swarm agent` (one vehicle on DDS) and `swarm play` (matches in process).
swarm_command(agent SOURCES agent_main.cpp LIBS swarm::agent swarm::cli spdlog::spdlog fmt::fmt)
swarm_command(play SOURCES play_main.cpp LIBS swarm::match swarm::cli spdlog::spdlog fmt::fmt)
