# perception/: AprilTag localisation. swarm::perception is pure (frames in, poses out:
# detection, pose estimation, configuration); swarm::perception_synthetic renders what a
# calibrated camera sees of the tags (the bridge's synthetic camera, the accuracy tests);
# swarm::perception_io holds the camera sources (OpenCV capture, image folders, the DDS
# camera topic); node/ is `swarm perception`.
find_package(apriltag REQUIRED)
# (global: its config cannot be found twice in one project, and tests link it too)
set_target_properties(apriltag::apriltag PROPERTIES IMPORTED_GLOBAL TRUE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs videoio)

swarm_library(perception SOURCES
  src/tag_bitmap.cpp
  src/camera_model.cpp
  src/tag_mount.cpp
  src/tag_detector.cpp
  src/pose_estimator.cpp
  src/perception_config.cpp
  src/localiser.cpp
  src/scenario_landmarks.cpp)
target_include_directories(swarm_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(swarm_perception PUBLIC swarm::core swarm::scenario opencv_core opencv_imgproc opencv_calib3d
                                       PRIVATE apriltag::apriltag yaml-cpp fmt::fmt)

swarm_library(perception_synthetic SOURCES src/synthetic_camera.cpp)
target_link_libraries(swarm_perception_synthetic PUBLIC swarm::perception PRIVATE opencv_imgproc)

swarm_library(perception_io SOURCES src/frame_source.cpp src/frame_message.cpp)
target_link_libraries(swarm_perception_io PUBLIC swarm::perception swarm::dds PRIVATE opencv_videoio opencv_imgcodecs fmt::fmt)

swarm_command(perception SOURCES node/perception_main.cpp
              LIBS swarm::perception_io swarm::cli spdlog::spdlog fmt::fmt)
