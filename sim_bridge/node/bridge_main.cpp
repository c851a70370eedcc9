// `swarm bridge`: the sim bridge node (stands in for the vehicles and the motion capture).
#include <spdlog/spdlog.h>

#include <fstream>

#include "swarm/sim/bridge.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/dds/participant_names.hpp"

int main(int argc, char** argv) {
  CLI::App app{"The sim bridge: one simulated world on DDS in place of the hardware. Publishes mocap poses, "
               "detections, match status, combat events and the sim clock; takes velocity and fire commands.",
               "swarm bridge"};
  swarm::cli::DdsFlags dds;
  swarm::cli::ScenarioFlags scenario;
  swarm::sim::BridgeOptions o;
  std::string log_level = "info";
  app.add_flag("--lockstep", o.lockstep, "step as soon as every live vehicle's command for the tick has arrived");
  app.add_option("--matches", o.matches, "matches to play in a row")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kMatches));
  app.add_option("--seed", o.seed, "seed of the first match (match k uses seed + k)")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kSeed));
  app.add_option("--start-timeout", o.start_timeout_s, "lockstep and --start-together: seconds the first tick waits for every vehicle")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_option("--red-partition", o.red_partition, "partition of red's commands")->capture_default_str();
  app.add_option("--blue-partition", o.blue_partition, "partition of blue's commands")->capture_default_str();
  app.add_option("--speed", o.speed, "real time: sim seconds per wall second")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kSpeed));
  app.add_option("--decision-period", o.decision_period_s,
                 "the agents' decision period (sim s): the round trip on decision ticks is also given per team")
      ->check(swarm::cli::in_range(swarm::limits::kDecisionPeriodS));
  app.add_flag("--start-together", o.start_together,
               "real time: the first tick waits (up to --start-timeout) for every vehicle's command");
  scenario.add(app);
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    auto s = scenario.load();
    auto participant = swarm::dds::Participant::create(dds.options(std::string(swarm::dds::participant_name::kBridge)));
    spdlog::info("bridge: scenario {} ({}v{}, {} obstacles), {} mode, {} match(es) from seed {}; {}", s.name,
                 s.red.count, s.blue.count, s.obstacles.size(), o.lockstep ? "lockstep" : "real-time", o.matches,
                 o.seed, participant.describe());
    swarm::sim::Bridge bridge(participant, s, o);
    auto results = bridge.run(swarm::cli::g_stop);
    // One line per match, fields in a fixed order (swarm launch reads them).
    for (const auto& r : results)
      std::printf("match %u seed %llu outcome %s ticks %u hash %016llx sim_s %.1f red_alive %d blue_alive %d "
                  "red_shots %d blue_shots %d late_ticks %d commands_due %d late_commands %d deadline_missed %llu "
                  "commands %d rtt_p50_ms %.3f rtt_p99_ms %.3f rtt_max_ms %.3f slow_commands %d clock_resends %d "
                  "first_tick_unix_s %.3f red_decisions %d red_decision_rtt_p50_ms %.3f red_decision_rtt_p99_ms %.3f "
                  "blue_decisions %d blue_decision_rtt_p50_ms %.3f blue_decision_rtt_p99_ms %.3f\n",
                  r.match_id, static_cast<unsigned long long>(r.seed), std::string(swarm::msg::label(r.outcome)).c_str(),
                  r.ticks, static_cast<unsigned long long>(r.world_hash), r.sim_s, r.red_alive, r.blue_alive, r.red_shots,
                  r.blue_shots, r.late_ticks, r.commands_due, r.late_commands,
                  static_cast<unsigned long long>(r.deadline_missed), r.commands, r.rtt_p50_ms, r.rtt_p99_ms, r.rtt_max_ms,
                  r.slow_commands, r.clock_resends, r.first_tick_unix_s, r.red_decisions, r.red_decision_rtt_p50_ms,
                  r.red_decision_rtt_p99_ms, r.blue_decisions, r.blue_decision_rtt_p50_ms, r.blue_decision_rtt_p99_ms);
    // What it wrote, per topic (compare with a recorder's counts).
    std::printf("published bridge");
    for (const auto& [topic, n] : bridge.published()) std::printf(" %s %llu", topic.c_str(), static_cast<unsigned long long>(n));
    std::printf("\n");
    return swarm::cli::g_stop ? swarm::cli::kExitFailed : swarm::cli::kExitOk;
  });
}
