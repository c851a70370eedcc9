# tests/view/: the live view. The WebSocket server against a Beast client on loopback and the
# scene messages (unit); `swarm view` on a running match, read by the same client (view_probe).
find_package(Boost 1.74 REQUIRED)
swarm_test(view_ws_server_test SOURCES ws_server_test.cpp LIBS swarm::view Boost::headers nlohmann_json::nlohmann_json)
swarm_test(view_scene_test SOURCES scene_test.cpp LIBS swarm::view nlohmann_json::nlohmann_json)
