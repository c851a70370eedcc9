// The scene and metrics messages of a hand-made snapshot: the entities, what a destroyed
// vehicle loses, the shots, the counts.
#include "swarm/view/scene.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace swarm::view {
namespace {

using nlohmann::json;

render::Snapshot snapshot() {
  render::Snapshot s;
  s.tick = 42;
  s.sim_time_s = 4.2;
  s.vehicles.push_back({1, msg::Team::red, 3, 4, 0.5, true, msg::PfsmState::track});
  s.vehicles.push_back({4, msg::Team::blue, 18, 9, 3.1, false, msg::PfsmState::search});
  s.vehicles.push_back({5, msg::Team::blue, 17, 8, 3.1, true, std::nullopt});
  s.shots.push_back({1, 4, msg::Team::red, 3, 4, 18, 9, 0.1});
  return s;
}

const json& entity(const json& update, const std::string& id) {
  for (const auto& e : update["entities"])
    if (e["id"] == id) return e;
  throw std::logic_error("no entity " + id);
}

TEST(Scene, DrawsTheArenaTheVehiclesAndTheShots) {
  sim::Scenario s = sim::load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  auto u = json::parse(scene_update_json(s, snapshot(), 1'500'000'000ull));
  ASSERT_EQ(u["deletions"].size(), 1u);
  EXPECT_EQ(u["deletions"][0]["type"], 1);  // everything, then the entities anew
  EXPECT_EQ(u["entities"].size(), 6u);      // arena, 3 vehicles, shots, status
  const auto& arena = entity(u, "arena");
  EXPECT_EQ(arena["lines"].size(), 1 + s.obstacles.size());
  EXPECT_EQ(arena["frame_id"], "arena");
  EXPECT_EQ(arena["timestamp"]["sec"], 1);
  EXPECT_EQ(arena["timestamp"]["nsec"], 500'000'000);

  const auto& red = entity(u, "vehicle/1");
  EXPECT_EQ(red["cylinders"].size(), 1u);
  EXPECT_DOUBLE_EQ(red["cylinders"][0]["pose"]["position"]["x"].get<double>(), 3);
  EXPECT_EQ(red["arrows"].size(), 1u);
  EXPECT_NEAR(2 * std::atan2(red["arrows"][0]["pose"]["orientation"]["z"].get<double>(),
                             red["arrows"][0]["pose"]["orientation"]["w"].get<double>()),
              0.5, 1e-12);
  EXPECT_EQ(red["lines"].size(), 2u);  // detection circle, attack sector
  EXPECT_EQ(red["texts"][0]["text"], "R1 TRCK");

  const auto& dead = entity(u, "vehicle/4");
  EXPECT_TRUE(dead["arrows"].empty());
  EXPECT_TRUE(dead["lines"].empty());
  EXPECT_EQ(dead["texts"][0]["text"], "B4 destroyed");
  EXPECT_EQ(entity(u, "vehicle/5")["texts"][0]["text"], "B5");  // no state reported yet

  const auto& shots = entity(u, "shots");
  ASSERT_EQ(shots["lines"].size(), 1u);
  EXPECT_DOUBLE_EQ(shots["lines"][0]["points"][1]["x"].get<double>(), 18);
  EXPECT_NE(entity(u, "status")["texts"][0]["text"].get<std::string>().find("tick 42"), std::string::npos);
}

TEST(Scene, MetricsCountTheLivingAndTheSwitchesPerAgentMinute) {
  MatchCounts c;
  c.shots = 3;
  c.kills = 1;
  c.switches = 6;
  c.agent_minutes = 2;
  auto m = json::parse(metrics_json(snapshot(), c));
  EXPECT_EQ(m["tick"], 42);
  EXPECT_EQ(m["red_alive"], 1);
  EXPECT_EQ(m["blue_alive"], 1);
  EXPECT_EQ(m["shots"], 3);
  EXPECT_EQ(m["kills"], 1);
  EXPECT_DOUBLE_EQ(m["switches_per_min"].get<double>(), 3);
  EXPECT_DOUBLE_EQ(json::parse(metrics_json({}, {}))["switches_per_min"].get<double>(), 0);
}

TEST(Scene, TheSchemasAreJsonSchemasOfTheFieldsSent) {
  auto s = json::parse(scene_update_schema());
  EXPECT_EQ(s["title"], "foxglove.SceneUpdate");
  EXPECT_TRUE(s["properties"]["entities"]["items"]["properties"].contains("cylinders"));
  EXPECT_TRUE(json::parse(metrics_schema())["properties"].contains("switches_per_min"));
}

}  // namespace
}  // namespace swarm::view
