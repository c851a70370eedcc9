#include "swarm/agent/plugin.hpp"

#include <dlfcn.h>

#include <filesystem>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::agent {

namespace {

template <class F>
F symbol(void* handle, const char* name, const std::string& path) {
  dlerror();
  void* s = dlsym(handle, name);
  if (!s)
    throw Error(fmt::format("decider plugin {}: no symbol '{}' (define the plugin with SWARM_DECIDER_PLUGIN(Class) "
                            "from swarm/agent/plugin_abi.hpp)",
                            path, name));
  return reinterpret_cast<F>(s);
}

}  // namespace

std::shared_ptr<const DeciderPlugin> DeciderPlugin::load(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(fmt::format("decider plugin {}: no such file", path));
  // dlopen() searches the library path for a bare name; a file of the working directory is
  // what the user meant.
  const std::string open_as = path.find('/') == std::string::npos ? "./" + path : path;
  std::shared_ptr<DeciderPlugin> p(new DeciderPlugin());
  p->path_ = path;
  p->handle_ = dlopen(open_as.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!p->handle_) throw Error(fmt::format("decider plugin {}: cannot load it: {}", path, dlerror()));
  auto version = symbol<std::uint32_t (*)()>(p->handle_, "swarm_decider_abi_version", path)();
  if (version != plugin::kDeciderAbiVersion)
    throw Error(fmt::format("decider plugin {}: built for decider interface version {}, this swarm has version {}: "
                            "rebuild it against this swarm's swarm/agent/plugin_abi.hpp",
                            path, version, plugin::kDeciderAbiVersion));
  p->create_ = symbol<plugin::TransitionPolicy* (*)()>(p->handle_, "swarm_decider_create", path);
  p->destroy_ = symbol<void (*)(plugin::TransitionPolicy*)>(p->handle_, "swarm_decider_destroy", path);
  return p;
}

DeciderPlugin::~DeciderPlugin() {
  if (handle_) dlclose(handle_);
}

DeciderPlugin::Policy DeciderPlugin::create() const {
  Policy policy(create_(), destroy_);
  if (!policy) throw Error(fmt::format("decider plugin {}: swarm_decider_create() returned no policy", path_));
  return policy;
}

}  // namespace swarm::agent
