#include "swarm/agent/agent_node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "swarm/agent/agent_step.hpp"
#include "swarm/agent/teammate_reports.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/participant_names.hpp"
#include "swarm/msg/agent.hpp"
#include "swarm/msg/command.hpp"
#include "swarm/msg/sensing.hpp"

namespace swarm::agent {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::chrono::milliseconds ms(double x) { return std::chrono::milliseconds(static_cast<long>(x)); }
const std::chrono::milliseconds kLockstepWait = ms(1000 * msg::kLockstepWaitS);

// Endpoint::wait_matched in slices of 100 ms, so that SIGTERM or SIGINT (`stop`) ends the
// wait at once; false when stopped or timed out.
template <class E>
bool wait_matched_or_stop(const E& e, int n, std::chrono::milliseconds timeout, const std::atomic<bool>& stop) {
  using namespace std::chrono_literals;
  const auto end = Clock::now() + timeout;
  while (!stop) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left <= 0ms) return e.matched() >= n;
    if (e.wait_matched(n, std::min(left, std::chrono::milliseconds(100)))) return true;
  }
  return false;
}

// The team's name, as the --team flag and the partitions spell it.
const char* team_label(msg::Team t) { return t == msg::Team::red ? "red" : "blue"; }

// The team's vehicle ids: the first one and how many (red first, then blue).
std::pair<int, int> team_ids(const sim::Scenario& s, msg::Team team) {
  return team == msg::Team::red ? std::pair{1, s.red.count} : std::pair{s.red.count + 1, s.blue.count};
}

}  // namespace

struct AgentNode::Impl {
  // What the DDS callbacks (vendor threads) leave for the deciding thread, under `m`.
  struct Inbox {
    std::mutex m;
    std::condition_variable cv;
    std::deque<msg::SimClock> ticks;
    std::optional<msg::VehiclePose> mocap, camera;
    std::optional<msg::Detections> detections;
    TeammateReports reports;  // the teammates' agent states; the referee's kills this match
    int shots = 0;  // this match's launched missiles (the referee's SHOT events)
    std::uint32_t events = 0;  // this match's combat events received
    std::optional<msg::TransitionMatrix> matrix;
    std::vector<std::uint16_t> killed;  // kills not yet taken out of the observation window
    bool destroyed = false;
    // The deciding thread waits for teammates' reports (lockstep only): only then does a
    // report wake it (else 2n wake-ups a tick in a team of n, for nothing).
    bool waiting_for_reports = false;
    std::uint32_t match_id = 0;
    std::vector<msg::CombatEvent> early;  // events of a match whose clock has not come yet
  };

  dds::Participant& participant;
  const sim::Scenario s;
  const AgentNodeOptions o;
  const std::uint16_t uid;
  const std::string team_name, decider_name;
  int first = 0, size = 0;  // the team's ids: first .. first + size - 1
  Inbox in;

  // Everything the agent writes is in its team's partition (DDS Security's permissions are
  // per topic and partition: a team writes its own commands only).
  dds::Writer<msg::VelocityCommand> vel_w;
  dds::Writer<msg::FireCommand> fire_w;
  dds::Writer<msg::AgentState> state_w;
  dds::Writer<msg::Observation> obs_w;
  dds::Writer<msg::TeamSignal> signal_w;
  // Readers last: they go first, so no callback outlives what it fills.
  dds::Reader<msg::VehiclePose> mocap_r, camera_r;
  dds::Reader<msg::Detections> det_r;
  dds::Reader<msg::AgentState> state_r;
  dds::Reader<msg::TeamStates> batch_r;  // with a team relay, instead of state_r
  dds::Reader<msg::TransitionMatrix> matrix_r;
  dds::Reader<msg::CombatEvent> event_r;
  dds::Reader<msg::SimClock> clock_r;

  // The deciding thread's own state.
  std::optional<AgentStep> step;  // this match's brain
  PoseFusion fusion;
  std::uint32_t model_version = 0, served = 0, missed = 0, missed_run = 0;
  std::uint32_t fires_total = 0, last_tick = UINT32_MAX;
  msg::VelocityCommand last_cmd;
  bool mocap_missed = false;  // the last tick's mocap pose did not come
  bool said_destroyed = false;

