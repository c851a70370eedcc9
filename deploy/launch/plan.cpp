#include "swarm/launch/plan.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::launch {
namespace {

namespace fs = std::filesystem;
using Kind = FleetProcess::Kind;
using Args = std::vector<std::string>;

const char* team_name(const Manifest& m, const TeamEntry* t) { return t == &m.red ? "red" : "blue"; }

// The log's name: perception (a fixed camera) or perception-0N (vehicle N's onboard camera).
std::string perception_name(int vehicle) { return vehicle ? fmt::format("perception-{:02}", vehicle) : "perception"; }

// What a fleet host asks of the manifest: agents it has, a process a fleet can place, a
// command center exactly for each team with a model. `manifest_path` names it in messages.
void check_fleet(const Manifest& m, const Fleet& f, const FleetHost& h) {
  for (const auto& p : h.processes)
    if (p.kind == Kind::agent && p.id > 2 * m.team_size)
      throw Error(fmt::format("{}: host {} runs agent {}, but manifest {} has {} vehicles", f.source, h.name, p.id,
                              f.manifest, 2 * m.team_size));
  // Each onboard camera's perception the manifest asks for is placed ('perception topic vehicle=N'), and no other.
  for (int v : m.onboard_perception)
    if (!onboard_perception_host(f, v))
      throw Error(fmt::format("{}: manifest {} runs perception on vehicle {}'s onboard camera: place it on a host "
                              "('perception topic vehicle={}' in its run list)",
                              f.source, f.manifest, v, v));
  for (const auto& host : f.hosts)
    for (const auto& p : host.processes)
      if (p.kind == Kind::perception && p.vehicle > 0 &&
          std::find(m.onboard_perception.begin(), m.onboard_perception.end(), p.vehicle) == m.onboard_perception.end())
        throw Error(fmt::format("{}: host {} runs perception on vehicle {}'s onboard camera, but manifest {} does not "
                                "list it in onboard_perception",
                                f.source, host.name, p.vehicle, f.manifest));
  // The manifest's perception process is placed by the fleet ('perception topic' on a host).
  if (m.perception && !perception_host(f))
    throw Error(fmt::format("{}: manifest {} runs the perception process: place it on a host ('perception topic' "
                            "in its run list, the bridge's synthetic camera; or a camera device, video or folder)",
                            f.source, f.manifest));
  // A fleet places each command center on a host ('center red' in its run list): one for
  // every team the manifest gives a model, and none for a team without one.
  for (const auto* t : {&m.red, &m.blue}) {
    std::string team = team_name(m, t);
    const auto* where = center_host(f, team);
    if (!t->model.empty() && !where)
      throw Error(fmt::format("{}: manifest {} gives team {} a model (P from a command center), but no host "
                              "runs 'center {}'", f.source, f.manifest, team, team));
    if (t->model.empty() && where)
      throw Error(fmt::format("{}: host {} runs 'center {}', but manifest {} gives team {} no model (decider {})",
                              f.source, where->name, team, f.manifest, team, t->decider));
  }
}

// Builds the plan's processes, one function per kind, in start order.
class Builder {
 public:
  Builder(Plan& plan, const Fleet* fleet, const FleetHost* host, const PlanOptions& o)
      : plan_(plan), m_(plan.manifest), fleet_(fleet), host_(host), o_(o) {
    common_ = {"--backend", m_.backend, "--domain", domain(), "--scenario", m_.scenario,
               "--team-size", std::to_string(m_.team_size), "--log-level", o.log_level};
    if (o.max_steps > 0) common_.insert(common_.end(), {"--max-steps", std::to_string(o.max_steps)});
    if (fleet_) {
      auto profile = (fs::path(o.run_dir) / "network.yaml").string();
      plan_.files.push_back({profile, profile_yaml(host_profile(*fleet_, *host_))});
      net_ = {"--network", profile};
      common_.insert(common_.end(), net_.begin(), net_.end());
    } else if (m_.network != "loopback") {
      net_ = {"--network", m_.network};
      common_.insert(common_.end(), net_.begin(), net_.end());
    }
  }

