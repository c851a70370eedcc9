# perception/: AprilTag localisation (issue #7). swarm_perception is pure (frames in, poses
# out: detection, pose estimation, configuration); swarm_perception_io holds the camera
# sources (OpenCV capture, image folders, the DDS camera topic); node/ is `swarm perception`.
find_package(apriltag REQUIRED)
# (global: its config cannot be found twice in one project, and tests link it too)
set_target_properties(apriltag::apriltag PROPERTIES IMPORTED_GLOBAL TRUE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs videoio)

add_library(swarm_perception STATIC
  src/tag_bitmap.cpp
  src/camera_model.cpp
  src/tag_mount.cpp
  src/tag_detector.cpp
  src/pose_estimator.cpp
  src/perception_config.cpp
  src/localiser.cpp)
target_include_directories(swarm_perception PUBLIC include)
target_include_directories(swarm_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(swarm_perception PUBLIC opencv_core opencv_imgproc opencv_calib3d
                                       PRIVATE apriltag::apriltag yaml-cpp fmt::fmt)
# swarm::Error lives with the DDS layer's headers; the core uses only that header.
target_include_directories(swarm_perception PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)
swarm_warnings(swarm_perception)

add_library(swarm_perception_io STATIC src/frame_source.cpp src/frame_message.cpp)
target_link_libraries(swarm_perception_io PUBLIC swarm_perception swarm_dds PRIVATE opencv_videoio opencv_imgcodecs fmt::fmt)
swarm_warnings(swarm_perception_io)

swarm_command(perception SOURCES node/perception_main.cpp
              LIBS swarm_perception_io swarm_cli swarm_sim spdlog::spdlog fmt::fmt)
target_include_directories(swarm-perception PRIVATE ${PROJECT_SOURCE_DIR}/sim_bridge/node)
target_compile_definitions(swarm-perception PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
