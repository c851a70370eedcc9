# core/: what every layer uses: swarm::Error and the one YAML reader. No DDS, no files of
# its own beyond the YAML it is asked to read.
add_library(swarm_core INTERFACE)
add_library(swarm::core ALIAS swarm_core)
target_include_directories(swarm_core INTERFACE include)
target_link_libraries(swarm_core INTERFACE yaml-cpp fmt::fmt)
