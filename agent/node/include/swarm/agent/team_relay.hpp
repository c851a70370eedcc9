// The team relay (`swarm relay`): fewer datagrams for agent states on one host.
//
// Every agent writes its state at each decision and every teammate reads it. Without
// multicast (our loopback profile has none) DDS sends each state to each teammate as a
// datagram of its own: n(n-1) a decision in a team of n, 49,000 a second at 50v50 and 10 Hz,
// which fills two cores. The relay is one participant that reads both teams' states and
// sends each team's, gathered in the order they came, as one TeamStates sample to every
// teammate: n datagrams in and about n out per batch. Agents started with team_relay read
// the batches instead of the states (AgentNodeOptions::team_relay); everyone else (the
// recorder, `swarm alive`) still reads the states themselves.
//
// A batch leaves once no state has come for `quiet` (the states of one decision arrive
// together), once its first state is `max_wait` old, or once it holds TeamStates::kMaxStates.
// What that costs: teammates get a state up to `max_wait` later (they use it at the next
// decision, 0.1 s or more after it was sent).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "swarm/dds/participant.hpp"

namespace swarm::agent {

struct TeamRelayOptions {
  std::string red_partition = "red", blue_partition = "blue";  // where each team's states travel
  std::chrono::microseconds quiet{2000};
  std::chrono::microseconds max_wait{10000};
};

struct TeamRelayStats {
  std::uint64_t states = 0;   // agent states received
  std::uint64_t batches = 0;  // TeamStates samples sent
};

class TeamRelay {
 public:
  // Creates the readers and writers on `p` (which must outlive the relay).
  TeamRelay(dds::Participant& p, TeamRelayOptions o);
  ~TeamRelay();
  // Sends batches until `stop` is set or `until` has come (and then what it holds).
  void run(const std::atomic<bool>& stop,
           std::chrono::steady_clock::time_point until = std::chrono::steady_clock::time_point::max());
  TeamRelayStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::agent
