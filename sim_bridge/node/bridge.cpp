#include "swarm/sim/bridge.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "swarm/core/error.hpp"
#include "swarm/msg/camera.hpp"
#include "swarm/msg/command.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/sim/world.hpp"
#ifdef SWARM_HAVE_SYNTHETIC_CAMERA
#include "swarm/perception/frame_message.hpp"
#include "swarm/perception/perception_config.hpp"
#include "swarm/perception/scenario_landmarks.hpp"
#include "swarm/perception/synthetic_camera.hpp"
#endif

namespace swarm::sim {

using Clock = std::chrono::steady_clock;

struct Bridge::Impl {
  dds::Participant& participant;
  Scenario scenario;
  BridgeOptions options;

  dds::Writer<msg::VehiclePose> pose_writer;
  dds::Writer<msg::Detections> detection_writer;
  dds::Writer<msg::MatchStatus> status_writer;
  dds::Writer<msg::CombatEvent> event_writer;
  dds::Writer<msg::SimClock> clock_writer;
  dds::Writer<msg::CameraFrame> frame_writer;
  std::vector<dds::Reader<msg::VelocityCommand>> velocity_readers;  // default, red, blue partitions
  std::vector<dds::Reader<msg::FireCommand>> fire_readers;
  std::atomic<int> refused{0};  // commands for a vehicle of the other team's partition

  // What the command callbacks (vendor threads) leave for the stepping thread.
  struct Latest {
    msg::VelocityCommand cmd;
    Clock::time_point at;
    bool any = false;
    Clock::time_point first_at;  // when this tick's command first arrived (re-sends keep it)
  };
  std::mutex m;
  std::condition_variable cv;
  std::map<std::uint16_t, Latest> latest;            // by vehicle id
  std::map<std::uint16_t, std::uint32_t> fires_got;  // fire commands received per shooter
  std::vector<msg::FireCommand> fire_queue;
  int clock_resends = 0;                // lockstep: clocks said again because a command was missing

  // Mocap imperfections: their own generator, so they never change the world.
  Rng mocap_rng{0};
  std::deque<std::pair<double, msg::VehiclePose>> delayed;  // (due sim time, pose)

  // The synthetic overhead camera and the onboard ones, when the scenario has them.
#ifdef SWARM_HAVE_SYNTHETIC_CAMERA
  std::optional<perception::SyntheticCamera> camera;
  struct Onboard {
    int vehicle_id;
    perception::SyntheticCamera camera;
    std::uint32_t frames = 0;
  };
  std::vector<Onboard> onboard;
  perception::CameraPose onboard_mount;
  std::vector<perception::Landmark> landmarks;
#else
  std::optional<int> camera;  // never set: this build has no synthetic camera
  std::vector<int> onboard;
#endif
  int tag_offset = 0;  // tag id = vehicle id - the config's id_offset
  std::uint32_t frames = 0;

