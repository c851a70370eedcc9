# sim_bridge/: the pure simulation core (no DDS, files only in the scenario loader) and
# the bridge node that stands in for the hardware.
add_library(swarm_sim STATIC src/geometry.cpp src/scenario.cpp src/world.cpp src/script.cpp)
target_include_directories(swarm_sim PUBLIC include)
target_link_libraries(swarm_sim PUBLIC swarm_msg PRIVATE yaml-cpp fmt::fmt)
# swarm::Error lives with the DDS layer's headers; the core uses only that header.
target_include_directories(swarm_sim PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)
swarm_warnings(swarm_sim)

add_subdirectory(camera)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