  // A fleet with a discovery server: its host starts it before anything else.
  void discovery_server() {
    if (!fleet_ || fleet_->discovery != Fleet::Discovery::server || fleet_->server_host != host_->name) return;
    Args args{"discovery-server", "--backend", m_.backend, "--domain", domain(), "--log-level", o_.log_level};
    add("discovery-server", with(args, net_), false);  // never secure: the fleet reader refuses that
  }

  // Each pfsm-drl team with a model gets its command center, before its agents.
  void centers() {
    for (const auto* t : {&m_.red, &m_.blue}) {
      std::string team = team_name(m_, t);
      if (t->model.empty() || !runs_here(Kind::center, 0, team)) continue;
      Args args{"center", "--team", team, "--model", t->model, "--backend", m_.backend, "--domain", domain(),
                "--log-level", o_.log_level};
      if (fleet_) args = with(args, {"--partition", partition(team == "red")});
      args = with(args, net_);
      add("center-" + team, secure(args, "center-" + team), false);
    }
  }

  // The team relay (a manifest's team_relay), before the agents that read it. Essential:
  // without it no agent hears its teammates, so the run ends when it does.
  void relay() {
    if (!m_.team_relay) return;
    add("relay", with({"relay", "--backend", m_.backend, "--domain", domain(), "--log-level", o_.log_level}, net_),
        true);
  }

  void agents() {
    for (int i = 1; i <= 2 * m_.team_size; ++i) {
      if (!runs_here(Kind::agent, i)) continue;
      bool red = i <= m_.team_size;
      const auto& t = red ? m_.red : m_.blue;
      Args args{"agent", "--id", std::to_string(i), "--team", red ? "red" : "blue", "--decider",
                t.plugin.empty() ? t.decider : t.decider + ":" + t.plugin, "--decision-period",
                fmt::format("{}", m_.decision_period_s)};
      if (!t.policy.empty()) args = with(args, {"--policy", t.policy});
      if (fleet_) args = with(args, {"--partition", partition(red)});
      if (!t.model.empty()) args = with(args, {"--wait-center", "20"});
      if (m_.team_relay) args.push_back("--team-relay");
      add(fmt::format("agent-{:02d}", i), secure(with(args, common_), fmt::format("agent-{}", i)), false);
    }
  }

  void recorder() {
    if (!(fleet_ ? runs_here(Kind::record) : m_.record)) return;  // a fleet names its recorder's host
    Args args{"record", "-a", "-o", (fs::path(o_.run_dir) / "match.mcap").string(), "--backend", m_.backend,
              "--domain", domain()};
    add("record", secure(with(args, net_), "record"), false);
  }

  // The live view: on a manifest's port, or where a fleet places it ("view [PORT]").
  void viewer() {
    int port = fleet_ ? 0 : m_.view_port;
    if (fleet_)
      for (const auto& p : host_->processes)
        if (p.kind == Kind::view) port = p.port;
    if (port <= 0) return;
    const std::string address = fleet_ ? host_->address : "127.0.0.1";
    Args args{"view", "--port", std::to_string(port), "--scenario", m_.scenario, "--backend", m_.backend, "--domain",
              domain(), "--log-level", o_.log_level};
    if (fleet_) args = with(args, {"--address", address, "--partition", fleet_->red_partition, fleet_->blue_partition});
    plan_.view_url = fmt::format("http://{}:{}/", address, port);
    add("view", secure(with(args, net_), "view"), false);
  }

  void monitor() {
    if (!fleet_ || !runs_here(Kind::monitor)) return;
    Args args{"alive", "--period", "1", "--red-partition", fleet_->red_partition, "--blue-partition",
              fleet_->blue_partition, "--backend", m_.backend, "--domain", domain()};
    add("alive", secure(with(args, net_), "monitor"), false);
  }

  // A manifest's on the bridge's synthetic camera; a fleet host's on its camera, config and calibration.
  void perception() {
    if (!fleet_) {
      if (m_.perception) add("perception", with({"perception", "--camera", "topic"}, common_), false);
      for (int v : m_.onboard_perception)
        add(perception_name(v), with({"perception", "--vehicle", std::to_string(v)}, common_), false);
      return;
    }
    for (const auto& p : host_->processes) {
      if (p.kind != Kind::perception) continue;
      Args args{"perception", "--camera", p.camera};
      if (!p.config.empty()) args = with(args, {"--config", p.config});
      if (!p.calibration.empty()) args = with(args, {"--calibration", p.calibration});
      if (p.vehicle > 0) args = with(args, {"--vehicle", std::to_string(p.vehicle)});
      const auto identity = p.vehicle ? fmt::format("perception-{}", p.vehicle) : std::string("perception");
      add(perception_name(p.vehicle), secure(with(args, common_), identity), false);
    }
  }

