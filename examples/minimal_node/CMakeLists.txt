# A node of one's own against the installed SDK (the swarm-dev package):
#   cmake -S examples/minimal_node -B build-minimal && cmake --build build-minimal
cmake_minimum_required(VERSION 3.25)
project(minimal_node LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(swarm 0.1 REQUIRED)

add_executable(minimal_node minimal_node.cpp)
target_link_libraries(minimal_node PRIVATE swarm::dds)
