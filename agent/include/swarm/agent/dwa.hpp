// The Dynamic Window Approach (PAPER-NOTES.md "Motion", eq. 24-25) for the sim core's double
// integrator: one call picks the velocity set-point for one vehicle for the next time step.
// Contract: pure and deterministic (no clock, no globals, no threads), allocation-free, safe to
// call concurrently on distinct inputs. Units: metres, seconds, m/s, m/s^2. The returned
// command is always reachable in one step (|command - v| <= max_accel_mps2 * dt_s and
// |command| <= max_speed_mps), so `sim::step` follows it exactly unless something blocks it.
//
// Method: sample accelerations over the disc of radius max_accel_mps2 (a samples_per_axis grid
// projected onto the disc, plus zero and straight braking); each gives a candidate velocity
// held for horizon_s. A candidate is rejected when its swept disc (radius + safety_margin_m)
// touches a wall or an obstacle, when its relative path meets a neighbour (predicted at
// constant velocity) within horizon_s, or when braking from it after one step would hit a
// wall or an obstacle. Clearance already below the margin may be kept but not reduced, so a
// vehicle touching something can still leave. The survivors are scored (see DwaParams) and
// the best one is returned; when none survives, the result is maximum braking and
// `blocked`. Inside stop_radius_m of the goal the vehicle brakes to a stop.
//
// Facing: the sim turns a vehicle to its velocity, and a shot needs its target inside the
// sector of the heading before the move. With `face` set, every candidate whose heading after
// the step (its direction; the present yaw when it stops) lies within a quarter of the attack
// sector of the face point beats every one that does not; when none does, a creep toward the
// point (kCreepMps, if reachable in one step and clear of walls and obstacles) turns the
// vehicle round without moving it to speak of.
//
// Guidance: plain DWA stalls in front of an obstacle between the vehicle and its goal (a
// local minimum), so when the straight line to the goal is not clear, the planner aims at
// the first corner of the shortest path over the obstacles' offset convex corners (a
// visibility graph, at most kMaxGuideCorners corners; further corners are ignored).
#pragma once

#include <optional>
#include <span>

#include "swarm/sim/geometry.hpp"
#include "swarm/sim/scenario.hpp"
#include "swarm/sim/command.hpp"

namespace swarm::agent {

inline constexpr int kMaxGuideCorners = 62;
inline constexpr double kCreepMps = 0.05;  // the turning-round speed of `DwaInput::face`

struct DwaParams {
  int samples_per_axis = 7;     // acceleration grid per axis (values < 1 count as 1)
  double horizon_s = 1.0;       // constant-velocity rollout and neighbour prediction (>= dt_s)
  // score = w_goal * progress_m + w_clearance * min(clearance_m, clearance_cap_m)
  //       + w_speed * speed_mps + w_heading * cos(angle to the aim)
  // progress: reduction of the distance to the goal over the rollout, or, while guided
  // round an obstacle, the advance along the direction to the next corner.
  double w_goal = 1.0;
  double w_clearance = 0.2;
  double w_speed = 0.1;
  double w_heading = 0.1;
  double clearance_cap_m = 0.5;
  double safety_margin_m = 0.05;   // added to the vehicle radius in every collision test
  double corner_offset_m = 0.15;   // guidance corners lie this far beyond radius + margin
};

// Another vehicle, predicted at constant velocity.
struct Neighbour {
  sim::Vec2 p, v;
};

struct DwaInput {
  sim::Vec2 p, v;   // this vehicle's position and velocity
  sim::Vec2 goal;
  double stop_radius_m = 0.1;
  std::span<const Neighbour> neighbours = {};  // not copied; may be empty
  std::optional<sim::Vec2> face = std::nullopt;  // a point to keep inside the attack sector (see above)
  double yaw_rad = 0;             // the present heading, kept by a vehicle that stops
};

struct DwaResult {
  sim::Command command;  // the velocity set-point for the next step
  double score = 0;      // the chosen candidate's score (0 when braking)
  bool blocked = false;  // every candidate was rejected: command is maximum braking
  sim::Vec2 aim;         // the point steered at: the goal, or the next guidance corner
};

DwaResult dwa(const sim::Scenario& s, const DwaParams& params, const DwaInput& in);

}  // namespace swarm::agent
