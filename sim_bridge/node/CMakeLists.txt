add_library(swarm_bridge STATIC bridge.cpp)
target_include_directories(swarm_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_bridge PUBLIC swarm_sim swarm_dds PRIVATE swarm_sim_camera swarm_perception_io spdlog::spdlog fmt::fmt)
swarm_warnings(swarm_bridge)

foreach(cmd bridge sim scripted)
  swarm_command(${cmd} SOURCES ${cmd}_main.cpp LIBS swarm_bridge swarm_cli spdlog::spdlog fmt::fmt)
  target_compile_definitions(swarm-${cmd} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
