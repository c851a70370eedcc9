// Scenario files: the shipped ones load, and every kind of bad file is refused with the
// file, line, field and reason.
#include "swarm/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "swarm/dds/error.hpp"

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
  EXPECT_NE(error_of(t).find("field 'weapon.missiles'"), std::string::npos) << error_of(t);
  EXPECT_NE(error_of(t).find("missing field 'missiles'"), std::string::npos);
}

TEST(Scenario, NegativeRadiusIsRefusedWithItsLine) {
  auto t = std::regex_replace(paper_text(), std::regex("radius_m: 0.2"), "radius_m: -0.2");
  auto e = error_of(t);
  EXPECT_NE(e.find("s.yaml:16:13:"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'vehicle.radius_m': -0.2 is out of range"), std::string::npos) << e;
}

TEST(Scenario, OverlappingStartRegionsAreRefused) {
  auto t = std::regex_replace(paper_text(), std::regex("x_min_m: 17.0"), "x_min_m: 4.0");
  EXPECT_NE(error_of(t).find("field 'teams.blue.start': overlaps the red start region"), std::string::npos)
      << error_of(t);
}

TEST(Scenario, ObstacleOutsideTheArenaIsRefused) {
  auto t = std::regex_replace(paper_text(), std::regex("x_max_m: 12.5"), "x_max_m: 30");
  EXPECT_NE(error_of(t).find("field 'obstacles[0]': lies outside the 22 x 15 m arena"), std::string::npos)
      << error_of(t);
}

TEST(Scenario, UnknownFieldsAndBadYamlAreRefused) {
  auto t = std::regex_replace(paper_text(), std::regex("  missiles: 2"), "  missiles: 2\n  misiles: 3");
  EXPECT_NE(error_of(t).find("unknown field 'misiles'"), std::string::npos) << error_of(t);
  EXPECT_NE(error_of("name: [x\n").find("malformed YAML"), std::string::npos);
  auto b = std::regex_replace(paper_text(), std::regex("missiles: 2"), "missiles: two");
  EXPECT_NE(error_of(b).find("field 'weapon.missiles': must be an integer"), std::string::npos) << error_of(b);
}

}  // namespace
}  // namespace swarm::sim
