// swarm-dwa-bench [scenario.yaml] [calls]: microseconds per dwa() call in the paper scenario
// for 0, 5 and 20 neighbours (median and p99 over `calls` calls, default 20000). Vehicles,
// velocities and goals are drawn at random in free space with a fixed seed; neighbours lie
// within 3 m of the vehicle, so they take part in the collision tests.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "swarm/agent/dwa.hpp"
#include "swarm/sim/rng.hpp"

namespace {

using swarm::sim::Vec2;

bool free_at(const swarm::sim::Scenario& s, Vec2 p, double room) {
  if (p.x < room || p.y < room || p.x > s.width_m - room || p.y > s.height_m - room) return false;
  for (const auto& o : s.obstacles)
    if (o.overlaps_disc(p, room)) return false;
  return true;
}

Vec2 free_point(const swarm::sim::Scenario& s, swarm::sim::Rng& rng) {
  for (;;) {
    Vec2 p{rng.uniform(0, s.width_m), rng.uniform(0, s.height_m)};
    if (free_at(s, p, s.vehicle_radius_m + 0.1)) return p;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml";
  const int calls = argc > 2 ? std::atoi(argv[2]) : 20000;
  const auto s = swarm::sim::load_scenario(path);
  const swarm::agent::DwaParams params;
  std::printf("dwa() in %s, samples_per_axis %d, horizon %.2f s, %d calls per case\n", s.name.c_str(),
              params.samples_per_axis, params.horizon_s, calls);
  std::printf("%10s %10s %10s %10s %10s\n", "neighbours", "median_us", "p99_us", "blocked%", "guided%");
  for (int count : {0, 5, 20}) {
    swarm::sim::Rng rng(42);
    std::vector<double> us(static_cast<std::size_t>(calls));
    std::vector<swarm::agent::Neighbour> nb(static_cast<std::size_t>(count));
    int blocked = 0, guided = 0;
    double sink = 0;
    for (int i = 0; i < calls; ++i) {
      swarm::agent::DwaInput in;
      in.p = free_point(s, rng);
      double sp = rng.uniform(0, s.max_speed_mps), th = rng.uniform(-3.14159, 3.14159);
      in.v = {sp * std::cos(th), sp * std::sin(th)};
      in.goal = free_point(s, rng);
      for (auto& n : nb) {
        do {
          n.p = in.p + Vec2{rng.uniform(-3, 3), rng.uniform(-3, 3)};
        } while (!free_at(s, n.p, s.vehicle_radius_m) || swarm::sim::norm(n.p - in.p) < 2 * s.vehicle_radius_m);
        n.v = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
      }
      in.neighbours = nb;
      auto t0 = std::chrono::steady_clock::now();
      auto r = swarm::agent::dwa(s, params, in);
      auto t1 = std::chrono::steady_clock::now();
      us[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
      blocked += r.blocked;
      guided += !(r.aim == in.goal);
      sink += r.command.vx_mps;
    }
    std::sort(us.begin(), us.end());
    auto at = [&](double q) { return us[std::min(us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(us.size())))]; };
    std::printf("%10d %10.2f %10.2f %10.1f %10.1f\n", count, at(0.5), at(0.99), 100.0 * blocked / calls,
                100.0 * guided / calls);
    if (sink == 12345.678) std::printf(" ");  // keeps the calls observable
  }
  return 0;
}
