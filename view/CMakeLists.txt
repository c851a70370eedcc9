# view/: watching the swarm live. swarm::view is a Foxglove WebSocket server (Boost.Beast and
# Asio, header-only from Debian's libboost-dev; nlohmann-json) and the scene of the arena in
# Foxglove's schemas, built on the snapshot swarm::replay draws recordings from; `swarm view`
# feeds them from DDS and serves web/index.html (compiled in) on the same port.
find_package(Boost 1.74 REQUIRED)

file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html SWARM_VIEW_PAGE)
configure_file(page.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/swarm/view/page.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS web/index.html)

swarm_library(view SOURCES src/ws_server.cpp src/scene.cpp)
target_include_directories(swarm_view PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(swarm_view PUBLIC swarm::replay swarm::scenario
                                 PRIVATE Boost::headers nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt
                                         Threads::Threads)

swarm_command(view SOURCES node/view_main.cpp
              LIBS swarm_view swarm_cli nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
