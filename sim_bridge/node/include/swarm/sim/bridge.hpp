// The sim bridge node: owns one world and plays the hardware's part over DDS. It publishes
// mocap poses (with the scenario's noise, latency and dropout), each vehicle's detections,
// the synthetic overhead camera's frames (when the scenario has a camera), match status,
// combat events and the sim clock, and takes velocity and fire commands.
// Real time: fixed rate on the wall clock. Lockstep: a tick runs as soon as every live
// vehicle's command for it (and every fire command that command counts) has arrived, or
// after the scenario's lockstep timeout. A vehicle without commands brakes to a stop.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "swarm/dds/participant.hpp"
#include "swarm/msg/world.hpp"
#include "swarm/sim/scenario.hpp"
#include "swarm/sim/world.hpp"

namespace swarm::sim {

struct BridgeOptions {
  bool lockstep = false;
  int matches = 1;
  std::uint64_t seed = 1;       // match k uses seed + k
  double speed = 1.0;           // real time: sim seconds per wall second
  double pause_between_s = 0.5; // real time: pause between matches
  double start_timeout_s = 10;  // lockstep (and start_together): how long the first tick waits for every vehicle
  // Real time: the first tick of a match waits (up to start_timeout_s) for every vehicle's
  // command, as in lockstep, so that the clock starts when the agents are up.
  bool start_together = false;
  std::string red_partition = "red", blue_partition = "blue";  // the teams' command partitions
  // The agents' decision period in sim seconds (0: unknown): the round trip of the ticks an
  // agent decides on (observation, a command center's P) is also given per team.
  double decision_period_s = 0;
  // If set, called on the stepping thread after every step (tests compare the world hashes
  // tick by tick with the in-process runner's).
  std::function<void(std::uint32_t match_id, const WorldState&)> on_step;
};

struct MatchSummary {
  std::uint32_t match_id = 0;
  std::uint64_t seed = 0;
  msg::MatchOutcome outcome = msg::MatchOutcome::none;
  std::uint32_t ticks = 0;
  std::uint64_t world_hash = 0;
  int late_ticks = 0;  // lockstep ticks that ran on the timeout, missing someone's command
  // Real time, every tick after the first: commands due (one per live vehicle) and those
  // not there when the tick ran (the agent had not answered the tick's clock in time).
  int commands_due = 0, late_commands = 0;
  std::uint64_t deadline_missed = 0;  // velocity-command deadlines missed (DDS), exactly
  double wall_s = 0;   // wall-clock duration of the match
  double sim_s = 0;    // its sim-time duration
  int red_alive = 0, blue_alive = 0;
  int red_shots = 0, blue_shots = 0;
  // Decision round trip: from the clock of a tick to that tick's velocity command, per live
  // vehicle and tick (wall clock, at the bridge; includes the agent's decision).
  int commands = 0;  // round trips measured
  double rtt_p50_ms = 0, rtt_p99_ms = 0, rtt_max_ms = 0;
  // The same on decision ticks only (tick > 0, a multiple of the decision period), per team:
  // with a command center these include the P hop (observation -> center -> P -> agent).
  int red_decisions = 0, blue_decisions = 0;
  double red_decision_rtt_p50_ms = 0, red_decision_rtt_p99_ms = 0;
  double blue_decision_rtt_p50_ms = 0, blue_decision_rtt_p99_ms = 0;
  int slow_commands = 0;    // round trips longer than one tick of wall time (dt / speed)
  int clock_resends = 0;    // lockstep: clocks said again for a missing command (losses)
  double first_tick_unix_s = 0;  // lockstep: when every vehicle had answered tick 0 (wall clock,
                                 // UNIX seconds: a fleet's discovery ends there)
};

class Bridge {
 public:
  Bridge(dds::Participant& p, Scenario s, BridgeOptions o);
  ~Bridge();
  // Runs the matches; returns early (after finishing the current tick) when `stop` is set.
  std::vector<MatchSummary> run(const std::atomic<bool>& stop);
  // Samples written so far per topic (what a recorder should have received).
  std::vector<std::pair<std::string, std::uint64_t>> published() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::sim
