// `swarm alive`: which vehicles are up, as a base station sees them. It reads every agent's
// state in both teams' partitions (transient local: a new monitor sees the last state of
// each live agent at once) and prints, every --period seconds, one line per vehicle: up
// (a state within --stale seconds), down (its states stopped: the agent process died or
// lost the network) or destroyed (its last state says so), with the agent's PFSM state and
// tick; and how many agent-state writers each team's reader has matched (DDS discovery).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/agent.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  CLI::App app{"Which vehicles are alive: each agent's last state and its age, per team (a base station's view).",
               "swarm alive"};
  swarm::cli::DdsFlags dds;
  std::string log_level = "warn", red_partition = "red", blue_partition = "blue";
  double period_s = 1, stale_s = 1, duration_s = 0;
  app.add_option("--period", period_s, "seconds between reports")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kPeriodS));
  app.add_option("--stale", stale_s, "a vehicle without a state for this many seconds is down")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kPeriodS));
  app.add_option("--duration", duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_option("--red-partition", red_partition, "red's partition")->capture_default_str();
  app.add_option("--blue-partition", blue_partition, "blue's partition")->capture_default_str();
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    const auto options = dds.options("swarm-alive");
    const bool secure = options.security.enabled();
    auto p = swarm::dds::Participant::create(options);
    struct Seen {
      swarm::msg::AgentState state;
      Clock::time_point at;
      swarm::dds::GuidPrefix publisher;
    };
    std::mutex m;
    std::map<std::uint16_t, Seen> seen;
    std::vector<swarm::dds::Reader<swarm::msg::AgentState>> readers;
    for (const auto& part : {red_partition, blue_partition}) {
      swarm::dds::EndpointOptions eo;
      eo.partition = part;
      readers.push_back(p.reader<swarm::msg::AgentState>(
          swarm::dds::topic::kAgentState, eo, [&](const swarm::msg::AgentState& a, const swarm::dds::SampleInfo& info) {
            std::lock_guard lock(m);
            seen[a.vehicle_id] = {a, Clock::now(), info.publisher};
          }));
    }
    auto end = Clock::now() + std::chrono::milliseconds(static_cast<long>(duration_s * 1000));
    auto report = [&] {
      const auto peers = p.peers();
      std::lock_guard lock(m);
      auto now = Clock::now();
      int up = 0;
      // The build an agent's participant announced (swarm/dds/participant.hpp, Peer).
      auto build = [&](const swarm::dds::GuidPrefix& g) -> std::string {
        for (const auto& q : peers)
          if (q.prefix == g) return q.swarm ? "swarm " + q.version + " idl " + q.idl_hash + " host " + q.host : "not swarm";
        return "unknown";
      };
      for (const auto& [id, s] : seen) {
        double age = std::chrono::duration<double>(now - s.at).count();
        const char* status = !s.state.alive ? "destroyed" : age <= stale_s ? "up" : "down";
        up += std::string(status) == "up";
        std::printf("vehicle %u team %s status %s state %s tick %u age_s %.2f build %s\n", id,
                    std::string(swarm::msg::label(s.state.team)).c_str(), status,
                    std::string(swarm::msg::label(s.state.state)).c_str(), s.state.tick, age,
                    build(s.publisher).c_str());
      }
      int other_idl = 0;
      for (const auto& q : peers) other_idl += !q.compatible;
      // (With DDS Security nothing is refused on an announcement: see dds/src/participant.cpp.)
      std::printf("alive %d of %zu vehicles seen; agent-state writers matched: red %d, blue %d; participants %zu, "
                  "%d with another IDL (%s)\n---\n",
                  up, seen.size(), readers[0].matched(), readers[1].matched(), peers.size(), other_idl,
                  secure ? "read: with security an announcement refuses nothing" : "not read");
      std::fflush(stdout);
    };
    while (!swarm::cli::g_stop && (duration_s <= 0 || Clock::now() < end)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<long>(period_s * 1000)));
      report();
    }
    return swarm::cli::kExitOk;
  });
}
