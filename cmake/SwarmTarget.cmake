# Warnings for the project's own targets (never for generated vendor code).
set(SWARM_CXX_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Wunused -Woverloaded-virtual -Wimplicit-fallthrough)
function(swarm_warnings target)
  target_compile_options(${target} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:${SWARM_CXX_WARNINGS}>")
  if(SWARM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# An executable of the `swarm` family: `swarm NAME` runs build/bin/swarm-NAME.
function(swarm_command name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(swarm-${name} ${ARG_SOURCES})
  target_link_libraries(swarm-${name} PRIVATE ${ARG_LIBS})
  swarm_warnings(swarm-${name})
endfunction()
