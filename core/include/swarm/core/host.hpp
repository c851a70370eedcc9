// This machine's host name (what participants announce and rollout workers are named by).
#pragma once

#include <unistd.h>

#include <string>

namespace swarm {

// gethostname(), or "?" when it fails.
inline std::string host_name() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) return "?";
  return host;
}

}  // namespace swarm
