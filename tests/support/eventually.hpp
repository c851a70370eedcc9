// Test helper: wait for a condition with a deadline (never sleep, then look). Polls `f`
// every 5 ms on the calling thread; true as soon as it holds, false when `timeout` passed.
#pragma once

#include <chrono>
#include <functional>
#include <thread>

namespace swarm::test {

inline bool eventually(const std::function<bool()>& f, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return f();
}

}  // namespace swarm::test
