// `swarm sim`: a headless match in process (no DDS), with scripted or random vehicles, for
// quick checks of a scenario. Prints each match's outcome, length, hash and speed.
#include <spdlog/spdlog.h>

#include <chrono>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/sim/script.hpp"
#include "swarm/sim/world.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Run headless matches in process with scripted or random vehicles.", "swarm sim"};
  swarm::cli::ScenarioFlags scenario;
  std::string script = "chase", log_level = "info";
  std::uint64_t seed = 1;
  int matches = 1;
  app.add_option("--script", script, "chase (head for the nearest enemy, fire when legal), wander, random")
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the first match")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kSeed));
  app.add_option("--matches", matches, "matches to play")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kMatches));
  scenario.add(app);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    if (script != "chase" && script != "wander" && script != "random")
      throw swarm::Error("--script: unknown script '" + script + "' (chase, wander or random)");
    auto s = scenario.load();
    std::map<swarm::msg::MatchOutcome, int> tally;
    for (int k = 0; k < matches && !swarm::cli::g_stop; ++k) {
      std::uint64_t sd = seed + static_cast<std::uint64_t>(k);
      swarm::sim::Rng rng(sd), script_rng(sd ^ 0x5eed);
      auto w = swarm::sim::initial_world(s, rng);
      std::vector<swarm::msg::CombatEvent> events;
      int shots = 0, kills = 0, rejected = 0;
      auto t0 = std::chrono::steady_clock::now();
      while (!w.finished()) {
        std::vector<swarm::sim::Command> c;
        std::vector<swarm::sim::FireRequest> f;
        if (script == "chase") {
          swarm::sim::chase(s, w, c, f);
        } else {
          for (const auto& v : w.vehicles) {
            if (script == "wander") {
              c.push_back(swarm::sim::wander_command(s, v.id, w.tick, sd));
              if (auto t = swarm::sim::wander_fire(s, v.id, w.tick, sd)) f.push_back({v.id, *t});
            } else {
              c.push_back({script_rng.uniform(-2, 2), script_rng.uniform(-2, 2)});
            }
          }
        }
        events.clear();
        swarm::sim::step(s, w, c, f, events);
        for (const auto& e : events) {
          shots += e.kind == swarm::msg::CombatEventKind::shot;
          kills += e.kind == swarm::msg::CombatEventKind::kill;
          rejected += e.kind == swarm::msg::CombatEventKind::shot_rejected;
        }
      }
      double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++tally[w.outcome];
      std::printf("match %d seed %llu: %s after %u steps (%.1f s simulated), red %d blue %d alive, %d shots, %d kills, "
                  "%d shots refused, hash %016llx, %.0f steps/s\n",
                  k + 1, static_cast<unsigned long long>(sd), std::string(swarm::msg::label(w.outcome)).c_str(), w.tick,
                  w.time_s, w.alive(swarm::msg::Team::red), w.alive(swarm::msg::Team::blue), shots, kills, rejected,
                  static_cast<unsigned long long>(swarm::sim::world_hash(w)), w.tick / std::max(secs, 1e-9));
    }
    if (matches > 1) {
      std::printf("red wins %d, blue wins %d, draws %d\n", tally[swarm::msg::MatchOutcome::red_win],
                  tally[swarm::msg::MatchOutcome::blue_win], tally[swarm::msg::MatchOutcome::draw]);
    }
    return 0;
  });
}
