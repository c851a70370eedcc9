// `swarm launch MANIFEST`: starts the sim bridge and one process per agent (and a recorder
// when asked), runs the manifest's matches, prints a result table, keeps each process's
// log in a run folder, and stops every process it started: at the end, on Ctrl-C, and when
// a child dies unexpectedly (reported). Children die with it (PR_SET_PDEATHSIG).
// `swarm launch --host NAME FLEET` runs the share of one host of a LAN fleet (fleet.hpp):
// its processes get the host's generated network profile (run folder, network.yaml).
// What runs is the plan (swarm/launch/plan.hpp), which --dry-run prints; supervisor.hpp
// runs it, report.hpp prints the outcome; --results FILE writes it as JSON
// (swarm/launch/results.hpp).
#include <spdlog/spdlog.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>

#include "report.hpp"
#include "supervisor.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/core/error.hpp"
#include "swarm/launch/fleet.hpp"
#include "swarm/launch/manifest.hpp"
#include "swarm/launch/plan.hpp"
#include "swarm/launch/results.hpp"

namespace {

namespace fs = std::filesystem;
namespace launch = swarm::launch;

const launch::FleetHost& find_host(const launch::Fleet& fleet, const std::string& name) {
  if (const auto* h = fleet.host(name)) return *h;
  std::string names;
  for (const auto& h : fleet.hosts) names += (names.empty() ? "" : ", ") + h.name;
  throw swarm::Error(fmt::format("--host {}: no such host in {} (hosts: {})", name, fleet.source, names));
}

// runs/NAME-<UTC time>
std::string default_run_dir(const std::string& name) {
  char stamp[32];
  std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  return "runs/" + name + "-" + stamp;
}

// --dry-run: the files the launcher would write, then each process's command line.
void print_plan(const launch::Plan& plan) {
  for (const auto& f : plan.files) std::printf("# %s\n%s", f.path.c_str(), f.text.c_str());
  for (const auto& p : plan.processes) std::printf("%s\n", launch::command_line(p).c_str());
}

// What the children would refuse at their start, refused here first with the reason: the
// scenario (with the team size and step limit of the run, by the children's own code) and
// every model and policy file this host's processes read.
void preflight(const launch::Plan& plan, int max_steps) {
  bool scenario = false;
  for (const auto& p : plan.processes)
    for (std::size_t i = 0; i + 1 < p.argv.size(); ++i) {
      const auto& flag = p.argv[i];
      if (flag == "--scenario") scenario = true;
      if ((flag == "--model" || flag == "--policy") && !fs::is_regular_file(p.argv[i + 1]))
        throw swarm::Error(fmt::format("{} of {}: {}: no such file (manifest {})", flag, p.name, p.argv[i + 1],
                                       plan.manifest.name));
    }
  if (scenario) swarm::cli::ScenarioFlags{plan.manifest.scenario, plan.manifest.team_size, max_steps}.load();
}

// --results FILE: refused before anything starts when its folder does not exist.
void check_results_path(const std::string& path) {
  if (path.empty()) return;
  const auto parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw swarm::Error(fmt::format("--results {}: folder {} does not exist", path, parent.string()));
  if (fs::is_directory(path, ec)) throw swarm::Error(fmt::format("--results {}: is a folder; give a file name", path));
}

// Runs the plan in `run_dir`: writes its files, starts, watches and stops its processes, prints
// the results (and writes them to `results_path` as JSON when given). Returns the exit code.
int run_plan(const launch::Plan& plan, const std::string& run_dir, const launch::WatchOptions& watch,
             const std::string& results_path) {
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec) throw swarm::Error(fmt::format("--run-dir {}: {}", run_dir, ec.message()));
  for (const auto& f : plan.files) std::ofstream(f.path) << f.text;
  const auto& m = plan.manifest;
  auto children = launch::start_all(plan.processes, (fs::path(run_dir) / "pids.txt").string());
  spdlog::info("launch {}: {} process(es) ({} vs {}), {} match(es) from seed {} on {} domain {}; logs in {}", m.name,
               children.size(), m.red.decider, m.blue.decider, m.matches, m.seed, m.backend, plan.domain, run_dir);
  if (!plan.view_url.empty())
    spdlog::info("launch: watch it at {} (in Foxglove: the same address as a Foxglove WebSocket connection)",
                 plan.view_url);
  int rc = launch::supervise(children, watch, swarm::cli::g_stop);
  launch::stop_all(children);
  if (!plan.has_bridge) {
    launch::print_exits(children, run_dir);
    return rc;
  }
  const auto results = launch::gather_run(plan.manifest, children, run_dir);
  for (const auto& why : results.skipped) spdlog::warn("results: line left out: {}", why);
  if (!results_path.empty()) launch::write_results(results_path, results);
  if (!launch::print_results(results, run_dir) && rc == swarm::cli::kExitOk) rc = swarm::cli::kExitFailed;
  for (const auto& why : results.unfinished) spdlog::error("launch: {}", why);
  for (const auto& why : results.foreign) {
    spdlog::error("launch: {}", why);
    rc = swarm::cli::kExitFailed;
  }
  for (const auto& why : launch::stalled_matches(results)) {
    spdlog::error("launch: {}", why);
    rc = swarm::cli::kExitFailed;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run the matches of a manifest: the sim bridge and one process per agent on DDS; print the results. "
               "With --host, run what one host of a fleet file runs (a LAN deployment).",
               "swarm launch"};
  std::string manifest_path, run_dir, host_name, results_path;
  int domain = 0;
  bool dry_run = false;
  launch::Overrides overrides;
  launch::PlanOptions plan_options;
  launch::WatchOptions watch;
  app.add_option("manifest", manifest_path, "manifest file (manifests/*.yaml), or with --host a fleet file "
                                            "(fleets/*.yaml)")->required()->transform(swarm::cli::data_file());
  app.add_option("--host", host_name, "run only what this host of the fleet file runs, on its interface, "
                                      "with the fleet's discovery, domain and security");
  app.add_flag("--dry-run", dry_run,
               "print the plan: the network profile and each command line (with its environment); start nothing");
  app.add_option("--matches", overrides.matches, "matches to play (overrides the manifest)")
      ->check(swarm::cli::in_range(swarm::limits::kMatches));
  app.add_option("--team-size", overrides.team_size, "vehicles per team (overrides the manifest)")
      ->check(swarm::cli::in_range(swarm::limits::kTeamSize));
  app.add_option("--scenario", overrides.scenario, "scenario file (overrides the manifest)")->transform(swarm::cli::data_file());
  app.add_option("--max-steps", plan_options.max_steps, "time limit of a match in steps (overrides the scenario)")
      ->check(swarm::cli::in_range(swarm::limits::kMaxSteps));
  app.add_option("--decision-period", overrides.decision_period_s, "seconds between decisions (overrides the manifest)")
      ->check(swarm::cli::in_range(swarm::limits::kDecisionPeriodS));
  app.add_option("--seed", overrides.seed, "seed of the first match (overrides the manifest)")
      ->check(swarm::cli::in_range(swarm::limits::kSeed));
  app.add_option("--run-dir", run_dir, "folder for the logs (default: runs/<name>-<UTC time>)");
  app.add_option("--results", results_path, "also write the results as JSON to this file: per match outcome, length, "
                                            "survivors, shots and every agent's figures (the format: "
                                            "deploy/launch/include/swarm/launch/results.hpp)");
  app.add_option("--domain", domain, "DDS domain id (overrides the fleet's)")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDomainId));
  app.add_flag("--realtime", overrides.realtime, "real time instead of lockstep (overrides the manifest)");
  app.add_option("--network", overrides.network,
                 "one host: every process's network profile, loopback or shm (overrides the manifest; a fleet "
                 "host uses its fleet's)")
      ->check(CLI::IsMember({"loopback", "shm"}));
  app.add_option("--speed", overrides.speed, "real time: sim seconds per wall second (overrides the manifest)")
      ->check(swarm::cli::in_range(swarm::limits::kSpeed));
  app.add_flag("--team-relay", overrides.team_relay,
               "one host: the team relay (swarm relay) gathers each team's agent states, n datagrams a decision "
               "instead of n(n-1) (for large teams; overrides the manifest)");
  app.add_flag("--record", overrides.record, "record every topic into the run folder (swarm record -a)");
  bool view = false;
  app.add_flag("--view", view, "watch live: swarm view beside the match, http://127.0.0.1:8765/ (docs/view.md)");
  app.add_option("--view-port", overrides.view_port, "the port of --view (implies --view)")
      ->check(swarm::cli::in_range(swarm::Range<int>{1, 65535}));
  app.add_flag("--keep-going", watch.keep_going, "an agent that dies is reported, and the matches go on (its vehicle brakes)");
  app.add_option("--timeout", watch.timeout_s, "stop everything after this many seconds")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  swarm::cli::add_log_flag(app, plan_options.log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(plan_options.log_level);
    std::optional<launch::Fleet> fleet;
    const launch::FleetHost* host = nullptr;
    if (!host_name.empty()) {
      fleet = launch::load_fleet(manifest_path);
      host = &find_host(*fleet, host_name);
      manifest_path = fleet->manifest;
    }
    auto manifest = launch::load_manifest(manifest_path);
    if (view && overrides.view_port == 0) overrides.view_port = 8765;
    launch::apply_overrides(manifest, overrides);
    if (run_dir.empty()) run_dir = default_run_dir(launch::run_name(manifest, fleet ? &*fleet : nullptr, host));
    std::error_code ec;
    plan_options.run_dir = run_dir;
    plan_options.bin_dir = fs::read_symlink("/proc/self/exe", ec).parent_path().string();
    if (app.count("--domain")) plan_options.domain = domain;
    auto plan = launch::make_plan(manifest, fleet ? &*fleet : nullptr, host, plan_options);
    if (dry_run) {
      print_plan(plan);
      return swarm::cli::kExitOk;
    }
    if (plan.processes.empty()) throw swarm::Error(fmt::format("host {} runs nothing in {}", host_name, fleet->source));
    check_results_path(results_path);
    preflight(plan, plan_options.max_steps);
    // (Measured at 50v50 in real time: 36-1,410 of 19,900 commands late without the relay, 0 with it.)
    if (!fleet && !plan.manifest.team_relay && plan.manifest.team_size >= 25)
      spdlog::info("launch: {} agents a team on one host: each state goes to each teammate as a datagram of its own; "
                   "team_relay: true (or --team-relay) gathers them (README, 50v50)",
                   plan.manifest.team_size);
    return run_plan(plan, run_dir, watch, results_path);
  });
}
