// A scenario: everything about a match that does not change while it runs (the arena,
// obstacles, teams, vehicle limits, sensors, weapons, referee, time step), plus the
// bridge's publishing settings. Read-only during a match. Defaults are the paper's values
// (PAPER-NOTES.md, "World"); deploy/scenarios/paper-3v3.yaml spells them out.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/sim/geometry.hpp"

namespace swarm::sim {

// One of a team's start regions, with the heading its vehicles start with (degrees
// counter-clockwise from east); without one they face the other team's start.
struct StartBox {
  Box box;
  std::optional<double> heading_deg;
};

struct TeamSpec {
  int count = 3;
  // The start regions: the team's k-th vehicle starts in start[k % start.size()]. They may
  // interleave with the other team's; no two regions overlap, no region touches an obstacle.
  std::vector<StartBox> start;

  TeamSpec() = default;
  TeamSpec(int n, Box b) : count(n), start{{b, std::nullopt}} {}
  // The regions' centre, weighted by their areas.
  Vec2 start_centre() const;
  bool starts_at(Vec2 p) const;  // p lies in one of the regions
  // The region the team's k-th vehicle starts in, and how many start in region j.
  const StartBox& region_of(int k) const { return start[static_cast<std::size_t>(k) % start.size()]; }
  int count_in(std::size_t j) const;
};

// The bridge's synthetic overhead camera (issue #7): off unless the file has a `camera`
// section. Its geometry (calibration, pose, tags) is the perception config it names, the
// very file `swarm perception` reads, so the two always agree.
struct SyntheticCameraSpec {
  bool enabled = false;
  std::string config;       // a perception config, resolved against the scenario's folder
  double rate_hz = 10;
  int camera_id = 0;
  double exposure = 1.0;    // imaging: gain, Gaussian blur, Gaussian noise (grey levels)
  double blur_sigma_px = 0;
  double noise_sigma = 0;
};

// A tag36h11 tag on a wall or an obstacle's face, for onboard cameras to localise from:
// upright, its centre at (x, y, z), its face towards `facing_deg` (counter-clockwise from east).
struct WallTag {
  int id = 0;
  double x_m = 0, y_m = 0, z_m = 0.3;
  double facing_deg = 0;
  double size_m = 0.3;  // the black square's edge
};

// The bridge's synthetic onboard cameras (issue #18): off unless the file has an
// `onboard_camera` section. Each listed vehicle carries one (the perception config it names
// has `camera_to_vehicle`); vehicle v's frames go out as camera `camera_id + v`.
struct OnboardCameraSpec : SyntheticCameraSpec {
  std::vector<int> vehicles;
  int camera_of(int vehicle_id) const { return camera_id + vehicle_id; }
};

struct Scenario {
  std::string name = "paper-3v3";
  double width_m = 22;
  double height_m = 15;
  std::vector<Polygon> obstacles;
  TeamSpec red{3, {{1, 1}, {5, 14}}};
  TeamSpec blue{3, {{17, 1}, {21, 14}}};

  // vehicles (double integrator, p' = v, v' = u)
  double vehicle_radius_m = 0.2;
  double max_speed_mps = 1.5;
  double max_accel_mps2 = 1.5;

  // sensing and weapons
  double detection_radius_m = 2.0;
  double attack_radius_m = 1.5;
  double attack_sector_deg = 80;  // full angle, centred on the velocity vector
  int missiles = 2;
  double hit_probability = 1.0;
  double missile_speed_mps = 0;   // 0: instant hit; else missiles fly (homing) at this speed
  double missile_max_flight_s = 3;

  // time
  double dt_s = 0.1;
  int max_steps = 512;            // the paper's episode length; then a draw

  // the bridge (not the world): publishing rates and mocap imperfections
  double pose_rate_hz = 10;
  double detection_rate_hz = 10;
  double mocap_noise_m = 0;
  double mocap_latency_s = 0;
  double mocap_dropout_start_s = -1;  // < 0: no dropout
  double mocap_dropout_duration_s = 0;
  double command_timeout_s = 0.5;     // no command for this long: the vehicle brakes
  double lockstep_timeout_s = 1.0;    // lockstep: step anyway after this long
  SyntheticCameraSpec camera;
  std::vector<WallTag> wall_tags;
  OnboardCameraSpec onboard_camera;

  // True while the mocap dropout window covers sim time `t_s`.
  bool mocap_dropout(double t_s) const {
    return mocap_dropout_start_s >= 0 && t_s >= mocap_dropout_start_s && t_s < mocap_dropout_start_s + mocap_dropout_duration_s;
  }

  int vehicle_count() const { return red.count + blue.count; }
};

// The scenario from the other side: the arena turned half a turn (x -> W - x, y -> H - y)
// and the colours swapped (red gets blue's count and turned start regions and headings, blue
// red's). On a
// world fair to both colours, a seed of the mirror plays as the mirror image of the same seed
// of the original, with the colours swapped (tests/sim_bridge/mirror_test.cpp).
Scenario mirrored(const Scenario& s);

// A team's own frame: the arena as seen from its start regions. A team that starts in the
// east half (by start_centre(); on the centre line, the north half; at the very centre, by
// its first region's centre) sees the arena
// turned half a turn, so code can say "my side" and "the other side" without a colour.
struct TeamFrame {
  bool turned = false;
  double width_m = 0, height_m = 0;
  Vec2 point(Vec2 p) const { return turned ? Vec2{width_m - p.x, height_m - p.y} : p; }  // both ways
  Vec2 direction(Vec2 d) const { return turned ? Vec2{-d.x, -d.y} : d; }
};
TeamFrame team_frame(const Scenario& s, const TeamSpec& team);

// Reads a scenario file. Throws swarm::Error naming the file, line, field and reason for a
// missing field, a bad value, start regions that touch each other or an obstacle, or
// obstacles outside the arena.
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source);
// Checks the consistency rules (also applied by the loader).
void validate(const Scenario& s, const std::string& source);

}  // namespace swarm::sim
