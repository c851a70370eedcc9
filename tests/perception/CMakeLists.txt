# tests/perception/: the AprilTag path (issue #7): bitmaps, calibration and config files,
# accuracy on synthetic frames, frame sources. No sockets.
swarm_test(tag_bitmap_test SOURCES tag_bitmap_test.cpp LIBS swarm_perception apriltag::apriltag)
target_include_directories(tag_bitmap_test PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)
swarm_test(perception_config_test SOURCES perception_config_test.cpp LIBS swarm_perception)
target_include_directories(perception_config_test PRIVATE ${PROJECT_SOURCE_DIR}/idl/include ${PROJECT_SOURCE_DIR}/tests/support)
swarm_test(accuracy_test SOURCES accuracy_test.cpp LIBS swarm_perception swarm_sim_camera opencv_imgcodecs)
target_include_directories(accuracy_test PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)
swarm_test(frame_source_test SOURCES frame_source_test.cpp LIBS swarm_perception_io opencv_imgcodecs opencv_videoio)
target_include_directories(frame_source_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_test(NAME perception_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/perception_cli_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(perception_cli_test PROPERTIES LABELS integration TIMEOUT 120)
