# tests/perception/: the AprilTag path: bitmaps, calibration and config files, accuracy on
# the synthetic camera's frames, frame sources (no sockets), and the command.
swarm_test(tag_bitmap_test SOURCES tag_bitmap_test.cpp LIBS swarm::perception apriltag::apriltag)
swarm_test(perception_config_test SOURCES perception_config_test.cpp LIBS swarm::perception)
swarm_test(accuracy_test SOURCES accuracy_test.cpp LIBS swarm::perception_synthetic opencv_imgcodecs)
swarm_test(frame_source_test SOURCES frame_source_test.cpp LIBS swarm::perception_io opencv_imgcodecs opencv_videoio)
swarm_script_test(perception_cli_test TIMEOUT 120)
