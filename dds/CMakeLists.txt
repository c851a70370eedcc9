# dds/: the vendor-neutral DDS layer (participant, typed writer and reader, QoS presets,
# topic table, network profiles, security) above a narrow seam (src/backend.hpp), and its
# three backends: Fast DDS, Cyclone DDS and the in-process transport the unit tests use.
# Vendor headers are seen only by the files in backends/<vendor>/.
swarm_library(dds SHARED SOURCES
  src/event.cpp
  src/qos.cpp
  src/topics.cpp
  src/network_profile.cpp
  src/security.cpp
  src/participant.cpp
  backends/inproc/inproc_backend.cpp)
target_include_directories(swarm_dds PRIVATE src)
target_link_libraries(swarm_dds PUBLIC swarm::msg swarm::core PRIVATE yaml-cpp spdlog::spdlog fmt::fmt Threads::Threads)
target_compile_definitions(swarm_dds PRIVATE SWARM_VERSION="${PROJECT_VERSION}")
if(SWARM_WITH_FASTDDS)
  target_sources(swarm_dds PRIVATE backends/fastdds/fastdds_backend.cpp)
  target_compile_definitions(swarm_dds PUBLIC SWARM_HAVE_FASTDDS)
  target_link_libraries(swarm_dds PRIVATE fastrtps fastcdr)
endif()
if(SWARM_WITH_CYCLONEDDS)
  target_sources(swarm_dds PRIVATE backends/cyclone/cyclone_backend.cpp)
  target_compile_definitions(swarm_dds PUBLIC SWARM_HAVE_CYCLONEDDS)
  target_link_libraries(swarm_dds PRIVATE CycloneDDS::ddsc)
  # DDS Security: Debian ships Cyclone's built-in plugins outside the loader's path.
  find_path(SWARM_CYCLONE_SECURITY_DIR libdds_security_auth.so
            PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
            NO_DEFAULT_PATH)
  if(SWARM_CYCLONE_SECURITY_DIR)
    set_property(SOURCE backends/cyclone/cyclone_backend.cpp APPEND PROPERTY COMPILE_DEFINITIONS
                 SWARM_CYCLONE_SECURITY_DIR="${SWARM_CYCLONE_SECURITY_DIR}")
  endif()
endif()