  // A training fleet: this host's rollout workers and learner (the lead has every rollout host's
  // worker; the others rendezvous at the lead's address). Their exit ends the host's run.
  void training() {
    if (!fleet_ || !fleet_->trains) return;
    const auto& t = fleet_->training;
    const Args dds = with({"--backend", m_.backend, "--domain", domain(), "--log-level", o_.log_level}, net_);
    int workers = 0, learners = 0;
    const FleetHost* lead = nullptr;
    for (const auto& h : fleet_->hosts)
      for (const auto& p : h.processes) {
        workers += p.kind == Kind::rollout;
        learners += p.kind == Kind::train;
        if (p.kind == Kind::train && p.rank == 0) lead = &h;
      }
    int n = 0;
    for (const auto& p : host_->processes) {
      if (p.kind == Kind::rollout) {
        const auto name = n++ ? fmt::format("rollout-{}", n) : std::string("rollout");
        add(name,
            secure(with({"rollout", "--config", t.config, "--name", host_->name + "/" + name, "--exit-with-learner"}, dds),
                   "rollout"),
            true);
      }
      if (p.kind != Kind::train) continue;
      Args args{"train", "--config", t.config};
      if (t.episodes > 0) args = with(args, {"--episodes", std::to_string(t.episodes)});
      if (p.rank == 0) {
        const auto checkpoint = fs::path(t.checkpoint).is_absolute() ? t.checkpoint
                                                                     : (fs::path(o_.run_dir) / t.checkpoint).string();
        args = with(args, {"-o", checkpoint});
        if (t.resume) args.push_back("--resume");
        if (workers > 0) args = with(args, {"--workers", std::to_string(workers)});
      } else {
        args = with(args, {"-o", (fs::path(o_.run_dir) / fmt::format("rank-{}.pt", p.rank)).string()});
      }
      if (learners > 1)
        args = with(args, {"--learners", std::to_string(learners), "--rank", std::to_string(p.rank), "--store",
                           fmt::format("{}:{}", lead->address, t.store_port), "--learner-interface",
                           host_->interface_name});
      // The other ranks have no DDS participant (they talk c10d with the lead).
      if (p.rank == 0) args = secure(with(args, dds), "train");
      else args = with(args, {"--log-level", o_.log_level});
      add(p.rank ? fmt::format("train-{}", p.rank) : std::string("train"), args, true);
    }
  }

  // Last: in lockstep it waits for every agent's first command, in real time it starts them together.
  void bridge() {
    plan_.has_bridge = runs_here(Kind::bridge);
    if (!plan_.has_bridge) return;
    Args args{"bridge", "--matches", std::to_string(m_.matches), "--seed", std::to_string(m_.seed),
              "--decision-period", fmt::format("{}", m_.decision_period_s)};
    if (m_.lockstep) args.push_back("--lockstep");
    else args = with(args, {"--speed", fmt::format("{}", m_.speed), "--start-together"});
    // On a LAN the hosts boot when they boot: the first tick waits longer for them.
    if (fleet_)
      args = with(args, {"--red-partition", fleet_->red_partition, "--blue-partition", fleet_->blue_partition,
                         "--start-timeout", "30"});
    add("bridge", secure(with(args, common_), "bridge"), true);
  }