  Impl(dds::Participant& p, sim::Scenario scenario, AgentNodeOptions options)
      : participant(p),
        s(std::move(scenario)), o(std::move(options)), uid(static_cast<std::uint16_t>(o.id)), team_name(team_label(o.team)),
        decider_name(to_string(o.config.decider)), fusion(o.fusion) {
    check_id(s, o);
    std::tie(first, size) = team_ids(s, o.team);
    last_cmd.tick = UINT32_MAX;
    dds::EndpointOptions mine;
    mine.partition = o.partition.empty() ? team_name : o.partition;
    vel_w = p.writer<msg::VelocityCommand>(dds::topic::kVelocityCmd, mine);
    fire_w = p.writer<msg::FireCommand>(dds::topic::kFireCmd, mine);
    state_w = p.writer<msg::AgentState>(dds::topic::kAgentState, mine);
    obs_w = p.writer<msg::Observation>(dds::topic::kObservation, mine);
    signal_w = p.writer<msg::TeamSignal>(dds::topic::kTeamSignal, mine);
    open_readers(p, mine);
    spdlog::info("agent {} ({}, {}): {}", uid, team_name, decider_name, p.describe());
  }

  void open_readers(dds::Participant& p, const dds::EndpointOptions& mine) {
    auto on_pose = [this](bool camera) {
      return [this, camera](const msg::VehiclePose& pose, const dds::SampleInfo&) {
        if (pose.vehicle_id != uid) return;
        std::lock_guard lock(in.m);
        (camera ? in.camera : in.mocap) = pose;
        in.cv.notify_all();
      };
    };
    // Only this vehicle's poses and detections reach it: each vehicle's travel in a partition
    // of its own (TopicInfo::instance_partition), and a reader with `instance` joins only that one.
    dds::EndpointOptions own_pose, own_detections;
    msg::VehiclePose key_pose;
    key_pose.vehicle_id = uid;
    own_pose.instance = dds::instance_of(key_pose);
    msg::Detections key_det;
    key_det.observer_id = uid;
    own_detections.instance = dds::instance_of(key_det);
    mocap_r = p.reader<msg::VehiclePose>(dds::topic::kMocapPose, own_pose, on_pose(false));
    camera_r = p.reader<msg::VehiclePose>(dds::topic::kPerceptionPose, own_pose, on_pose(true));
    det_r = p.reader<msg::Detections>(dds::topic::kDetections, own_detections, [this](const msg::Detections& d, const dds::SampleInfo&) {
      if (d.observer_id != uid) return;
      std::lock_guard lock(in.m);
      in.detections = d;
      in.cv.notify_all();
    });
    // Agent states travel in the team's partition: the other team's never reach this agent.
    dds::EndpointOptions history = mine;
    history.qos = teammate_state_qos();
    if (o.team_relay)
      batch_r = p.reader<msg::TeamStates>(dds::topic::kTeamStates, mine, [this](const msg::TeamStates& b, const dds::SampleInfo&) {
        if (b.team != o.team) return;
        std::lock_guard lock(in.m);
        for (const auto& a : b.states)
          if (teammates(a)) add_report(a);
        if (in.waiting_for_reports) in.cv.notify_all();
      });
    else
      state_r = p.reader<msg::AgentState>(dds::topic::kAgentState, history, [this](const msg::AgentState& a, const dds::SampleInfo&) {
        if (!teammates(a)) return;
        std::lock_guard lock(in.m);
        add_report(a);
        if (in.waiting_for_reports) in.cv.notify_all();
      });
    matrix_r = p.reader<msg::TransitionMatrix>(dds::topic::kTransition, mine, [this](const msg::TransitionMatrix& m, const dds::SampleInfo&) {
      if (m.vehicle_id != uid) return;
      std::lock_guard lock(in.m);
      in.matrix = m;
      in.cv.notify_all();
    });
    // Combat events are transient local: an agent that (re)starts mid-match gets the
    // referee's recent events before its first clock, and keeps them until that clock says
    // which match runs; then its shots (missiles left), kills and the lockstep count of
    // events are restored from them.
    event_r = p.reader<msg::CombatEvent>(dds::topic::kCombatEvent, {}, [this](const msg::CombatEvent& e, const dds::SampleInfo&) {
      std::lock_guard lock(in.m);
      if (e.match_id == in.match_id) {
        apply(e);
      } else if (e.match_id > in.match_id) {
        in.early.push_back(e);
      }
    });
    clock_r = p.reader<msg::SimClock>(dds::topic::kSimClock, {}, [this](const msg::SimClock& c, const dds::SampleInfo&) {
      std::lock_guard lock(in.m);
      in.ticks.push_back(c);
      in.cv.notify_all();
    });
  }

