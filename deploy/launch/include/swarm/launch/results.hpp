// The outcome of a `swarm launch` run as data: each match the bridge reported (its `match`
// line) with the figures every agent printed for it (their `figures` lines), gathered from
// the run folder's logs. `swarm launch` prints it as a table and, with `--results FILE`,
// writes it as JSON (schema below); `swarm eval --dds` reads that file instead of the logs.
//
//   {"format": "swarm-launch-results", "version": 1,
//    "manifest": {"name", "scenario", "team_size", "matches", "seed", "lockstep", "backend",
//                 "decision_period_s", "red": {"decider", "model", "policy"}, "blue": {...}},
//    "matches": [{"match", "seed", "outcome": "red_win" | "blue_win" | "draw", "ticks",
//                 "sim_s", "red_alive", "blue_alive", "red_shots", "blue_shots",
//                 "late_commands", "commands_due", "late_ticks",
//                 "agents": [{"id", "team": "red" | "blue", "decider", "alive_s",
//                             "switches_per_min", "oscillations", "deadlock", "overridden",
//                             "stalled", "rejected_p"}]}]}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/launch/manifest.hpp"

namespace swarm::launch {

struct AgentResult {
  int id = 0;
  std::string team;  // "red" or "blue"
  std::string decider;
  double alive_s = 0, switches_per_min = 0, oscillations = 0;
  double deadlock = 0, overridden = 0, stalled = 0;  // fractions of alive time
  std::uint64_t rejected_p = 0;                      // transition matrices the agent refused
};

struct MatchResult {
  std::uint32_t match = 0;
  std::uint64_t seed = 0;
  std::string outcome;  // "red_win", "blue_win" or "draw"
  std::uint32_t ticks = 0;
  double sim_s = 0;
  int red_alive = 0, blue_alive = 0, red_shots = 0, blue_shots = 0;
  int late_commands = 0, commands_due = 0;  // real time: commands that missed their tick
  int late_ticks = 0;                        // lockstep: ticks that ran on the timeout
  double rtt_p50_ms = 0;                     // median clock -> command round trip (0: not reported)
  std::vector<AgentResult> agents;  // those that ran in this run (a fleet host: its own)
};

struct RunResults {
  Manifest manifest;
  std::vector<MatchResult> matches;
  std::vector<std::string> skipped;  // gather_results: the log lines it could not read, and why (not in the JSON)
  // gather_results: agents' figures for a match the bridge did not play (a clock of another
  // run on the same domain, or forged), one line each (not in the JSON).
  std::vector<std::string> foreign;
  // gather_results: the bridge's matches that were stopped before their end (outcome none:
  // launch's timeout, Ctrl-C), with how far they got (not in the JSON).
  std::vector<std::string> unfinished;
};

// From the logs: `bridge_log`'s match lines, `agent_logs`' figures lines (other logs may be
// given: only lines tagged `figures` are read). A malformed line (a process killed while
// writing it) is left out and named in `skipped` with the log, line and field; the rest is kept.
RunResults gather_results(const Manifest& m, const std::string& bridge_log, const std::vector<std::string>& agent_logs);

// The matches that stalled: more than half of their commands late (real time: the bridge's
// late_commands against commands_due), or of their ticks run on the lockstep timeout
// (late_ticks against ticks), or a median round trip of at least the agents' lockstep wait
// (msg::kLockstepWaitS: they decided without a teammate's report or P on most ticks); a run
// that cannot be reported as a normal result (forged packets that froze or fooled the agents,
// an overloaded host). One line per such match, for the log.
std::vector<std::string> stalled_matches(const RunResults& r);

std::string to_json(const RunResults& r);
// Writes `to_json(r)` to `path` (through a temporary file, renamed). Throws swarm::Error.
void write_results(const std::string& path, const RunResults& r);
// Reads a file written by write_results. Throws swarm::Error naming the file and the field
// (`FILE: matches[3].outcome: ...`) for a missing or ill-typed field, an unknown format or
// version, or a file that is not JSON.
RunResults read_results(const std::string& path);

}  // namespace swarm::launch
