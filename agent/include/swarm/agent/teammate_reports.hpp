// What one agent has heard from its teammates: their AgentState reports, sent at each of
// their decisions, and which of them the referee has killed this match. The DDS node fills
// it from its agent-state reader, the in-process runner from its teammates' outputs; both
// pick from it the same way, so both decide on the same reports. Not thread-safe (the node
// holds its inbox lock); no clock.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "swarm/agent/agent.hpp"
#include "swarm/msg/agent.hpp"

namespace swarm::agent {

class TeammateReports {
 public:
  // Reports kept per teammate: the one of its last decision must not be replaced by a newer
  // one that arrives before this agent has decided the tick (reports count from the tick
  // after they were sent).
  static constexpr std::size_t kKept = 2;

  void add(const TeammateReport& r);
  // The teammate said it is destroyed (alive false): its reports go.
  void drop(std::uint16_t id) { by_id_.erase(id); }
  // The referee killed it this match: its reports stay but are never picked again, so a
  // late one cannot revive it.
  void kill(std::uint16_t id) { dead_.insert(id); }
  bool dead(std::uint16_t id) const { return dead_.count(id) > 0; }
  // A new match, joined at `tick`: nobody is dead yet, and reports of a later tick are the
  // last match's (ticks restart at 0).
  void new_match(std::uint32_t tick);

  // What the agent decides on at `tick`: the newest report of each live teammate sent
  // before `tick`, in id order.
  std::vector<TeammateReport> pick(std::uint32_t tick) const;
  // Whether every live teammate among ids [first, first + count) other than `self` has a
  // report of `tick` or later (lockstep waits for the reports of the last decision).
  bool all_reported(std::uint16_t first, int count, std::uint16_t self, std::uint32_t tick) const;

 private:
  std::map<std::uint16_t, std::vector<TeammateReport>> by_id_;  // oldest first
  std::set<std::uint16_t> dead_;
};

// A teammate's AgentState as a report: a Cooperate state's target is the threat it asks
// help against.
TeammateReport report_of(const msg::AgentState& a);

}  // namespace swarm::agent