  // Whether a state is a teammate's (not ours, not the other team's).
  bool teammates(const msg::AgentState& a) const { return a.team == o.team && a.vehicle_id != uid; }
  // A teammate's state (under the inbox lock).
  void add_report(const msg::AgentState& a) {
    if (!a.alive) return in.reports.drop(a.vehicle_id);
    in.reports.add(report_of(a));
  }

  // A combat event of this match (under the inbox lock).
  void apply(const msg::CombatEvent& e) {
    ++in.events;
    if (e.kind == msg::CombatEventKind::kill && e.target_id == uid) in.destroyed = true;
    if (e.kind == msg::CombatEventKind::kill) {
      in.reports.kill(e.target_id);
      in.killed.push_back(e.target_id);
    }
    if (e.kind == msg::CombatEventKind::shot && e.shooter_id == uid) ++in.shots;
    in.cv.notify_all();
  }

  // Returns false when it gives up its participant (AgentNodeOptions::remake_without_clock_s):
  // after 10 s some teammate's state writer has not matched though every teammate's
  // participant is known.
  bool start_up(const std::atomic<bool>& stop) {
    // Every teammate reads and writes agent states: wait (bounded) until all have found
    // each other, so that the first tick is decided on the same reports as in process.
    // With a team relay: until the relay reads our states and we read its batches (both
    // transient local: a side that matches later still gets the last ones).
    if (o.team_relay) {
      if (!wait_matched_or_stop(batch_r, 1, 10s, stop) || !wait_matched_or_stop(state_w, 1, 10s, stop)) {
        if (stop) return true;
        spdlog::warn("agent {}: no team relay after 10 s ({} batch writers, {} readers of agent states); is `swarm relay` "
                     "running?", uid, batch_r.matched(), state_w.matched());
      }
      return wait_for_center(stop);
    }
    const int others = size - 1;  // teammates (states are in the team's partition)
    if (!wait_matched_or_stop(state_r, others, 10s, stop) || !wait_matched_or_stop(state_w, others, 10s, stop)) {
      if (stop) return true;
      spdlog::warn("agent {}: not every teammate found after 10 s ({} writers, {} readers of agent states)", uid,
                   state_r.matched(), state_w.matched());
      if (o.remake_without_clock_s > 0 && state_r.matched() < others && teammates_known()) {
        spdlog::warn("agent {}: every teammate's participant is known but not every one's state writer matched: giving "
                     "up this participant (DDS discovery left a pair unmatched)",
                     uid);
        return false;
      }
    }
    return wait_for_center(stop);
  }

  bool wait_for_center(const std::atomic<bool>& stop) {
    if (o.center_wait_s > 0 && o.config.decider == DeciderKind::pfsm_drl) {
      auto wait = ms(o.center_wait_s * 1000);
      if (!wait_matched_or_stop(obs_w, 1, wait, stop) || !wait_matched_or_stop(matrix_r, 1, wait, stop)) {
        if (stop) return true;
        spdlog::warn("agent {}: no command center for team {} after {} s: deciding on P^t until one serves", uid, team_name,
                     o.center_wait_s);
      } else {
        spdlog::info("agent {}: command center found", uid);
      }
    }
    return true;
  }

