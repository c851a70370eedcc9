// The in-process transport: the backend seam implemented with a mutex and queues, for unit
// tests (no sockets) and for running several nodes in one process. It follows the DDS rules
// the contract tests check: topic + type + partition matching, request/offered QoS
// compatibility, keep-last per instance, transient-local history for late joiners, and
// deadlines. Delivery is synchronous: write() calls the readers' listeners before it returns.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <fnmatch.h>

#include "backend.hpp"

namespace swarm::dds::backend {
namespace {

using Clock = std::chrono::steady_clock;
using Bytes = std::vector<std::uint8_t>;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

msg::KeyHash key_of(const msg::TypeSupport& t, std::span<const std::uint8_t> cdr) {
  msg::KeyHash k{};
  if (t.keyed) t.key_hash(cdr, k);  // a sample that fails to decode its key is keyed as zero
  return k;
}

// Per-instance deadline bookkeeping shared by writers (offered) and readers (requested).
struct DeadlineClock {
  std::map<msg::KeyHash, Clock::time_point> last;
  int missed = 0;
};

struct EndpointState {
  EndpointSpec spec;
  Listener* listener;
  std::mutex callback_m;  // held while calling the listener; the destructor takes it to wait
  bool alive = true;
  int matched = 0;
  DeadlineClock deadline;

  EndpointState(EndpointSpec s, Listener& l) : spec(std::move(s)), listener(&l) {}
  void notify(const Event& e) {
    std::lock_guard lock(callback_m);
    if (alive) listener->on_event(e);
  }
};

struct ReaderState : EndpointState {
  using EndpointState::EndpointState;
  std::mutex queue_m;
  std::deque<std::pair<msg::KeyHash, std::pair<Bytes, SampleInfo>>> queue;

  void push(const msg::KeyHash& key, std::span<const std::uint8_t> cdr, const SampleInfo& info) {
    {
      std::lock_guard lock(queue_m);
      int depth = spec.qos.depth;
      if (depth > 0) {
        int same = 0;
        for (auto& e : queue) same += e.first == key;
        if (same >= depth) {
          auto it = std::find_if(queue.begin(), queue.end(), [&](auto& e) { return e.first == key; });
          queue.erase(it);
        }
      }
      queue.emplace_back(key, std::make_pair(Bytes(cdr.begin(), cdr.end()), info));
    }
    std::lock_guard lock(callback_m);
    if (alive) listener->on_data_available();
  }
};

struct WriterState : EndpointState {
  using EndpointState::EndpointState;
  // Transient-local history per instance (the last `depth` samples, or up to 1000 for keep-all).
  std::map<msg::KeyHash, std::deque<Bytes>> history;
};

struct Domain {
  std::mutex m;
  std::vector<std::shared_ptr<WriterState>> writers;
  std::vector<std::shared_ptr<ReaderState>> readers;
  std::thread watchdog;
  bool stop = false;
  std::condition_variable stop_cv;
  int deadline_endpoints = 0;
};

struct Bus {
  std::mutex m;
  std::map<int, std::shared_ptr<Domain>> domains;
  static Bus& get() {
    static Bus* bus = new Bus;  // never destroyed: watchdog threads may outlive main()
    return *bus;
  }
  std::shared_ptr<Domain> domain(int id) {
    std::lock_guard lock(m);
    auto& d = domains[id];
    if (!d) d = std::make_shared<Domain>();
    return d;
  }
};

// Partitions as both vendors match them: equal names, or a pattern (POSIX fnmatch) on one
// side that matches a plain name on the other. Two patterns never match; the default
// partition ("") matches only itself (Fast DDS's reading; Cyclone also lets "*" match it).
bool is_pattern(const std::string& p) { return p.find_first_of("*?[") != std::string::npos; }
bool same_partition(const std::string& a, const std::string& b) {
  if (a == b) return true;
  if (a.empty() || b.empty() || is_pattern(a) == is_pattern(b)) return false;
  const auto& pattern = is_pattern(a) ? a : b;
  const auto& name = is_pattern(a) ? b : a;
  return fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
}

bool same_topic(const EndpointSpec& w, const EndpointSpec& r) {
  return w.topic == r.topic && w.type->name == r.type->name && same_partition(w.partition, r.partition);
}

void check_deadlines(Domain& d) {
  std::vector<std::pair<std::shared_ptr<EndpointState>, Event>> events;
  auto now = Clock::now();
  auto visit = [&](const std::shared_ptr<EndpointState>& e, EventKind kind) {
    if (e->spec.qos.deadline_s <= 0) return;
    auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(e->spec.qos.deadline_s));
    for (auto& [key, last] : e->deadline.last) {
      if (now - last > period) {
        last = now;
        ++e->deadline.missed;
        events.emplace_back(e, Event{kind, e->spec.topic, e->deadline.missed, 1, {}, {}});
      }
    }
  };
  {
    std::lock_guard lock(d.m);
    for (auto& w : d.writers) visit(w, EventKind::offered_deadline_missed);
    for (auto& r : d.readers) visit(r, EventKind::requested_deadline_missed);
  }
  for (auto& [e, ev] : events) e->notify(ev);
}

void start_watchdog(const std::shared_ptr<Domain>& d) {
  // Called with d->m held.
  if (d->watchdog.joinable()) return;
  d->watchdog = std::thread([raw = d.get()] {
    std::unique_lock lock(raw->m);
    while (!raw->stop) {
      raw->stop_cv.wait_for(lock, std::chrono::milliseconds(5));
      if (raw->stop || raw->deadline_endpoints == 0) continue;
      lock.unlock();
      check_deadlines(*raw);
      lock.lock();
    }
  });
  d->watchdog.detach();  // lives as long as the process; exits when the bus is destroyed
}

class InprocWriter final : public Writer {
 public:
  InprocWriter(std::shared_ptr<Domain> d, std::shared_ptr<WriterState> s)
      : domain_(std::move(d)), state_(std::move(s)) {}
  ~InprocWriter() override { unregister(domain_, state_); }

