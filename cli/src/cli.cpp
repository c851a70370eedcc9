#include "swarm/cli/cli.hpp"

#include <sstream>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <charconv>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"

namespace swarm::cli {

std::atomic<bool> g_stop{false};

dds::ParticipantOptions DdsFlags::options(const std::string& participant_name) const {
  dds::ParticipantOptions o;
  o.backend = dds::parse_backend(backend);
  o.domain_id = domain;
  o.network = dds::load_profile(data::find(network), profile_dirs());
  o.name = participant_name;
  if (!security.empty()) o.security = dds::load_security(security);
  return o;
}

void add_dds_flags(CLI::App& app, DdsFlags& flags) {
  app.add_option("--backend", flags.backend, "DDS vendor: fast, cyclone or inproc")
      ->capture_default_str();
  app.add_option("--domain", flags.domain, fmt::format("DDS domain id (0..{})", dds::kMaxDomainId))
      ->capture_default_str()
      ->check(in_range(limits::kDomainId));
  app.add_option("--network", flags.network,
                 "network profile: 'loopback' (127.0.0.1 only), 'shm' (the same host, shared memory where the vendor can), a profile name from the "
                 "data folder's profiles/ (lan-multicast, lan-peers, lan-server), or a .yaml file")
      ->capture_default_str();
  app.add_option("--security", flags.security,
                 "DDS Security: this participant's folder made by `swarm security init` (default: off)");
}

void add_log_flag(CLI::App& app, std::string& level) {
  if (const char* env = std::getenv("SWARM_LOG_LEVEL"); env && *env) level = env;
  app.add_option("--log-level", level, "trace, debug, info, warn, error or off (env SWARM_LOG_LEVEL)")
      ->capture_default_str();
}

void setup_logging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt("swarm");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  auto l = spdlog::level::from_str(level);
  if (l == spdlog::level::off && level != "off")
    throw Error(fmt::format("--log-level: unknown level '{}' (trace, debug, info, warn, error, off)", level));
  spdlog::set_level(l);
}

std::vector<std::string> profile_dirs() {
  std::vector<std::string> dirs;
  for (const auto& d : data::search_dirs()) dirs.push_back((d / "profiles").string());
  return dirs;
}

CLI::Validator data_file() {
  return CLI::Validator(
      [](std::string& text) {
        text = data::find(text);
        return std::string();
      },
      "", "data file");
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_stop = true; };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  app.footer(app.get_footer() + (app.get_footer().empty() ? "" : "\n\n") +
             "Files with a relative name are looked for in " + data::search_text() + ".");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  try {
    install_signal_handlers();
    return body();
  } catch (const Error& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": internal error: " << e.what() << "\n";
    return kExitFailed;
  } catch (...) {
    std::cerr << app.get_name() << ": internal error (not a std::exception)\n";
    return kExitFailed;
  }
}

namespace {

// The whole of `s` as a T, or an error text.
template <class T>
std::string parse_whole(const std::string& s, T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    char* end = nullptr;
    errno = 0;
    v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) return fmt::format("'{}' is not a number", s);
    if (!std::isfinite(v)) return fmt::format("'{}' is not a finite number", s);
  } else {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range) return fmt::format("'{}' is out of range", s);
    if (ec != std::errc() || p != s.data() + s.size()) return fmt::format("'{}' is not an integer", s);
  }
  return {};
}

template <class T>
CLI::Validator range_validator(Range<T> r) {
  return CLI::Validator(
      [r](std::string& text) -> std::string {
        T v{};
        if (auto err = parse_whole(text, v); !err.empty()) return err;
        return r.contains(v) ? std::string() : out_of_range(v, r);
      },
      r.hi >= std::numeric_limits<int>::max() ? fmt::format("at least {}", r.lo) : fmt::format("in [{}, {}]", r.lo, r.hi));
}

}  // namespace

CLI::Validator in_range(Range<int> r) { return range_validator(r); }
CLI::Validator in_range(Range<std::int64_t> r) { return range_validator(r); }
CLI::Validator in_range(Range<double> r) { return range_validator(r); }

namespace {
void check_parent(const std::filesystem::path& p, const std::string& path, const std::string& flag) {
  std::error_code ec;
  const auto parent = p.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw Error(fmt::format("{} {}: the folder {} does not exist", flag, path, parent.string()));
}
}  // namespace

void check_output_file(const std::string& path, const std::string& flag) {
  check_parent(path, path, flag);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(fmt::format("{} {}: is a folder; give a file name", flag, path));
}

void make_output_dir(const std::string& path, const std::string& flag) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return;
  const fs::path p = fs::path(path).lexically_normal();
  // Under the working directory (a relative path that stays inside it: runs/train/...) the
  // missing folders are made; anywhere else only the last one, inside an existing parent.
  const bool inside = p.is_relative() && !p.empty() && *p.begin() != "..";
  if (!inside) check_parent(p, path, flag);
  if (inside) fs::create_directories(p, ec);
  else fs::create_directory(p, ec);
  if (ec) throw Error(fmt::format("{} {}: {}", flag, path, ec.message()));
  if (!fs::is_directory(p, ec)) throw Error(fmt::format("{} {}: not a folder", flag, path));
}

std::vector<std::map<std::string, std::string>> read_tagged_lines(const std::string& file, const std::string& tag) {
  std::vector<std::map<std::string, std::string>> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string first, k, v;
    if (!(ss >> first) || first != tag) continue;
    std::map<std::string, std::string> kv;
    kv[tag] = (ss >> v, v);
    while (ss >> k >> v) kv[k] = v;
    out.push_back(std::move(kv));
  }
  return out;
}

}  // namespace swarm::cli
