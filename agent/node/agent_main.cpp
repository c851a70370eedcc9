// `swarm agent`: one vehicle's decision making as its own DDS participant. It answers every
// tick of the bridge's clock: pose (mocap while fresh, the camera pose when mocap goes
// stale), detections, teammates' states and help signals, and (pfsm-drl) its transition
// matrix in; velocity and fire commands, its state and team signals out.
#include <spdlog/spdlog.h>

#include <condition_variable>
#include <deque>
#include <map>
#include <set>
#include <mutex>
#include <optional>
#include <thread>
#include <cmath>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/agent/agent.hpp"
#include "swarm/agent/observation.hpp"
#include "swarm/agent/pose_fusion.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/agent.hpp"
#include "swarm/msg/command.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/msg/world.hpp"

namespace {

using namespace std::chrono_literals;
namespace ag = swarm::agent;
namespace msg = swarm::msg;

struct Inbox {
  std::mutex m;
  std::condition_variable cv;
  std::deque<msg::SimClock> ticks;
  std::optional<msg::VehiclePose> mocap, camera;
  std::optional<msg::Detections> detections;
  std::map<std::uint16_t, std::vector<swarm::agent::TeammateReport>> mates;  // the last two, by id
  std::set<std::uint16_t> dead;  // destroyed this match
  int shots = 0;  // this match's launched missiles (the referee's SHOT events)
  std::uint32_t events = 0;  // this match's combat events received
  std::optional<msg::TransitionMatrix> matrix;
  std::vector<std::uint16_t> killed;  // kills not yet taken out of the observation window
  bool destroyed = false;
  // The main thread waits for teammates' reports (lockstep only): only then does a report
  // wake it (else 2n wake-ups a tick in a team of n, for nothing).
  bool waiting_for_reports = false;
  std::uint32_t match_id = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One agent: the PFSM decision making of one vehicle, on DDS.", "swarm agent"};
  swarm::cli::DdsFlags dds;
  swarm::cli::ScenarioFlags scenario;
  std::string log_level = "info", team_name, decider_name = "fsm", policy_file, partition;
  int id = 0;
  double period_s = 0.2, run_s = 0, matrix_wait_ms = 50, center_wait_s = 0;
  ag::PoseFusionConfig fusion_config;
  app.add_option("--id", id, "vehicle id (1..N: red first, then blue)")->required();
  app.add_option("--team", team_name, "red or blue")->required();
  app.add_option("--decider", decider_name, "pfsm-drl, pfsm-rl, fsm or ifelse")->capture_default_str();
  app.add_option("--policy", policy_file, "pfsm-rl: the linear policy file (default: the rule template)");
  app.add_option("--decision-period", period_s, "seconds of sim time between decisions")->capture_default_str();
  app.add_option("--pose-timeout", fusion_config.mocap_timeout_s, "mocap older than this (sim s) falls back to the camera pose")
      ->capture_default_str();
  app.add_option("--camera-timeout", fusion_config.camera_timeout_s, "a camera pose older than this (sim s) is not used")
      ->capture_default_str();
  app.add_option("--fusion-blend", fusion_config.blend_s,
                 "after a pose source switch, the sources' offset fades out over this long (sim s)")
      ->capture_default_str();
  app.add_option("--matrix-wait", matrix_wait_ms,
                 "pfsm-drl: milliseconds to wait for the command center's P at a decision (then P^t; lockstep waits 300)")
      ->capture_default_str();
  app.add_option("--wait-center", center_wait_s, "pfsm-drl: seconds to wait at start for the team's command center")
      ->capture_default_str();
  app.add_option("--partition", partition, "DDS partition of the team's topics (default: the team's name)");
  app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C)");
  scenario.add(app);
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    auto s = scenario.load();
    if (team_name != "red" && team_name != "blue") throw swarm::Error("--team: expected red or blue, got '" + team_name + "'");
    msg::Team team = team_name == "red" ? msg::Team::red : msg::Team::blue;
    int first = team == msg::Team::red ? 1 : s.red.count + 1;
    int size = team == msg::Team::red ? s.red.count : s.blue.count;
    if (id < first || id >= first + size)
      throw swarm::Error(fmt::format("--id {}: team {} has ids {}..{} in scenario {}", id, team_name, first, first + size - 1, s.name));
    ag::AgentConfig config;
    config.decider = ag::parse_decider(decider_name);
    config.decision_period_s = period_s;
    // A served P answers one decision's observation: it is used for that decision only.
    auto external = std::make_shared<ag::ExternalMatrix>(0.5 * period_s);
    config.decider_config.external = external;
    if (!policy_file.empty()) config.decider_config.policy = ag::load_linear_policy(policy_file);