  std::string write(std::span<const std::uint8_t> cdr) override {
    auto key = key_of(*state_->spec.type, cdr);
    SampleInfo info{now_ns()};
    std::vector<std::shared_ptr<ReaderState>> targets;
    {
      std::lock_guard lock(domain_->m);
      if (state_->spec.qos.durability == Qos::Durability::transient_local) {
        auto& h = state_->history[key];
        h.emplace_back(cdr.begin(), cdr.end());
        std::size_t keep = state_->spec.qos.depth > 0 ? static_cast<std::size_t>(state_->spec.qos.depth) : 1000;
        while (h.size() > keep) h.pop_front();
      }
      if (state_->spec.qos.deadline_s > 0) state_->deadline.last[key] = Clock::now();
      for (auto& r : domain_->readers)
        if (matches(*state_, *r)) {
          targets.push_back(r);
          if (r->spec.qos.deadline_s > 0) r->deadline.last[key] = Clock::now();
        }
    }
    for (auto& r : targets) r->push(key, cdr, info);
    return {};
  }
  int matched() const override {
    std::lock_guard lock(domain_->m);
    return state_->matched;
  }
  bool wait_acknowledged(std::chrono::milliseconds) override { return true; }  // delivery is synchronous

  static bool matches(const EndpointSpec& w, const EndpointSpec& r) {
    return same_topic(w, r) && incompatible_policy(w.qos, r.qos).empty();
  }
  static bool matches(const WriterState& w, const ReaderState& r) { return matches(w.spec, r.spec); }
  static void unregister(const std::shared_ptr<Domain>& d, const std::shared_ptr<WriterState>& s);

 private:
  std::shared_ptr<Domain> domain_;
  std::shared_ptr<WriterState> state_;
};

class InprocReader final : public Reader {
 public:
  InprocReader(std::shared_ptr<Domain> d, std::shared_ptr<ReaderState> s)
      : domain_(std::move(d)), state_(std::move(s)) {}
  ~InprocReader() override;

  bool take(std::vector<std::uint8_t>& cdr, SampleInfo& info) override {
    std::lock_guard lock(state_->queue_m);
    if (state_->queue.empty()) return false;
    auto& front = state_->queue.front().second;
    cdr.swap(front.first);
    info = front.second;
    state_->queue.pop_front();
    return true;
  }
  int matched() const override {
    std::lock_guard lock(domain_->m);
    return state_->matched;
  }

