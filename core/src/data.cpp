#include "swarm/core/data.hpp"

#include <cstdlib>
#include <system_error>

#include <fmt/format.h>

namespace swarm::data {

namespace fs = std::filesystem;

namespace {

bool is_file(const fs::path& p) {
  std::error_code ec;  // a name too long for the system, a folder without permission: not found
  return fs::is_regular_file(p, ec);
}

const char* env_dir() {
  const char* d = std::getenv("SWARM_DATA_DIR");
  return d && *d ? d : nullptr;
}

// <the running program's folder>/../share/swarm, whether it exists or not; read once (the
// program does not move while it runs).
const fs::path& installed_dir() {
  static const fs::path dir = [] {
    std::error_code ec;
    auto exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : (exe.parent_path().parent_path() / "share" / "swarm").lexically_normal();
  }();
  return dir;
}

}  // namespace

std::vector<fs::path> search_dirs() {
  std::vector<fs::path> dirs;
  if (const char* d = env_dir()) dirs.emplace_back(d);
  std::error_code ec;
  if (const auto& d = installed_dir(); !d.empty() && fs::is_directory(d, ec)) dirs.push_back(d);
  return dirs;
}

std::string find(const std::string& name, const std::string& beside) {
  const fs::path p(name);
  if (name.empty() || p.is_absolute()) return name;
  if (!beside.empty()) {
    auto near = (fs::path(beside).parent_path() / p).lexically_normal();
    if (is_file(near)) return near.string();
  }
  if (is_file(p)) return name;
  for (const auto& d : search_dirs())
    if (is_file(d / p)) return (d / p).string();
  return name;
}

std::string search_text() {
  const char* env = env_dir();
  const auto& installed = installed_dir();
  return fmt::format("the working directory, then $SWARM_DATA_DIR ({}), then {}", env ? env : "unset",
                     installed.empty() ? std::string("<prefix>/share/swarm") : installed.string());
}

}  // namespace swarm::data