    auto p = swarm::dds::Participant::create(dds.options(fmt::format("swarm-agent-{}", id)));
    swarm::dds::EndpointOptions mine;
    mine.partition = partition.empty() ? team_name : partition;
    Inbox in;
    auto uid = static_cast<std::uint16_t>(id);
    auto on_pose = [&](bool camera) {
      return [&, camera](const msg::VehiclePose& pose, const swarm::dds::SampleInfo&) {
        if (pose.vehicle_id != uid) return;
        std::lock_guard lock(in.m);
        (camera ? in.camera : in.mocap) = pose;
        in.cv.notify_all();
      };
    };
    // Only this vehicle's poses and detections reach it: each vehicle's travel in a partition of
    // its own (TopicInfo::instance_partition), and a reader with `instance` joins only that one.
    swarm::dds::EndpointOptions own_pose, own_detections;
    msg::VehiclePose key_pose;
    key_pose.vehicle_id = uid;
    own_pose.instance = swarm::dds::instance_of(key_pose);
    msg::Detections key_det;
    key_det.observer_id = uid;
    own_detections.instance = swarm::dds::instance_of(key_det);
    auto mocap_r = p.reader<msg::VehiclePose>(swarm::dds::topic::kMocapPose, own_pose, on_pose(false));
    auto camera_r = p.reader<msg::VehiclePose>(swarm::dds::topic::kPerceptionPose, own_pose, on_pose(true));
    auto det_r = p.reader<msg::Detections>(swarm::dds::topic::kDetections, own_detections, [&](const msg::Detections& d, const swarm::dds::SampleInfo&) {
      if (d.observer_id != uid) return;
      std::lock_guard lock(in.m);
      in.detections = d;
      in.cv.notify_all();
    });
    // Keep a few states per teammate: the one of the last decision must not be replaced by
    // a newer one before the callback has seen it (keep-last 1 would do that). Agent states
    // travel in the team's partition: the other team's never reach this agent.
    swarm::dds::EndpointOptions history = mine;
    history.qos = swarm::dds::find_topic(swarm::dds::topic::kAgentState)->qos;
    history.qos->depth = 4;
    auto state_r = p.reader<msg::AgentState>(swarm::dds::topic::kAgentState, history, [&](const msg::AgentState& a, const swarm::dds::SampleInfo&) {
      if (a.team != team || a.vehicle_id == uid) return;
      std::lock_guard lock(in.m);
      auto& list = in.mates[a.vehicle_id];
      if (!a.alive) {
        list.clear();
        return;
      }
      list.push_back({a.vehicle_id, a.motion, a.state, a.has_target ? a.target_id : std::uint16_t{0}, a.tick});
      if (in.waiting_for_reports) in.cv.notify_all();
      if (list.size() > 2) list.erase(list.begin());
    });
    auto matrix_r = p.reader<msg::TransitionMatrix>(swarm::dds::topic::kTransition, mine, [&](const msg::TransitionMatrix& m, const swarm::dds::SampleInfo&) {
      if (m.vehicle_id != uid) return;
      std::lock_guard lock(in.m);
      in.matrix = m;
      in.cv.notify_all();
    });
    // Combat events are transient local: an agent that (re)starts mid-match gets the
    // referee's recent events before its first clock, and keeps them until that clock says
    // which match runs; then its shots (missiles left), kills and the lockstep count of
    // events are restored from them.
    auto apply = [&](const msg::CombatEvent& e) {
      ++in.events;
      if (e.kind == msg::CombatEventKind::kill && e.target_id == uid) in.destroyed = true;
      if (e.kind == msg::CombatEventKind::kill) {
        in.dead.insert(e.target_id);  // its reports stay, unused: a late one cannot revive it
        in.killed.push_back(e.target_id);
      }
      if (e.kind == msg::CombatEventKind::shot && e.shooter_id == uid) ++in.shots;
      in.cv.notify_all();
    };
    std::vector<msg::CombatEvent> early;  // events of a match whose clock has not come yet
    auto event_r = p.reader<msg::CombatEvent>(swarm::dds::topic::kCombatEvent, {}, [&](const msg::CombatEvent& e, const swarm::dds::SampleInfo&) {
      std::lock_guard lock(in.m);
      if (e.match_id == in.match_id) {
        apply(e);
      } else if (e.match_id > in.match_id) {
        early.push_back(e);
      }
    });
    auto clock_r = p.reader<msg::SimClock>(swarm::dds::topic::kSimClock, {}, [&](const msg::SimClock& c, const swarm::dds::SampleInfo&) {
      std::lock_guard lock(in.m);
      in.ticks.push_back(c);
      in.cv.notify_all();
    });
    // Everything the agent writes is in its team's partition (DDS Security's permissions
    // are per topic and partition: a team writes its own commands only).
    auto vel_w = p.writer<msg::VelocityCommand>(swarm::dds::topic::kVelocityCmd, mine);
    auto fire_w = p.writer<msg::FireCommand>(swarm::dds::topic::kFireCmd, mine);
    auto state_w = p.writer<msg::AgentState>(swarm::dds::topic::kAgentState, mine);
    auto obs_w = p.writer<msg::Observation>(swarm::dds::topic::kObservation, mine);
    // The network's input: this agent's recent steps, and each teammate's and each seen
    // enemy's (the same window the in-process runner keeps).
    ag::ObservationWindow window;
    std::uint32_t model_version = 0, served = 0, missed = 0, missed_run = 0;
    auto signal_w = p.writer<msg::TeamSignal>(swarm::dds::topic::kTeamSignal, mine);
    spdlog::info("agent {} ({}, {}): {}", id, team_name, decider_name, p.describe());
    // Every teammate reads and writes agent states: wait (bounded) until all have found
    // each other, so that the first tick is decided on the same reports as in process.
    const int others = size - 1;  // teammates (states are in the team's partition)
    if (!state_r.wait_matched(others, 10s) || !state_w.wait_matched(others, 10s))
      spdlog::warn("agent {}: not every teammate found after 10 s ({} writers, {} readers of agent states)", id,
                   state_r.matched(), state_w.matched());

