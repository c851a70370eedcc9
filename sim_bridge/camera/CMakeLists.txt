# The synthetic camera (issue #7): renders the vehicles' tags as a calibrated camera over the
# arena sees them. Pure (poses in, an image out); the bridge node publishes its frames.
add_library(swarm_sim_camera STATIC src/synthetic_camera.cpp)
target_include_directories(swarm_sim_camera PUBLIC include)
target_link_libraries(swarm_sim_camera PUBLIC swarm_perception PRIVATE opencv_imgproc)
swarm_warnings(swarm_sim_camera)
