# idl/: the message types: the IDL files, their plain C++ mirrors and the CDR codec
# (swarm::msg, no DDS), and the vendors' generated code for the drift tests and the
# latency benchmark's vendor baselines (the DDS layer itself is in dds/).

set(SWARM_IDL_FILES Common Sensing Command Agent World Camera Training)
set(SWARM_IDL_PATHS)
foreach(f ${SWARM_IDL_FILES})
  list(APPEND SWARM_IDL_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/msg/${f}.idl)
endforeach()

# --- messages: plain structs, codec, type support (no DDS) ---
swarm_library(msg SHARED SOURCES src/msg/type_support.cpp)
target_link_libraries(swarm_msg PUBLIC swarm::core)
# The IDL's hash (msg::idl_hash()): every participant announces it, and refuses the samples of
# one whose IDL differs (issue #15). Recomputed when an IDL file changes.
set(idl_text "")
foreach(f ${SWARM_IDL_PATHS})
  file(READ ${f} text)
  string(APPEND idl_text "${text}")
endforeach()
string(SHA256 idl_sha "${idl_text}")
string(SUBSTRING ${idl_sha} 0 16 SWARM_IDL_HASH)
set(SWARM_IDL_HASH ${SWARM_IDL_HASH} PARENT_SCOPE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SWARM_IDL_PATHS})
set_property(SOURCE src/msg/type_support.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWARM_IDL_HASH="${SWARM_IDL_HASH}")

# --- generated vendor code, used by the drift tests and the vendor baselines of the
#     latency benchmark (the layer itself moves CDR bytes through both vendors) ---
if(SWARM_WITH_FASTDDS)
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
  idlc_generate(TARGET swarm_idl_cyclone_gen_if FILES ${SWARM_IDL_PATHS}
                INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/msg)
  # idlc_generate() makes an INTERFACE library; wrap it in a static one.
  add_library(swarm_idl_cyclone_gen STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/gen_anchor.c)
  target_link_libraries(swarm_idl_cyclone_gen PRIVATE swarm_idl_cyclone_gen_if PUBLIC CycloneDDS::ddsc)
  target_include_directories(swarm_idl_cyclone_gen SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
endif()