    if (center_wait_s > 0 && config.decider == ag::DeciderKind::pfsm_drl) {
      auto wait = std::chrono::milliseconds(static_cast<long>(center_wait_s * 1000));
      if (!obs_w.wait_matched(1, wait) || !matrix_r.wait_matched(1, wait))
        spdlog::warn("agent {}: no command center for team {} after {} s: deciding on P^t until one serves", id, team_name,
                     center_wait_s);
      else
        spdlog::info("agent {}: command center found", id);
    }
    std::optional<ag::AgentCore> core;
    // One machine-readable line per match (swarm launch reads them), from the same
    // BehaviourMetrics the in-process runner uses.
    auto report = [&](std::uint32_t match, const ag::AgentCore& a) {
      auto f = a.figures();
      std::printf("figures %u id %d team %s decider %s alive_s %.2f switches_per_min %.3f oscillations %d "
                  "deadlock %.4f stalled %.4f rejected_p %llu\n",
                  match, id, team_name.c_str(), decider_name.c_str(), f.alive_s, f.switches_per_min, f.oscillations,
                  f.deadlock_fraction, f.stalled_fraction, static_cast<unsigned long long>(a.decider().rejected_matrices()));
      std::fflush(stdout);
    };
    std::uint32_t fires_total = 0, last_tick = UINT32_MAX;
    msg::VelocityCommand last_cmd;
    last_cmd.tick = UINT32_MAX;
    ag::PoseFusion fusion(fusion_config);
    bool mocap_missed = false;  // the last tick's mocap pose did not come
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(run_s * 1000));
    // A destroyed vehicle says so once (alive false in its last state: teammates drop its
    // reports, a base station's `swarm alive` shows it destroyed rather than silent).
    bool said_destroyed = false;
    auto destroyed_now = [&](std::unique_lock<std::mutex>& lock, std::uint32_t tick) {
      if (!in.destroyed) return false;
      if (!said_destroyed) {
        said_destroyed = true;
        lock.unlock();  // our own reader's callback takes the lock (local delivery)
        msg::AgentState a;
        a.vehicle_id = uid;
        a.team = team;
        a.alive = false;
        a.decider = decider_name;
        a.tick = tick;
        state_w.write(a);
      }
      return true;
    };
    // A start-up failure's trace: no clock at all after 10 s (what DDS matched by then).
    const auto started = std::chrono::steady_clock::now();
    bool said_no_clock = false;
    while (!swarm::cli::g_stop && (run_s <= 0 || std::chrono::steady_clock::now() < end)) {
      std::unique_lock lock(in.m);
      if (!in.cv.wait_for(lock, 100ms, [&] { return !in.ticks.empty(); })) {
        if (!said_no_clock && in.match_id == 0 && std::chrono::steady_clock::now() - started > 10s) {
          said_no_clock = true;
          spdlog::warn("agent {}: no clock from the bridge after 10 s (clock writers matched {}, velocity readers matched {})",
                       id, clock_r.matched(), vel_w.matched());
        }
        continue;
      }
      auto c = in.ticks.back();  // a late agent answers the newest tick only
      in.ticks.clear();
      if (c.tick == last_tick && c.match_id == in.match_id) {
        // The bridge said this tick again: our command was lost (best effort). Say it again.
        if (last_cmd.tick == c.tick) vel_w.write(last_cmd);
        continue;
      }
      if (c.match_id != in.match_id) {  // a new match: a fresh brain
        if (core) report(in.match_id, *core);
        in.match_id = c.match_id;
        in.destroyed = false;
        said_destroyed = false;
        in.dead.clear();
        in.killed.clear();
        in.shots = 0;
        window.clear();
        in.events = 0;
        int restored = 0;
        for (const auto& e : early)
          if (e.match_id == c.match_id) apply(e), ++restored;
        std::erase_if(early, [&](const auto& e) { return e.match_id <= c.match_id; });
        if (c.tick > 0)
          spdlog::warn("agent {}: joined match {} at tick {}: {} combat events restored ({} shots fired, {})", id,
                       c.match_id, c.tick, restored, in.shots, in.destroyed ? "destroyed" : "alive");
        // Reports already here with a higher tick are the last match's (ticks restart at 0).
        for (auto& [mid, list] : in.mates) std::erase_if(list, [&](const auto& r) { return r.tick > c.tick; });
        core.emplace(uid, team, id - first, size, config);
        fusion.reset();
        spdlog::info("agent {}: match {} begins", id, c.match_id);
      }
      // Lockstep barrier: what the referee said before this tick (kills, shots) first.
      if (c.lockstep && !in.cv.wait_for(lock, 300ms, [&] { return in.events >= c.events_total; }))
        spdlog::warn("agent {}: tick {}: {} of {} combat events after 300 ms", id, c.tick, in.events, c.events_total);
      if (destroyed_now(lock, c.tick)) continue;
      // The sensors for this tick come just before the clock; give them a moment.
      const auto tick_ns = static_cast<std::int64_t>(c.sim_time_s * 1e9);
      // (Lockstep waits longer: there a late sample changes the match, in real time it is news.)
      const auto sensor_wait = c.lockstep ? 300ms : 20ms;
      // Once mocap has missed a tick (it is out, or on the camera already), this tick's camera
      // pose is as good a reason to stop waiting as this tick's mocap.
      const bool mocap_out = (mocap_missed && in.camera) || fusion.choice() == ag::PoseChoice::camera;
      auto pose_now = [&](const std::optional<msg::VehiclePose>& q) { return q && q->stamp_ns == tick_ns; };
      if (!in.cv.wait_for(lock, sensor_wait, [&] {
            return in.detections && in.detections->tick == c.tick && (pose_now(in.mocap) || (mocap_out && pose_now(in.camera)));
          }) && c.lockstep && !mocap_out)
        spdlog::warn("agent {}: tick {}: no fresh detections or pose after 300 ms; deciding on older ones", id, c.tick);
      mocap_missed = !pose_now(in.mocap);
      if (destroyed_now(lock, c.tick)) continue;
      const double now_s = c.sim_time_s;
      auto fused = fusion.update(in.mocap, in.camera, now_s);
      if (!fused) continue;  // nothing to act on yet: the bridge says the tick again, or brakes us
      const msg::VehiclePose* pose = &*fused;
      last_tick = c.tick;
      if (const auto& sw = fusion.last_switch())
        spdlog::warn("agent {}: pose source {} -> {} at {:.1f} s ({} switches; the new source is {:.3f} m, {:.1f} deg from the last pose)",
                     id, ag::label(sw->from), ag::label(sw->to), now_s, fusion.switches(), sw->disagreement_m,
                     sw->disagreement_rad * 180 / M_PI);
      // Reports count from the tick after they were sent, as in process. Every teammate
      // reports at each decision, so wait (briefly) for the reports of the last decision
      // before this tick: then both paths decide on the same reports.
      const auto period_ticks = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(period_s / s.dt_s)));
      const std::uint32_t last_decision = c.tick == 0 ? 0 : (c.tick - 1) / period_ticks * period_ticks;
      in.waiting_for_reports = c.lockstep && c.tick > 0;
      if (in.waiting_for_reports && !in.cv.wait_for(lock, 300ms, [&] {
          for (int mate = first; mate < first + size; ++mate) {
            auto mid = static_cast<std::uint16_t>(mate);
            if (mid == uid || in.dead.count(mid)) continue;
            auto it = in.mates.find(mid);
            if (it == in.mates.end() || it->second.empty() || it->second.back().tick < last_decision) return false;
          }
          return true;
        }))  // in real time nobody waits: stale reports are what a real radio gives
        spdlog::warn("agent {}: tick {}: a teammate's report of tick {} is missing after 300 ms", id, c.tick, last_decision);
      in.waiting_for_reports = false;
      std::vector<ag::TeammateReport> mates;
      for (const auto& [mid, list] : in.mates)
        for (auto it = list.rbegin(); it != list.rend() && !in.dead.count(mid); ++it)
          if (it->tick < c.tick) {
            mates.push_back(*it);
            break;
          }
      const msg::Detections* det = in.detections && in.detections->tick == c.tick ? &*in.detections : nullptr;
      auto per = ag::perceive(*pose, s.missiles - in.shots, det, mates);
      for (auto k : in.killed) window.forget(k);
      in.killed.clear();
      window.push(now_s, pose->motion, core->state(), mates, det, team);
      external->clear();
      external->now(now_s);
      if (core->decision_due(now_s)) {
        // The observation goes out before the decision; pfsm-drl waits (bounded) for the
        // command center's P for it, and decides on P^t without one.
        obs_w.write(ag::observe(s, *core, per, window, c.tick));
        if (config.decider == ag::DeciderKind::pfsm_drl && obs_w.matched() > 0) {
          const auto wait = c.lockstep ? 300ms : std::chrono::milliseconds(static_cast<long>(matrix_wait_ms));
          if (in.cv.wait_for(lock, wait, [&] { return in.matrix && in.matrix->tick == c.tick; })) {
            ag::Matrix m;
            std::copy(in.matrix->p.begin(), in.matrix->p.end(), m.begin());
            external->set(m, now_s);
            ++served;
            if (missed_run > 0)
              spdlog::info("agent {}: P from the command center again after {} decisions on P^t", id, missed_run);
            missed_run = 0;
            if (in.matrix->model_version != model_version) {
              spdlog::info("agent {}: P from model version {}", id, in.matrix->model_version);
              model_version = in.matrix->model_version;
            }
          } else {
            ++missed;
            if (++missed_run == 1 || missed % 50 == 0)
              spdlog::warn("agent {}: tick {}: no P from the command center after {} ms: deciding on P^t ({} times)", id,
                           c.tick, std::chrono::duration_cast<std::chrono::milliseconds>(wait).count(), missed);
          }
        }
      }
      lock.unlock();

      auto out = core->tick(s, per, now_s);
      if (out.fire_at) {
        fire_w.write({uid, *out.fire_at, c.tick, 0});
        ++fires_total;
      }
      msg::VelocityCommand v;
      v.vehicle_id = uid;
      v.tick = c.tick;
      v.vx_mps = static_cast<float>(out.command.vx_mps);
      v.vy_mps = static_cast<float>(out.command.vy_mps);
      v.fires_total = fires_total;
      vel_w.write(v);
      last_cmd = v;
      if (out.help) {
        msg::TeamSignal t{uid, team, msg::SignalKind::help_request, out.help->threat, 0,
                          static_cast<float>(per.p.x), static_cast<float>(per.p.y), c.tick, 0};
        signal_w.write(t);
      }
      if (out.decided) {
        msg::AgentState a;
        a.vehicle_id = uid;
        a.team = team;
        a.state = out.state;
        a.motion = pose->motion;
        a.yaw_rad = pose->yaw_rad;
        a.missiles_left = static_cast<std::uint8_t>(std::max(0, per.missiles));
        a.alive = true;
        a.has_target = out.help.has_value();  // Cooperate: the threat it asks help against
        a.target_id = out.help ? out.help->threat : 0;
        a.decider = decider_name;
        a.tick = c.tick;
        state_w.write(a);
      }
    }
    if (core) report(in.match_id, *core);
    // What it wrote, per topic (compare with a recorder's counts).
    std::printf("published agent-%d", id);
    for (const swarm::dds::Endpoint* w : std::initializer_list<const swarm::dds::Endpoint*>{&vel_w, &fire_w, &state_w, &obs_w, &signal_w})
      std::printf(" %s %llu", w->topic().c_str(), static_cast<unsigned long long>(w->stats().samples));
    std::printf("\n");
    std::fflush(stdout);
    auto f = core ? core->figures() : ag::BehaviourFigures{};
    spdlog::info("agent {}: {:.1f} switches/min, {} oscillations, deadlock {:.1f}%, {} bad P rejected, {} pose source switches, "
                 "{} P served, {} decisions without one",
                 id, f.switches_per_min, f.oscillations, 100 * f.deadlock_fraction,
                 core ? core->decider().rejected_matrices() : 0, fusion.switches(), served, missed);
    return 0;
  });
}
