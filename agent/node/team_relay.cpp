#include "swarm/agent/team_relay.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <deque>
#include <mutex>

#include "swarm/agent/agent_node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/agent.hpp"

namespace swarm::agent {

using Clock = std::chrono::steady_clock;

struct TeamRelay::Impl {
  // One team's side: its states in, its batches out.
  struct Side {
    msg::Team team;
    std::vector<msg::AgentState> pending;           // the batch being gathered
    std::deque<std::vector<msg::AgentState>> full;  // gathered batches of kMaxStates, to send
    Clock::time_point first{}, last{};
    std::uint32_t batch = 0;  // batches numbered (a gap: one not written)
    dds::Writer<msg::TeamStates> out;
  };

  const TeamRelayOptions o;
  std::mutex m;
  std::condition_variable cv;
  std::array<Side, 2> sides{Side{msg::Team::red, {}, {}, {}, {}, 0, {}}, Side{msg::Team::blue, {}, {}, {}, {}, 0, {}}};
  std::atomic<std::uint64_t> states_in{0}, batches_out{0};
  // Readers last: they go first, so no callback outlives what it fills.
  std::array<dds::Reader<msg::AgentState>, 2> in;

  Impl(dds::Participant& p, TeamRelayOptions options) : o(std::move(options)) {
    for (std::size_t i = 0; i < sides.size(); ++i) {
      dds::EndpointOptions where;
      where.partition = i == 0 ? o.red_partition : o.blue_partition;
      sides[i].out = p.writer<msg::TeamStates>(dds::topic::kTeamStates, where);
      where.qos = teammate_state_qos();
      in[i] = p.reader<msg::AgentState>(dds::topic::kAgentState, where,
                                        [this, i](const msg::AgentState& a, const dds::SampleInfo&) { add(sides[i], a); });
    }
  }

  void add(Side& side, const msg::AgentState& a) {
    ++states_in;
    std::lock_guard lock(m);
    const auto now = Clock::now();
    // Only a first state or a cut brings the next batch forward: only then wake the sender.
    const bool wake = side.pending.empty();
    if (wake) side.first = now;
    side.last = now;
    side.pending.push_back(a);
    if (side.pending.size() == msg::TeamStates::kMaxStates) {
      side.full.push_back(std::move(side.pending));
      side.pending.clear();
      return cv.notify_one();
    }
    if (wake) cv.notify_one();
  }

  // When the side's next batch is due (max() when it has none).
  Clock::time_point due(const Side& s) const {
    if (!s.full.empty()) return Clock::time_point::min();
    if (s.pending.empty()) return Clock::time_point::max();
    return std::min(s.first + o.max_wait, s.last + o.quiet);
  }

  // The side's next batch: a full one, else the one being gathered (under the lock).
  std::vector<msg::AgentState> take(Side& s) {
    std::vector<msg::AgentState> states;
    if (!s.full.empty()) {
      states = std::move(s.full.front());
      s.full.pop_front();
    } else {
      states.swap(s.pending);
      s.pending.reserve(states.size());
    }
    return states;
  }

  // The side's next batch, numbered (under the lock).
  std::pair<Side*, msg::TeamStates> next_batch(Side& s) {
    msg::TeamStates batch;
    batch.team = s.team;
    batch.batch = ++s.batch;
    batch.states = take(s);
    return {&s, std::move(batch)};
  }

  // Writes a batch (without the lock: a vendor may deliver to a reader of this process).
  void send(std::pair<Side*, msg::TeamStates>& b) {
    if (b.first->out.write(b.second)) ++batches_out;
  }

  void run(const std::atomic<bool>& stop, Clock::time_point until) {
    std::unique_lock lock(m);
    while (!stop && Clock::now() < until) {
      const auto next = std::min(due(sides[0]), due(sides[1]));
      const auto now = Clock::now();
      if (next > now) {
        cv.wait_until(lock, std::min({next, now + std::chrono::milliseconds(100), until}));
        continue;
      }
      for (auto& s : sides)
        if (due(s) <= now) {
          auto b = next_batch(s);
          lock.unlock();
          send(b);
          lock.lock();
        }
    }
    // What it holds now, and no more (states may go on coming).
    std::vector<std::pair<Side*, msg::TeamStates>> left;
    for (auto& s : sides)
      while (!s.full.empty() || !s.pending.empty()) left.push_back(next_batch(s));
    lock.unlock();
    for (auto& b : left) send(b);
  }
};

TeamRelay::TeamRelay(dds::Participant& p, TeamRelayOptions o) : impl_(std::make_unique<Impl>(p, std::move(o))) {}
TeamRelay::~TeamRelay() = default;
void TeamRelay::run(const std::atomic<bool>& stop, Clock::time_point until) { impl_->run(stop, until); }
TeamRelayStats TeamRelay::stats() const { return {impl_->states_in.load(), impl_->batches_out.load()}; }

}  // namespace swarm::agent
