# bench/: benchmarks that print figures (never timed tests).
if(SWARM_WITH_FASTDDS AND SWARM_WITH_CYCLONEDDS)
  swarm_command(bench SOURCES latency_main.cpp sim_bench.cpp perception_bench.cpp replay_compare.cpp
                LIBS swarm_cli swarm_dds swarm_bridge swarm_mcap swarm_sim_camera swarm_perception_io swarm_idl_fastdds_gen
                     swarm_idl_cyclone_gen spdlog::spdlog fmt::fmt)
  target_compile_definitions(swarm-bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The vendor baselines use the backend's own settings (idl/src/*/..._config.hpp).
  target_include_directories(swarm-bench PRIVATE ${PROJECT_SOURCE_DIR}/idl/src)
endif()
