// The wall clock as recordings and the live view stamp messages: nanoseconds since the Unix
// epoch (the system clock; DDS source timestamps use the same).
#pragma once

#include <chrono>
#include <cstdint>

namespace swarm {

inline std::uint64_t system_now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace swarm
