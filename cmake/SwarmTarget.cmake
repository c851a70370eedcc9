# Warnings for the project's own targets (never for generated vendor code).
set(SWARM_CXX_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Wunused -Woverloaded-virtual -Wimplicit-fallthrough)
function(swarm_warnings target)
  target_compile_options(${target} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:${SWARM_CXX_WARNINGS}>")
  if(SWARM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# A library of the project: swarm_NAME, its ALIAS swarm::NAME, and its public headers in
# INCLUDE (the one folder it exports; default: the folder's `include`). Static, linked into the
# programs, unless SHARED: the SDK's libraries (cmake/SwarmInstall.cmake) are shared, installed
# with the runtime package and exported to `find_package(swarm)`.
function(swarm_library name)
  cmake_parse_arguments(ARG "SHARED" "INCLUDE" "SOURCES" ${ARGN})
  if(NOT ARG_INCLUDE)
    set(ARG_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  if(ARG_SHARED)
    add_library(swarm_${name} SHARED ${ARG_SOURCES})
    set_target_properties(swarm_${name} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                                                   EXPORT_NAME ${name} SWARM_PUBLIC_INCLUDE ${ARG_INCLUDE})
  else()
    add_library(swarm_${name} STATIC ${ARG_SOURCES})
  endif()
  add_library(swarm::${name} ALIAS swarm_${name})
  target_include_directories(swarm_${name} PUBLIC $<BUILD_INTERFACE:${ARG_INCLUDE}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  swarm_warnings(swarm_${name})
endfunction()

# An executable of the `swarm` family: `swarm NAME` runs bin/swarm-NAME. Installed into bin/
# with COMPONENT (default: runtime, the package every machine gets; center: the command
# center's package, with libtorch), unless NO_INSTALL (the developers' benchmarks).
function(swarm_command name)
  cmake_parse_arguments(ARG "NO_INSTALL" "COMPONENT" "SOURCES;LIBS" ${ARGN})
  add_executable(swarm-${name} ${ARG_SOURCES})
  target_link_libraries(swarm-${name} PRIVATE ${ARG_LIBS})
  swarm_warnings(swarm-${name})
  if(NOT ARG_COMPONENT)
    set(ARG_COMPONENT runtime)
  endif()
  if(NOT ARG_NO_INSTALL)
    install(TARGETS swarm-${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${ARG_COMPONENT})
  endif()
endfunction()
