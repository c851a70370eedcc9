# deploy/: the `swarm` command family, network profiles and (later) manifests and launch.
add_library(swarm_cli STATIC cli/cli.cpp)
target_include_directories(swarm_cli PUBLIC cli/include)
target_link_libraries(swarm_cli PUBLIC swarm_dds CLI11::CLI11 PRIVATE spdlog::spdlog fmt::fmt)
target_compile_definitions(swarm_cli PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarm_warnings(swarm_cli)

add_executable(swarm cli/swarm_main.cpp)
target_compile_definitions(swarm PRIVATE SWARM_VERSION="${PROJECT_VERSION}")
swarm_warnings(swarm)

swarm_command(topics SOURCES cli/topics_main.cpp LIBS swarm_cli)
swarm_command(echo SOURCES cli/echo_main.cpp LIBS swarm_cli spdlog::spdlog)
swarm_command(demo SOURCES cli/demo_main.cpp LIBS swarm_cli spdlog::spdlog)
swarm_command(alive SOURCES cli/alive_main.cpp LIBS swarm_cli spdlog::spdlog)
swarm_command(discovery-server SOURCES cli/discovery_server_main.cpp LIBS swarm_cli spdlog::spdlog fmt::fmt)

# MCAP recording library and the record/replay/info commands (issue #6).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mcap/CMakeLists.txt)
  add_subdirectory(mcap)
endif()

# Drawing recordings: video, PNG frames, PFSM state timelines (issue #6, part 5).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

# swarm launch: a manifest's processes on one machine.
swarm_command(launch SOURCES launch/launch_main.cpp launch/manifest.cpp launch/fleet.cpp LIBS swarm_cli spdlog::spdlog fmt::fmt yaml-cpp)

# swarm security: a fleet's DDS Security material (OpenSSL command line).
swarm_command(security SOURCES security/security_main.cpp security/access.cpp launch/fleet.cpp launch/manifest.cpp
              LIBS swarm_cli fmt::fmt yaml-cpp)
