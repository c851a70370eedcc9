// A participant that claims another build (`--idl HASH`, default a changed one) and writes what
// would wreck a match if it were read: sim clocks of tick 999999 and full-speed velocity
// commands for vehicles 1..12, in the default and both team partitions, every 20 ms, for
// --duration seconds. tests/dds/idl_mismatch_test.sh runs it beside a match.
#include <chrono>
#include <condition_variable>
#include <mutex>

#include <spdlog/spdlog.h>

#include "swarm/cli/cli.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/messages.hpp"

int main(int argc, char** argv) {
  CLI::App app{"A participant of another build writing forged clocks and commands.", "idl_probe"};
  swarm::cli::DdsFlags dds;
  std::string idl = "0123456789abcdef", log_level = "info";
  double duration_s = 10;
  app.add_option("--idl", idl, "the IDL hash to announce")->capture_default_str();
  app.add_option("--duration", duration_s, "seconds to write")->capture_default_str()->check(CLI::Range(0.1, 600.0));
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    auto o = dds.options("idl-probe");
    o.idl_hash = idl;
    auto p = swarm::dds::Participant::create(o);
    namespace topic = swarm::dds::topic;
    auto clock = p.writer<swarm::msg::SimClock>(topic::kSimClock);
    std::vector<swarm::dds::Writer<swarm::msg::VelocityCommand>> commands;
    for (const char* partition : {"", "red", "blue"}) {
      swarm::dds::EndpointOptions eo;
      eo.partition = partition;
      commands.push_back(p.writer<swarm::msg::VelocityCommand>(topic::kVelocityCmd, eo));
    }
    spdlog::info("idl-probe: announcing IDL {}, writing forged clocks and commands for {} s", idl, duration_s);
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(duration_s));
    std::uint64_t written = 0;
    std::mutex m;
    std::condition_variable pace;  // (nobody notifies it: a timer of 20 ms per round, up to `end`)
    auto next = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() < end && !swarm::cli::g_stop) {
      swarm::msg::SimClock c{};
      c.tick = 999999;
      c.lockstep = true;
      written += clock.write(c);
      for (auto& w : commands)
        for (std::uint16_t id = 1; id <= 12; ++id) {
          swarm::msg::VelocityCommand v{};
          v.vehicle_id = id;
          v.vx_mps = 10;
          v.fires_total = 1000;
          written += w.write(v);
        }
      next += std::chrono::milliseconds(20);
      std::unique_lock lock(m);
      pace.wait_until(lock, std::min(next, end), [] { return swarm::cli::g_stop.load(); });
    }
    std::printf("idl-probe: %llu samples written\n", static_cast<unsigned long long>(written));
    return 0;
  });
}
