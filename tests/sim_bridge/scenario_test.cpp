// Scenario files: the shipped ones load, and every kind of bad file is refused with the
// file, line, field and reason.
#include "swarm/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "swarm/core/error.hpp"

namespace swarm::sim {
namespace {

std::string paper_text() {
  std::ifstream in(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "s.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string with_red_start(const std::string& start) {
  return std::regex_replace(paper_text(), std::regex("  red: \\{count: 3, start: .*\\}\\}\n"),
                            "  red:\n    count: 3\n    start:" + start + "\n");
}

TEST(Scenario, ShippedScenariosLoadWithThePapersValues) {
  for (const auto& e : std::filesystem::directory_iterator(SWARM_SOURCE_DIR "/deploy/scenarios")) {
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(load_scenario(e.path().string()));
  }
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  EXPECT_EQ(s.width_m, 22);
  EXPECT_EQ(s.height_m, 15);
  EXPECT_EQ(s.detection_radius_m, 2.0);
  EXPECT_EQ(s.attack_radius_m, 1.5);
  EXPECT_EQ(s.attack_sector_deg, 80);
  EXPECT_EQ(s.missiles, 2);
  EXPECT_EQ(s.max_speed_mps, 1.5);
  EXPECT_EQ(s.max_steps, 512);
  EXPECT_EQ(s.obstacles.size(), 5u);
}

TEST(Scenario, MissingFieldIsNamed) {
  auto t = std::regex_replace(paper_text(), std::regex("  missiles: 2\n"), "");
  EXPECT_NE(error_of(t).find("field 'weapon.missiles': missing"), std::string::npos) << error_of(t);
}

TEST(Scenario, NegativeRadiusIsRefusedWithItsLine) {
  auto t = std::regex_replace(paper_text(), std::regex("radius_m: 0.2"), "radius_m: -0.2");
  auto e = error_of(t);
  EXPECT_NE(e.find("s.yaml:18:13:"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'vehicle.radius_m': -0.2 is out of range"), std::string::npos) << e;
}

TEST(Scenario, OverlappingStartRegionsAreRefused) {
  auto t = std::regex_replace(paper_text(), std::regex("x_min_m: 17.0"), "x_min_m: 4.0");
  EXPECT_NE(error_of(t).find("field 'teams.blue.start': overlaps the red start region"), std::string::npos)
      << error_of(t);
}

// Issue #21: several start regions per team, with headings, interleaving with the other's.
TEST(Scenario, SeveralStartRegionsWithHeadingsLoadAndMirror) {
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/mixed-22x15.yaml");
  ASSERT_EQ(s.red.start.size(), 2u);
  ASSERT_EQ(s.blue.start.size(), 2u);
  EXPECT_EQ(s.red.start[0].heading_deg, 0.0);
  EXPECT_EQ(s.red.start[1].heading_deg, -90.0);
  EXPECT_EQ(s.blue.start[0].heading_deg, 180.0);
  EXPECT_EQ(s.red.count_in(0), 2);
  EXPECT_EQ(s.red.count_in(1), 1);
  EXPECT_FALSE(team_frame(s, s.red).turned);
  EXPECT_TRUE(team_frame(s, s.blue).turned);
  // The layout is point-symmetric: its mirror (turned, colours swapped) is itself.
  auto m = mirrored(s);
  for (auto [a, b] : {std::pair{&s.red, &m.red}, std::pair{&s.blue, &m.blue}})
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_EQ(a->start[j].box.min, b->start[j].box.min) << j;
      EXPECT_EQ(a->start[j].box.max, b->start[j].box.max) << j;
      EXPECT_EQ(a->start[j].heading_deg, b->start[j].heading_deg) << j;
    }
  // Regions centred on the arena's centre take their frame from the first region.
  Scenario c;
  c.red.start = {{{{1, 1}, {4, 6}}, {}}, {{{18, 9}, {21, 14}}, {}}};
  c.blue.start = {{{{18, 1}, {21, 6}}, {}}, {{{1, 9}, {4, 14}}, {}}};
  validate(c, "c");
  EXPECT_FALSE(team_frame(c, c.red).turned);
  EXPECT_TRUE(team_frame(c, c.blue).turned);
  auto cm = mirrored(c);
  EXPECT_FALSE(team_frame(cm, cm.red).turned);
  EXPECT_TRUE(team_frame(cm, cm.blue).turned);
}

TEST(Scenario, StartRegionsTouchingObstaclesOrEachOtherAreRefused) {
  // Inside the centre block (issue #17: this aborted every command that played the match).
  auto inside = with_red_start(" {x_min_m: 10, y_min_m: 6.5, x_max_m: 12, y_max_m: 8.5}");
  EXPECT_NE(error_of(inside).find("field 'teams.red.start': touches obstacles[0]"), std::string::npos) << error_of(inside);
  auto across = with_red_start(" {x_min_m: 1, y_min_m: 1, x_max_m: 9, y_max_m: 5}");  // through the block at x 7-8
  EXPECT_NE(error_of(across).find("field 'teams.red.start': touches obstacles[1]"), std::string::npos) << error_of(across);
  auto triangle = with_red_start(" {x_min_m: 7.4, y_min_m: 11.2, x_max_m: 7.6, y_max_m: 11.4}");  // inside the triangle
  EXPECT_NE(error_of(triangle).find("touches obstacles[3]"), std::string::npos) << error_of(triangle);
  auto own = with_red_start("\n      - {x_min_m: 1, y_min_m: 1, x_max_m: 5, y_max_m: 8}\n      - {x_min_m: 2, y_min_m: 7, x_max_m: 5, y_max_m: 14}");
  EXPECT_NE(error_of(own).find("field 'teams.red.start[1]': overlaps the red start region teams.red.start[0]"), std::string::npos)
      << error_of(own);
  auto other = with_red_start("\n      - {x_min_m: 1, y_min_m: 1, x_max_m: 5, y_max_m: 8}\n      - {x_min_m: 16, y_min_m: 2, x_max_m: 18, y_max_m: 4}");
  EXPECT_NE(error_of(other).find("field 'teams.blue.start': overlaps the red start region teams.red.start[1]"), std::string::npos)
      << error_of(other);
  auto interleaved = with_red_start("\n      - {x_min_m: 1, y_min_m: 1, x_max_m: 5, y_max_m: 8}\n      - {x_min_m: 17, y_min_m: 14.2, x_max_m: 21, y_max_m: 14.9}");
  EXPECT_EQ(error_of(interleaved), "(accepted)");  // next to blue's region, not on it
  auto empty = with_red_start(" []");
  EXPECT_NE(error_of(empty).find("field 'teams.red.start'"), std::string::npos) << error_of(empty);
  auto heading = with_red_start(" {x_min_m: 1, y_min_m: 1, x_max_m: 5, y_max_m: 14, heading_deg: 400}");
  EXPECT_NE(error_of(heading).find("field 'teams.red.start.heading_deg': 400 is out of range"), std::string::npos)
      << error_of(heading);
  auto crowded = with_red_start("\n      - {x_min_m: 1, y_min_m: 1, x_max_m: 5, y_max_m: 14}\n      - {x_min_m: 1, y_min_m: 14.2, x_max_m: 1.5, y_max_m: 14.4}");
  EXPECT_NE(error_of(crowded).find("field 'teams.red.start[1]': too small for 1 vehicles"), std::string::npos) << error_of(crowded);
}

TEST(Scenario, ObstacleOutsideTheArenaIsRefused) {
  auto t = std::regex_replace(paper_text(), std::regex("x_max_m: 12.5"), "x_max_m: 30");
  EXPECT_NE(error_of(t).find("field 'obstacles[0]': lies outside the 22 x 15 m arena"), std::string::npos)
      << error_of(t);
}

TEST(Scenario, UnknownFieldsAndBadYamlAreRefused) {
  auto t = std::regex_replace(paper_text(), std::regex("  missiles: 2"), "  missiles: 2\n  misiles: 3");
  EXPECT_NE(error_of(t).find("field 'weapon.misiles': unknown field (known: "), std::string::npos) << error_of(t);
  EXPECT_NE(error_of("name: [x\n").find("malformed YAML"), std::string::npos);
  auto b = std::regex_replace(paper_text(), std::regex("missiles: 2"), "missiles: two");
  EXPECT_NE(error_of(b).find("field 'weapon.missiles': must be an integer"), std::string::npos) << error_of(b);
}

TEST(Scenario, CameraIsOffByDefaultAndReadFromItsSection) {
  auto paper = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  EXPECT_FALSE(paper.camera.enabled);
  EXPECT_FALSE(paper.mocap_dropout(10.0));
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/dropout-3v3.yaml");
  EXPECT_TRUE(s.camera.enabled);
  EXPECT_EQ(s.camera.rate_hz, 10);
  // relative to the scenario's folder
  EXPECT_EQ(std::filesystem::path(s.camera.config).lexically_normal(),
            std::filesystem::path(SWARM_SOURCE_DIR "/deploy/perception/sim-overhead.yaml").lexically_normal());
  EXPECT_FALSE(s.mocap_dropout(4.9));
  EXPECT_TRUE(s.mocap_dropout(5.0));
  EXPECT_TRUE(s.mocap_dropout(14.9));
  EXPECT_FALSE(s.mocap_dropout(15.0));
  auto bad = paper_text() + "camera: {config: x.yaml, rate_hz: 0}\n";
  EXPECT_NE(error_of(bad).find("field 'camera.rate_hz': 0 is out of range"), std::string::npos) << error_of(bad);
  auto unknown = paper_text() + "camera: {config: x.yaml, fps: 3}\n";
  EXPECT_NE(error_of(unknown).find("field 'camera.fps': unknown field"), std::string::npos) << error_of(unknown);
  auto missing = paper_text() + "camera: {rate_hz: 3}\n";
  EXPECT_NE(error_of(missing).find("field 'camera.config': missing"), std::string::npos) << error_of(missing);
}

TEST(Scenario, WallTagsAndOnboardCamerasAreReadAndChecked) {
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/onboard-3v3.yaml");
  ASSERT_EQ(s.wall_tags.size(), 38u);
  EXPECT_EQ(s.wall_tags[0].id, 100);
  EXPECT_DOUBLE_EQ(s.wall_tags[0].z_m, 0.3);
  EXPECT_DOUBLE_EQ(s.wall_tags[0].facing_deg, 90);
  EXPECT_TRUE(s.onboard_camera.enabled);
  EXPECT_FALSE(s.camera.enabled);
  EXPECT_EQ(s.onboard_camera.vehicles, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(s.onboard_camera.camera_of(2), 102);
  EXPECT_EQ(std::filesystem::path(s.onboard_camera.config).lexically_normal(),
            std::filesystem::path(SWARM_SOURCE_DIR "/deploy/perception/sim-onboard.yaml").lexically_normal());
  // the mirror turns the tags with the arena and keeps the cameras on the same vehicles
  auto m = mirrored(s);
  EXPECT_DOUBLE_EQ(m.wall_tags[0].x_m, 22 - 1.5);
  EXPECT_DOUBLE_EQ(m.wall_tags[0].y_m, 15);
  EXPECT_DOUBLE_EQ(m.wall_tags[0].facing_deg, -90);
  EXPECT_EQ(m.onboard_camera.vehicles, (std::vector<int>{4, 5, 6, 1, 2, 3}));

  const std::string tags = "wall_tags:\n  tags:\n    - {id: 100, x_m: 0, y_m: 2, facing_deg: 0}\n";
  auto e = error_of(paper_text() + "wall_tags:\n  tags:\n    - {id: 600, x_m: 0, y_m: 2, facing_deg: 0}\n");
  EXPECT_NE(e.find("wall_tags.tags[0].id"), std::string::npos) << e;
  e = error_of(paper_text() + "wall_tags:\n  tags:\n    - {id: 1, x_m: 30, y_m: 2, facing_deg: 0}\n");
  EXPECT_NE(e.find("wall_tags.tags[0].x_m"), std::string::npos) << e;
  e = error_of(paper_text() + tags + "    - {id: 100, x_m: 1, y_m: 0, facing_deg: 90}\n");
  EXPECT_NE(e.find("used twice"), std::string::npos) << e;
  e = error_of(paper_text() + "onboard_camera: {config: x.yaml, vehicles: [1]}\n");
  EXPECT_NE(e.find("need wall_tags"), std::string::npos) << e;
  e = error_of(paper_text() + tags + "onboard_camera: {config: x.yaml, vehicles: [7]}\n");
  EXPECT_NE(e.find("onboard_camera.vehicles[0]"), std::string::npos) << e;
  e = error_of(paper_text() + tags + "onboard_camera: {config: x.yaml, vehicles: [2, 2]}\n");
  EXPECT_NE(e.find("listed twice"), std::string::npos) << e;
  e = error_of(paper_text() + tags + "camera: {config: y.yaml, camera_id: 101}\nonboard_camera: {config: x.yaml, vehicles: [1]}\n");
  EXPECT_NE(e.find("overhead camera"), std::string::npos) << e;
}

}  // namespace
}  // namespace swarm::sim
