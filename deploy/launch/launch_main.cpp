// `swarm launch MANIFEST`: starts the sim bridge and one process per agent (and a recorder
// when asked), runs the manifest's matches, prints a result table, keeps each process's
// log in a run folder, and stops every process it started: at the end, on Ctrl-C, and when
// a child dies unexpectedly (reported). Children die with it (PR_SET_PDEATHSIG).
// `swarm launch --host NAME FLEET` runs the share of one host of a LAN fleet (fleet.hpp):
// its processes get the host's generated network profile (run folder, network.yaml).
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "swarm/launch/fleet.hpp"
#include "swarm/launch/manifest.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Child {
  std::string name;
  pid_t pid = 0;
  fs::path log;
  bool essential = false;  // the bridge: when it ends, the run ends
  bool running = true;
  int status = 0;
};

pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  pid_t pid = fork();
  if (pid < 0) throw swarm::Error("fork failed");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // no orphans, even if launch is killed
    int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// SIGTERM to every child whose name passes `which`; SIGKILL to those still there after 3 s.
template <class Which>
void stop(std::vector<Child>& children, Which which) {
  for (auto& c : children)
    if (c.running && which(c)) kill(c.pid, SIGTERM);
  auto deadline = std::chrono::steady_clock::now() + 3s;
  for (;;) {
    bool any = false;
    for (auto& c : children) {
      if (!c.running || !which(c)) continue;
      if (waitpid(c.pid, &c.status, WNOHANG) == c.pid) {
        c.running = false;
      } else {
        any = true;
      }
    }
    if (!any) return;
    if (std::chrono::steady_clock::now() > deadline) {
      for (auto& c : children)
        if (c.running && which(c)) {
          spdlog::warn("launch: {} (pid {}) did not stop on SIGTERM; killing it", c.name, c.pid);
          kill(c.pid, SIGKILL);
          waitpid(c.pid, &c.status, 0);
          c.running = false;
        }
      return;
    }
    std::this_thread::sleep_for(20ms);
  }
}

// The recorder last, so that it gets what the others write as they stop.
void stop_all(std::vector<Child>& children) {
  stop(children, [](const Child& c) { return c.name != "record"; });
  stop(children, [](const Child&) { return true; });
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return "unknown status";
}

