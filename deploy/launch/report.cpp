#include "report.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

namespace swarm::launch {

RunResults gather_run(const Manifest& m, const std::vector<Child>& children, const std::string& run_dir) {
  std::vector<std::string> logs;
  for (const auto& c : children) logs.push_back(c.log);
  return gather_results(m, (std::filesystem::path(run_dir) / "bridge.log").string(), logs);
}

bool print_results(const RunResults& r, const std::string& run_dir) {
  const auto& m = r.manifest;
  // A team's mean over its agents that ran here; "-" where none did (a fleet
  // host without agents).
  auto mean = [](const MatchResult& x, const std::string& team, double AgentResult::*key, double scale = 1) {
    double sum = 0;
    int n = 0;
    for (const auto& a : x.agents)
      if (a.team == team) sum += a.*key, ++n;
    return n ? fmt::format("{:.1f}", scale * sum / n) : std::string("-");
  };
  auto label = [](const std::string& outcome) {
    return outcome == "red_win" ? "OUTCOME_RED_WIN" : outcome == "blue_win" ? "OUTCOME_BLUE_WIN" : "OUTCOME_DRAW";
  };
  std::printf("\n%s: red %s vs blue %s, %d v %d, %s\n\n", m.name.c_str(), m.red.decider.c_str(), m.blue.decider.c_str(),
              m.team_size, m.team_size, m.lockstep ? "lockstep" : "real time");
  std::printf("%-5s %-16s %7s %9s %9s %8s %8s %11s %11s %9s %9s %9s %9s\n", "match", "result", "sim s", "red left",
              "blue left", "red shot", "blue shot", "red sw/min", "blue sw/min", "red osc", "blue osc", "red dead%",
              "blue dead%");
  for (const auto& x : r.matches)
    std::printf(
        "%-5u %-16s %7.1f %9d %9d %8d %8d %11s %11s %9s %9s %9s %9s\n", x.match, label(x.outcome), x.sim_s, x.red_alive,
        x.blue_alive, x.red_shots, x.blue_shots, mean(x, "red", &AgentResult::switches_per_min).c_str(),
        mean(x, "blue", &AgentResult::switches_per_min).c_str(), mean(x, "red", &AgentResult::oscillations).c_str(),
        mean(x, "blue", &AgentResult::oscillations).c_str(), mean(x, "red", &AgentResult::deadlock, 100).c_str(),
        mean(x, "blue", &AgentResult::deadlock, 100).c_str());
  if (r.matches.empty()) std::printf("(no match finished)\n");
  std::printf("\nlogs: %s\n", run_dir.c_str());
  return !r.matches.empty();
}

void print_exits(const std::vector<Child>& children, const std::string& run_dir) {
  for (const auto& c : children) std::printf("%s: %s\n", c.name.c_str(), describe_exit(c.status).c_str());
  std::printf("\nlogs: %s\n", run_dir.c_str());
}

}  // namespace swarm::launch
