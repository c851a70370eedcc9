# cli/: what every `swarm-*` command shares (swarm::cli: the DDS flags, logging, signals,
# exit codes, the scenario flags, the project's default files), the `swarm` umbrella, and
# the generic DDS tools (topics, echo, demo, alive, discovery-server).
swarm_library(cli SOURCES src/cli.cpp)
target_link_libraries(swarm_cli PUBLIC swarm::dds swarm::scenario CLI11::CLI11 PRIVATE spdlog::spdlog fmt::fmt)

add_executable(swarm commands/swarm_main.cpp)
target_compile_definitions(swarm PRIVATE SWARM_VERSION="${PROJECT_VERSION}" SWARM_IDL_HASH="${SWARM_IDL_HASH}")
swarm_warnings(swarm)
install(TARGETS swarm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

swarm_command(topics SOURCES commands/topics_main.cpp LIBS swarm::cli)
target_compile_definitions(swarm-topics PRIVATE SWARM_VERSION="${PROJECT_VERSION}")
swarm_command(echo SOURCES commands/echo_main.cpp LIBS swarm::cli spdlog::spdlog)
swarm_command(demo SOURCES commands/demo_main.cpp LIBS swarm::cli spdlog::spdlog)
swarm_command(alive SOURCES commands/alive_main.cpp LIBS swarm::cli spdlog::spdlog)
swarm_command(discovery-server SOURCES commands/discovery_server_main.cpp LIBS swarm::cli spdlog::spdlog fmt::fmt)