  Impl(dds::Participant& p, Scenario s, BridgeOptions o) : participant(p), scenario(std::move(s)), options(o) {
    if (scenario.camera.enabled || scenario.onboard_camera.enabled) {
#ifndef SWARM_HAVE_SYNTHETIC_CAMERA
      throw Error(fmt::format("scenario {}: it has a camera section, but this build has no synthetic camera "
                              "(configured with SWARM_WITH_OPENCV or SWARM_WITH_APRILTAG off)",
                              scenario.name));
#else
      const auto obstacles = perception::obstacle_outlines(scenario);
      auto imaging = [&](const SyntheticCameraSpec& cs, std::uint64_t seed) {
        return perception::ImagingOptions{cs.exposure, cs.blur_sigma_px, cs.noise_sigma, seed};
      };
      if (const auto& cs = scenario.camera; cs.enabled) {
        auto c = perception::load_perception_config(cs.config);
        if (c.onboard) throw Error(fmt::format("scenario {}: camera.config {} is an onboard camera's (camera_to_vehicle)",
                                               scenario.name, cs.config));
        camera.emplace(c.camera, c.tag, imaging(cs, o.seed), obstacles, scenario.vehicle_radius_m);
        tag_offset = c.id_offset;
        spdlog::info("bridge: synthetic camera {} at {} Hz, {}x{} ({})", cs.camera_id, cs.rate_hz,
                     c.camera.intrinsics.width_px, c.camera.intrinsics.height_px, cs.config);
      }
      if (const auto& cs = scenario.onboard_camera; cs.enabled) {
        auto c = perception::load_perception_config(cs.config);
        if (!c.onboard)
          throw Error(fmt::format("scenario {}: onboard_camera.config {} has no camera_to_vehicle", scenario.name, cs.config));
        onboard_mount = c.mount;
        landmarks = perception::landmarks_of(scenario);
        for (int v : cs.vehicles) {
          auto im = imaging(cs, o.seed + static_cast<std::uint64_t>(v));
          im.floor = false;
          onboard.push_back({v, perception::SyntheticCamera(c.camera, c.tag, im, obstacles)});
        }
        spdlog::info("bridge: onboard cameras on vehicles {} (cameras {} + id) at {} Hz, {}x{}, {} wall tags ({})",
                     fmt::join(cs.vehicles, ", "), cs.camera_id, cs.rate_hz, c.camera.intrinsics.width_px,
                     c.camera.intrinsics.height_px, landmarks.size(), cs.config);
      }
      frame_writer = p.writer<msg::CameraFrame>(dds::topic::kCameraImage);
#endif
    }
    pose_writer = p.writer<msg::VehiclePose>(dds::topic::kMocapPose);
    detection_writer = p.writer<msg::Detections>(dds::topic::kDetections);
    // Each vehicle's pose and detections go out in its own partition (the topic table says
    // so): create those writers now, so that the agents have matched them by the first tick.
    for (int id = 1; id <= scenario.vehicle_count(); ++id) {
      msg::VehiclePose pose;
      pose.vehicle_id = static_cast<std::uint16_t>(id);
      pose_writer.register_instance(pose);
      msg::Detections det;
      det.observer_id = pose.vehicle_id;
      detection_writer.register_instance(det);
    }
    status_writer = p.writer<msg::MatchStatus>(dds::topic::kMatchStatus);
    event_writer = p.writer<msg::CombatEvent>(dds::topic::kCombatEvent);
    clock_writer = p.writer<msg::SimClock>(dds::topic::kSimClock);
    // Commands come in the default partition (scripted vehicles, tests) and in each team's
    // partition (agents). A team partition carries only that team's vehicles: a command for
    // another team's vehicle is dropped (with DDS Security, permissions also keep a team's
    // writers out of the other team's partition).
    const std::pair<std::string, int> sources[] = {{"", 0}, {options.red_partition, 1}, {options.blue_partition, 2}};
    for (const auto& [partition, team] : sources) {
      dds::EndpointOptions eo;
      eo.partition = partition;
      auto allowed = [this, team = team](std::uint16_t id, const std::string& what) {
        if (team == 0 || (team == 1) == (id <= scenario.red.count)) return true;
        if (refused++ % 100 == 0)
          spdlog::warn("bridge: {} for vehicle {} in the other team's partition dropped ({} so far)", what, id, refused.load());
        return false;
      };
      velocity_readers.push_back(p.reader<msg::VelocityCommand>(
          dds::topic::kVelocityCmd, eo, [this, allowed](const msg::VelocityCommand& c, const dds::SampleInfo&) {
            if (!allowed(c.vehicle_id, "a velocity command")) return;
            std::lock_guard lock(m);
            auto& l = latest[c.vehicle_id];
            auto now = Clock::now();
            if (!l.any || l.cmd.tick != c.tick) l.first_at = now;
            l.cmd = c;
            l.at = now;
            l.any = true;
            cv.notify_all();
          }));
      fire_readers.push_back(p.reader<msg::FireCommand>(
          dds::topic::kFireCmd, eo, [this, allowed](const msg::FireCommand& c, const dds::SampleInfo&) {
            if (!allowed(c.shooter_id, "a fire command")) return;
            std::lock_guard lock(m);
            ++fires_got[c.shooter_id];
            fire_queue.push_back(c);
            cv.notify_all();
          }));
    }
  }

  // Velocity-command deadlines missed so far, exactly (the readers' counts, all partitions).
  std::uint64_t velocity_deadlines_missed() const {
    std::uint64_t n = 0;
    for (const auto& r : velocity_readers) n += r.stats().deadline_missed;
    return n;
  }

