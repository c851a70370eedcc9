# tests/fuzz/: fuzz targets (issue #17) for what reads outside input: the CDR codec of every
# type, the MCAP reader, summary and recover, the YAML loaders (scenario, manifest, fleet,
# network profile, perception config, calibration, training config), the linear policy and
# the model file.
# Every build makes fuzz_NAME_replay (the target on its seeds and deterministic mutations of
# them: the test fuzz_NAME_corpus); with SWARM_FUZZ (the `fuzz` preset: clang, libFuzzer,
# ASan and UBSan) also fuzz_NAME, run for a fixed number of runs by the test fuzz_NAME.
set(SWARM_FUZZ_BUDGET "" CACHE STRING "each libFuzzer test's budget instead of its own runs: a number of runs, or Ns seconds")
set(SWARM_FUZZ_MUTATIONS 300 CACHE STRING "mutations of each seed in the corpus-replay tests")

add_executable(fuzz_seeds seeds_main.cpp)
target_link_libraries(fuzz_seeds PRIVATE swarm::mcap swarm::msg swarm_test_support)
swarm_warnings(fuzz_seeds)
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_test(NAME fuzz_seeds COMMAND fuzz_seeds ${seeds})
set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS "unit;fuzz" TIMEOUT 60)
if(SWARM_FUZZ)
  add_custom_target(fuzz)
endif()

# swarm_fuzz(NAME SOURCES ... LIBS ... SEEDS dir-or-file ... [MUTATIONS N] [RUNS N] [DEFINES ...])
# RUNS: the libFuzzer test's runs (about 5 s of this target on the project's machine).
function(swarm_fuzz name)
  cmake_parse_arguments(ARG "" "MUTATIONS;RUNS" "SOURCES;LIBS;SEEDS;DEFINES" ${ARGN})
  if(NOT ARG_MUTATIONS)
    set(ARG_MUTATIONS ${SWARM_FUZZ_MUTATIONS})
  endif()
  if(SWARM_FUZZ_BUDGET)
    set(ARG_RUNS ${SWARM_FUZZ_BUDGET})
  elseif(NOT ARG_RUNS)
    set(ARG_RUNS 20000)
  endif()
  foreach(kind replay fuzzer)
    if(kind STREQUAL "fuzzer" AND NOT SWARM_FUZZ)
      continue()
    endif()
    set(exe fuzz_${name})
    if(kind STREQUAL "replay")
      set(exe fuzz_${name}_replay)
      add_executable(${exe} ${ARG_SOURCES} fuzz_support.cpp replay_main.cpp)
    else()
      add_executable(${exe} ${ARG_SOURCES} fuzz_support.cpp)
      target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
      add_dependencies(fuzz ${exe})
    endif()
    target_link_libraries(${exe} PRIVATE ${ARG_LIBS})
    target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${exe} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${ARG_DEFINES})
    swarm_warnings(${exe})
  endforeach()
  add_test(NAME fuzz_${name}_corpus COMMAND fuzz_${name}_replay --mutations ${ARG_MUTATIONS} ${ARG_SEEDS})
  set_tests_properties(fuzz_${name}_corpus PROPERTIES FIXTURES_REQUIRED fuzz_seeds LABELS unit TIMEOUT 120)
  if(SWARM_FUZZ)
    add_test(NAME fuzz_${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}> ${ARG_RUNS}
                                       ${CMAKE_BINARY_DIR}/fuzz-artifacts/${name} ${ARG_SEEDS})
    set_tests_properties(fuzz_${name} PROPERTIES FIXTURES_REQUIRED fuzz_seeds LABELS fuzz TIMEOUT 300)
  endif()
endfunction()

set(d ${PROJECT_SOURCE_DIR}/deploy)
swarm_fuzz(cdr SOURCES cdr.cpp LIBS swarm::msg SEEDS ${seeds}/cdr RUNS 300000)
swarm_fuzz(mcap SOURCES mcap.cpp LIBS swarm::mcap SEEDS ${seeds}/mcap RUNS 6000)
swarm_fuzz(scenario SOURCES yaml_loaders.cpp LIBS swarm::scenario DEFINES SWARM_FUZZ_LOADER_scenario=1
           SEEDS ${d}/scenarios RUNS 10000)
swarm_fuzz(manifest SOURCES yaml_loaders.cpp LIBS swarm::launch DEFINES SWARM_FUZZ_LOADER_manifest=1
           SEEDS ${d}/manifests RUNS 14000)
swarm_fuzz(fleet SOURCES yaml_loaders.cpp LIBS swarm::launch DEFINES SWARM_FUZZ_LOADER_fleet=1 SEEDS ${d}/fleets
           RUNS 20000)
swarm_fuzz(network_profile SOURCES yaml_loaders.cpp LIBS swarm::dds DEFINES SWARM_FUZZ_LOADER_network_profile=1
           SEEDS ${d}/profiles RUNS 20000)
swarm_fuzz(policy SOURCES policy.cpp LIBS swarm::agent SEEDS ${d}/models/pfsm-rl.txt RUNS 20000)
if(SWARM_PERCEPTION)
  swarm_fuzz(perception_config SOURCES yaml_loaders.cpp LIBS swarm::perception
             DEFINES SWARM_FUZZ_LOADER_perception_config=1
             SEEDS ${d}/perception/sim-overhead.yaml ${d}/perception/sim-onboard.yaml RUNS 10000)
  swarm_fuzz(calibration SOURCES yaml_loaders.cpp LIBS swarm::perception DEFINES SWARM_FUZZ_LOADER_calibration=1
             SEEDS ${d}/perception/sim-overhead-calibration.yaml ${d}/perception/sim-onboard-calibration.yaml
             RUNS 15000)
endif()
if(SWARM_WITH_TORCH)
  find_package(Torch REQUIRED)  # its imported targets are local to each folder
  swarm_fuzz(train_config SOURCES yaml_loaders.cpp LIBS swarm::cc DEFINES SWARM_FUZZ_LOADER_train_config=1
             SEEDS ${d}/train)
  swarm_fuzz(model SOURCES model.cpp LIBS swarm::cc SEEDS ${d}/models/pfsm-drl.pt MUTATIONS 40)
endif()
