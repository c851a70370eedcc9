cmake_minimum_required(VERSION 3.25)
project(swarm VERSION 0.1.0 DESCRIPTION "DDS middleware for swarm confrontation" LANGUAGES C CXX)

option(SWARM_WITH_FASTDDS "Build the Fast DDS backend" ON)
option(SWARM_WITH_CYCLONEDDS "Build the Cyclone DDS backend" ON)
option(SWARM_BUILD_TESTS "Build the tests" ON)
option(SWARM_BUILD_BENCH "Build the benchmarks" ON)
option(SWARM_WERROR "Treat warnings as errors" OFF)
# What a vehicle does not need: without libtorch no command center (train, center, eval);
# without OpenCV no perception, synthetic camera or rendering; without AprilTag no perception
# or synthetic camera. The DDS layer, the agent, the bridge and launch build with all three off.
option(SWARM_WITH_TORCH "Build the command center (libtorch)" ON)
option(SWARM_WITH_OPENCV "Build perception, the synthetic camera and rendering (OpenCV)" ON)
option(SWARM_WITH_APRILTAG "Build perception and the synthetic camera (AprilTag)" ON)
option(SWARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWARM_FUZZ "Build the libFuzzer targets (clang), everything with ASan and UBSan (the fuzz preset)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
include(GNUInstallDirs)
# Installed programs find the SDK's libraries beside them, wherever the tree is installed.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(NOT SWARM_WITH_FASTDDS AND NOT SWARM_WITH_CYCLONEDDS)
  message(WARNING "No DDS backend: only the in-process transport is built")
endif()

include(cmake/SwarmTarget.cmake)

if(SWARM_SANITIZE)
  # Every target, generated vendor code included; the vendors' own libraries are not rebuilt.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SWARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWARM_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Coverage for libFuzzer in every target; the fuzz targets alone link its main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
set(SWARM_PERCEPTION OFF)
if(SWARM_WITH_OPENCV AND SWARM_WITH_APRILTAG)
  set(SWARM_PERCEPTION ON)
endif()

find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(SWARM_WITH_FASTDDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
endif()
if(SWARM_WITH_CYCLONEDDS)
  find_package(CycloneDDS REQUIRED)
endif()

# Layers, lowest first: each folder uses only those above it in this list.
add_subdirectory(core)            # swarm::Error, the YAML reader
add_subdirectory(idl)             # message types: IDL, plain structs, CDR codec
add_subdirectory(dds)             # the vendor-neutral DDS layer and its backends
add_subdirectory(sim_bridge/scenario)  # the scenario description and geometry
add_subdirectory(cli)             # the `swarm` umbrella, shared flags, the DDS tools
if(SWARM_PERCEPTION)
  add_subdirectory(perception)    # AprilTag localisation, the synthetic camera
endif()
add_subdirectory(sim_bridge)      # the world stepper and the bridge node
add_subdirectory(agent)           # the decision core, the DWA, the agent node
if(SWARM_WITH_TORCH)
  add_subdirectory(command_center)  # the network, PPO, train/center/eval
endif()
add_subdirectory(recording)       # MCAP record/replay/info, rendering
add_subdirectory(view)            # the live view: Foxglove WebSocket server, scene, page
add_subdirectory(deploy)          # launch, fleets, security
if(SWARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/SwarmInstall.cmake)  # cmake --install, the Debian packages, the SDK's CMake package, docs
if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
