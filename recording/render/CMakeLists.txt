# recording/render/: drawing recordings. swarm::replay decodes a recording (or a live
# stream: swarm view) into the arena at any instant, plain data; swarm::render turns it into
# frames and timelines in memory (OpenCV); `swarm render` writes them as video or PNG.
swarm_library(replay SOURCES src/replay.cpp)
target_link_libraries(swarm_replay PUBLIC swarm::mcap PRIVATE fmt::fmt)
if(NOT SWARM_WITH_OPENCV)
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

swarm_library(render SOURCES
  src/frame.cpp
  src/timeline.cpp
  src/frame_sink.cpp)
# OpenCV types (cv::Mat) are in the public headers; the scenario (swarm::scenario) too.
target_link_libraries(swarm_render PUBLIC swarm::replay swarm::scenario opencv_core opencv_imgproc opencv_videoio
                                   PRIVATE opencv_imgcodecs fmt::fmt)
target_include_directories(swarm_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

swarm_command(render SOURCES render_main.cpp LIBS swarm_render swarm_cli opencv_imgcodecs spdlog::spdlog fmt::fmt)
