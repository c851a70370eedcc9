// Loading a decider plugin (swarm/agent/plugin_abi.hpp): a shared library opened once and
// shared by every decider made from it; each decider gets its own TransitionPolicy.
#pragma once

#include <memory>
#include <string>

#include "swarm/agent/plugin_abi.hpp"

namespace swarm::agent {

class DeciderPlugin {
 public:
  // Opens `path` and checks its ABI version and symbols; throws swarm::Error naming the file
  // and what is wrong (not found, not a shared library, a symbol missing, another ABI version).
  static std::shared_ptr<const DeciderPlugin> load(const std::string& path);
  ~DeciderPlugin();
  DeciderPlugin(const DeciderPlugin&) = delete;
  DeciderPlugin& operator=(const DeciderPlugin&) = delete;

  using Policy = std::unique_ptr<plugin::TransitionPolicy, void (*)(plugin::TransitionPolicy*)>;
  // A new instance (throws swarm::Error when the plugin's factory returns none).
  Policy create() const;
  const std::string& path() const { return path_; }

 private:
  DeciderPlugin() = default;
  std::string path_;
  void* handle_ = nullptr;
  plugin::TransitionPolicy* (*create_)() = nullptr;
  void (*destroy_)(plugin::TransitionPolicy*) = nullptr;
};

}  // namespace swarm::agent
