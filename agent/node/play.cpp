#include "swarm/agent/play.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "swarm/agent/player.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/core/error.hpp"

namespace swarm::agent {
namespace {

// One team's player: its spec from --red/--blue and the file flags, its agent settings.
struct Side {
  Side(msg::Team t, std::string n, std::string s) : team(t), name(std::move(n)), spec(std::move(s)) {}
  msg::Team team;
  std::string name, spec, model, policy;
  PlayerSpec player;
  AgentConfig config;

  void add(CLI::App& app) {
    app.add_option("--" + name, spec, name + "'s player: DECIDER[:FILE] (pfsm-drl, pfsm-rl, fsm, ifelse; pfsm-drl:MODEL, "
                                          "pfsm-rl:POLICY; a bare pfsm-drl or pfsm-rl decides on P^t)")
        ->capture_default_str();
    app.add_option("--" + name + "-model", model, name + "'s network for pfsm-drl (swarm train's model; needs libtorch)")->transform(swarm::cli::data_file());
    app.add_option("--" + name + "-policy", policy, name + "'s linear policy for pfsm-rl (swarm train --export-linear)")->transform(swarm::cli::data_file());
  }

  // The spec and its files; throws swarm::Error naming the flag.
  void resolve(NetworkServers* networks, double period_s) {
    try {
      player = parse_player(spec);
    } catch (const Error& e) {
      throw Error(fmt::format("--{}: {}", name, e.what()));
    }
    attach_model(player, model, "--" + name + "-model", name);
    attach_policy(player, policy, "--" + name + "-policy", name);
    // The flag that named the file, for the messages.
    const auto from = [&](const std::string& flag_file, std::string_view kind) {
      return flag_file.empty() ? "--" + name + " " + spec : "--" + name + "-" + std::string(kind) + " " + flag_file;
    };
    if (!player.model_file.empty()) {
      if (!networks)
        throw Error(fmt::format("{}: this build has no command center (SWARM_WITH_TORCH=OFF), so no network runs in "
                                "process; use a build with libtorch, or pfsm-drl on P^t",
                                from(model, "model")));
      try {
        networks->load(player.model_file);
      } catch (const Error& e) {
        throw Error(fmt::format("{}: {}", from(model, "model"), e.what()));
      }
    }
    config.decider = player.decider;
    config.decision_period_s = period_s;
    try {
      if (!player.policy_file.empty()) config.decider_config.policy = load_linear_policy(player.policy_file);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", from(policy, "policy"), e.what()));
    }
    try {
      if (!player.plugin_file.empty()) config.decider_config.plugin = DeciderPlugin::load(player.plugin_file);
    } catch (const Error& e) {
      throw Error(fmt::format("--{} {}: {}", name, spec, e.what()));
    }
  }
};

}  // namespace

int play_command(int argc, char** argv, NetworkServers* networks) {
  CLI::App app{"Matches between two players (a decider, and the network or linear policy it runs on) in process, no DDS: "
               "outcomes, survivors, shots, jitter and deadlock.",
               "swarm play"};
  cli::ScenarioFlags scenario;
  Side red(msg::Team::red, "red", "pfsm-drl"), blue(msg::Team::blue, "blue", "fsm");
  std::string log_level = "warn";
  std::uint64_t seed = 1;
  int matches = 20;
  bool quiet = false, timing = false;
  double period_s = 0.2;
  std::string trace_path;
  red.add(app);
  blue.add(app);
  app.add_option("--seed", seed, "seed of the first match")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kSeed));
  app.add_option("--matches", matches, "matches to play")->capture_default_str()->check(swarm::cli::in_range(swarm::limits::kMatches));
  app.add_option("--decision-period", period_s, "seconds of sim time between decisions")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDecisionPeriodS));
  app.add_flag("--quiet", quiet, "only the summary");
  app.add_flag("--timing", timing, "measure each agent's tick (decision, action, DWA): median and p99");
  app.add_option("--trace", trace_path,
                 "write every vehicle after every step of every match to this CSV file (seed, tick, time_s, vehicle, "
                 "team, x_m, y_m, yaw_rad, alive, missiles, state: the PFSM state it acted in on that step)");
  scenario.add(app);
  cli::add_log_flag(app, log_level);
  return cli::run(app, argc, argv, [&] {
    cli::setup_logging(log_level);
    auto s = scenario.load();
    red.resolve(networks, period_s);
    blue.resolve(networks, period_s);
    MatchOptions o;
    o.red = red.config;
    o.blue = blue.config;
    std::vector<double> tick_us;
    if (timing) o.tick_us = &tick_us;
    std::ofstream trace;
    std::vector<MatchOptions::StateSample> states;
    if (!trace_path.empty()) {
      trace.open(trace_path);
      if (!trace) throw Error(fmt::format("--trace {}: cannot write the file", trace_path));
      trace << "seed,tick,time_s,vehicle,team,x_m,y_m,yaw_rad,alive,missiles,state\n";
      o.states = &states;
      o.on_step = [&](const sim::WorldState& w) {
        // The states pushed this step are the live agents' (before it); a vehicle destroyed by
        // it keeps the state it acted in.
        std::vector<std::string_view> state_of(w.vehicles.size() + 1, "-");
        for (const auto& st : states)
          if (st.id < state_of.size()) state_of[st.id] = name(st.state);
        states.clear();
        for (const auto& v : w.vehicles)
          trace << fmt::format("{},{},{:.2f},{},{},{:.3f},{:.3f},{:.3f},{},{},{}\n", o.seed, w.tick, w.time_s, v.id,
                               msg::label(v.team), v.p.x, v.p.y, v.yaw_rad, v.alive ? 1 : 0, v.missiles, state_of[v.id]);
      };
    }
    int wins[3] = {0, 0, 0};
    double sw[2] = {0, 0}, osc[2] = {0, 0}, dead[2] = {0, 0}, over[2] = {0, 0};
    int played = 0;
    for (int k = 0; k < matches && !cli::g_stop; ++k) {
      o.seed = seed + static_cast<std::uint64_t>(k);
      // A team with a network gets its P server for the match (P^t for the others).
      std::unique_ptr<MatrixServer> servers[2];
      for (auto* side : {&red, &blue})
        if (!side->player.model_file.empty())
          servers[side == &blue] = networks->server(side->player.model_file, side->team, o.seed);
      o.red_server = servers[0].get();
      o.blue_server = servers[1].get();
      auto r = play_match(s, o);
      ++played;
      wins[r.outcome == msg::MatchOutcome::red_win ? 0 : r.outcome == msg::MatchOutcome::blue_win ? 1 : 2]++;
      sw[0] += r.red.mean.switches_per_min, sw[1] += r.blue.mean.switches_per_min;
      osc[0] += r.red.oscillations_per_agent(), osc[1] += r.blue.oscillations_per_agent();
      dead[0] += r.red.mean.deadlock_fraction, dead[1] += r.blue.mean.deadlock_fraction;
      over[0] += r.red.mean.overridden_fraction, over[1] += r.blue.mean.overridden_fraction;
      if (!quiet)
        std::printf("match %d seed %llu outcome %s ticks %u hash %016llx red_alive %d blue_alive %d red_shots %d "
                    "blue_shots %d red_missiles %d blue_missiles %d\n",
                    k + 1, static_cast<unsigned long long>(o.seed), std::string(msg::label(r.outcome)).c_str(), r.ticks,
                    static_cast<unsigned long long>(r.world_hash), r.red.alive, r.blue.alive, r.red.shots, r.blue.shots,
                    r.red.missiles, r.blue.missiles);
    }
    if (trace.is_open() && !trace.flush()) throw Error(fmt::format("--trace {}: write failed", trace_path));
    const double n = std::max(played, 1);
    auto [rl, rh] = wilson(wins[0], std::max(played, 1));
    std::printf("%s (red) vs %s (blue), %d matches: red wins %d (%.0f%%, 95%% CI %.0f-%.0f%%), blue wins %d, draws %d\n",
                red.player.label().c_str(), blue.player.label().c_str(), played, wins[0], 100 * wins[0] / n, 100 * rl,
                100 * rh, wins[1], wins[2]);
    std::printf("switches/min red %.1f blue %.1f, oscillations per agent red %.2f blue %.2f, deadlock red %.1f%% blue %.1f%%, "
                "overridden red %.1f%% blue %.1f%%\n",
                sw[0] / n, sw[1] / n, osc[0] / n, osc[1] / n, 100 * dead[0] / n, 100 * dead[1] / n, 100 * over[0] / n,
                100 * over[1] / n);
    if (timing && !tick_us.empty()) {
      std::sort(tick_us.begin(), tick_us.end());
      std::printf("agent tick (decision + action + DWA), %zu ticks: median %.1f us, p99 %.1f us, max %.1f us\n",
                  tick_us.size(), tick_us[tick_us.size() / 2], tick_us[tick_us.size() * 99 / 100], tick_us.back());
    }
    return cli::kExitOk;
  });
}

}  // namespace swarm::agent
