# bench/: benchmarks that print figures (never timed tests).
if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS)
  swarm_command(bench SOURCES latency_main.cpp
                LIBS swarm_cli swarm_dds swarm_idl_fastdds_gen swarm_idl_cyclone_gen spdlog::spdlog fmt::fmt)
  # The vendor baselines use the backend's own settings (idl/src/*/..._config.hpp).
  target_include_directories(swarm-bench PRIVATE ${PROJECT_SOURCE_DIR}/idl/src)
endif()
