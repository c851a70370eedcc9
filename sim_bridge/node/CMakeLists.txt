# The bridge node (swarm::sim::Bridge: one world on DDS) and its commands.
swarm_library(bridge SOURCES bridge.cpp)
target_link_libraries(swarm_bridge PUBLIC swarm::sim swarm::dds PRIVATE spdlog::spdlog fmt::fmt)
if(SWARM_PERCEPTION)
  target_link_libraries(swarm_bridge PRIVATE swarm::perception_synthetic swarm::perception_io)
  target_compile_definitions(swarm_bridge PRIVATE SWARM_HAVE_SYNTHETIC_CAMERA)
endif()

foreach(cmd bridge sim scripted)
  swarm_command(${cmd} SOURCES ${cmd}_main.cpp LIBS swarm::bridge swarm::cli spdlog::spdlog fmt::fmt)
endforeach()
