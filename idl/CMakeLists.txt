# idl/: the message types (IDL, their plain C++ mirrors and the CDR codec) and the
# vendor-neutral DDS layer with its Fast DDS, Cyclone DDS and in-process backends.

set(SWARM_IDL_FILES Common Sensing Command Agent World Camera)
set(SWARM_IDL_PATHS)
foreach(f ${SWARM_IDL_FILES})
  list(APPEND SWARM_IDL_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/msg/${f}.idl)
endforeach()

# --- messages: plain structs, codec, type support (no DDS) ---
add_library(swarm_msg STATIC src/msg/type_support.cpp)
target_include_directories(swarm_msg PUBLIC include)
swarm_warnings(swarm_msg)

# --- generated vendor code, used by the drift tests and the vendor baselines of the
#     latency benchmark (the layer itself moves CDR bytes through both vendors) ---
if(SWARM_WITH_FASTDDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  find_program(FASTDDSGEN fastddsgen REQUIRED)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen/fastdds)
  set(outputs)
  foreach(f ${SWARM_IDL_FILES})
    list(APPEND outputs ${gen}/${f}.cxx ${gen}/${f}PubSubTypes.cxx)
  endforeach()
  # One fastddsgen run for all files: the JVM start costs about a second.
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    COMMAND ${FASTDDSGEN} -replace -d ${gen} -I ${CMAKE_CURRENT_SOURCE_DIR}/msg ${SWARM_IDL_PATHS}
            > ${gen}/fastddsgen.log
    DEPENDS ${SWARM_IDL_PATHS}
    COMMENT "fastddsgen: generating Fast DDS types from idl/msg/*.idl")
  add_library(swarm_idl_fastdds_gen STATIC ${outputs})
  # Consumers include "fastdds/XPubSubTypes.h": idlc's C headers have the same names.
  target_include_directories(swarm_idl_fastdds_gen SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
  target_link_libraries(swarm_idl_fastdds_gen PUBLIC fastrtps fastcdr)
endif()

if(SWARM_WITH_CYCLONEDDS)
  find_package(CycloneDDS REQUIRED)
  idlc_generate(TARGET swarm_idl_cyclone_gen_if FILES ${SWARM_IDL_PATHS}
                INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/msg)
  # idlc_generate() makes an INTERFACE library; wrap it in a static one.
  add_library(swarm_idl_cyclone_gen STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/cyclone/gen_anchor.c)
  target_link_libraries(swarm_idl_cyclone_gen PRIVATE swarm_idl_cyclone_gen_if PUBLIC CycloneDDS::ddsc)
  target_include_directories(swarm_idl_cyclone_gen SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
endif()

# --- the DDS layer ---
add_library(swarm_dds STATIC
  src/dds/event.cpp
  src/dds/qos.cpp
  src/dds/topics.cpp
  src/dds/network_profile.cpp
  src/dds/security.cpp
  src/dds/participant.cpp
  src/inproc/inproc_backend.cpp)
target_include_directories(swarm_dds PUBLIC include)
target_link_libraries(swarm_dds PUBLIC swarm_msg PRIVATE yaml-cpp spdlog::spdlog fmt::fmt Threads::Threads)
if(SWARM_WITH_FASTDDS)
  target_sources(swarm_dds PRIVATE src/fastdds/fastdds_backend.cpp)
  target_compile_definitions(swarm_dds PUBLIC SWARM_HAVE_FASTDDS)
  target_link_libraries(swarm_dds PRIVATE fastrtps fastcdr)
endif()
if(SWARM_WITH_CYCLONEDDS)
  target_sources(swarm_dds PRIVATE src/cyclone/cyclone_backend.cpp)
  target_compile_definitions(swarm_dds PUBLIC SWARM_HAVE_CYCLONEDDS)
  target_link_libraries(swarm_dds PRIVATE CycloneDDS::ddsc)
  # DDS Security: Debian ships Cyclone's built-in plugins outside the loader's path.
  find_path(SWARM_CYCLONE_SECURITY_DIR libdds_security_auth.so
            PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
            NO_DEFAULT_PATH)
  if(SWARM_CYCLONE_SECURITY_DIR)
    set_property(SOURCE src/cyclone/cyclone_backend.cpp APPEND PROPERTY COMPILE_DEFINITIONS
                 SWARM_CYCLONE_SECURITY_DIR="${SWARM_CYCLONE_SECURITY_DIR}")
  endif()
endif()
swarm_warnings(swarm_dds)
