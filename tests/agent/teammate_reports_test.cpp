// What an agent decides on from its teammates' reports: the newest one sent before the tick,
// from the last two kept per teammate; the dead are never picked; a new match drops the
// last match's later ticks; lockstep's wait asks whether every live teammate has reported.
#include "swarm/agent/teammate_reports.hpp"

#include <gtest/gtest.h>

namespace swarm::agent {
namespace {

TeammateReport at(std::uint16_t id, std::uint32_t tick) {
  TeammateReport r;
  r.id = id;
  r.tick = tick;
  return r;
}

std::vector<std::pair<std::uint16_t, std::uint32_t>> picked(const TeammateReports& reports, std::uint32_t tick) {
  std::vector<std::pair<std::uint16_t, std::uint32_t>> out;
  for (const auto& r : reports.pick(tick)) out.emplace_back(r.id, r.tick);
  return out;
}

TEST(TeammateReports, TheNewestReportSentBeforeTheTickOfEachTeammate) {
  TeammateReports reports;
  reports.add(at(3, 0));
  reports.add(at(2, 0));
  reports.add(at(2, 2));
  using Picks = std::vector<std::pair<std::uint16_t, std::uint32_t>>;
  EXPECT_EQ(picked(reports, 2), (Picks{{2, 0}, {3, 0}}));  // tick 2's own report counts from tick 3, in id order
  EXPECT_EQ(picked(reports, 3), (Picks{{2, 2}, {3, 0}}));
  reports.add(at(2, 4));  // the third: tick 0's goes
  EXPECT_EQ(picked(reports, 2), (Picks{{3, 0}}));
  EXPECT_TRUE(picked(reports, 0).empty());
}

TEST(TeammateReports, TheDeadAreNotPickedAndANewMatchForgetsThem) {
  TeammateReports reports;
  reports.add(at(2, 4));
  reports.add(at(3, 4));
  reports.kill(3);
  EXPECT_TRUE(reports.dead(3));
  EXPECT_EQ(reports.pick(5).size(), 1u);
  reports.add(at(3, 6));  // a late report does not revive it
  EXPECT_EQ(reports.pick(7).size(), 1u);
  reports.new_match(0);  // ticks restart: the last match's reports of later ticks go
  EXPECT_FALSE(reports.dead(3));
  EXPECT_TRUE(reports.pick(100).empty());
  reports.add(at(2, 0));
  reports.drop(2);  // it said it is destroyed
  EXPECT_TRUE(reports.pick(1).empty());
}

TEST(TeammateReports, EveryLiveTeammateHasReported) {
  TeammateReports reports;  // team ids 4..6, this agent 5
  reports.add(at(4, 2));
  EXPECT_FALSE(reports.all_reported(4, 3, 5, 2));  // 6 is missing
  reports.add(at(6, 0));
  EXPECT_FALSE(reports.all_reported(4, 3, 5, 2));  // 6's is older than the last decision
  EXPECT_TRUE(reports.all_reported(4, 3, 5, 0));
  reports.kill(6);
  EXPECT_TRUE(reports.all_reported(4, 3, 5, 2));  // the dead are not waited for
}

TEST(TeammateReports, AnAgentStateAsAReport) {
  msg::AgentState a;
  a.vehicle_id = 2;
  a.state = State::cooperate;
  a.target_id = 5;
  a.tick = 8;
  EXPECT_EQ(report_of(a).threat, 0);  // no target: no threat
  a.has_target = true;
  auto r = report_of(a);
  EXPECT_EQ(r.id, 2);
  EXPECT_EQ(r.threat, 5);
  EXPECT_EQ(r.state, State::cooperate);
  EXPECT_EQ(r.tick, 8u);
}

}  // namespace
}  // namespace swarm::agent
