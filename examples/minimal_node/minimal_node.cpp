// The smallest node on the swarm's DDS layer (ROS 2's minimal publisher and subscriber in one):
// it drives one vehicle of a running `swarm bridge`, reading the vehicle poses and the sim
// clock, and answering each clock tick with a velocity command toward the arena's centre.
//
//   swarm bridge --team-size 1 &            # a simulated world (real time)
//   ./minimal_node --vehicle 1 --ticks 50   # drive vehicle 1 for 50 ticks
//
// The participant uses the project's loopback profile (nothing leaves 127.0.0.1) unless
// ParticipantOptions::network names a LAN profile (swarm::dds::load_profile).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <swarm/core/error.hpp>
#include <swarm/dds/participant.hpp>
#include <swarm/dds/topics.hpp>
#include <swarm/msg/command.hpp>
#include <swarm/msg/sensing.hpp>
#include <swarm/msg/world.hpp>

namespace {

struct Options {
  std::string backend = "cyclone";
  int domain = 0;
  int vehicle = 1;
  int ticks = 50;
  double target_x = 11, target_y = 7.5, speed = 0.5;
};

int usage(const char* self, int code) {
  std::fprintf(code ? stderr : stdout,
               "usage: %s [--backend fast|cyclone] [--domain N] [--vehicle ID] [--ticks N]\n"
               "Drives one vehicle of a running `swarm bridge` toward the arena's centre for N clock ticks.\n",
               self);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return usage(argv[0], 0);
    if (i + 1 >= argc) return usage(argv[0], 2);
    const char* v = argv[++i];
    if (a == "--backend") o.backend = v;
    else if (a == "--domain") o.domain = std::atoi(v);
    else if (a == "--vehicle") o.vehicle = std::atoi(v);
    else if (a == "--ticks") o.ticks = std::atoi(v);
    else return usage(argv[0], 2);
  }
  try {
    swarm::dds::ParticipantOptions po;
    po.backend = swarm::dds::parse_backend(o.backend);
    po.domain_id = o.domain;
    po.name = "minimal-node";
    auto participant = swarm::dds::Participant::create(po);

    // Every vehicle's pose (one reader of every instance), the bridge's clock, our commands.
    auto poses = participant.reader<swarm::msg::VehiclePose>(swarm::dds::topic::kMocapPose);
    auto clock = participant.reader<swarm::msg::SimClock>(swarm::dds::topic::kSimClock);
    auto commands = participant.writer<swarm::msg::VelocityCommand>(swarm::dds::topic::kVelocityCmd);

    swarm::msg::VehiclePose mine{};
    bool have_pose = false;
    int answered = 0, poses_seen = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (answered < o.ticks) {
      if (std::chrono::steady_clock::now() > deadline) {
        std::fprintf(stderr, "minimal_node: only %d of %d ticks answered in 60 s: is `swarm bridge` running on domain %d?\n",
                     answered, o.ticks, o.domain);
        return 1;
      }
      while (auto p = poses.take()) {
        ++poses_seen;
        if (p->vehicle_id == o.vehicle) mine = *p, have_pose = true;
      }
      auto tick = clock.take_wait(std::chrono::milliseconds(200));
      if (!tick || !have_pose) continue;
      swarm::msg::VelocityCommand c;
      c.vehicle_id = static_cast<std::uint16_t>(o.vehicle);
      c.tick = tick->tick;
      const double dx = o.target_x - mine.motion.x_m, dy = o.target_y - mine.motion.y_m;
      const double d = std::hypot(dx, dy);
      const double k = d > 0.1 ? o.speed / d : 0.0;
      c.vx_mps = static_cast<float>(dx * k);
      c.vy_mps = static_cast<float>(dy * k);
      commands.write(c);
      if (++answered % 10 == 0)
        std::printf("tick %u: vehicle %d at (%.2f, %.2f), %.2f m from the centre, command (%.2f, %.2f) m/s\n", tick->tick,
                    o.vehicle, mine.motion.x_m, mine.motion.y_m, d, c.vx_mps, c.vy_mps);
    }
    std::printf("minimal_node: answered %d ticks, read %d poses\n", answered, poses_seen);
    return 0;
  } catch (const swarm::Error& e) {
    std::fprintf(stderr, "minimal_node: %s\n", e.what());
    return 2;
  }
}
