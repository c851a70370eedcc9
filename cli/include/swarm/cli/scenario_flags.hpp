// The scenario flags every command that plays or serves a match shares (bridge, sim, agent,
// play, perception, train, eval): which scenario, and the few values a user overrides most
// (precedence: struct default < file < command line).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "swarm/cli/cli.hpp"
#include "swarm/core/data.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::cli {

struct ScenarioFlags {
  std::string file;
  int team_size = 0;
  int max_steps = 0;

  void add(CLI::App& app) {
    app.add_option("--scenario", file, "scenario file (default: scenarios/paper-3v3.yaml)")->transform(data_file());
    app.add_option("--team-size", team_size, "vehicles per team (overrides the file)")->check(in_range(limits::kTeamSize));
    app.add_option("--max-steps", max_steps, "time limit in steps (overrides the file)")->check(in_range(limits::kMaxSteps));
  }
  sim::Scenario load() const {
    const std::string path = file.empty() ? data::find("scenarios/paper-3v3.yaml") : file;
    sim::Scenario s = sim::load_scenario(path);
    if (team_size > 0) s.red.count = s.blue.count = team_size;
    if (max_steps > 0) s.max_steps = max_steps;
    sim::validate(s, path + " (with the command line's overrides)");
    return s;
  }
};

}  // namespace swarm::cli
