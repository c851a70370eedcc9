// `swarm discovery-server`: the Fast DDS discovery SERVER of a LAN whose network profile
// says `discovery: server` (a fleet's `network.discovery: server`; `swarm launch --host`
// starts it on the host named by `network.server`). Every other participant of the fleet is
// its CLIENT: each tells the server about itself and its endpoints and learns the others'
// from it (no multicast, no peer probing). The server is one participant with no endpoints,
// on the profile's server address and port, under a GUID prefix fixed per domain; it runs
// until stopped (SIGINT/SIGTERM) or --duration.
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"The Fast DDS discovery server of a LAN profile with 'discovery: server' (the others are its clients).",
               "swarm discovery-server"};
  swarm::cli::DdsFlags dds;
  dds.backend = "fast";
  std::string log_level = "info";
  double duration_s = 0;
  app.add_option("--duration", duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    if (dds.backend != "fast")
      throw swarm::Error(fmt::format("--backend {}: the discovery server is a Fast DDS participant (--backend fast)",
                                     dds.backend));
    auto o = dds.options("swarm-discovery-server");
    if (o.network.discovery_server.empty())
      throw swarm::Error(fmt::format("--network {}: the profile has no 'discovery: server' (and 'server: ADDRESS')",
                                     dds.network));
    o.discovery_server = true;
    auto p = swarm::dds::Participant::create(o);
    spdlog::info("discovery server: {}", p.describe());
    swarm::cli::install_signal_handlers();
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(duration_s * 1000));
    while (!swarm::cli::g_stop && (duration_s <= 0 || std::chrono::steady_clock::now() < end))
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    spdlog::info("discovery server: stopped");
    return swarm::cli::kExitOk;
  });
}
