// `swarm relay`: the team relay (swarm/agent/team_relay.hpp): both teams' agent states in,
// each team's gathered into TeamStates batches out, until Ctrl-C or --duration.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "swarm/agent/team_relay.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/participant_names.hpp"
#include "swarm/dds/topics.hpp"

int main(int argc, char** argv) {
  CLI::App app{"The team relay: each team's agent states gathered into one sample for every teammate (one host's "
               "large swarms: n datagrams a decision instead of n(n-1)); agents read it with --team-relay.",
               "swarm relay"};
  swarm::cli::DdsFlags dds;
  swarm::agent::TeamRelayOptions o;
  std::string log_level = "info";
  double quiet_ms = 2, max_wait_ms = 10, run_s = 0;
  app.add_option("--red-partition", o.red_partition, "partition of red's agent states")->capture_default_str();
  app.add_option("--blue-partition", o.blue_partition, "partition of blue's agent states")->capture_default_str();
  app.add_option("--quiet", quiet_ms, "a batch leaves once no state came for this many milliseconds")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kWaitMs));
  app.add_option("--max-wait", max_wait_ms, "or once its first state is this many milliseconds old")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kWaitMs));
  app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    if (o.red_partition == o.blue_partition)
      throw swarm::Error("--red-partition and --blue-partition are both '" + o.red_partition +
                         "': the relay tells the teams apart by partition");
    auto us = [](double ms) { return std::chrono::microseconds(static_cast<long long>(ms * 1000)); };
    o.quiet = us(quiet_ms);
    o.max_wait = us(max_wait_ms);
    auto p = swarm::dds::Participant::create(dds.options(std::string(swarm::dds::participant_name::kRelay)));
    swarm::agent::TeamRelay relay(p, o);
    spdlog::info("relay: agent states of partitions {} and {} in, batches out ({} ms quiet, at most {} ms); {}",
                 o.red_partition, o.blue_partition, quiet_ms, max_wait_ms, p.describe());
    relay.run(swarm::cli::g_stop, run_s > 0 ? std::chrono::steady_clock::now() +
                                                  std::chrono::milliseconds(static_cast<long long>(run_s * 1000))
                                            : std::chrono::steady_clock::time_point::max());
    const auto s = relay.stats();
    spdlog::info("relay: {} agent states in {} batches ({:.1f} a batch)", s.states, s.batches,
                 s.batches ? static_cast<double>(s.states) / static_cast<double>(s.batches) : 0.0);
    // What it wrote, as the agents and the bridge say it (compare with a recorder's counts).
    std::printf("published relay %s %llu\n", std::string(swarm::dds::topic::kTeamStates).c_str(),
                static_cast<unsigned long long>(s.batches));
    return swarm::cli::kExitOk;
  });
}
