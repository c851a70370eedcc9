// libtorch's failures as swarm::Error (private to command_center/src/): c10::Error, and the
// others its readers throw (torch::jit::ErrorReport for an unknown type in a damaged archive,
// found by fuzzing), as "CONTEXT: cannot WHAT (the first line of libtorch's message)".
#pragma once

#include <c10/util/Exception.h>
#include <fmt/format.h>

#include <string>

#include "swarm/core/error.hpp"

namespace swarm::cc {

// The first non-empty line of a libtorch message (they run on with source excerpts).
inline std::string first_line(const std::string& msg) {
  const auto start = msg.find_first_not_of(" \n");
  if (start == std::string::npos) return "no reason given";
  return msg.substr(start, msg.find('\n', start) - start);
}

template <class F>
auto guarded(const std::string& context, const char* what, F&& f) {
  try {
    return f();
  } catch (const c10::Error& e) {
    throw Error(fmt::format("{}: cannot {} ({})", context, what, first_line(e.what_without_backtrace())));
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: cannot {} ({})", context, what, first_line(e.what())));
  }
}

}  // namespace swarm::cc
