# A decider of one's own, as a plugin (swarm/agent/plugin_abi.hpp: a header alone, nothing to
# link), built against the installed SDK (the swarm-dev package):
#   cmake -S examples/plugin_decider -B build-plugin && cmake --build build-plugin
#   swarm play --red plugin:build-plugin/libcautious.so --blue fsm
cmake_minimum_required(VERSION 3.25)
project(plugin_decider LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(swarm 0.1 REQUIRED)

add_library(cautious MODULE cautious.cpp)
# The headers only: the plugin interface stands alone.
target_include_directories(cautious PRIVATE $<TARGET_PROPERTY:swarm::agent,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(cautious PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
