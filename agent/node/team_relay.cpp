#include "swarm/agent/team_relay.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <condition_variable>
#include <deque>
#include <mutex>

#include "swarm/dds/topics.hpp"
#include "swarm/msg/agent.hpp"

namespace swarm::agent {

using Clock = std::chrono::steady_clock;

struct TeamRelay::Impl {
  // One team's side: its states in, its batches out.
  struct Side {
    msg::Team team;
    msg::TeamStates pending;  // the batch being gathered
    std::deque<std::vector<msg::AgentState>> full;  // gathered batches of kMaxStates, to send
    Clock::time_point first{}, last{};
    dds::Writer<msg::TeamStates> out;
  };

  const TeamRelayOptions o;
  std::mutex m;
  std::condition_variable cv;
  std::array<Side, 2> sides{Side{msg::Team::red, {}, {}, {}, {}, {}}, Side{msg::Team::blue, {}, {}, {}, {}, {}}};
  std::atomic<std::uint64_t> states{0}, batches{0};
  // Readers last: they go first, so no callback outlives what it fills.
  std::array<dds::Reader<msg::AgentState>, 2> in;

  Impl(dds::Participant& p, TeamRelayOptions options) : o(std::move(options)) {
    for (std::size_t i = 0; i < sides.size(); ++i) {
      dds::EndpointOptions where;
      where.partition = i == 0 ? o.red_partition : o.blue_partition;
      sides[i].pending.team = sides[i].team;
      sides[i].out = p.writer<msg::TeamStates>(dds::topic::kTeamStates, where);
      // A few states per agent, as an agent's own reader keeps: none is replaced unseen.
      where.qos = dds::find_topic(dds::topic::kAgentState)->qos;
      where.qos->depth = 4;
      in[i] = p.reader<msg::AgentState>(dds::topic::kAgentState, where,
                                        [this, i](const msg::AgentState& a, const dds::SampleInfo&) { add(sides[i], a); });
    }
  }

  void add(Side& side, const msg::AgentState& a) {
    ++states;
    std::lock_guard lock(m);
    const auto now = Clock::now();
    if (side.pending.states.empty()) side.first = now;
    side.last = now;
    side.pending.states.push_back(a);
    if (side.pending.states.size() == msg::TeamStates::kMaxStates) {
      side.full.push_back(std::move(side.pending.states));
      side.pending.states.clear();
    }
    cv.notify_one();
  }

  // When the side's next batch is due (max() when it has none).
  Clock::time_point due(const Side& s) const {
    if (!s.full.empty()) return Clock::time_point::min();
    if (s.pending.states.empty()) return Clock::time_point::max();
    return std::min(s.first + o.max_wait, s.last + o.quiet);
  }

  // Sends the side's next batch: a full one, else the one being gathered (called with `lock`
  // held; writes without it).
  void send(Side& s, std::unique_lock<std::mutex>& lock) {
    msg::TeamStates batch;
    batch.team = s.team;
    batch.batch = ++s.pending.batch;
    if (!s.full.empty()) {
      batch.states = std::move(s.full.front());
      s.full.pop_front();
    } else {
      batch.states.swap(s.pending.states);
    }
    lock.unlock();
    if (s.out.write(batch)) ++batches;
    lock.lock();
  }

  void run(const std::atomic<bool>& stop) {
    std::unique_lock lock(m);
    while (!stop) {
      const auto next = std::min(due(sides[0]), due(sides[1]));
      const auto now = Clock::now();
      if (next > now) {
        cv.wait_until(lock, std::min(next, now + std::chrono::milliseconds(100)));
        continue;
      }
      for (auto& s : sides)
        if (due(s) <= now) send(s, lock);
    }
    for (auto& s : sides)
      while (!s.full.empty() || !s.pending.states.empty()) send(s, lock);
  }
};

TeamRelay::TeamRelay(dds::Participant& p, TeamRelayOptions o) : impl_(std::make_unique<Impl>(p, std::move(o))) {}
TeamRelay::~TeamRelay() = default;
void TeamRelay::run(const std::atomic<bool>& stop) { impl_->run(stop); }
TeamRelayStats TeamRelay::stats() const { return {impl_->states.load(), impl_->batches.load()}; }

}  // namespace swarm::agent
