// The YAML loaders, one per build of this file (SWARM_FUZZ_LOADER names it): scenario,
// manifest, fleet, network profile, perception config (the calibrations it may name sit beside
// it), camera calibration, training config.
#include "fuzz_target.hpp"
#include "swarm/core/error.hpp"

#if SWARM_FUZZ_LOADER_scenario
#include "swarm/sim/scenario.hpp"
#elif SWARM_FUZZ_LOADER_manifest || SWARM_FUZZ_LOADER_fleet
#include "swarm/launch/fleet.hpp"
#include "swarm/launch/manifest.hpp"
#elif SWARM_FUZZ_LOADER_network_profile
#include "swarm/dds/network_profile.hpp"
#elif SWARM_FUZZ_LOADER_perception_config || SWARM_FUZZ_LOADER_calibration
#include "swarm/perception/perception_config.hpp"
#elif SWARM_FUZZ_LOADER_train_config
#include "swarm/cc/config.hpp"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
#if SWARM_FUZZ_LOADER_scenario
    (void)swarm::sim::parse_scenario(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
#elif SWARM_FUZZ_LOADER_manifest
    (void)swarm::launch::load_manifest(swarm::fuzz::write_input(data, size, "manifest.yaml"));
#elif SWARM_FUZZ_LOADER_fleet
    (void)swarm::launch::parse_fleet(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
#elif SWARM_FUZZ_LOADER_network_profile
    (void)swarm::dds::parse_profile(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
#elif SWARM_FUZZ_LOADER_perception_config
    for (const char* cal : {"sim-overhead-calibration.yaml", "sim-onboard-calibration.yaml"})
      swarm::fuzz::provide(std::string(SWARM_SOURCE_DIR "/deploy/perception/") + cal, cal);
    (void)swarm::perception::load_perception_config(swarm::fuzz::write_input(data, size, "camera.yaml"));
#elif SWARM_FUZZ_LOADER_calibration
    (void)swarm::perception::load_calibration(swarm::fuzz::write_input(data, size, "calibration.yaml"));
#elif SWARM_FUZZ_LOADER_train_config
    (void)swarm::cc::load_train_config(swarm::fuzz::write_input(data, size, "train.yaml"));
#endif
  } catch (const swarm::Error&) {
  }
  return 0;
}
