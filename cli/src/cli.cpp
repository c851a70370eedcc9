#include "swarm/cli/cli.hpp"

#include <sstream>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::cli {

std::atomic<bool> g_stop{false};

dds::ParticipantOptions DdsFlags::options(const std::string& participant_name) const {
  dds::ParticipantOptions o;
  o.backend = dds::parse_backend(backend);
  o.domain_id = domain;
  o.network = dds::load_profile(network, profile_dirs());
  o.name = participant_name;
  if (!security.empty()) o.security = dds::load_security(security);
  return o;
}

void add_dds_flags(CLI::App& app, DdsFlags& flags) {
  app.add_option("--backend", flags.backend, "DDS vendor: fast, cyclone or inproc")
      ->capture_default_str();
  app.add_option("--domain", flags.domain, fmt::format("DDS domain id (0..{})", dds::kMaxDomainId))
      ->capture_default_str();
  app.add_option("--network", flags.network,
                 "network profile: 'loopback' (127.0.0.1 only), a profile name from "
                 "deploy/profiles/, or a .yaml file")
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
  std::vector<std::string> dirs{"deploy/profiles"};
#ifdef SWARM_SOURCE_DIR
  dirs.push_back(std::string(SWARM_SOURCE_DIR) + "/deploy/profiles");
#endif
  return dirs;
}

std::string project_file(const std::string& relative) {
  if (std::ifstream(relative)) return relative;
#ifdef SWARM_SOURCE_DIR
  std::string in_tree = std::string(SWARM_SOURCE_DIR) + "/" + relative;
  if (std::ifstream(in_tree)) return in_tree;
#endif
  return relative;
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_stop = true; };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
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
  }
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
