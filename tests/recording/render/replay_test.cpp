// load_replay on synthetic recordings (what it keeps, which files it refuses and how) and
// snapshot_at (latest pose at or before, kills per match, shots fading), and the time axis
// frames follow (sim time match after match, or log time).
#include "swarm/render/replay.hpp"

#include <gtest/gtest.h>

#include "render_test_files.hpp"
#include "swarm/core/error.hpp"

namespace swarm::render {
namespace {

using test::RecordingWriter;
using test::TempDir;
constexpr std::uint64_t kT0 = RecordingWriter::kT0;
constexpr std::uint64_t ns(double s) { return static_cast<std::uint64_t>(s * 1e9); }

std::string error_of(const std::string& path, const LoadOptions& o = {}) {
  try {
    load_replay(path, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Replay, KeepsEveryDrawnTopicInLogTimeOrder) {
  TempDir d;
  test::write_duel(d.file("duel.mcap"));
  auto r = load_replay(d.file("duel.mcap"));
  EXPECT_TRUE(r.read_status.ok) << r.read_status.message;
  EXPECT_EQ(r.start_ns, kT0);
  EXPECT_EQ(r.end_ns, kT0 + ns(4.0));
  ASSERT_EQ(r.poses.size(), 2u);
  EXPECT_EQ(r.poses.at(1).size(), 41u);
  EXPECT_EQ(r.states.at(2).size(), 41u);
  EXPECT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.statuses.size(), 41u);
  EXPECT_EQ(r.scenario_name(), "paper-3v3");
  EXPECT_EQ(r.undecodable, 0u);
  for (const auto& [id, poses] : r.poses)
    for (std::size_t i = 1; i < poses.size(); ++i) EXPECT_LE(poses[i - 1].log_time_ns, poses[i].log_time_ns);
}

TEST(Replay, SnapshotTakesTheLatestPoseAtOrBeforeTheInstant) {
  TempDir d;
  test::write_duel(d.file("duel.mcap"));
  auto r = load_replay(d.file("duel.mcap"));
  // Poses every 0.1 s; red 1 is at x = 2 + 0.1 i. At 1.05 s the latest is i = 10 (x = 3).
  auto s = snapshot_at(r, kT0 + ns(1.05));
  ASSERT_EQ(s.vehicles.size(), 2u);
  EXPECT_EQ(s.vehicles[0].id, 1);
  EXPECT_NEAR(s.vehicles[0].x_m, 3.0, 1e-5);
  EXPECT_EQ(s.vehicles[0].state, msg::PfsmState::track);
  EXPECT_NEAR(s.recording_time_s, 1.05, 1e-9);
  ASSERT_TRUE(s.sim_time_s);
  EXPECT_NEAR(*s.sim_time_s, 1.0, 1e-9);
  // Exactly at a message's log time it is included.
  EXPECT_NEAR(snapshot_at(r, kT0 + ns(1.1)).vehicles[0].x_m, 3.1, 1e-5);
  // Before the first message nothing is drawn.
  EXPECT_TRUE(snapshot_at(r, kT0 - 1).vehicles.empty());
}

TEST(Replay, KillsAndShotsAppearAtTheirTimeAndShotsFade) {
  TempDir d;
  test::write_duel(d.file("duel.mcap"), /*with_states=*/false);
  auto r = load_replay(d.file("duel.mcap"));
  auto before = snapshot_at(r, kT0 + ns(1.99));
  EXPECT_TRUE(before.vehicles[1].alive);
  EXPECT_TRUE(before.shots.empty());
  EXPECT_FALSE(before.vehicles[0].state);  // no AgentState recorded

  auto at = snapshot_at(r, kT0 + ns(2.0));
  EXPECT_FALSE(at.vehicles[1].alive);
  ASSERT_EQ(at.shots.size(), 1u);
  EXPECT_EQ(at.shots[0].shooter_id, 1);
  EXPECT_EQ(at.shots[0].team, msg::Team::red);
  EXPECT_NEAR(at.shots[0].to_x_m, 12.0, 1e-5);
  EXPECT_NEAR(at.shots[0].age_s, 0.0, 1e-9);

  EXPECT_EQ(snapshot_at(r, kT0 + ns(2.4)).shots.size(), 1u);
  EXPECT_TRUE(snapshot_at(r, kT0 + ns(2.6)).shots.empty());
  EXPECT_FALSE(snapshot_at(r, kT0 + ns(3.9)).vehicles[1].alive);
}

TEST(Replay, KillsOfAnEarlierMatchDoNotCarryOver) {
  Replay r;
  r.start_ns = 0;
  r.end_ns = ns(10);
  r.poses[3].push_back({0, test::pose(3, msg::Team::blue, 5, 5)});
  r.events.push_back({ns(1), test::event(msg::CombatEventKind::kill, 1, 3, /*match=*/1)});
  msg::MatchStatus m1, m2;
  m1.match_id = 1;
  m2.match_id = 2;
  r.statuses.push_back({ns(0.5), m1});
  r.statuses.push_back({ns(5), m2});
  EXPECT_FALSE(snapshot_at(r, ns(2)).vehicles[0].alive);
  EXPECT_TRUE(snapshot_at(r, ns(6)).vehicles[0].alive);
}

TEST(Replay, AgentStateNotAliveMarksTheVehicleDestroyed) {
  Replay r;
  r.end_ns = ns(2);
  r.poses[4].push_back({0, test::pose(4, msg::Team::blue, 5, 5)});
  r.states[4].push_back({0, test::agent_state(4, msg::Team::blue, msg::PfsmState::escape, true)});
  r.states[4].push_back({ns(1), test::agent_state(4, msg::Team::blue, msg::PfsmState::escape, false)});
  EXPECT_TRUE(snapshot_at(r, ns(0.5)).vehicles[0].alive);
  EXPECT_FALSE(snapshot_at(r, ns(1.5)).vehicles[0].alive);
}

TEST(Replay, FirstPosesIsWhenTheFirstRoundOfPosesIsComplete) {
  Replay r;
  r.start_ns = 0;
  EXPECT_EQ(r.first_poses_ns(), 0u);  // no pose
  r.poses[1].push_back({ns(1.000), test::pose(1, msg::Team::red, 1, 1)});
  r.poses[2].push_back({ns(1.002), test::pose(2, msg::Team::blue, 2, 2)});
  r.poses[3].push_back({ns(1.001), test::pose(3, msg::Team::blue, 3, 3)});
  r.poses[4].push_back({ns(7.0), test::pose(4, msg::Team::red, 4, 4)});  // appears much later: not waited for
  EXPECT_EQ(r.first_poses_ns(), ns(1.002));
  EXPECT_EQ(snapshot_at(r, r.first_poses_ns()).vehicles.size(), 3u);
}

// A lockstep recording: ticks 10 ms apart on the log, 0.1 s apart in the simulation; tick 0
// of match 1 published twice (a resend); match 2 starts again at sim time 0.
Replay lockstep_two_matches() {
  Replay r;
  r.source = "two.mcap";
  r.start_ns = 0;
  std::uint64_t t = ns(1);
  auto tick = [&](std::uint32_t match, std::uint32_t k) {
    msg::SimClock c;
    c.match_id = match;
    c.tick = k;
    c.sim_time_s = 0.1 * k;
    c.dt_s = 0.1f;
    c.lockstep = true;
    r.clocks.push_back({t, c});
    // the world after this tick: red 1 at x = match * 10 + tick
    r.poses[1].push_back({t + ns(0.005), test::pose(1, msg::Team::red, 10.0 * match + k, 1)});
    t += ns(0.01);
  };
  tick(1, 0);
  r.clocks.push_back({t, r.clocks.back().msg});  // the resend
  t += ns(0.01);
  for (std::uint32_t k = 1; k < 10; ++k) tick(1, k);
  for (std::uint32_t k = 0; k < 5; ++k) tick(2, k);
  r.end_ns = t;
  return r;
}

// (Within a microsecond: the clock's dt is a float.)
TEST(TimeAxis, SimTimeFollowsTheClockMatchAfterMatch) {
  const auto r = lockstep_two_matches();
  TimeAxis sim(r, TimeBase::sim);
  EXPECT_NEAR(sim.span_s(), 1.5, 1e-6);  // 10 ticks, then 5, of 0.1 s
  EXPECT_NEAR(sim.at(r.clocks[0].log_time_ns), 0.0, 1e-6);
  EXPECT_NEAR(sim.at(r.clocks[1].log_time_ns), 0.0, 1e-6);  // the resend adds nothing
  EXPECT_NEAR(sim.at(r.clocks[11].log_time_ns), 1.0, 1e-6);  // match 2, tick 0
  EXPECT_NEAR(sim.at(r.clocks[11].log_time_ns - 1), 0.9, 1e-6);
  // Sim time 0.35 is tick 3 of match 1: its pose, not tick 4's.
  EXPECT_NEAR(snapshot_at(r, sim.log_at(0.35)).vehicles.at(0).x_m, 13.0, 1e-5);
  EXPECT_NEAR(snapshot_at(r, sim.log_at(0.4)).vehicles.at(0).x_m, 14.0, 1e-5);
  EXPECT_NEAR(snapshot_at(r, sim.log_at(1.2)).vehicles.at(0).x_m, 22.0, 1e-5);
  EXPECT_EQ(sim.log_at(1.5), r.end_ns);
  // On log time the same recording lasts 0.16 s.
  TimeAxis log(r, TimeBase::log);
  EXPECT_NEAR(log.span_s(), 0.16 + 1.0, 1e-6);
  EXPECT_EQ(log.log_at(0.5), ns(0.5));
}

TEST(TimeAxis, WithoutTheClockTheMatchStatusTicks) {
  Replay r = lockstep_two_matches();
  for (const auto& c : r.clocks) {
    msg::MatchStatus st;
    st.match_id = c.msg.match_id;
    st.tick = c.msg.tick;
    st.sim_time_s = c.msg.sim_time_s;
    r.statuses.push_back({c.log_time_ns, st});
  }
  const TimeAxis with_clock(r, TimeBase::sim);
  r.clocks.clear();
  const TimeAxis with_status(r, TimeBase::sim);
  EXPECT_NEAR(with_status.span_s(), with_clock.span_s(), 1e-6);
  for (double t : {0.0, 0.35, 0.95, 1.0, 1.2, 1.45}) EXPECT_EQ(with_status.log_at(t), with_clock.log_at(t)) << t;
}

TEST(TimeAxis, SimTimeNeedsTheClock) {
  Replay r;
  r.source = "noclock.mcap";
  r.end_ns = ns(2);
  EXPECT_NO_THROW(TimeAxis(r, TimeBase::log));
  try {
    TimeAxis axis(r, TimeBase::sim);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("noclock.mcap: no SimClock (swarm/sim/clock) or MatchStatus"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(parse_time_base("sim", "--time"), TimeBase::sim);
  EXPECT_EQ(parse_time_base("log", "--time"), TimeBase::log);
  try {
    parse_time_base("wall", "--time");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--time wall: expected sim or log");
  }
}

TEST(ReplayErrors, MissingFileNamesIt) {
  auto e = error_of("/nonexistent/rec.mcap");
  EXPECT_NE(e.find("/nonexistent/rec.mcap"), std::string::npos) << e;
}

TEST(ReplayErrors, NotMcapIsRefusedWithTheFileName) {
  TempDir d;
  test::write_all(d.file("notes.mcap"), {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'});
  auto e = error_of(d.file("notes.mcap"));
  EXPECT_NE(e.find(d.file("notes.mcap")), std::string::npos) << e;
  EXPECT_NE(e.find("MCAP"), std::string::npos) << e;
}

TEST(ReplayErrors, TruncatedFileIsRefusedUnlessAllowed) {
  TempDir d;
  mcap::WriterOptions o;
  o.chunk_size_bytes = 2000;  // many chunks, so a cut keeps some
  test::write_duel(d.file("full.mcap"), true, o);
  auto bytes = test::read_all(d.file("full.mcap"));
  bytes.resize(bytes.size() * 2 / 3);
  test::write_all(d.file("cut.mcap"), bytes);

  auto e = error_of(d.file("cut.mcap"));
  EXPECT_NE(e.find(d.file("cut.mcap")), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("--allow-truncated"), std::string::npos) << e;

  LoadOptions allow;
  allow.allow_truncated = true;
  auto r = load_replay(d.file("cut.mcap"), allow);
  EXPECT_TRUE(r.read_status.truncated);
  ASSERT_FALSE(r.poses.empty());
  EXPECT_LT(r.poses.at(1).size(), 41u);
  EXPECT_GT(r.poses.at(1).size(), 0u);
}

TEST(ReplayErrors, UnknownPoseTopicListsTheTopicsThereAre) {
  TempDir d;
  test::write_duel(d.file("duel.mcap"));
  LoadOptions o;
  o.pose_topic = "swarm/perception/pose";
  auto e = error_of(d.file("duel.mcap"), o);
  EXPECT_NE(e.find("'swarm/perception/pose'"), std::string::npos) << e;
  EXPECT_NE(e.find("swarm/mocap/pose"), std::string::npos) << e;  // what the file has
  EXPECT_NE(e.find(d.file("duel.mcap")), std::string::npos) << e;
}

TEST(ReplayErrors, AnotherTypeOnTheStatusTopicIsRefused) {
  TempDir d;
  {
    RecordingWriter w(d.file("odd.mcap"));
    w.add("swarm/mocap/pose", 0, test::pose(1, msg::Team::red, 1, 1));
    w.add("swarm/world/status", 0, test::pose(1, msg::Team::red, 1, 1));  // a pose where a status belongs
  }
  auto e = error_of(d.file("odd.mcap"));
  EXPECT_NE(e.find("swarm/world/status"), std::string::npos) << e;
  EXPECT_NE(e.find("swarm_idl::VehiclePose"), std::string::npos) << e;
}

}  // namespace
}  // namespace swarm::render