  static std::int64_t sim_ns(double t) { return static_cast<std::int64_t>(t * 1e9); }

  // start_together: before the first sample, wait (bounded) until every vehicle's process
  // reads the clock, then a moment more: matching is one-sided, and a reader (an agent's,
  // a recorder's) drops what a writer sent before the reader itself had matched it.
  void wait_for_vehicles() {
    const auto timeout = std::chrono::milliseconds(static_cast<long>(options.start_timeout_s * 1000));
    if (clock_writer.matched() >= scenario.vehicle_count()) return;  // already there (a later match)
    if (!clock_writer.wait_matched(scenario.vehicle_count(), timeout))
      spdlog::warn("bridge: {} of {} vehicles' clock readers after {} s", clock_writer.matched(),
                   scenario.vehicle_count(), options.start_timeout_s);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }

  void publish_status(const WorldState& w, std::uint32_t match_id, std::uint64_t seed, msg::MatchPhase phase) {
    msg::MatchStatus st;
    st.match_id = match_id;
    st.seed = seed;
    st.phase = phase;
    st.outcome = w.outcome;
    st.tick = w.tick;
    st.sim_time_s = w.time_s;
    st.red_alive = static_cast<std::uint16_t>(w.alive(msg::Team::red));
    st.blue_alive = static_cast<std::uint16_t>(w.alive(msg::Team::blue));
    st.world_hash = world_hash(w);
    st.scenario = scenario.name.substr(0, 64);
    status_writer.write(st);
  }

  // What the overhead camera sees now: every live vehicle's tag at its true pose.
  void publish_frame([[maybe_unused]] const WorldState& w) {
#ifdef SWARM_HAVE_SYNTHETIC_CAMERA
    std::vector<perception::TagInView> tags;
    for (const auto& v : w.vehicles)
      if (v.alive) tags.push_back({v.id - tag_offset, v.p.x, v.p.y, v.yaw_rad});
    frame_writer.write(perception::to_message(camera->render(tags), static_cast<std::uint16_t>(scenario.camera.camera_id),
                                              frames++, sim_ns(w.time_s)));
#endif
  }

  // What each live carrier's onboard camera sees now of the wall tags, from its true pose.
  void publish_onboard_frames([[maybe_unused]] const WorldState& w) {
#ifdef SWARM_HAVE_SYNTHETIC_CAMERA
    for (auto& c : onboard) {
      const auto* v = w.find(static_cast<std::uint16_t>(c.vehicle_id));
      if (!v || !v->alive) continue;
      c.camera.set_pose(perception::camera_on_vehicle(onboard_mount, v->p.x, v->p.y, v->yaw_rad));
      frame_writer.write(perception::to_message(c.camera.render({}, landmarks),
                                                static_cast<std::uint16_t>(scenario.onboard_camera.camera_of(c.vehicle_id)),
                                                c.frames++, sim_ns(w.time_s)));
    }
#endif
  }

  void publish_sensors(const WorldState& w, bool poses, bool detections) {
    const auto& s = scenario;
    if (poses) {
      bool dropout = s.mocap_dropout(w.time_s);
      for (const auto& v : w.vehicles) {
        if (!v.alive || dropout) continue;
        auto p = pose_of(v, w.time_s);
        if (s.mocap_noise_m > 0) {
          p.motion.x_m += static_cast<float>(s.mocap_noise_m * mocap_rng.normal());
          p.motion.y_m += static_cast<float>(s.mocap_noise_m * mocap_rng.normal());
        }
        delayed.emplace_back(w.time_s + s.mocap_latency_s, p);
      }
    }
    while (!delayed.empty() && delayed.front().first <= w.time_s + 1e-9) {
      pose_writer.write(delayed.front().second);
      delayed.pop_front();
    }
    if (detections) publish_detections(w);
  }

  void publish_detections(const WorldState& w) {
    for (auto& d : detect_all(scenario, w)) {
      if (!w.find(d.observer_id)->alive) continue;
      d.stamp_ns = sim_ns(w.time_s);
      detection_writer.write(d);
    }
  }

