#include "results.hpp"

#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "swarm/cli/cli.hpp"

namespace swarm::launch {

bool print_results(const Plan& plan, const std::vector<Child>& children, const std::string& run_dir) {
  const auto& m = plan.manifest;
  auto results = cli::read_tagged_lines((std::filesystem::path(run_dir) / "bridge.log").string(), "match");
  std::map<std::pair<std::string, std::string>, std::vector<std::map<std::string, std::string>>> figures;
  for (const auto& c : children)
    for (auto& f : cli::read_tagged_lines(c.log, "figures")) figures[{f["figures"], f["team"]}].push_back(f);
  // "-" where no agent of that team ran here (a fleet host without agents).
  auto mean = [&](const std::string& match, const std::string& team, const std::string& key, double scale = 1) {
    const auto& v = figures[{match, team}];
    double sum = 0;
    for (const auto& f : v) sum += std::stod(f.at(key));
    return v.empty() ? std::string("-") : fmt::format("{:.1f}", scale * sum / static_cast<double>(v.size()));
  };
  std::printf("\n%s: red %s vs blue %s, %d v %d, %s\n\n", m.name.c_str(), m.red.decider.c_str(), m.blue.decider.c_str(),
              m.team_size, m.team_size, m.lockstep ? "lockstep" : "real time");
  std::printf("%-5s %-16s %7s %9s %9s %8s %8s %11s %11s %9s %9s %9s %9s\n", "match", "result", "sim s", "red left",
              "blue left", "red shot", "blue shot", "red sw/min", "blue sw/min", "red osc", "blue osc", "red dead%",
              "blue dead%");
  for (auto& r : results) {
    const auto& id = r["match"];
    std::printf("%-5s %-16s %7s %9s %9s %8s %8s %11s %11s %9s %9s %9s %9s\n", id.c_str(), r["outcome"].c_str(),
                r["sim_s"].c_str(), r["red_alive"].c_str(), r["blue_alive"].c_str(), r["red_shots"].c_str(),
                r["blue_shots"].c_str(), mean(id, "red", "switches_per_min").c_str(),
                mean(id, "blue", "switches_per_min").c_str(), mean(id, "red", "oscillations").c_str(),
                mean(id, "blue", "oscillations").c_str(), mean(id, "red", "deadlock", 100).c_str(),
                mean(id, "blue", "deadlock", 100).c_str());
  }
  if (results.empty()) std::printf("(no match finished)\n");
  std::printf("\nlogs: %s\n", run_dir.c_str());
  return !results.empty();
}

void print_exits(const std::vector<Child>& children, const std::string& run_dir) {
  for (const auto& c : children) std::printf("%s: %s\n", c.name.c_str(), describe_exit(c.status).c_str());
  std::printf("\nlogs: %s\n", run_dir.c_str());
}

}  // namespace swarm::launch
