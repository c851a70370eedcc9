# deploy/render/: drawing recordings (issue #6, part 5). swarm_render turns a recording into
# frames and timelines in memory (OpenCV); `swarm render` writes them as video or PNG.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(swarm_render STATIC
  src/replay.cpp
  src/frame.cpp
  src/timeline.cpp
  src/frame_sink.cpp)
target_include_directories(swarm_render PUBLIC include)
# OpenCV types (cv::Mat) are in the public headers; the scenario (swarm_sim) too.
target_link_libraries(swarm_render PUBLIC swarm_mcap swarm_sim opencv_core opencv_imgproc opencv_videoio
                                   PRIVATE opencv_imgcodecs fmt::fmt)
target_include_directories(swarm_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
swarm_warnings(swarm_render)

swarm_command(render SOURCES render_main.cpp LIBS swarm_render swarm_cli opencv_imgcodecs spdlog::spdlog fmt::fmt)
target_compile_definitions(swarm-render PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