 private:
  std::shared_ptr<Domain> domain_;
  std::shared_ptr<ReaderState> state_;
};

// Pairs a new endpoint with the existing ones; returns the events to send (outside the lock).
using Pending = std::vector<std::pair<std::shared_ptr<EndpointState>, Event>>;

void pair_up(const std::shared_ptr<WriterState>& w, const std::shared_ptr<ReaderState>& r,
             Pending& out, std::vector<std::pair<std::shared_ptr<ReaderState>, std::vector<Bytes>>>& history) {
  if (!same_topic(w->spec, r->spec)) return;
  auto policy = incompatible_policy(w->spec.qos, r->spec.qos);
  if (!policy.empty()) {
    out.emplace_back(w, Event{EventKind::offered_incompatible_qos, w->spec.topic, 1, 1, policy, {}});
    out.emplace_back(r, Event{EventKind::requested_incompatible_qos, r->spec.topic, 1, 1, policy, {}});
    return;
  }
  ++w->matched;
  ++r->matched;
  out.emplace_back(w, Event{EventKind::publication_matched, w->spec.topic, w->matched, 1, {}, {}});
  out.emplace_back(r, Event{EventKind::subscription_matched, r->spec.topic, r->matched, 1, {}, {}});
  out.emplace_back(r, Event{EventKind::liveliness_changed, r->spec.topic, r->matched, 1, {}, {}});
  if (r->spec.qos.durability == Qos::Durability::transient_local) {
    std::vector<Bytes> samples;
    for (auto& [key, h] : w->history)
      for (auto& b : h) samples.push_back(b);
    if (!samples.empty()) history.emplace_back(r, std::move(samples));
  }
}

void notify_all(Pending& events) {
  for (auto& [e, ev] : events) e->notify(ev);
}

void InprocWriter::unregister(const std::shared_ptr<Domain>& d, const std::shared_ptr<WriterState>& s) {
  Pending events;
  {
    std::lock_guard lock(d->m);
    std::erase(d->writers, s);
    if (s->spec.qos.deadline_s > 0) --d->deadline_endpoints;
    for (auto& r : d->readers)
      if (matches(*s, *r)) {
        --r->matched;
        events.emplace_back(r, Event{EventKind::subscription_matched, r->spec.topic, r->matched, -1, {}, {}});
        events.emplace_back(r, Event{EventKind::liveliness_changed, r->spec.topic, r->matched, -1, {}, {}});
      }
  }
  {
    std::lock_guard lock(s->callback_m);
    s->alive = false;
  }
  notify_all(events);
}

InprocReader::~InprocReader() {
  Pending events;
  {
    std::lock_guard lock(domain_->m);
    std::erase(domain_->readers, state_);
    if (state_->spec.qos.deadline_s > 0) --domain_->deadline_endpoints;
    for (auto& w : domain_->writers)
      if (InprocWriter::matches(*w, *state_)) {
        --w->matched;
        events.emplace_back(w, Event{EventKind::publication_matched, w->spec.topic, w->matched, -1, {}, {}});
      }
  }
  {
    std::lock_guard lock(state_->callback_m);  // waits for a callback in progress
    state_->alive = false;
  }
  notify_all(events);
}

class InprocParticipant final : public Participant {
 public:
  explicit InprocParticipant(const ParticipantOptions& o)
      : domain_id_(o.domain_id), domain_(Bus::get().domain(o.domain_id)) {}

  std::unique_ptr<Writer> create_writer(const EndpointSpec& spec, Listener& l) override {
    auto s = std::make_shared<WriterState>(spec, l);
    join(s, domain_->writers, domain_->readers);
    return std::make_unique<InprocWriter>(domain_, s);
  }

  std::unique_ptr<Reader> create_reader(const EndpointSpec& spec, Listener& l) override {
    auto s = std::make_shared<ReaderState>(spec, l);
    join(s, domain_->readers, domain_->writers);
    return std::make_unique<InprocReader>(domain_, s);
  }

  std::string describe() const override {
    return fmt::format("inproc transport, domain {} (this process only, no sockets)", domain_id_);
  }

 private:
  // Adds a new endpoint to its list and pairs it with every endpoint of the other kind;
  // then delivers match events and, to transient-local readers, the writers' history.
  template <class State, class Other>
  void join(const std::shared_ptr<State>& s, std::vector<std::shared_ptr<State>>& mine,
            std::vector<std::shared_ptr<Other>>& others) {
    Pending events;
    std::vector<std::pair<std::shared_ptr<ReaderState>, std::vector<Bytes>>> history;
    {
      std::lock_guard lock(domain_->m);
      mine.push_back(s);
      if (s->spec.qos.deadline_s > 0) {
        ++domain_->deadline_endpoints;
        start_watchdog(domain_);
      }
      for (auto& o : others) {
        if constexpr (std::is_same_v<State, WriterState>) pair_up(s, o, events, history);
        else pair_up(o, s, events, history);
      }
    }
    notify_all(events);
    for (auto& [r, samples] : history)
      for (auto& b : samples) r->push(key_of(*r->spec.type, b), b, SampleInfo{now_ns()});
  }

  int domain_id_;
  std::shared_ptr<Domain> domain_;
};

}  // namespace

std::unique_ptr<Participant> create_inproc(const ParticipantOptions& o) {
  return std::make_unique<InprocParticipant>(o);
}

std::string incompatible_policy(const Qos& offered, const Qos& requested) {
  if (offered.reliability == Qos::Reliability::best_effort &&
      requested.reliability == Qos::Reliability::reliable)
    return "RELIABILITY";
  if (offered.durability == Qos::Durability::volatile_ &&
      requested.durability == Qos::Durability::transient_local)
    return "DURABILITY";
  if (requested.deadline_s > 0 && (offered.deadline_s <= 0 || offered.deadline_s > requested.deadline_s))
    return "DEADLINE";
  if (requested.liveliness_lease_s > 0 &&
      (offered.liveliness_lease_s <= 0 || offered.liveliness_lease_s > requested.liveliness_lease_s))
    return "LIVELINESS";
  return {};
}

}  // namespace swarm::dds::backend
