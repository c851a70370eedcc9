# core/: what every layer uses: swarm::Error and the one YAML reader (swarm/core/yaml.hpp).
# No DDS, no files of its own beyond the YAML it is asked to read.
swarm_library(core SHARED SOURCES src/yaml.cpp src/data.cpp)
# fmt stays public: the libraries above have long had it through swarm::core.
target_link_libraries(swarm_core PUBLIC yaml-cpp fmt::fmt)
