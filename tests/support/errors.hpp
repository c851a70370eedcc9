// Test helper: the message of the swarm::Error an expression throws, and a check on it.
#pragma once

#include <functional>
#include <string>

#include "swarm/core/error.hpp"

namespace swarm::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace swarm::test

#define EXPECT_ERROR_HAS(expr, text)                                                            \
  EXPECT_NE(::swarm::test::error_of([&] { (void)(expr); }).find(text), std::string::npos) \
      << ::swarm::test::error_of([&] { (void)(expr); })
