// Test helpers for DDS: a fresh domain id per test, an event recorder, and polling
// (eventually.hpp).
#pragma once

#include <chrono>
#include <cstdlib>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "support/eventually.hpp"
#include "swarm/dds/participant.hpp"

namespace swarm::test {

using namespace std::chrono_literals;

// Each test gets its own domain, so leftovers of one test never reach the next.
// `base` separates test binaries that ctest may run at the same time.
inline int fresh_domain(int base) {
  static int next = 0;
  return base + next++;
}

// The loopback profile, or the built-in profile $SWARM_TEST_NETWORK names (contract_shm runs
// the contract tests on "shm").
inline dds::ParticipantOptions options(dds::Backend b, int domain, const char* name = "test") {
  dds::ParticipantOptions o;
  o.backend = b;
  o.domain_id = domain;
  o.name = name;
  if (const char* n = std::getenv("SWARM_TEST_NETWORK"); n && *n) o.network = dds::load_profile(n);
  return o;
}

class EventLog {
 public:
  void attach(dds::Participant& p) {
    p.on_event([this](const dds::Event& e) {
      std::lock_guard lock(m_);
      events_.push_back(e);
      cv_.notify_all();
    });
  }
  // The first event of `kind` (optionally on `topic`) within `timeout`.
  std::optional<dds::Event> wait_for(dds::EventKind kind, std::chrono::milliseconds timeout,
                                     const std::string& topic = {}) {
    std::unique_lock lock(m_);
    std::optional<dds::Event> found;
    cv_.wait_for(lock, timeout, [&] {
      for (const auto& e : events_)
        if (e.kind == kind && (topic.empty() || e.topic == topic)) {
          found = e;
          return true;
        }
      return false;
    });
    return found;
  }

  // The latest event of `kind` on `topic` so far.
  std::optional<dds::Event> last(dds::EventKind kind, const std::string& topic) {
    std::lock_guard lock(m_);
    for (auto it = events_.rbegin(); it != events_.rend(); ++it)
      if (it->kind == kind && it->topic == topic) return *it;
    return std::nullopt;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<dds::Event> events_;
};

}  // namespace swarm::test