  // What a vehicle that joined late needs to answer this tick: its pose and detections again
  // (without the mocap latency queue: these are repeats of what was already due).
  void republish(const WorldState& w) {
    for (const auto& v : w.vehicles)
      if (v.alive && !scenario.mocap_dropout(w.time_s)) pose_writer.write(pose_of(v, w.time_s));
    publish_detections(w);
  }

  // Gathers this tick's commands: with `wait` (lockstep, and real time's first tick when
  // start_together) until every live vehicle's has come (bounded), else it takes the latest.
  // Missing or stale commands brake the vehicle (zero set-point). Adds to `late` the live
  // vehicles without a command for this tick.
  bool gather(const WorldState& w, const msg::SimClock& clock, std::vector<Command>& cmds,
              std::vector<FireRequest>& fires, Clock::time_point deadline, bool wait, int* late = nullptr) {
    cmds.assign(w.vehicles.size(), Command{});
    std::unique_lock lock(m);
    const auto stale_after = std::chrono::duration<double>(scenario.command_timeout_s);
    auto ready = [&] {
      for (const auto& v : w.vehicles) {
        if (!v.alive) continue;
        auto it = latest.find(v.id);
        if (it == latest.end()) return false;  // not heard from yet: wait (up to the deadline)
        // A vehicle whose commands stopped (its agent died) is not waited for: it brakes.
        if (it->second.cmd.tick != w.tick && Clock::now() - it->second.at > stale_after) continue;
        if (it->second.cmd.tick != w.tick) return false;
        if (fires_got[v.id] < it->second.cmd.fires_total) return false;
      }
      return true;
    };
    bool complete = true;
    if (wait) {
      // A clock written before an agent matched is lost to it (volatile): say it again
      // every 100 ms until everyone has answered or the deadline passes.
      while (!(complete = cv.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(100)), ready)) &&
             Clock::now() < deadline) {
        lock.unlock();
        republish(w);
        clock_writer.write(clock);
        ++clock_resends;
        lock.lock();
      }
    }
    auto now = Clock::now();
    auto timeout = std::chrono::duration<double>(scenario.command_timeout_s);
    if (late)
      for (const auto& v : w.vehicles) {
        auto it = latest.find(v.id);
        if (v.alive && (it == latest.end() || it->second.cmd.tick != w.tick)) ++*late;
      }
    for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
      auto it = latest.find(w.vehicles[i].id);
      if (it == latest.end() || !it->second.any) continue;
      bool fresh = options.lockstep ? it->second.cmd.tick == w.tick : now - it->second.at <= timeout;
      if (fresh) cmds[i] = {it->second.cmd.vx_mps, it->second.cmd.vy_mps};
    }
    std::vector<msg::FireCommand> keep;
    for (const auto& f : fire_queue) {
      if (options.lockstep && f.tick > w.tick) {
        keep.push_back(f);  // for a later tick
      } else {
        fires.push_back({f.shooter_id, f.target_id});
      }
    }
    fire_queue.swap(keep);
    return complete;
  }

  MatchSummary play(std::uint32_t match_id, std::uint64_t seed, const std::atomic<bool>& stop) {
    mocap_rng = Rng(seed ^ 0x6d6f636170ull);
    delayed.clear();
    auto w = initial_world(scenario, MatchSeeds::of(seed));
    {
      std::lock_guard lock(m);
      fire_queue.clear();  // nothing carries over from the last match
    }
    if (options.start_together && !options.lockstep) wait_for_vehicles();
    MatchSummary sum{match_id, seed};
    auto started = Clock::now();
    const auto missed_before = velocity_deadlines_missed();
    publish_status(w, match_id, seed, msg::MatchPhase::running);
    const double dt = scenario.dt_s;
    auto every = [&](double rate_hz) { return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * dt)))); };
    const int pose_every = every(scenario.pose_rate_hz), det_every = every(scenario.detection_rate_hz);
    const int frame_every = every(scenario.camera.rate_hz), onboard_every = every(scenario.onboard_camera.rate_hz);
    auto next_wall = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt / options.speed));
    std::vector<msg::CombatEvent> events;
    std::uint32_t events_total = 0;
    std::vector<double> rtt_ms;  // clock sent -> that tick's command received, per vehicle and tick
    std::vector<double> decision_rtt_ms[2];  // the same on decision ticks: red, blue
    const int decision_every = options.decision_period_s > 0
                                   ? std::max(1, static_cast<int>(std::lround(options.decision_period_s / dt)))
                                   : 0;
    clock_resends = 0;
    while (!w.finished() && !stop) {
      // What the vehicles perceive of this tick, then the clock that asks them to act.
      publish_sensors(w, w.tick % pose_every == 0, w.tick % det_every == 0);
      if (camera && w.tick % frame_every == 0) publish_frame(w);
      if (!onboard.empty() && w.tick % onboard_every == 0) publish_onboard_frames(w);
      msg::SimClock c{match_id, w.tick, w.time_s, static_cast<float>(dt), options.lockstep, events_total};
      clock_writer.write(c);
      const auto sent = Clock::now();
      std::vector<Command> cmds;
      std::vector<FireRequest> fires;
      if (options.lockstep) {
        // The first tick also waits for the agents to start and discover the bridge.
        double wait_s = w.tick == 0 ? options.start_timeout_s : scenario.lockstep_timeout_s;
        auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
        bool complete = gather(w, c, cmds, fires, deadline, true);
        if (w.tick == 0)
          sum.first_tick_unix_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
        if (!complete && w.tick == 0) {
          // Which vehicles never answered, and what DDS matched: a start-up failure's trace.
          std::string missing;
          {
            std::lock_guard lock(m);
            for (const auto& v : w.vehicles)
              if (latest.find(v.id) == latest.end()) missing += (missing.empty() ? "" : ", ") + std::to_string(v.id);
          }
          std::string readers;
          for (const auto& r : velocity_readers) readers += (readers.empty() ? "" : "/") + std::to_string(r.matched());
          spdlog::warn("match {}: tick 0: no command yet from vehicle(s) {}; clock readers matched {}, velocity "
                       "writers matched {} (default/red/blue partitions)",
                       match_id, missing.empty() ? "none (late ones)" : missing, clock_writer.matched(), readers);
        }
        if (!complete) {
          ++sum.late_ticks;
          if (sum.late_ticks == 1 || sum.late_ticks % 100 == 0)
            spdlog::warn("match {}: tick {} ran without every vehicle's command after {} s ({} such ticks)", match_id,
                         w.tick, wait_s, sum.late_ticks);
        }
      } else if (w.tick == 0 && options.start_together) {
        auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options.start_timeout_s));
        if (gather(w, c, cmds, fires, deadline, true))
          spdlog::info("match {}: every vehicle answered the first tick; real time from now", match_id);
        else
          spdlog::warn("match {}: not every vehicle answered the first tick after {} s; starting anyway", match_id,
                       options.start_timeout_s);
        next_wall = Clock::now();
      } else {
        next_wall += period;
        std::this_thread::sleep_until(next_wall);
        if (w.tick > 0) sum.commands_due += w.alive(msg::Team::red) + w.alive(msg::Team::blue);
        gather(w, c, cmds, fires, Clock::now(), false, w.tick > 0 ? &sum.late_commands : nullptr);
      }
      {
        std::lock_guard lock(m);
        for (const auto& v : w.vehicles) {
          auto it = latest.find(v.id);
          if (v.alive && it != latest.end() && it->second.any && it->second.cmd.tick == w.tick && it->second.first_at >= sent) {
            rtt_ms.push_back(std::chrono::duration<double, std::milli>(it->second.first_at - sent).count());
            if (decision_every > 0 && w.tick > 0 && w.tick % static_cast<std::uint32_t>(decision_every) == 0)
              decision_rtt_ms[v.team == msg::Team::red ? 0 : 1].push_back(rtt_ms.back());
          }
        }
      }
      events.clear();
      step(scenario, w, cmds, fires, events);
      if (options.on_step) options.on_step(match_id, w);
      events_total += static_cast<std::uint32_t>(events.size());
      for (auto& e : events) {
        e.match_id = match_id;
        if (e.kind == msg::CombatEventKind::shot)
          ++(w.find(e.shooter_id)->team == msg::Team::red ? sum.red_shots : sum.blue_shots);
        event_writer.write(e);
        if (e.kind == msg::CombatEventKind::kill) spdlog::info("match {}: tick {}: vehicle {} destroyed by {}", match_id, e.tick, e.target_id, e.shooter_id);
      }
      if (w.tick % 10 == 0) publish_status(w, match_id, seed, msg::MatchPhase::running);
    }
    publish_sensors(w, true, true);
    publish_status(w, match_id, seed, msg::MatchPhase::finished);
    sum.outcome = w.outcome;
    sum.ticks = w.tick;
    sum.world_hash = world_hash(w);
    sum.sim_s = w.time_s;
    sum.red_alive = w.alive(msg::Team::red);
    sum.blue_alive = w.alive(msg::Team::blue);
    sum.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
    sum.commands = static_cast<int>(rtt_ms.size());
    if (!rtt_ms.empty()) {
      std::sort(rtt_ms.begin(), rtt_ms.end());
      auto at = [&](double q) { return rtt_ms[std::min(rtt_ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(rtt_ms.size())))]; };
      sum.rtt_p50_ms = at(0.5);
      sum.rtt_p99_ms = at(0.99);
      sum.rtt_max_ms = rtt_ms.back();
    }
    for (auto& d : decision_rtt_ms) std::sort(d.begin(), d.end());
    auto pick = [](const std::vector<double>& v, double q) {
      return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
    };
    sum.red_decisions = static_cast<int>(decision_rtt_ms[0].size());
    sum.blue_decisions = static_cast<int>(decision_rtt_ms[1].size());
    sum.red_decision_rtt_p50_ms = pick(decision_rtt_ms[0], 0.5);
    sum.red_decision_rtt_p99_ms = pick(decision_rtt_ms[0], 0.99);
    sum.blue_decision_rtt_p50_ms = pick(decision_rtt_ms[1], 0.5);
    sum.blue_decision_rtt_p99_ms = pick(decision_rtt_ms[1], 0.99);
    // Slow: longer than a tick of wall time at this speed (lockstep: at speed 1).
    const double tick_ms = 1000 * dt / (options.lockstep ? 1.0 : options.speed);
    sum.slow_commands = static_cast<int>(std::count_if(rtt_ms.begin(), rtt_ms.end(), [&](double x) { return x > tick_ms; }));
    sum.deadline_missed = velocity_deadlines_missed() - missed_before;
    sum.clock_resends = clock_resends;
    return sum;
  }
};

