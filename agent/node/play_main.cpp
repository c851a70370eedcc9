// `swarm play`: matches between two deciders in process (the sim core and one AgentCore per
// vehicle, no DDS): the fast path of the experiments. Prints each match and a summary.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/agent/match.hpp"
#include "swarm/cli/cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Matches between two deciders in process, no DDS: outcomes, survivors, shots, jitter and deadlock.",
               "swarm play"};
  swarm::cli::ScenarioFlags scenario;
  std::string red = "pfsm-drl", blue = "fsm", log_level = "warn";
  std::uint64_t seed = 1;
  int matches = 20;
  bool quiet = false, timing = false;
  double period_s = 0.2;
  app.add_option("--red", red, "red's decider: pfsm-drl, pfsm-rl, fsm, ifelse")->capture_default_str();
  app.add_option("--blue", blue, "blue's decider")->capture_default_str();
  app.add_option("--seed", seed, "seed of the first match")->capture_default_str();
  app.add_option("--matches", matches, "matches to play")->capture_default_str();
  app.add_option("--decision-period", period_s, "seconds of sim time between decisions")->capture_default_str();
  app.add_flag("--quiet", quiet, "only the summary");
  app.add_flag("--timing", timing, "measure each agent's tick (decision, action, DWA): median and p99");
  scenario.add(app);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    auto s = scenario.load();
    swarm::agent::MatchOptions o;
    o.red.decider = swarm::agent::parse_decider(red);
    o.blue.decider = swarm::agent::parse_decider(blue);
    o.red.decision_period_s = o.blue.decision_period_s = period_s;
    std::vector<double> tick_us;
    if (timing) o.tick_us = &tick_us;
    int wins[3] = {0, 0, 0};
    double sw[2] = {0, 0}, osc[2] = {0, 0}, dead[2] = {0, 0};
    for (int k = 0; k < matches && !swarm::cli::g_stop; ++k) {
      o.seed = seed + static_cast<std::uint64_t>(k);
      auto r = swarm::agent::play_match(s, o);
      wins[r.outcome == swarm::msg::MatchOutcome::red_win ? 0 : r.outcome == swarm::msg::MatchOutcome::blue_win ? 1 : 2]++;
      sw[0] += r.red.mean.switches_per_min, sw[1] += r.blue.mean.switches_per_min;
      osc[0] += r.red.mean.oscillations, osc[1] += r.blue.mean.oscillations;
      dead[0] += r.red.mean.deadlock_fraction, dead[1] += r.blue.mean.deadlock_fraction;
      if (!quiet)
        std::printf("match %d seed %llu outcome %s ticks %u hash %016llx red_alive %d blue_alive %d red_shots %d "
                    "blue_shots %d red_missiles %d blue_missiles %d\n",
                    k + 1, static_cast<unsigned long long>(o.seed), std::string(swarm::msg::label(r.outcome)).c_str(),
                    r.ticks, static_cast<unsigned long long>(r.world_hash), r.red.alive, r.blue.alive, r.red.shots,
                    r.blue.shots, r.red.missiles, r.blue.missiles);
    }
    double n = std::max(matches, 1);
    auto ci = [&](int w) { return swarm::agent::wilson(w, std::max(matches, 1)); };
    auto [rl, rh] = ci(wins[0]);
    std::printf("%s (red) vs %s (blue), %d matches: red wins %d (%.0f%%, 95%% CI %.0f-%.0f%%), blue wins %d, draws %d\n",
                red.c_str(), blue.c_str(), matches, wins[0], 100 * wins[0] / n, 100 * rl, 100 * rh, wins[1], wins[2]);
    std::printf("switches/min red %.1f blue %.1f, oscillations per agent red %.2f blue %.2f, deadlock red %.1f%% blue %.1f%%\n",
                sw[0] / n, sw[1] / n, osc[0] / n, osc[1] / n, 100 * dead[0] / n, 100 * dead[1] / n);
    if (timing && !tick_us.empty()) {
      std::sort(tick_us.begin(), tick_us.end());
      std::printf("agent tick (decision + action + DWA), %zu ticks: median %.1f us, p99 %.1f us, max %.1f us\n",
                  tick_us.size(), tick_us[tick_us.size() / 2], tick_us[tick_us.size() * 99 / 100], tick_us.back());
    }
    return 0;
  });
}
