# Installation and packages (issue #15): `cmake --install build` lays the project out as
#   bin/swarm, bin/swarm-*                      the umbrella and its commands
#   lib/<arch>/libswarm_{core,msg,dds,scenario,dwa,agent}.so.*   the SDK's libraries
#   share/swarm/{scenarios,manifests,profiles,fleets,perception,models,train,plots}   data
#   lib/systemd/system/swarm-{host,agent}@.service
#   include/swarm/..., lib/<arch>/cmake/swarm/  the SDK (find_package(swarm))
# and `cpack` (the `package` preset) makes three Debian packages of it, one per component:
#   swarm          runtime: every machine of a fleet (vehicles, sim host, base station)
#   swarm-center   the command center: train, center, eval, play (libtorch, Python for plots)
#   swarm-dev      headers and the CMake package of swarm::core, msg, dds, scenario, dwa, agent
# Programs find their data as swarm/core/data.hpp says; the build tree mirrors the layout with
# build/share/swarm/* linking to the source's deploy/* (so edits there show at once).

set(SWARM_SDK_TARGETS swarm_core swarm_msg swarm_dds swarm_scenario swarm_dwa swarm_agent)
set(SWARM_DATA_DIR ${CMAKE_INSTALL_DATADIR}/swarm)
set(SWARM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/swarm)

# --- data: installed, and linked into the build tree ---
set(swarm_runtime_data scenarios manifests profiles fleets perception)
set(swarm_center_data train)
foreach(d ${swarm_runtime_data} ${swarm_center_data})
  set(component runtime)
  if(d IN_LIST swarm_center_data)
    set(component center)
  endif()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/${d} DESTINATION ${SWARM_DATA_DIR} COMPONENT ${component})
endforeach()
# Models: the linear policy runs on the agents, the network in the command center.
install(FILES ${PROJECT_SOURCE_DIR}/deploy/models/pfsm-rl.txt DESTINATION ${SWARM_DATA_DIR}/models COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/models/pfsm-drl.pt ${PROJECT_SOURCE_DIR}/deploy/models/README.md
        DESTINATION ${SWARM_DATA_DIR}/models COMPONENT center)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/command_center/plots DESTINATION ${SWARM_DATA_DIR} COMPONENT center
        FILES_MATCHING PATTERN "*.py")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/swarm)
foreach(d ${swarm_runtime_data} ${swarm_center_data} models)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/deploy/${d} ${CMAKE_BINARY_DIR}/share/swarm/${d} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/command_center/plots ${CMAKE_BINARY_DIR}/share/swarm/plots SYMBOLIC)

# --- systemd units, pointing at the installed programs: made at install time, when the
#     prefix is known (cpack installs into /usr, a plain `cmake --install` into /usr/local) ---
foreach(unit swarm-host@.service swarm-agent@.service)
  install(CODE "set(bindir \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    set(datadir \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}\")
    configure_file(\"${PROJECT_SOURCE_DIR}/deploy/systemd/${unit}.in\"
                   \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/${unit}\" @ONLY)
    message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/${unit}\")"
          COMPONENT runtime)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/agent.env.example DESTINATION ${SWARM_DATA_DIR}/systemd
        COMPONENT runtime)

# --- the SDK: shared libraries (runtime), headers and the CMake package (dev) ---
install(TARGETS ${SWARM_SDK_TARGETS} EXPORT swarmTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev)
foreach(t ${SWARM_SDK_TARGETS})
  get_target_property(include_dir ${t} SWARM_PUBLIC_INCLUDE)
  # (agent/include also holds the headers of two libraries the SDK does not export: the
  # in-process match runner and the match statistics)
  install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
          PATTERN "match.hpp" EXCLUDE PATTERN "stats.hpp" EXCLUDE)
endforeach()
install(EXPORT swarmTargets NAMESPACE swarm:: DESTINATION ${SWARM_CMAKE_DIR} COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/swarmConfig.cmake.in ${CMAKE_BINARY_DIR}/swarmConfig.cmake
                              INSTALL_DESTINATION ${SWARM_CMAKE_DIR})
# 0.x: a minor version may change the SDK, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/swarmConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/swarmConfig.cmake ${CMAKE_BINARY_DIR}/swarmConfigVersion.cmake
        DESTINATION ${SWARM_CMAKE_DIR} COMPONENT dev)

# --- the SDK's API reference: `cmake --build build --target doc` (build/doc/html), from the
#     public headers' comments (the project writes `//`; a filter hands them to Doxygen as
#     `///`). docs_test runs it with warnings as errors. ---
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME "swarm")
  set(DOXYGEN_PROJECT_NUMBER ${PROJECT_VERSION})
  set(DOXYGEN_PROJECT_BRIEF "${PROJECT_DESCRIPTION}: the SDK")
  set(DOXYGEN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/doc)
  set(DOXYGEN_FILE_PATTERNS *.hpp)
  set(DOXYGEN_RECURSIVE YES)
  set(DOXYGEN_EXTRACT_ALL YES)
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_HAVE_DOT NO)
  set(DOXYGEN_QUIET YES)
  set(DOXYGEN_WARN_AS_ERROR FAIL_ON_WARNINGS)
  set(DOXYGEN_INPUT_FILTER "sed -e 's|^\\([[:space:]]*\\)// |\\1/// |'")
  set(DOXYGEN_FULL_PATH_NAMES YES)
  set(DOXYGEN_STRIP_FROM_PATH ${PROJECT_SOURCE_DIR})
  set(doc_inputs)
  foreach(t ${SWARM_SDK_TARGETS})
    get_target_property(include_dir ${t} SWARM_PUBLIC_INCLUDE)
    list(APPEND doc_inputs ${include_dir})
  endforeach()
  list(REMOVE_DUPLICATES doc_inputs)
  set(DOXYGEN_STRIP_FROM_INC_PATH ${doc_inputs})
  doxygen_add_docs(doc ${doc_inputs} COMMENT "Doxygen: the SDK's public headers -> build/doc/html")
endif()

# --- Debian packages ---
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME swarm)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "swarm developers <swarm@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
if(SWARM_WITH_TORCH)
  list(APPEND CPACK_COMPONENTS_ALL center)  # (a vehicle build has no command center to package)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # debug info stays in the build tree
# The center's programs use the runtime's libraries: found in the build tree while packaging.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${CMAKE_BINARY_DIR}/lib)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME swarm)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "swarm: DDS middleware for swarm confrontation (every machine)
 The DDS layer's libraries, the swarm umbrella and its commands (agent, bridge, perception,
 record, replay, info, render, view, launch, alive, security, echo, topics, bench), the data
 (scenarios, manifests, network profiles, fleets, perception configs, the linear policy) and
 the systemd units. No libtorch: a vehicle needs only this package.")
set(CPACK_DEBIAN_CENTER_PACKAGE_NAME swarm-center)
set(CPACK_DEBIAN_CENTER_PACKAGE_DEPENDS "swarm (= ${PROJECT_VERSION}), python3-matplotlib")
set(CPACK_DEBIAN_CENTER_DESCRIPTION "swarm: the command center (base station)
 The compound network and PPO on libtorch: swarm train, center, eval and play, the shipped
 network and the training configs.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME swarm-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "swarm (= ${PROJECT_VERSION}), libyaml-cpp-dev, libfmt-dev")
set(CPACK_DEBIAN_DEV_DESCRIPTION "swarm: the SDK
 Headers and the CMake package (find_package(swarm)) of swarm::dds, swarm::msg and the agent
 core, to build nodes and decider plugins of one's own (examples/).")
include(CPack)
