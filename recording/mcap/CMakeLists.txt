# recording/mcap/: MCAP recording. swarm::mcap is the file format alone (no DDS);
# swarm::recorder moves samples between DDS and files; the commands sit on top.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SWARM_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(SWARM_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

swarm_library(mcap SOURCES
  src/records.cpp
  src/record_codec.cpp
  src/compression.cpp
  src/writer.cpp
  src/reader.cpp
  src/recover.cpp
  src/file_summary.cpp)
target_link_libraries(swarm_mcap PUBLIC swarm::msg swarm::core PRIVATE PkgConfig::SWARM_ZSTD PkgConfig::SWARM_LZ4 ZLIB::ZLIB fmt::fmt)

swarm_library(recorder SOURCES
  src/qos_text.cpp
  src/topic_selection.cpp
  src/recorder.cpp
  src/player.cpp)
# GCC 12 reports std::regex's std::function members as maybe-uninitialized under the
# sanitizers' instrumentation (a false positive in libstdc++'s headers).
if(SWARM_SANITIZE)
  set_source_files_properties(src/topic_selection.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
target_link_libraries(swarm_recorder PUBLIC swarm::mcap swarm::dds PRIVATE spdlog::spdlog fmt::fmt Threads::Threads)

swarm_command(record SOURCES record_main.cpp LIBS swarm_recorder swarm_cli spdlog::spdlog fmt::fmt)
swarm_command(replay SOURCES replay_main.cpp LIBS swarm_recorder swarm_cli spdlog::spdlog fmt::fmt)
swarm_command(info SOURCES info_main.cpp LIBS swarm_mcap swarm_cli fmt::fmt)
swarm_command(record-bench NO_INSTALL SOURCES record_bench_main.cpp LIBS swarm_mcap swarm_cli fmt::fmt)
