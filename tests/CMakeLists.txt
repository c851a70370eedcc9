# tests/: unit tests (no sockets: the in-process transport) and integration tests
# (label "integration": DDS on loopback only). Each DDS test binary uses its own domain
# ids and runs as one ctest test, so parallel ctest jobs never share a domain.
find_package(GTest REQUIRED)
include(GoogleTest)

function(swarm_test name)
  cmake_parse_arguments(ARG "INTEGRATION" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  swarm_warnings(${name})
  if(ARG_INTEGRATION)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT 240)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT 60)
  endif()
endfunction()

swarm_test(cdr_test SOURCES idl/cdr_test.cpp LIBS swarm_msg)
swarm_test(idl_drift_test SOURCES idl/idl_drift_test.cpp LIBS swarm_msg)
if(SWARM_WITH_FASTDDS)
  target_link_libraries(idl_drift_test PRIVATE swarm_idl_fastdds_gen)
  target_compile_definitions(idl_drift_test PRIVATE SWARM_HAVE_FASTDDS_GEN)
endif()

swarm_test(topics_test SOURCES dds/topics_test.cpp LIBS swarm_dds)
swarm_test(contract_test INTEGRATION SOURCES dds/contract_test.cpp LIBS swarm_dds)
# The in-process instance is a unit test (no sockets); the vendor instances are integration.
add_test(NAME contract_inproc COMMAND contract_test --gtest_filter=*/Contract.*/inproc)
set_tests_properties(contract_inproc PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(contract_test PROPERTIES ENVIRONMENT "GTEST_FILTER=-*/Contract.*/inproc")

if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS)
  swarm_test(interop_test INTEGRATION SOURCES dds/interop_test.cpp LIBS swarm_dds swarm_idl_cyclone_gen)
endif()

swarm_test(profile_test INTEGRATION SOURCES dds/profile_test.cpp LIBS swarm_dds)

add_test(NAME cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_test PROPERTIES LABELS integration TIMEOUT 240)

if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS)
  swarm_test(scale_test INTEGRATION SOURCES dds/scale_test.cpp LIBS swarm_dds)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mcap/CMakeLists.txt)
  add_subdirectory(mcap)
endif()

swarm_test(world_test SOURCES sim/world_test.cpp LIBS swarm_sim)
target_compile_definitions(world_test PRIVATE GOLDEN_HASH=10026063476321242959ull)
swarm_test(scenario_test SOURCES sim/scenario_test.cpp LIBS swarm_sim)
target_include_directories(scenario_test PRIVATE ${PROJECT_SOURCE_DIR}/idl/include)

add_test(NAME lockstep_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim/lockstep_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(lockstep_test PROPERTIES LABELS integration TIMEOUT 120)

swarm_test(bridge_test SOURCES sim/bridge_test.cpp LIBS swarm_bridge swarm_perception_io)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/agent/CMakeLists.txt)
  add_subdirectory(agent)
endif()

add_subdirectory(cc)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lan/CMakeLists.txt)
  add_subdirectory(lan)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/perception/CMakeLists.txt)
  add_subdirectory(perception)
endif()
