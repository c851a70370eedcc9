# tests/render/: the renderer in memory (frames, timelines, decoded recordings), its outputs,
# the command's exit codes (unit: no sockets), and a real match drawn (integration).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
swarm_test(render_replay_test SOURCES replay_test.cpp LIBS swarm::render)
swarm_test(render_frame_test SOURCES frame_test.cpp LIBS swarm::render)
swarm_test(render_timeline_test SOURCES timeline_test.cpp LIBS swarm::render)
swarm_test(render_frame_sink_test SOURCES frame_sink_test.cpp LIBS swarm::render opencv_imgcodecs)
swarm_test(render_cli_test SOURCES render_cli_test.cpp LIBS swarm::render opencv_imgcodecs)
add_dependencies(render_cli_test swarm-render)
if(SWARM_WITH_CYCLONEDDS)
  swarm_test(render_integration_test INTEGRATION SOURCES render_integration_test.cpp
             LIBS swarm::render opencv_imgcodecs nlohmann_json::nlohmann_json)
  add_dependencies(render_integration_test swarm-render swarm-record swarm-bridge swarm-scripted swarm-launch swarm-agent)
endif()
