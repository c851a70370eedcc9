// `swarm topics`: the topic table, and the IDL of each type; with --peers, the participants
// of a domain and the build each announced (version, IDL hash).
#include <chrono>
#include <cstdio>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/type_support.hpp"

namespace {

// Listens for `wait_s` seconds, then prints every participant discovered, ours first.
int list_peers(const swarm::cli::DdsFlags& dds, double wait_s) {
  const auto options = dds.options("swarm-topics");
  auto p = swarm::dds::Participant::create(options);
  std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));  // discovery's time: no condition to wait on
  auto peers = p.peers();
  std::printf("%-22s %-12s %-8s %-17s %s\n", "participant", "host", "version", "IDL", "");
  std::printf("%-22s %-12s %-8s %-17s %s\n", "swarm-topics (this)", "-", SWARM_VERSION,
              std::string(swarm::msg::idl_hash()).c_str(), "");
  int refused = 0;
  for (const auto& q : peers) {
    if (!q.swarm) {
      std::printf("%-22s %-12s %-8s %-17s %s\n", "(not swarm)", "-", "-", "-", "a vendor tool: read as any DDS peer");
      continue;
    }
    refused += !q.compatible;
    std::printf("%-22s %-12s %-8s %-17s %s\n", q.name.c_str(), q.host.c_str(), q.version.c_str(), q.idl_hash.c_str(),
                q.compatible                    ? ""
                : options.security.enabled() ? "OTHER IDL: read (with security an announcement refuses nothing)"
                                             : "OTHER IDL: its samples are not read");
  }
  std::printf("%zu other participant(s), %d with another IDL\n", peers.size(), refused);
  return refused ? swarm::cli::kExitFailed : swarm::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"List the topics the system uses, with their types and QoS; or, with --peers, the participants "
               "on the domain and their builds.",
               "swarm topics"};
  bool show_idl = false, peers = false;
  double wait_s = 2.0;
  std::string only, log_level = "warn";
  swarm::cli::DdsFlags dds;
  app.add_flag("--idl", show_idl, "also print each type's flattened IDL definition");
  app.add_flag("--peers", peers,
               "list the participants on the domain with their version and IDL hash (exit 1 when one has "
               "another IDL)");
  app.add_option("--wait", wait_s, "--peers: seconds of discovery before listing")->capture_default_str()->check(
      CLI::Range(0.1, 600.0));
  app.add_option("topic", only, "show only this topic");
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    if (peers) return list_peers(dds, wait_s);
    bool found = false;
    for (const auto& t : swarm::dds::topics()) {
      if (!only.empty() && t.name != only) continue;
      found = true;
      std::string scope = t.per_team ? ", per team" : t.also_in_team_partitions ? ", default and team partitions" : "";
      if (!t.instance_partition.empty()) scope += ", per instance (partition " + std::string(t.instance_partition) + "<key>)";
      std::printf("%-26s %-28s %s%s\n", std::string(t.name).c_str(), std::string(t.type->name).c_str(),
                  swarm::dds::describe(t.qos).c_str(), scope.c_str());
      if (show_idl) std::printf("%s\n", t.type->idl().c_str());
    }
    if (!found) throw swarm::Error("unknown topic '" + only + "' (swarm topics lists them)");
    return 0;
  });
}