  // One machine-readable line per match (swarm launch reads them), from the same
  // BehaviourMetrics the in-process runner uses.
  void print_figures(std::uint32_t match) const {
    auto f = step->core().figures();
    std::printf("figures %u id %d team %s decider %s alive_s %.2f switches_per_min %.3f oscillations %d "
                "deadlock %.4f stalled %.4f rejected_p %llu overridden %.4f\n",
                match, uid, team_name.c_str(), decider_name.c_str(), f.alive_s, f.switches_per_min, f.oscillations,
                f.deadlock_fraction, f.stalled_fraction,
                static_cast<unsigned long long>(step->core().decider().rejected_matrices()), f.overridden_fraction);
    std::fflush(stdout);
  }

  // A new match (under the inbox lock): a fresh brain, and what the referee said of this
  // match before its first clock reached us.
  void begin_match(const msg::SimClock& c) {
    if (step) print_figures(in.match_id);
    in.match_id = c.match_id;
    in.destroyed = false;
    said_destroyed = false;
    // Reports already here with a higher tick are the last match's (ticks restart at 0).
    in.reports.new_match(c.tick);
    in.killed.clear();
    in.shots = 0;
    in.events = 0;
    int restored = 0;
    for (const auto& e : in.early)
      if (e.match_id == c.match_id) apply(e), ++restored;
    std::erase_if(in.early, [&](const auto& e) { return e.match_id <= c.match_id; });
    if (c.tick > 0)
      spdlog::warn("agent {}: joined match {} at tick {}: {} combat events restored ({} shots fired, {})", uid,
                   c.match_id, c.tick, restored, in.shots, in.destroyed ? "destroyed" : "alive");
    step.emplace(uid, o.team, uid - first, size, o.config);
    fusion.reset();
    spdlog::info("agent {}: match {} begins", uid, c.match_id);
  }

  // A destroyed vehicle says so once (alive false in its last state: teammates drop its
  // reports, a base station's `swarm alive` shows it destroyed rather than silent).
  bool destroyed_now(std::unique_lock<std::mutex>& lock, std::uint32_t tick) {
    if (!in.destroyed) return false;
    if (!said_destroyed) {
      said_destroyed = true;
      lock.unlock();  // our own reader's callback takes the lock (local delivery)
      msg::AgentState a;
      a.vehicle_id = uid;
      a.team = o.team;
      a.alive = false;
      a.decider = decider_name;
      a.tick = tick;
      state_w.write(a);
    }
    return true;
  }

  // The sensors for this tick come just before the clock; give them a moment.
  void wait_for_sensors(const msg::SimClock& c, std::unique_lock<std::mutex>& lock) {
    const auto tick_ns = static_cast<std::int64_t>(c.sim_time_s * 1e9);
    // (Lockstep waits longer: there a late sample changes the match, in real time it is news.)
    const auto sensor_wait = c.lockstep ? kLockstepWait : ms(20);
    // Once mocap has missed a tick (it is out, or on the camera already), this tick's camera
    // pose is as good a reason to stop waiting as this tick's mocap.
    const bool mocap_out = (mocap_missed && in.camera) || fusion.choice() == PoseChoice::camera;
    auto pose_now = [&](const std::optional<msg::VehiclePose>& q) { return q && q->stamp_ns == tick_ns; };
    if (!in.cv.wait_for(lock, sensor_wait, [&] {
          return in.detections && in.detections->tick == c.tick && (pose_now(in.mocap) || (mocap_out && pose_now(in.camera)));
        }) && c.lockstep && !mocap_out)
      spdlog::warn("agent {}: tick {}: no fresh detections or pose after {} ms; deciding on older ones", uid, c.tick,
                   kLockstepWait.count());
    mocap_missed = !pose_now(in.mocap);
  }