// "key value key value ..." lines that start with `tag`.
std::vector<std::map<std::string, std::string>> read_lines(const fs::path& log, const std::string& tag) {
  std::vector<std::map<std::string, std::string>> out;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string first;
    ss >> first;
    if (first != tag) continue;
    std::map<std::string, std::string> kv;
    std::string k, v;
    kv[tag] = (ss >> v, v);
    while (ss >> k >> v) kv[k] = v;
    out.push_back(kv);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run the matches of a manifest: the sim bridge and one process per agent on DDS; print the results. "
               "With --host, run what one host of a fleet file runs (a LAN deployment).",
               "swarm launch"};
  std::string manifest_path, run_dir, log_level = "info", host_name;
  int matches = 0, domain = 0, team_size = 0, max_steps = 0;
  std::string scenario;
  double period_s = 0;
  std::int64_t seed = -1;
  bool record = false, keep_going = false, realtime = false, dry_run = false;
  double speed = 0;
  double timeout_s = 1800;
  app.add_option("manifest", manifest_path, "manifest file (deploy/manifests/*.yaml), or with --host a fleet file "
                                            "(deploy/fleets/*.yaml)")->required();
  app.add_option("--host", host_name, "run only what this host of the fleet file runs, on its interface, "
                                      "with the fleet's discovery, domain and security");
  app.add_flag("--dry-run", dry_run, "print the network profile and the commands, start nothing");
  app.add_option("--matches", matches, "matches to play (overrides the manifest)");
  app.add_option("--team-size", team_size, "vehicles per team (overrides the manifest)");
  app.add_option("--scenario", scenario, "scenario file (overrides the manifest)");
  app.add_option("--max-steps", max_steps, "time limit of a match in steps (overrides the scenario)");
  app.add_option("--decision-period", period_s, "seconds between decisions (overrides the manifest)");
  app.add_option("--seed", seed, "seed of the first match (overrides the manifest)");
  app.add_option("--run-dir", run_dir, "folder for the logs (default: runs/<name>-<UTC time>)");
  app.add_option("--domain", domain, "DDS domain id (overrides the fleet's)")->capture_default_str();
  app.add_flag("--realtime", realtime, "real time instead of lockstep (overrides the manifest)");
  app.add_option("--speed", speed, "real time: sim seconds per wall second (overrides the manifest)");
  app.add_flag("--record", record, "record every topic into the run folder (swarm record -a)");
  app.add_flag("--keep-going", keep_going, "an agent that dies is reported, and the matches go on (its vehicle brakes)");
  app.add_option("--timeout", timeout_s, "stop everything after this many seconds")->capture_default_str();
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    std::optional<swarm::launch::Fleet> fleet;
    const swarm::launch::FleetHost* host = nullptr;
    if (!host_name.empty()) {
      fleet = swarm::launch::load_fleet(manifest_path);
      host = fleet->host(host_name);
      if (!host) {
        std::string names;
        for (const auto& h : fleet->hosts) names += (names.empty() ? "" : ", ") + h.name;
        throw swarm::Error(fmt::format("--host {}: no such host in {} (hosts: {})", host_name, manifest_path, names));
      }
      manifest_path = fleet->manifest;
    }
    auto m = swarm::launch::load_manifest(manifest_path);
    if (matches > 0) m.matches = matches;
    if (team_size > 0) m.team_size = team_size;
    if (!scenario.empty()) m.scenario = scenario;
    if (period_s > 0) m.decision_period_s = period_s;
    if (seed >= 0) m.seed = static_cast<std::uint64_t>(seed);
    if (record) m.record = true;
    if (realtime) m.lockstep = false;
    if (speed > 0) m.speed = speed;
    if (fleet) {
      m.backend = fleet->backend;
      if (!app.count("--domain")) domain = fleet->domain_id;
      for (const auto& p : host->processes)
        if (p.kind == swarm::launch::FleetProcess::Kind::agent && p.id > 2 * m.team_size)
          throw swarm::Error(fmt::format("{}: host {} runs agent {}, but manifest {} has {} vehicles", fleet->source,
                                         host->name, p.id, manifest_path, 2 * m.team_size));
      m.name = fleet->name + "-" + host->name;
    }
    std::error_code ec;
    fs::path bin = fs::read_symlink("/proc/self/exe", ec).parent_path();
    if (run_dir.empty()) {
      char stamp[32];
      std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
      run_dir = "runs/" + m.name + "-" + stamp;
    }
    std::vector<std::string> common{"--backend", m.backend, "--domain", std::to_string(domain), "--scenario", m.scenario,
                                    "--team-size", std::to_string(m.team_size), "--log-level", log_level};
    if (max_steps > 0) common.insert(common.end(), {"--max-steps", std::to_string(max_steps)});
    std::vector<std::string> net;  // the DDS flags of every child (record takes no scenario)
    std::string profile_text;
    if (fleet) {
      profile_text = swarm::launch::profile_yaml(swarm::launch::host_profile(*fleet, *host));
      net = {"--network", (fs::path(run_dir) / "network.yaml").string()};
      common.insert(common.end(), net.begin(), net.end());
    }
    if (!dry_run) {
      fs::create_directories(run_dir, ec);
      if (ec) throw swarm::Error(fmt::format("--run-dir {}: {}", run_dir, ec.message()));
      if (fleet) std::ofstream(fs::path(run_dir) / "network.yaml") << profile_text;
    } else if (fleet) {
      std::printf("# %s\n%s", net[1].c_str(), profile_text.c_str());
    }
    // A secure fleet: each process gets its own participant folder of `swarm security init`.
    auto secure = [&](std::vector<std::string>& args, const std::string& participant) {
      if (fleet && !fleet->security.empty())
        args.insert(args.end(), {"--security", (fs::path(fleet->security) / participant).string()});
    };
    // What runs here: everything (a manifest), or the host's share of the fleet.
    auto runs_here = [&](swarm::launch::FleetProcess::Kind k, int id, const std::string& team = "") {
      if (!fleet) return true;
      for (const auto& p : host->processes)
        if (p.kind == k && (k != swarm::launch::FleetProcess::Kind::agent || p.id == id) &&
            (k != swarm::launch::FleetProcess::Kind::center || p.team == team))
          return true;
      return false;
    };
    std::vector<Child> children;
    auto launch = [&](const std::string& name, std::vector<std::string> args, bool essential) {
      fs::path log = fs::path(run_dir) / (name + ".log");
      args.insert(args.begin(), (bin / ("swarm-" + args[0])).string());
      args.erase(args.begin() + 1);
      if (dry_run) {
        std::string line;
        for (const auto& a : args) line += (line.empty() ? "" : " ") + a;
        std::printf("%s\n", line.c_str());
        return;
      }
      pid_t pid = start(args, log);
      children.push_back({name, pid, log, essential});
      std::ofstream(fs::path(run_dir) / "pids.txt", std::ios::app) << name << " " << pid << "\n";
      spdlog::debug("launch: {} is pid {}", name, pid);
    };
    // Not yet in a fleet file: no host, partition or security identity for it.
    if (fleet && m.perception)
      throw swarm::Error(fmt::format("{}: manifest {} runs the perception process, which a fleet file cannot place yet",
                                     fleet->source, manifest_path));
    // A fleet places each command center on a host ('center red' in its run list): one for
    // every team the manifest gives a model, and none for a team without one.
    if (fleet)
      for (const auto* t : {&m.red, &m.blue}) {
        std::string team = t == &m.red ? "red" : "blue";
        const auto* where = swarm::launch::center_host(*fleet, team);
        if (!t->model.empty() && !where)
          throw swarm::Error(fmt::format("{}: manifest {} gives team {} a model (P from a command center), but no host "
                                         "runs 'center {}'", fleet->source, manifest_path, team, team));
        if (t->model.empty() && where)
          throw swarm::Error(fmt::format("{}: host {} runs 'center {}', but manifest {} gives team {} no model (decider {})",
                                         fleet->source, where->name, team, manifest_path, team, t->decider));
      }
    // A fleet with a discovery server: its host starts it before anything else.
    if (fleet && fleet->discovery == swarm::launch::Fleet::Discovery::server && fleet->server_host == host->name) {
      std::vector<std::string> args{"discovery-server", "--backend", m.backend, "--domain", std::to_string(domain),
                                    "--log-level", log_level};
      args.insert(args.end(), net.begin(), net.end());  // never secure: the fleet reader refuses that
      launch("discovery-server", args, false);
    }
    // Each pfsm-drl team with a model gets its command center, started first.
    for (const auto* t : {&m.red, &m.blue}) {
      std::string team = t == &m.red ? "red" : "blue";
      if (t->model.empty() || !runs_here(swarm::launch::FleetProcess::Kind::center, 0, team)) continue;
      std::vector<std::string> args{"center", "--team", team, "--model", t->model, "--backend", m.backend, "--domain",
                                    std::to_string(domain), "--log-level", log_level};
      if (fleet) {
        args.insert(args.end(), {"--partition", team == "red" ? fleet->red_partition : fleet->blue_partition});
        args.insert(args.end(), net.begin(), net.end());
      }
      secure(args, "center-" + team);
      launch("center-" + team, args, false);
    }
    for (int i = 1; i <= 2 * m.team_size; ++i) {
      if (!runs_here(swarm::launch::FleetProcess::Kind::agent, i)) continue;
      bool red = i <= m.team_size;
      const auto& t = red ? m.red : m.blue;
      std::vector<std::string> args{"agent", "--id", std::to_string(i), "--team", red ? "red" : "blue", "--decider",
                                    t.decider, "--decision-period", fmt::format("{}", m.decision_period_s)};
      if (!t.policy.empty()) args.insert(args.end(), {"--policy", t.policy});
      if (fleet) args.insert(args.end(), {"--partition", red ? fleet->red_partition : fleet->blue_partition});
      if (!t.model.empty()) args.insert(args.end(), {"--wait-center", "20"});
      args.insert(args.end(), common.begin(), common.end());
      secure(args, fmt::format("agent-{}", i));
      launch(fmt::format("agent-{:02d}", i), args, false);
    }
    if (fleet ? runs_here(swarm::launch::FleetProcess::Kind::record, 0) : m.record) {  // a fleet names its recorder's host
      std::vector<std::string> args{"record", "-a", "-o", (fs::path(run_dir) / "match.mcap").string(), "--backend",
                                    m.backend, "--domain", std::to_string(domain)};
      args.insert(args.end(), net.begin(), net.end());
      secure(args, "record");
      launch("record", args, false);
    }
    if (fleet && runs_here(swarm::launch::FleetProcess::Kind::monitor, 0)) {
      std::vector<std::string> args{"alive", "--period", "1", "--red-partition", fleet->red_partition, "--blue-partition",
                                    fleet->blue_partition, "--backend", m.backend, "--domain", std::to_string(domain)};
      args.insert(args.end(), net.begin(), net.end());
      secure(args, "monitor");
      launch("alive", args, false);
    }
    if (m.perception) {
      std::vector<std::string> args{"perception", "--camera", "topic"};
      args.insert(args.end(), common.begin(), common.end());
      launch("perception", args, false);
    }
    bool bridge_here = runs_here(swarm::launch::FleetProcess::Kind::bridge, 0);
    if (bridge_here) {
      std::vector<std::string> bridge{"bridge", "--matches", std::to_string(m.matches), "--seed", std::to_string(m.seed),
                                      "--decision-period", fmt::format("{}", m.decision_period_s)};
      if (m.lockstep) bridge.push_back("--lockstep");
      else bridge.insert(bridge.end(), {"--speed", fmt::format("{}", m.speed), "--start-together"});
      // On a LAN the hosts boot when they boot: the first tick waits longer for them.
      if (fleet)
        bridge.insert(bridge.end(), {"--red-partition", fleet->red_partition, "--blue-partition", fleet->blue_partition,
                                     "--start-timeout", "30"});
      bridge.insert(bridge.end(), common.begin(), common.end());
      secure(bridge, "bridge");
      launch("bridge", bridge, true);
    }
    if (dry_run) return swarm::cli::kExitOk;
    if (children.empty()) throw swarm::Error(fmt::format("host {} runs nothing in {}", host_name, fleet->source));
    spdlog::info("launch {}: {} process(es) ({} vs {}), {} match(es) from seed {} on {} domain {}; logs in {}", m.name,
                 children.size(), m.red.decider, m.blue.decider, m.matches, m.seed, m.backend, domain, run_dir);

    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
    int rc = swarm::cli::kExitOk;
    bool done = false;
    while (!done) {
      if (swarm::cli::g_stop) {
        spdlog::warn("launch: interrupted; stopping every process");
        rc = swarm::cli::kExitFailed;
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        spdlog::error("launch: {} s timeout; stopping every process", timeout_s);
        rc = swarm::cli::kExitFailed;
        break;
      }
      for (auto& c : children) {
        if (!c.running || waitpid(c.pid, &c.status, WNOHANG) != c.pid) continue;
        c.running = false;
        if (c.essential) {
          done = true;
          if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
            spdlog::error("launch: the bridge ended with {} (see {})", describe_exit(c.status), c.log.string());
            rc = swarm::cli::kExitFailed;
          }
        } else {
          spdlog::error("launch: {} (pid {}) died unexpectedly: {} (see {})", c.name, c.pid, describe_exit(c.status),
                        c.log.string());
          if (!keep_going) {
            rc = swarm::cli::kExitFailed;
            done = true;
          }
        }
      }
      std::this_thread::sleep_for(50ms);
    }
    stop_all(children);
    if (!bridge_here) {  // a host without the bridge: its processes ran until stopped
      for (const auto& c : children)
        std::printf("%s: %s\n", c.name.c_str(), describe_exit(c.status).c_str());
      std::printf("\nlogs: %s\n", run_dir.c_str());
      return rc;
    }

    // The result table: the bridge's match lines, the agents' figures lines.
    auto results = read_lines(fs::path(run_dir) / "bridge.log", "match");
    std::map<std::pair<std::string, std::string>, std::vector<std::map<std::string, std::string>>> figures;
    for (const auto& c : children)
      for (auto& f : read_lines(c.log, "figures")) figures[{f["figures"], f["team"]}].push_back(f);
    // "-" where no agent of that team ran here (a fleet host without agents).
    auto mean = [&](const std::string& match, const std::string& team, const std::string& key, double scale = 1) {
      const auto& v = figures[{match, team}];
      double sum = 0;
      for (const auto& f : v) sum += std::stod(f.at(key));
      return v.empty() ? std::string("-") : fmt::format("{:.1f}", scale * sum / static_cast<double>(v.size()));
    };
    std::printf("\n%s: red %s vs blue %s, %d v %d, %s\n\n", m.name.c_str(), m.red.decider.c_str(), m.blue.decider.c_str(),
                m.team_size, m.team_size, m.lockstep ? "lockstep" : "real time");
    std::printf("%-5s %-16s %7s %9s %9s %8s %8s %11s %11s %9s %9s %9s %9s\n", "match", "result", "sim s", "red left",
                "blue left", "red shot", "blue shot", "red sw/min", "blue sw/min", "red osc", "blue osc", "red dead%",
                "blue dead%");
    for (auto& r : results) {
      const auto& id = r["match"];
      std::printf("%-5s %-16s %7s %9s %9s %8s %8s %11s %11s %9s %9s %9s %9s\n", id.c_str(), r["outcome"].c_str(),
                  r["sim_s"].c_str(), r["red_alive"].c_str(), r["blue_alive"].c_str(), r["red_shots"].c_str(),
                  r["blue_shots"].c_str(), mean(id, "red", "switches_per_min").c_str(),
                  mean(id, "blue", "switches_per_min").c_str(), mean(id, "red", "oscillations").c_str(),
                  mean(id, "blue", "oscillations").c_str(), mean(id, "red", "deadlock", 100).c_str(),
                  mean(id, "blue", "deadlock", 100).c_str());
    }
    if (results.empty()) {
      std::printf("(no match finished)\n");
      if (rc == swarm::cli::kExitOk) rc = swarm::cli::kExitFailed;
    }
    std::printf("\nlogs: %s\n", run_dir.c_str());
    return rc;
  });
}
