// The error of the DDS layer and of configuration: thrown at set-up time (bad flag, bad
// file, a participant that cannot apply its network profile), never from a data path.
// `main` catches it at one seam (swarm/dds/cli.hpp) and exits with a message and code.
#pragma once

#include <stdexcept>
#include <string>

namespace swarm {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace swarm