Bridge::Bridge(dds::Participant& p, Scenario s, BridgeOptions o) : impl_(std::make_unique<Impl>(p, std::move(s), o)) {}
Bridge::~Bridge() = default;

std::vector<MatchSummary> Bridge::run(const std::atomic<bool>& stop) {
  std::vector<MatchSummary> out;
  for (int k = 0; k < impl_->options.matches && !stop; ++k) {
    auto sum = impl_->play(static_cast<std::uint32_t>(k + 1), impl_->options.seed + static_cast<std::uint64_t>(k), stop);
    spdlog::info("match {} (seed {}): {} after {} ticks in {:.2f} s, world hash {:016x}{}{}", sum.match_id, sum.seed,
                 msg::label(sum.outcome), sum.ticks, sum.wall_s, sum.world_hash,
                 sum.late_ticks ? fmt::format(", {} ticks on the lockstep timeout", sum.late_ticks) : "",
                 impl_->options.lockstep ? ""
                                         : fmt::format(", {} of {} commands late, {} command deadlines missed",
                                                       sum.late_commands, sum.commands_due, sum.deadline_missed));
    out.push_back(sum);
    if (!impl_->options.lockstep && k + 1 < impl_->options.matches)
      std::this_thread::sleep_for(std::chrono::duration<double>(impl_->options.pause_between_s));
  }
  return out;
}

std::vector<std::pair<std::string, std::uint64_t>> Bridge::published() const {
  std::vector<std::pair<std::string, std::uint64_t>> out;
  const auto& d = *impl_;
  for (const dds::Endpoint* w : std::initializer_list<const dds::Endpoint*>{
           &d.pose_writer, &d.detection_writer, &d.status_writer, &d.event_writer, &d.clock_writer})
    out.emplace_back(w->topic(), w->stats().samples);
  return out;
}

}  // namespace swarm::sim