 private:
  static Args with(Args args, const Args& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
  std::string domain() const { return std::to_string(plan_.domain); }
  const std::string& partition(bool red) const { return red ? fleet_->red_partition : fleet_->blue_partition; }

  // What runs here: everything (a manifest), or the host's share of the fleet.
  bool runs_here(Kind k, int id = 0, const std::string& team = "") const {
    if (!fleet_) return true;
    for (const auto& p : host_->processes)
      if (p.kind == k && (k != Kind::agent || p.id == id) && (k != Kind::center || p.team == team)) return true;
    return false;
  }
  // A secure fleet: each process gets its own participant folder of `swarm security init`.
  Args secure(Args args, const std::string& participant) const {
    if (fleet_ && !fleet_->security.empty())
      args = with(args, {"--security", (fs::path(fleet_->security) / participant).string()});
    return args;
  }
  // args[0] names the command: "agent" runs BIN/swarm-agent.
  void add(const std::string& name, Args args, bool essential) {
    args[0] = (fs::path(o_.bin_dir) / ("swarm-" + args[0])).string();
    auto log = (fs::path(o_.run_dir) / (name + ".log")).string();
    plan_.processes.push_back({name, std::move(args), {}, log, essential});
  }

  Plan& plan_;
  const Manifest& m_;
  const Fleet* fleet_;
  const FleetHost* host_;
  const PlanOptions& o_;
  Args common_;  // the flags of every process that runs a match: DDS, scenario, teams, log level
  Args net_;     // the DDS flags of every child (record takes no scenario)
};

}  // namespace

void apply_overrides(Manifest& m, const Overrides& o) {
  if (o.matches > 0) m.matches = o.matches;
  if (o.team_size > 0) m.team_size = o.team_size;
  if (!o.scenario.empty()) m.scenario = o.scenario;
  if (o.decision_period_s > 0) m.decision_period_s = o.decision_period_s;
  if (o.seed >= 0) m.seed = static_cast<std::uint64_t>(o.seed);
  if (o.record) m.record = true;
  if (o.view_port > 0) m.view_port = o.view_port;
  if (o.realtime) m.lockstep = false;
  if (o.speed > 0) m.speed = o.speed;
  if (!o.network.empty()) m.network = o.network;
  if (o.team_relay) m.team_relay = true;
}

std::string run_name(const Manifest& m, const Fleet* fleet, const FleetHost* host) {
  return fleet ? fleet->name + "-" + host->name : m.name;
}

Plan make_plan(const Manifest& m, const Fleet* fleet, const FleetHost* host, const PlanOptions& o) {
  if (fleet && !host) throw Error("make_plan: a fleet needs the host to plan for");
  if (fleet && m.network != "loopback")
    throw Error(fmt::format("{}: its manifest asks for network {}, which is for one host; a fleet's hosts use the "
                            "fleet's network",
                            fleet->source, m.network));
  if (fleet) check_fleet(m, *fleet, *host);
  // (A LAN has multicast: one datagram a state reaches every teammate without a relay.)
  if (fleet && m.team_relay)
    throw Error(fmt::format("{}: team_relay (the manifest's, or --team-relay) is for one host; a fleet's agents read "
                            "each other's states (multicast on a LAN)",
                            fleet->source));
  Plan plan;
  plan.manifest = m;
  plan.manifest.name = run_name(m, fleet, host);
  if (fleet) plan.manifest.backend = fleet->backend;
  plan.domain = o.domain ? *o.domain : fleet ? fleet->domain_id : 0;
  for (int v : plan.manifest.onboard_perception)
    if (v > 2 * plan.manifest.team_size)
      throw Error(fmt::format("manifest {}: onboard_perception lists vehicle {}, but a {}v{} match has vehicles 1 to {}",
                              m.name, v, plan.manifest.team_size, plan.manifest.team_size, 2 * plan.manifest.team_size));
  Builder b(plan, fleet, host, o);
  b.discovery_server();
  b.centers();
  b.relay();
  b.agents();
  b.recorder();
  b.viewer();
  b.monitor();
  b.perception();
  b.training();
  b.bridge();
  // Each process is a DDS participant; one host holds about 120 in a domain (the RTPS port
  // mapping; our Cyclone profile probes participant indices up to 127).
  constexpr std::size_t kMaxParticipantsPerHost = 120;
  if (plan.processes.size() > kMaxParticipantsPerHost)
    throw Error(fmt::format("team size {}: {} processes on {}, more than the {} DDS participants one host holds in "
                            "a domain; place the agents on several hosts (a fleet file) or play fewer",
                            plan.manifest.team_size, plan.processes.size(), host ? "host " + host->name : "this host",
                            kMaxParticipantsPerHost));
  return plan;
}

std::string command_line(const Process& p) {
  std::string line;
  for (const auto& [k, v] : p.env) line += (line.empty() ? "" : " ") + k + "=" + v;
  for (const auto& a : p.argv) line += (line.empty() ? "" : " ") + a;
  return line;
}

}  // namespace swarm::launch
