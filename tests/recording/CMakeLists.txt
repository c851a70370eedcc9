add_subdirectory(mcap)
if(SWARM_WITH_OPENCV)
  add_subdirectory(render)
endif()
