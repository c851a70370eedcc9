# tests/mcap/: the MCAP library (unit), the recorder and player on the in-process transport
# (unit), and the record/replay/info commands across processes on both vendors (integration).
find_package(ZLIB REQUIRED)  # the layout test checks CRCs independently of the library
swarm_test(mcap_writer_test SOURCES writer_test.cpp LIBS swarm::mcap swarm::dds ZLIB::ZLIB)
swarm_test(mcap_reader_test SOURCES reader_test.cpp LIBS swarm::mcap)
swarm_test(mcap_recover_test SOURCES recover_test.cpp LIBS swarm::mcap)
swarm_test(mcap_qos_text_test SOURCES qos_text_test.cpp LIBS swarm::recorder)
swarm_test(mcap_recorder_test SOURCES recorder_test.cpp LIBS swarm::recorder)
if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS)
  swarm_test(mcap_record_integration_test INTEGRATION SOURCES record_integration_test.cpp LIBS swarm::recorder)
  # The commands it runs.
  add_dependencies(mcap_record_integration_test swarm-record swarm-replay swarm-info swarm-demo)
endif()
