// `swarm agent`: one vehicle's decision making as its own DDS participant (AgentNode): the
// flags, then the node answers the bridge's clock until Ctrl-C or --duration.
#include <spdlog/spdlog.h>

#include "swarm/agent/agent_node.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/agent/player.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/participant_names.hpp"

int main(int argc, char** argv) {
  namespace ag = swarm::agent;
  CLI::App app{"One agent: the PFSM decision making of one vehicle, on DDS.", "swarm agent"};
  swarm::cli::DdsFlags dds;
  swarm::cli::ScenarioFlags scenario;
  ag::AgentNodeOptions o;
  std::string log_level = "info", team_name, decider_name = "fsm", policy_file;
  double run_s = 0;
  app.add_option("--id", o.id, "vehicle id (1..N: red first, then blue)")->required();
  app.add_option("--team", team_name, "red or blue")->required();
  app.add_option("--decider", decider_name, "pfsm-drl, pfsm-rl, fsm, ifelse or plugin:LIB.so (a decider plugin)")
      ->capture_default_str();
  app.add_option("--policy", policy_file, "pfsm-rl: the linear policy file (default: the rule template)")->transform(swarm::cli::data_file());
  app.add_option("--decision-period", o.config.decision_period_s, "seconds of sim time between decisions")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDecisionPeriodS));
  app.add_option("--pose-timeout", o.fusion.mocap_timeout_s, "mocap older than this (sim s) falls back to the camera pose")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kAgeS));
  app.add_option("--camera-timeout", o.fusion.camera_timeout_s, "a camera pose older than this (sim s) is not used")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kAgeS));
  app.add_option("--fusion-blend", o.fusion.blend_s,
                 "after a pose source switch, the sources' offset fades out over this long (sim s)")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kAgeS));
  app.add_option("--matrix-wait", o.matrix_wait_ms,
                 "pfsm-drl: milliseconds to wait for the command center's P at a decision (then P^t; lockstep waits 300)")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kWaitMs));
  app.add_option("--wait-center", o.center_wait_s, "pfsm-drl: seconds to wait at start for the team's command center")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_flag("--team-relay", o.team_relay,
               "teammates' states from the team relay's batches (swarm relay), not from each teammate");
  app.add_option("--partition", o.partition, "DDS partition of the team's topics (default: the team's name)");
  app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  scenario.add(app);
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    auto s = scenario.load();
    if (team_name != "red" && team_name != "blue") throw swarm::Error("--team: expected red or blue, got '" + team_name + "'");
    o.team = team_name == "red" ? swarm::msg::Team::red : swarm::msg::Team::blue;
    ag::check_id(s, o);
    auto player = ag::parse_player(decider_name);
    if (!player.model_file.empty())
      throw swarm::Error("--decider " + decider_name + ": an agent's network runs in its command center (swarm center)");
    ag::attach_policy(player, policy_file, "--policy", "this agent");
    o.config.decider = player.decider;
    if (!player.policy_file.empty()) o.config.decider_config.policy = ag::load_linear_policy(player.policy_file);
    if (!player.plugin_file.empty()) {
      o.config.decider_config.plugin = ag::DeciderPlugin::load(swarm::data::find(player.plugin_file));
      spdlog::info("decider plugin {} (decider interface version {})", o.config.decider_config.plugin->path(),
                   swarm::plugin::kDeciderAbiVersion);
    }
    const auto options = dds.options(swarm::dds::participant_name::agent(o.id));
    // With DDS Security, a participant that never gets the bridge's clock writer is made
    // again, twice at most (AgentNodeOptions::remake_without_clock_s).
    constexpr int kTries = 3;
    if (options.security.enabled()) o.remake_without_clock_s = 12;
    for (int attempt = 1;; ++attempt) {
      if (attempt == kTries) o.remake_without_clock_s = 0;
      auto p = swarm::dds::Participant::create(options);
      ag::AgentNode node(p, s, o);
      if (node.run(swarm::cli::g_stop, run_s)) return 0;
      spdlog::warn("agent {}: making its DDS participant again ({} of {})", o.id, attempt + 1, kTries);
    }
  });
}
