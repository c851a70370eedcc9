// The project's one error type: bad input found at set-up time (a bad flag, a bad file, a
// participant that cannot apply its network profile), never thrown from a data path.
// Every command catches it at one seam (swarm::cli::run in swarm/cli/cli.hpp), which prints
// the message and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace swarm {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace swarm
