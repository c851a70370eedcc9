# bench/: benchmarks that print figures (never timed tests).
if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS AND SWARM_PERCEPTION)
  swarm_command(bench SOURCES latency_main.cpp throughput.cpp frames.cpp sim_bench.cpp perception_bench.cpp replay_compare.cpp
                LIBS swarm::cli swarm::dds swarm::bridge swarm::mcap swarm::perception_synthetic swarm::perception_io
                     swarm_idl_fastdds_gen swarm_idl_cyclone_gen spdlog::spdlog fmt::fmt)
  # The vendor baselines use the backend's own settings (dds/backends/*/..._config.hpp).
  target_include_directories(swarm-bench PRIVATE ${PROJECT_SOURCE_DIR}/dds/backends)
endif()
