# tests/idl/: the plain structs against the IDL files, and the CDR codec.
swarm_test(cdr_test SOURCES cdr_test.cpp LIBS swarm::msg)
swarm_test(idl_drift_test SOURCES idl_drift_test.cpp LIBS swarm::msg)
if(SWARM_WITH_FASTDDS)
  target_link_libraries(idl_drift_test PRIVATE swarm_idl_fastdds_gen)
  target_compile_definitions(idl_drift_test PRIVATE SWARM_HAVE_FASTDDS_GEN)
endif()
