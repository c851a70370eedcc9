# tests/view/: the live view. The WebSocket server against a Beast client on loopback and the
# scene messages (unit); `swarm view` on a running match, read by the same client (view_probe).
find_package(Boost 1.74 REQUIRED)
swarm_test(view_ws_server_test SOURCES ws_server_test.cpp LIBS swarm::view Boost::headers nlohmann_json::nlohmann_json)
swarm_test(view_scene_test SOURCES scene_test.cpp LIBS swarm::view nlohmann_json::nlohmann_json)
add_executable(view_probe view_probe.cpp)
target_link_libraries(view_probe PRIVATE swarm::dds Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
swarm_warnings(view_probe)
# A 3v3 match on Cyclone with `swarm view` beside it, read by view_probe.
swarm_script_test(view_match_test TIMEOUT 180)
add_dependencies(view_probe swarm-view swarm-launch)
