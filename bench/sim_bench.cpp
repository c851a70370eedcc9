// `swarm bench sim`: the simulation core's speed in process (physics, sensing for every
// vehicle, referee; no planner) for 3v3, 10v10 and 50v50, and the bridge's lockstep tick
// rate over DDS with scripted vehicles in another process.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <cmath>

#include "swarm/sim/bridge.hpp"
#include "sim_bench.hpp"
#include "swarm/core/error.hpp"
#include "swarm/sim/script.hpp"
#include "swarm/sim/world.hpp"

extern char** environ;

namespace swarm::bench {
namespace {

using Clock = std::chrono::steady_clock;

// The scenario with every length multiplied by k (arena, obstacles, start regions).
sim::Scenario scaled(sim::Scenario s, double k) {
  s.width_m *= k;
  s.height_m *= k;
  for (auto& o : s.obstacles) {
    auto v = o.vertices();
    for (auto& p : v) p = p * k;
    o = sim::Polygon(v);
  }
  for (auto* t : {&s.red, &s.blue})
    for (auto& b : t->start) b.box = {b.box.min * k, b.box.max * k};
  return s;
}

sim::Scenario scenario(const std::string& file, int team, bool constant_density) {
  auto s = sim::load_scenario(file);
  // Constant density: the arena grows with the swarm (area proportional to N).
  if (constant_density) s = scaled(s, std::sqrt(team / static_cast<double>(s.red.count)));
  s.red.count = s.blue.count = team;
  s.hit_probability = 0;  // nobody dies: every step has all N vehicles
  s.max_steps = 1 << 30;
  sim::validate(s, file);
  return s;
}

void in_process(const std::string& file, int team, int steps, bool constant_density) {
  auto s = scenario(file, team, constant_density);
  sim::Rng rng(1);
  auto w = sim::initial_world(s, rng);
  std::vector<msg::CombatEvent> events;
  std::vector<sim::Command> c(w.vehicles.size());
  std::vector<sim::FireRequest> f;
  std::size_t seen = 0;
  auto t0 = Clock::now();
  for (int t = 0; t < steps; ++t) {
    for (std::size_t i = 0; i < w.vehicles.size(); ++i)
      c[i] = sim::wander_command(s, w.vehicles[i].id, w.tick, 1);
    f.clear();
    for (const auto& v : w.vehicles)
      if (auto target = sim::wander_fire(s, v.id, w.tick, 1)) f.push_back({v.id, *target});
    events.clear();
    sim::step(s, w, c, f, events);
    for (const auto& d : sim::detect_all(s, w)) seen += d.seen.size();
  }
  double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  double n = 2.0 * team;
  std::printf("%-9s %-22s %8.0f steps/s %10.0f vehicle-steps/s %7.3f us/vehicle-step (%.2f seen/vehicle)\n",
              (std::to_string(team) + "v" + std::to_string(team)).c_str(),
              constant_density ? fmt::format("{:.0f} x {:.0f} m", s.width_m, s.height_m).c_str() : "paper arena",
              steps / secs, steps * n / secs, 1e6 * secs / (steps * n), seen / (steps * n));
}

void lockstep(const std::string& file, int team, int ticks, int domain) {
  std::error_code ec;
  auto dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  auto scripted = (dir / "swarm-scripted").string();
  std::vector<std::string> args{scripted, "--backend", "cyclone", "--domain", std::to_string(domain),
                                "--team-size", std::to_string(team), "--duration", "120",
                                "--scenario", file, "--log-level", "error"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw Error("cannot start " + scripted);
  auto s = sim::load_scenario(file);
  s.red.count = s.blue.count = team;
  s.hit_probability = 0;
  s.max_steps = ticks;
  dds::ParticipantOptions o;
  o.backend = dds::Backend::cyclonedds;
  o.domain_id = domain;
  o.name = "bench-bridge";
  auto p = dds::Participant::create(o);
  sim::BridgeOptions bo;
  bo.lockstep = true;
  bo.matches = 2;  // the first includes discovery; the second is timed
  sim::Bridge bridge(p, s, bo);
  std::atomic<bool> stop{false};
  auto results = bridge.run(stop);
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  const auto& r = results.back();  // the first match includes discovery and start-up
  std::printf("%-9s %10.0f ticks/s lockstep over Cyclone DDS (%u ticks in %.2f s, %d on the timeout)\n",
              (std::to_string(team) + "v" + std::to_string(team)).c_str(), r.ticks / r.wall_s, r.ticks, r.wall_s,
              r.late_ticks);
}

}  // namespace

int run_sim_bench(const std::string& file, int steps, int lockstep_ticks) {
  std::printf("swarm bench sim: scenario %s, wander script, nobody destroyed (all vehicles every step);\n"
              "one thread. In process: %d steps per size.\n\n", file.c_str(), steps);
  std::printf("Fixed arena (density grows with N), then an arena scaled to keep the density of 3v3:\n");
  for (bool constant : {false, true})
    for (int team : {3, 10, 50}) in_process(file, team, team == 50 ? steps / 5 : steps, constant);
  std::printf("\n");
  std::printf("Lockstep: the bridge here, scripted vehicles (swarm scripted) in another process.\n");
  for (int team : {3, 10}) lockstep(file, team, lockstep_ticks, 160 + team);
  return 0;
}

}  // namespace swarm::bench
