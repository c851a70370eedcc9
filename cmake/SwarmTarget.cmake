# Warnings for the project's own targets (never for generated vendor code).
set(SWARM_CXX_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Wunused -Woverloaded-virtual -Wimplicit-fallthrough)
function(swarm_warnings target)
  target_compile_options(${target} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:${SWARM_CXX_WARNINGS}>")
  if(SWARM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# A library of the project: the static library swarm_NAME, its ALIAS swarm::NAME, and its
# public headers in INCLUDE (the one folder it exports; default: the folder's `include`).
function(swarm_library name)
  cmake_parse_arguments(ARG "" "INCLUDE" "SOURCES" ${ARGN})
  if(NOT ARG_INCLUDE)
    set(ARG_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  add_library(swarm_${name} STATIC ${ARG_SOURCES})
  add_library(swarm::${name} ALIAS swarm_${name})
  target_include_directories(swarm_${name} PUBLIC ${ARG_INCLUDE})
  swarm_warnings(swarm_${name})
endfunction()

# An executable of the `swarm` family: `swarm NAME` runs build/bin/swarm-NAME.
function(swarm_command name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(swarm-${name} ${ARG_SOURCES})
  target_link_libraries(swarm-${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(swarm-${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  swarm_warnings(swarm-${name})
endfunction()
