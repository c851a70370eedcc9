// `swarm scripted`: scripted vehicles over DDS (the wander script of swarm/sim/script.hpp),
// for checking the bridge without agents. In lockstep it answers every clock tick.
#include <spdlog/spdlog.h>

#include <map>
#include <thread>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/msg/command.hpp"
#include "swarm/msg/world.hpp"
#include "swarm/sim/script.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Scripted vehicles: answer the bridge's clock with the wander script's velocity and fire commands.",
               "swarm scripted"};
  swarm::cli::DdsFlags dds;
  swarm::cli::ScenarioFlags scenario;
  std::string log_level = "warn";
  std::uint64_t seed = 1;
  double run_s = 0;
  app.add_option("--seed", seed, "the script's seed (the bridge's match seed reproduces an in-process run)")
      ->capture_default_str();
  app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C)");
  scenario.add(app);
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    auto s = scenario.load();
    auto participant = swarm::dds::Participant::create(dds.options("swarm-scripted"));
    auto vel = participant.writer<swarm::msg::VelocityCommand>(swarm::dds::topic::kVelocityCmd);
    auto fire = participant.writer<swarm::msg::FireCommand>(swarm::dds::topic::kFireCmd);
    std::map<std::uint16_t, std::uint32_t> fires_total;
    std::uint64_t match_seed_offset = 0;
    auto answer = [&](const swarm::msg::SimClock& c) {
      // Match k of the bridge runs seed + k - 1: follow it so every match repeats in-process.
      std::uint64_t sd = seed + c.match_id - 1 + match_seed_offset;
      for (std::uint16_t id = 1; id <= s.vehicle_count(); ++id) {
        if (auto target = swarm::sim::wander_fire(s, id, c.tick, sd)) {
          fire.write({id, *target, c.tick, 0});
          ++fires_total[id];
        }
        auto cmd = swarm::sim::wander_command(s, id, c.tick, sd);
        swarm::msg::VelocityCommand v;
        v.vehicle_id = id;
        v.tick = c.tick;
        v.vx_mps = static_cast<float>(cmd.vx_mps);
        v.vy_mps = static_cast<float>(cmd.vy_mps);
        v.fires_total = fires_total[id];
        vel.write(v);
      }
    };
    auto clock = participant.reader<swarm::msg::SimClock>(
        swarm::dds::topic::kSimClock, {}, [&](const swarm::msg::SimClock& c, const swarm::dds::SampleInfo&) { answer(c); });
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(run_s * 1000));
    while (!swarm::cli::g_stop && (run_s <= 0 || std::chrono::steady_clock::now() < end))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return swarm::cli::kExitOk;
  });
}