  // Reports count from the tick after they were sent, as in process. Every teammate reports
  // at each decision, so wait (briefly) for the reports of the last decision before this
  // tick: then both paths decide on the same reports.
  void wait_for_reports(const msg::SimClock& c, std::unique_lock<std::mutex>& lock) {
    const auto period_ticks =
        std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(o.config.decision_period_s / s.dt_s)));
    const std::uint32_t last_decision = c.tick == 0 ? 0 : (c.tick - 1) / period_ticks * period_ticks;
    in.waiting_for_reports = c.lockstep && c.tick > 0;
    if (in.waiting_for_reports && !in.cv.wait_for(lock, kLockstepWait, [&] {
          return in.reports.all_reported(static_cast<std::uint16_t>(first), size, uid, last_decision);
        }))
      // (in real time nobody waits: stale reports are what a real radio gives)
      spdlog::warn("agent {}: tick {}: a teammate's report of tick {} is missing after {} ms", uid, c.tick,
                   last_decision, kLockstepWait.count());
    in.waiting_for_reports = false;
  }

  // pfsm-drl: wait (bounded) for the command center's P for this tick's observation; the
  // decision is on P^t without one.
  void wait_for_matrix(const msg::SimClock& c, std::unique_lock<std::mutex>& lock) {
    const auto wait = c.lockstep ? kLockstepWait : ms(o.matrix_wait_ms);
    if (in.cv.wait_for(lock, wait, [&] { return in.matrix && in.matrix->tick == c.tick; })) {
      Matrix m;
      std::copy(in.matrix->p.begin(), in.matrix->p.end(), m.begin());
      step->serve(m);
      ++served;
      if (missed_run > 0) spdlog::info("agent {}: P from the command center again after {} decisions on P^t", uid, missed_run);
      missed_run = 0;
      if (in.matrix->model_version != model_version) {
        spdlog::info("agent {}: P from model version {}", uid, in.matrix->model_version);
        model_version = in.matrix->model_version;
      }
    } else {
      ++missed;
      if (++missed_run == 1 || missed % 50 == 0)
        spdlog::warn("agent {}: tick {}: no P from the command center after {} ms: deciding on P^t ({} times)", uid, c.tick,
                     wait.count(), missed);
    }
  }

  // One tick of the clock (called with the inbox locked; returns with it unlocked or not).
  void answer(const msg::SimClock& c, std::unique_lock<std::mutex>& lock) {
    // Lockstep barrier: what the referee said before this tick (kills, shots) first.
    if (c.lockstep && !in.cv.wait_for(lock, kLockstepWait, [&] { return in.events >= c.events_total; }))
      spdlog::warn("agent {}: tick {}: {} of {} combat events after {} ms", uid, c.tick, in.events, c.events_total,
                   kLockstepWait.count());
    if (destroyed_now(lock, c.tick)) return;
    wait_for_sensors(c, lock);
    if (destroyed_now(lock, c.tick)) return;
    const double now_s = c.sim_time_s;
    auto pose = fusion.update(in.mocap, in.camera, now_s);
    if (!pose) return;  // nothing to act on yet: the bridge says the tick again, or brakes us
    last_tick = c.tick;
    if (const auto& sw = fusion.last_switch())
      spdlog::warn("agent {}: pose source {} -> {} at {:.1f} s ({} switches; the new source is {:.3f} m, {:.1f} deg from the last pose)",
                   uid, label(sw->from), label(sw->to), now_s, fusion.switches(), sw->disagreement_m,
                   sw->disagreement_rad * 180 / M_PI);
    wait_for_reports(c, lock);
    const msg::Detections* det = in.detections && in.detections->tick == c.tick ? &*in.detections : nullptr;
    for (auto k : in.killed) step->forget(k);
    in.killed.clear();
    if (step->sense(*pose, s.missiles - in.shots, det, in.reports, c.tick, now_s)) {
      // The observation goes out before the decision (for every decider: a recorder sees
      // what each would have asked).
      obs_w.write(step->observation(s));
      if (step->takes_matrix() && obs_w.matched() > 0) wait_for_matrix(c, lock);
    }
    lock.unlock();
    publish(c, step->act(s));
  }

  void publish(const msg::SimClock& c, const AgentOutput& out) {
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
      const auto& per = step->perception();
      msg::TeamSignal t{uid, o.team, msg::SignalKind::help_request, out.help->threat, 0,
                        static_cast<float>(per.p.x), static_cast<float>(per.p.y), c.tick, 0};
      signal_w.write(t);
    }
    if (out.decided) state_w.write(step->report(out));
  }

  // Whether discovery has announced a participant of each name.
  bool known(const std::vector<std::string>& names) const {
    const auto peers = participant.peers();
    return std::all_of(names.begin(), names.end(), [&](const std::string& n) {
      return std::any_of(peers.begin(), peers.end(), [&](const dds::Peer& p) { return p.name == n; });
    });
  }
  bool bridge_known() const { return known({std::string(dds::participant_name::kBridge)}); }
  bool teammates_known() const {
    std::vector<std::string> names;
    for (int id = first; id < first + size; ++id)
      if (id != uid) names.push_back(dds::participant_name::agent(id));
    return known(names);
  }

  bool run(const std::atomic<bool>& stop, double duration_s) {
    if (!start_up(stop)) {
      finish();
      return false;
    }
    const auto end = Clock::now() + ms(duration_s * 1000);
    // A start-up failure's trace: no clock at all after 10 s (what DDS matched by then).
    const auto started = Clock::now();
    bool said_no_clock = false;
    while (!stop && (duration_s <= 0 || Clock::now() < end)) {
      std::unique_lock lock(in.m);
      if (!in.cv.wait_for(lock, 100ms, [&] { return !in.ticks.empty(); })) {
        if (!said_no_clock && in.match_id == 0 && Clock::now() - started > 10s) {
          said_no_clock = true;
          spdlog::warn("agent {}: no clock from the bridge after 10 s (clock writers matched {}, velocity readers matched {})",
                       uid, clock_r.matched(), vel_w.matched());
        }
        if (o.remake_without_clock_s > 0 && in.match_id == 0 && clock_r.matched() == 0 &&
            Clock::now() - started > ms(o.remake_without_clock_s * 1000) && bridge_known()) {
          spdlog::warn("agent {}: the bridge's participant is known but none of its clock writers matched in {} s: "
                       "giving up this participant (DDS discovery left this pair unmatched)",
                       uid, o.remake_without_clock_s);
          finish();
          return false;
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
      if (c.match_id != in.match_id) begin_match(c);
      answer(c, lock);
    }
    finish();
    return true;
  }

  void finish() {
    if (step) print_figures(in.match_id);
    // What it wrote, per topic (compare with a recorder's counts); one write, so that nodes
    // sharing a process (tests) do not interleave their lines.
    auto line = fmt::format("published agent-{}", uid);
    for (const dds::Endpoint* w : std::initializer_list<const dds::Endpoint*>{&vel_w, &fire_w, &state_w, &obs_w, &signal_w})
      line += fmt::format(" {} {}", w->topic(), w->stats().samples);
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    auto f = step ? step->core().figures() : BehaviourFigures{};
    spdlog::info("agent {}: {:.1f} switches/min, {} oscillations, deadlock {:.1f}%, {} bad P rejected, {} pose source switches, "
                 "{} P served, {} decisions without one",
                 uid, f.switches_per_min, f.oscillations, 100 * f.deadlock_fraction,
                 step ? step->core().decider().rejected_matrices() : 0, fusion.switches(), served, missed);
  }
};

dds::Qos teammate_state_qos() {
  auto q = dds::find_topic(dds::topic::kAgentState)->qos;
  q.depth = 4;
  return q;
}

void check_id(const sim::Scenario& s, const AgentNodeOptions& o) {
  auto [first, size] = team_ids(s, o.team);
  if (o.id < first || o.id >= first + size)
    throw Error(fmt::format("--id {}: team {} has ids {}..{} in scenario {}", o.id, team_label(o.team), first, first + size - 1, s.name));
}

AgentNode::AgentNode(dds::Participant& p, sim::Scenario s, AgentNodeOptions o)
    : impl_(std::make_unique<Impl>(p, std::move(s), std::move(o))) {}
AgentNode::~AgentNode() = default;

bool AgentNode::run(const std::atomic<bool>& stop, double duration_s) { return impl_->run(stop, duration_s); }

}  // namespace swarm::agent
