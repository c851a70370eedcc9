// A recording decoded for drawing: per vehicle its poses and PFSM states, the combat events,
// match statuses and sim clocks, each with its log time (the recorder's receive time), and
// the state of the arena at any instant (snapshot_at). Plain data, no OpenCV, no DDS.
// load_replay reads the whole file into memory; a Replay is read-only afterwards and may be
// shared between threads.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/mcap/reader.hpp"
#include "swarm/msg/agent.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/msg/world.hpp"

namespace swarm::render {

template <class T>
struct Timed {
  std::uint64_t log_time_ns = 0;
  T msg;
};

// Every sequence is in log-time order (tests that fill a Replay by hand keep that order).
struct Replay {
  std::string source;  // the file, for messages
  std::uint64_t start_ns = 0;  // log-time span of every message in the file
  std::uint64_t end_ns = 0;
  std::map<std::uint16_t, std::vector<Timed<msg::VehiclePose>>> poses;  // by vehicle id
  std::map<std::uint16_t, std::vector<Timed<msg::AgentState>>> states;  // by vehicle id
  std::vector<Timed<msg::CombatEvent>> events;
  std::vector<Timed<msg::MatchStatus>> statuses;
  std::vector<Timed<msg::SimClock>> clocks;
  std::uint64_t undecodable = 0;   // messages on a known topic whose bytes did not decode (skipped)
  std::string first_decode_error;  // "" when none
  mcap::ReadStatus read_status;    // how far the file was read

  double duration_s() const { return static_cast<double>(end_ns - start_ns) * 1e-9; }
  // When the first round of poses is complete: the latest first pose among the vehicles
  // whose first pose comes within `window_s` of the earliest one (a publisher sends a tick's
  // poses one after another, so the very first pose alone shows one vehicle). start_ns when
  // there is no pose.
  std::uint64_t first_poses_ns(double window_s = 0.5) const;
  // The scenario name of the latest MatchStatus, "" when none was recorded.
  std::string scenario_name() const;
};

struct LoadOptions {
  std::string pose_topic = "swarm/mocap/pose";  // VehiclePose; swarm/perception/pose also fits
  bool allow_truncated = false;  // render what a cut-off or corrupt file holds instead of refusing it
};

// Reads `path`. Throws swarm::Error naming the file when it cannot be opened, is not MCAP,
// is cut off or corrupt (unless allow_truncated), has no channel on the pose topic (the
// message lists the topics it has), carries another type on a known topic, or has no pose
// that decodes. Topics this renderer does not draw are ignored.
Replay load_replay(const std::string& path, const LoadOptions& options = {});

// PFSM state s's short label ("SRCH", "TRCK", ...) and its name ("search", "track", "escape",
// "cooperate", "support").
std::string_view state_short_name(msg::PfsmState s);
std::string_view state_name(msg::PfsmState s);

// One vehicle as drawn at an instant.
struct VehicleView {
  std::uint16_t id = 0;
  msg::Team team = msg::Team::red;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  bool alive = true;
  std::optional<msg::PfsmState> state;  // none: no AgentState recorded (yet) for it
};

// A shot still visible: shooter and target positions at the instant, and how long ago.
struct ShotView {
  std::uint16_t shooter_id = 0, target_id = 0;
  msg::Team team = msg::Team::red;  // the shooter's
  double from_x_m = 0, from_y_m = 0, to_x_m = 0, to_y_m = 0;
  double age_s = 0;
};

// What one frame shows.
struct Snapshot {
  double recording_time_s = 0;          // since the first message of the file
  std::optional<double> sim_time_s;     // latest SimClock (else MatchStatus) at or before the instant
  std::optional<std::uint32_t> tick;
  std::optional<msg::MatchStatus> status;
  std::vector<VehicleView> vehicles;    // by id
  std::vector<ShotView> shots;
};

// The time that frames and the timeline follow: the simulation's (the recorded SimClock; a
// lockstep match runs faster than the clock on the wall, a real-time one at --speed) or the
// recorder's log time.
enum class TimeBase { sim, log };

// "sim" or "log"; throws swarm::Error naming `flag` otherwise.
TimeBase parse_time_base(const std::string& text, const std::string& flag);
std::string_view to_string(TimeBase b);

// A map between log time and the time of an axis, in seconds from the axis's start. Sim time
// is the recorded SimClock's, or without one the MatchStatus's (its tick and sim time; a tick's
// length from their spacing). The matches of the recording follow one another: each new
// match id (or a clock going back) starts where the last one's last tick ended. A tick
// published again (lockstep resends) counts once.
class TimeAxis {
 public:
  // Throws swarm::Error naming the file when `base` is sim and the recording has neither.
  TimeAxis(const Replay& replay, TimeBase base);
  TimeBase base() const { return base_; }
  // The axis's length: the log span, or the sim time from the first clock to the end of the last tick.
  double span_s() const { return span_s_; }
  // The axis time of a log instant (sim: that of the latest clock at or before it; 0 before the first).
  double at(std::uint64_t log_ns) const;
  // The log instant whose snapshot shows axis time t_s: sim: the tick of the latest clock at or
  // before t_s, with every pose and state that came after its clock and before the next one.
  std::uint64_t log_at(double t_s) const;

 private:
  TimeBase base_;
  std::uint64_t start_ns_ = 0, end_ns_ = 0;
  double span_s_ = 0;
  std::vector<std::uint64_t> clock_ns_;  // sim: the distinct ticks, in log order
  std::vector<double> clock_s_;          // and their axis times (non-decreasing)
};

// The arena at log time `t_ns`: each vehicle's latest pose at or before it (vehicles without
// one are left out), its latest AgentState, whether a KILL event (of the current match:
// the match id of the latest status or clock) or its AgentState says it is destroyed, and the
// SHOT events of the last `shot_fade_s` seconds.
Snapshot snapshot_at(const Replay& replay, std::uint64_t t_ns, double shot_fade_s = 0.5);

}  // namespace swarm::render
