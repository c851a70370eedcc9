# deploy/: what is deployed: `swarm launch` (launch/: manifests, fleets, the launcher),
# `swarm security` (security/), and the data they use (profiles, scenarios, manifests,
# fleets, systemd units, models, training and perception configs), setup and packages.

# Manifests, fleet files and the launch plan made of them (swarm::launch): read by launch and
# security. The command adds the supervisor and the result table.
# The run's results as data (results.hpp: gathered from the logs, JSON both ways), read by eval --dds.
swarm_library(launch SOURCES launch/manifest.cpp launch/fleet.cpp launch/plan.cpp launch/run_results.cpp
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/launch/include)
target_link_libraries(swarm_launch PUBLIC swarm::dds PRIVATE swarm::core swarm::cli yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
swarm_command(launch SOURCES launch/launch_main.cpp launch/supervisor.cpp launch/report.cpp LIBS swarm::launch swarm::cli spdlog::spdlog fmt::fmt)

# A fleet's DDS Security documents (swarm::security) and `swarm security` (OpenSSL command line).
swarm_library(security SOURCES security/access.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/security/include)
target_link_libraries(swarm_security PUBLIC swarm::launch swarm::dds PRIVATE fmt::fmt)
swarm_command(security SOURCES security/security_main.cpp LIBS swarm::security swarm::cli fmt::fmt)
