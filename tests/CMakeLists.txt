# tests/: mirrors the source tree (tests/<folder>/ for <folder>/). Unit tests (label "unit")
# open no sockets: the in-process transport serves them. Integration tests (label
# "integration") use DDS on loopback only, or network namespaces they make (label "lan").
# Each DDS test binary uses its own domain ids and runs as one ctest test, so parallel
# ctest jobs never share a domain.
find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers every test may include as "support/NAME.hpp".
add_library(swarm_test_support INTERFACE)
target_include_directories(swarm_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

function(swarm_test name)
  cmake_parse_arguments(ARG "INTEGRATION" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} swarm_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  swarm_warnings(${name})
  if(SWARM_SANITIZE)  # std::regex under the sanitizers: see recording/mcap/CMakeLists.txt
    target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>)
  endif()
  if(ARG_INTEGRATION)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT 240)
  else()
    # (listing the tests runs the binary: a libtorch one takes seconds to load on a busy machine)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit TIMEOUT 60)
  endif()
endfunction()

# A test script: `tests/<folder>/NAME.sh BIN_DIR SOURCE_DIR`.
# swarm_script_test(NAME [SCRIPT S] [ARGS ...]): runs S.sh (default NAME.sh) with the binary and
# source folders, then ARGS.
function(swarm_script_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;SCRIPT" "LABELS;ARGS" ${ARGN})
  if(NOT ARG_SCRIPT)
    set(ARG_SCRIPT ${name})
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS integration)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 240)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_SCRIPT}.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR}
                                ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_subdirectory(fuzz)
if(SWARM_FUZZ)
  return()  # the fuzz tree builds and runs the fuzz targets only
endif()
add_subdirectory(core)
add_subdirectory(idl)
add_subdirectory(dds)
add_subdirectory(cli)
add_subdirectory(sim_bridge)
add_subdirectory(agent)
if(SWARM_PERCEPTION)
  add_subdirectory(perception)
endif()
if(SWARM_WITH_TORCH)
  add_subdirectory(command_center)
endif()
add_subdirectory(recording)
add_subdirectory(view)
add_subdirectory(deploy)

# The folders' layering, from the sources' #include lines (tests/layering/layering_test.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME layering_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering/layering_test.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(layering_test PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The Debian packages built, installed and used with the source and build trees hidden
# (tests/packaging/; root only, else skipped). Not in sanitizer trees: packages are built
# from a plain one.
if(SWARM_WITH_TORCH AND SWARM_PERCEPTION AND NOT SWARM_SANITIZE)
  add_test(NAME package_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packaging/package_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                                     ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_test PROPERTIES LABELS "integration;packaging" TIMEOUT 900 SKIP_RETURN_CODE 77
                                               RUN_SERIAL TRUE)
endif()

# The SDK's API reference builds without a warning (Doxygen, warnings as errors).
if(DOXYGEN_FOUND)
  add_test(NAME docs_test COMMAND Doxygen::doxygen ${CMAKE_BINARY_DIR}/Doxyfile.doc)
  set_tests_properties(docs_test PROPERTIES LABELS unit TIMEOUT 120)
endif()
