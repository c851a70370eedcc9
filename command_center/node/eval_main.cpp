// `swarm eval`: the paper's ablation. Each player under test (PFSM-DRL on the network, PFSM-RL
// on the linear policy, the FSM and if-else by default) against the enemy player, in 3v3, 5v5
// and 10v10, N games each with distinct seeds, colours alternated (the tested player red in
// even games, blue in odd ones); `--compare A B` adds the paired comparison of two players on
// the same games. Writes a report folder (results.md, games.csv, timeline.csv and the plots).
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "swarm/cc/evaluate.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/launch/results.hpp"

namespace {

namespace ag = swarm::agent;
namespace cc = swarm::cc;
using swarm::msg::Team;

std::string outcome_name(swarm::msg::MatchOutcome o) {
  switch (o) {
    case swarm::msg::MatchOutcome::red_win: return "red";
    case swarm::msg::MatchOutcome::blue_win: return "blue";
    case swarm::msg::MatchOutcome::draw: return "draw";
    default: return "none";
  }
}

constexpr const char* kPlayerSyntax =
    "DECIDER[:FILE]: pfsm-drl:MODEL runs that network, pfsm-rl:POLICY that linear policy, a bare pfsm-drl or pfsm-rl "
    "runs --model or --policy if given, else the rule template P^t; fsm and ifelse take no file";

struct Options {
  std::string model_file, linear_file, out_dir = "runs/report", enemy = "fsm", enemy_model, enemy_policy, sides,
                                       log_level = "info", config_file;
  std::vector<std::string> deciders{"pfsm-drl", "pfsm-rl", "fsm", "ifelse"}, compare, train_logs, linear_logs;
  std::vector<int> sizes{3, 5, 10};
  int games = 50;
  std::uint64_t seed = 100000;
  double period_s = 0.2;
  bool no_plots = false, dds = false;
  int domain = 60;
  swarm::cli::ScenarioFlags scenario;

  void add(CLI::App& app) {
    app.add_option("--model", model_file, "the network of a bare pfsm-drl in --deciders and --compare (swarm train's model)")->transform(swarm::cli::data_file());
    app.add_option("--policy", linear_file,
                   "the linear policy of a bare pfsm-rl in --deciders and --compare (swarm train --linear --export-linear)");
    auto* d = app.add_option("--deciders", deciders, std::string("the players to test, each ") + kPlayerSyntax)
                  ->delimiter(',')
                  ->capture_default_str();
    app.add_option("--compare", compare,
                   "A B: test the two players A and B (each DECIDER[:FILE]) on the same seeds and sides, and print per size "
                   "their paired comparison: each win rate with its 95% Wilson interval, the difference A - B with its "
                   "95% interval for paired proportions (Newcombe 1998, method 10: the Wilson intervals combined with the "
                   "pairs' correlation), the games won by only A and by only B, and the exact two-sided McNemar p-value "
                   "(a binomial test on those discordant games); e.g. --compare pfsm-drl:deploy/models/pfsm-drl.pt pfsm-drl "
                   "(the network against P^t)")
        ->expected(2)
        ->excludes(d);
    app.add_option("--sizes", sizes, "team sizes")
        ->delimiter(',')
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kTeamSize));
    app.add_option("--games", games, "games per player and size (seeds SEED, SEED+1, ...)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kMatches));
    app.add_option("--seed", seed, "first game's seed")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kSeed));
    app.add_option("--sides", sides,
                   "the tested player's colour: red, blue, or both (game g as red when g is even, as blue when odd, on the "
                   "same seeds). Default: both in process; red with --dds, which plays one side per run");
    app.add_option("--enemy", enemy,
                   "the other side's player, DECIDER[:FILE] (a bare pfsm-drl or pfsm-rl runs --enemy-model or "
                   "--enemy-policy if given, else P^t; --model and --policy are not the enemy's)")
        ->capture_default_str();
    app.add_option("--enemy-model", enemy_model, "the enemy's network (its decider must be pfsm-drl)")->transform(swarm::cli::data_file());
    app.add_option("--enemy-policy", enemy_policy, "the enemy's linear policy (its decider must be pfsm-rl)")->transform(swarm::cli::data_file());
    app.add_option("--decision-period", period_s, "seconds between decisions")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kDecisionPeriodS));
    app.add_option("--train-logs", train_logs, "swarm train CSV logs of pfsm-drl (one per training seed) for the curves")->delimiter(',');
    app.add_option("--linear-logs", linear_logs, "the same for pfsm-rl")->delimiter(',');
    app.add_option("--config", config_file, "training config whose reward weights score the games (default: train/ppo.yaml)")->transform(swarm::cli::data_file());
    app.add_option("-o,--output", out_dir, "report folder")->capture_default_str();
    app.add_flag("--no-plots", no_plots, "write the tables only");
    app.add_flag("--dds", dds,
                 "play through the DDS processes (swarm launch of a generated manifest, lockstep) instead of in process; "
                 "the tested player takes one side for all the games of a run (--sides red, the default, or blue)");
    app.add_option("--domain", domain, "--dds: the DDS domain id")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kDomainId));
    scenario.add(app);
    swarm::cli::add_log_flag(app, log_level);
  }
};

// The players the flags name, loaded, and the colours: everything is checked before any game.
struct Setup {
  std::vector<ag::PlayerSpec> specs;  // the tested players, in order
  std::vector<std::string> sources;   // the flag that gave each its file (for messages)
  std::vector<cc::Player> tested;
  ag::PlayerSpec enemy_spec;
  cc::EvalSetup eval;
  bool compare = false;
};

ag::PlayerSpec parse_flag(const std::string& flag, const std::string& text) {
  try {
    return ag::parse_player(text);
  } catch (const swarm::Error& e) {
    throw swarm::Error(fmt::format("{}: {}", flag, e.what()));
  }
}

Setup make_setup(const Options& o, cc::PlayerLoader& loader) {
  Setup x;
  x.compare = !o.compare.empty();
  const std::string flag = x.compare ? "--compare" : "--deciders";
  for (const auto& text : x.compare ? o.compare : o.deciders) {
    auto spec = parse_flag(flag, text);
    std::string source = flag + " " + text;
    if (!spec.has_file() && spec.decider == ag::DeciderKind::pfsm_drl && !o.model_file.empty()) {
      spec.model_file = o.model_file;
      source = "--model " + o.model_file;
    }
    if (!spec.has_file() && spec.decider == ag::DeciderKind::pfsm_rl && !o.linear_file.empty()) {
      spec.policy_file = o.linear_file;
      source = "--policy " + o.linear_file;
    }
    x.specs.push_back(spec);
    x.sources.push_back(source);
  }
  if (x.specs.empty()) throw swarm::Error("--deciders: no player to test");
  x.enemy_spec = parse_flag("--enemy", o.enemy);
  ag::attach_model(x.enemy_spec, o.enemy_model, "--enemy-model", "the enemy");
  ag::attach_policy(x.enemy_spec, o.enemy_policy, "--enemy-policy", "the enemy");
  if (o.sides.empty()) {
    x.eval.sides = o.dds ? cc::Sides::red : cc::Sides::both;
  } else {
    try {
      x.eval.sides = cc::parse_sides(o.sides);
    } catch (const swarm::Error& e) {
      throw swarm::Error(fmt::format("--sides: {}", e.what()));
    }
  }
  if (o.dds && x.eval.sides == cc::Sides::both)
    throw swarm::Error("--sides both: with --dds the tested player takes one side per run (swarm launch plays "
                       "consecutive seeds); give --sides red (the default with --dds) or --sides blue");
  const std::string cfg = o.config_file.empty() ? swarm::data::find("train/ppo.yaml") : o.config_file;
  x.eval.reward = cc::load_train_config(cfg).reward;
  x.eval.decision_period_s = o.period_s;
  auto load = [&](const ag::PlayerSpec& spec, const std::string& source) {
    try {
      return loader.load(spec);
    } catch (const swarm::Error& e) {
      throw swarm::Error(fmt::format("{}: {}", source, e.what()));
    }
  };
  const std::string enemy_source = !o.enemy_model.empty()    ? "--enemy-model " + o.enemy_model
                                   : !o.enemy_policy.empty() ? "--enemy-policy " + o.enemy_policy
                                                             : "--enemy " + o.enemy;
  x.eval.enemy = load(x.enemy_spec, enemy_source);
  const auto& texts = x.compare ? o.compare : o.deciders;
  for (std::size_t i = 0; i < x.specs.size(); ++i) {
    x.tested.push_back(load(x.specs[i], x.sources[i]));
    x.tested.back().label = texts[i];  // as written: a bare pfsm-drl with --model stays "pfsm-drl"
  }
  return x;
}

std::string sides_text(const Options& o, cc::Sides s) {
  switch (s) {
    case cc::Sides::red: return o.dds ? "the tested player red in every game (--dds plays one side per run)"
                                      : "the tested player red in every game";
    case cc::Sides::blue: return "the tested player blue in every game";
    case cc::Sides::both: break;
  }
  return "colours alternated (the tested player red in even games, blue in odd ones, on the same seeds)";
}

// A lockstep manifest for `swarm launch` of the games of `tested` in `size`v`size` on `side`;
// its path.
std::string write_manifest(const Options& o, const Setup& x, std::size_t i, Team side, int size, const std::string& dir) {
  namespace fs = std::filesystem;
  auto team = [](const ag::PlayerSpec& p) {
    std::string s = fmt::format("{{decider: {}", ag::to_string(p.decider));
    if (!p.model_file.empty()) s += ", model: " + fs::absolute(p.model_file).string();
    if (!p.policy_file.empty()) s += ", policy: " + fs::absolute(p.policy_file).string();
    return s + "}";
  };
  const std::string scenario = o.scenario.file.empty() ? "deploy/scenarios/paper-3v3.yaml" : o.scenario.file;
  auto manifest = dir + "/manifest.yaml";
  std::ofstream m(manifest);
  const bool red = side == Team::red;
  m << "name: eval-" << ag::to_string(x.specs[i].decider) << "-" << size << "\nscenario: " << scenario
    << "\nteam_size: " << size << "\nmatches: " << o.games << "\nseed: " << o.seed
    << "\nlockstep: true\nbackend: cyclone\ndecision_period_s: " << o.period_s << "\nred: "
    << team(red ? x.specs[i] : x.enemy_spec) << "\nblue: " << team(red ? x.enemy_spec : x.specs[i]) << "\n";
  return manifest;
}

// One game from a match of launch's results, with the tested side's agents' figures.
cc::GameFigures game_of(const swarm::launch::MatchResult& x, Team side) {
  cc::GameFigures g;
  g.seed = x.seed;
  g.side = side;
  g.outcome = x.outcome == "red_win"    ? swarm::msg::MatchOutcome::red_win
              : x.outcome == "blue_win" ? swarm::msg::MatchOutcome::blue_win
                                        : swarm::msg::MatchOutcome::draw;
  g.result = cc::result_for(g.outcome, side);
  g.ticks = x.ticks;
  g.shots = side == Team::red ? x.red_shots : x.blue_shots;
  g.shots_d = g.shots;
  g.red_alive = x.red_alive;
  g.blue_alive = x.blue_alive;
  g.reward = std::nan("");  // the reward needs the in-process referee's events per agent
  std::vector<const swarm::launch::AgentResult*> mine;
  for (const auto& a : x.agents)
    if (a.team == cc::side_name(side)) mine.push_back(&a);
  for (const auto* a : mine) {
    const double n = static_cast<double>(mine.size());
    g.switches_per_min += a->switches_per_min / n;
    g.oscillations += a->oscillations / n;
    g.deadlock += a->deadlock / n;
    g.overridden += a->overridden / n;
  }
  return g;
}

// The same games through the DDS processes: `swarm launch` of a generated manifest (lockstep),
// its results read from the JSON file it writes (--results).
cc::EvalRow dds_row(const Options& o, const Setup& x, std::size_t i, int size) {
  namespace fs = std::filesystem;
  const auto side = cc::side_of_game(x.eval.sides, 0);  // one side per run (make_setup refuses both)
  const std::string dir = fmt::format("{}/dds/{}-{}-{}-{}", o.out_dir, i + 1, ag::to_string(x.specs[i].decider), size,
                                      cc::side_name(side));
  fs::create_directories(dir);
  const auto manifest = write_manifest(o, x, i, side, size, dir);
  auto bin = fs::read_symlink("/proc/self/exe").parent_path();
  const std::string results = dir + "/results.json";
  auto cmd = fmt::format("'{}' '{}' --run-dir '{}/run' --results '{}' --domain {} --log-level warn > '{}/launch.out' 2>&1",
                         (bin / "swarm-launch").string(), manifest, dir, results, o.domain, dir);
  if (std::system(cmd.c_str()) != 0) throw swarm::Error(fmt::format("--dds: {} failed (see {}/launch.out)", cmd, dir));
  cc::EvalRow row;
  row.decider = x.tested[i].label;
  row.team_size = size;
  for (const auto& m : swarm::launch::read_results(results).matches) row.games.push_back(game_of(m, side));
  if (static_cast<int>(row.games.size()) != o.games)
    throw swarm::Error(fmt::format("--dds: {} of {} matches reported (see {}/run/bridge.log)", row.games.size(), o.games, dir));
  return row;
}

std::string wins_of(int k, int n) { return n ? fmt::format("{}/{} ({:.0f}%)", k, n, 100.0 * k / n) : "-"; }

// results.md and games.csv in the report folder: their headers, a row per player and size,
// the paired comparison, and results.md's closing notes.
class Report {
 public:
  Report(const Options& o, const Setup& x, const swarm::sim::Scenario& s) : o_(o), x_(x) {
    swarm::cli::make_output_dir(o.out_dir, "-o");
    csv_.open(o.out_dir + "/games.csv");
    if (!csv_) throw swarm::Error(o.out_dir + "/games.csv: cannot write");
    csv_ << "decider,team_size,seed,side,outcome,result,ticks,reward,shots,red_alive,blue_alive,switches_per_min,"
            "oscillations,deadlock,cooperate,support,overridden\n";
    md_.open(o.out_dir + "/results.md");
    md_ << "# Evaluation: each player against " << x.eval.enemy.label << " (" << x.eval.enemy.runs << "), " << o.games
        << " games each" << (o.dds ? ", through the DDS processes (lockstep)" : ", in process") << "\n\n"
        << "Scenario " << s.name << "; " << sides_text(o, x.eval.sides) << "; seeds " << o.seed << ".."
        << o.seed + static_cast<std::uint64_t>(o.games) - 1 << ". Players:";
    for (const auto& p : x.tested) md_ << " " << p.label << " (" << p.runs << ");";
    md_ << "\n\n| player | size | win rate | 95% CI | wins as red | wins as blue | draws | losses | mean reward | shots | "
           "switches/min | oscillations/agent | deadlock | overridden |\n"
        << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  }

  // The games to games.csv, the row to results.md and the log.
  void add(const cc::EvalRow& row) {
    const int games = static_cast<int>(row.games.size());
    const int size = row.team_size;
    auto [lo, hi] = ag::wilson(row.wins(), games);
    for (const auto& g : row.games)
      csv_ << fmt::format("{},{},{},{},{},{},{},{:.4f},{},{},{},{:.3f},{:.3f},{:.5f},{:.4f},{:.4f},{:.5f}\n", row.decider, size,
                          g.seed, cc::side_name(g.side), outcome_name(g.outcome), cc::to_string(g.result), g.ticks,
                          g.reward, g.shots, g.red_alive, g.blue_alive, g.switches_per_min, g.oscillations, g.deadlock,
                          g.cooperate, g.support, g.overridden);
    const auto red = wins_of(row.wins_as(Team::red), row.games_as(Team::red));
    const auto blue = wins_of(row.wins_as(Team::blue), row.games_as(Team::blue));
    md_ << fmt::format("| {} | {}v{} | {:.0f}% | {:.0f}-{:.0f}% | {} | {} | {} | {} | {:.2f} | {:.1f} | {:.1f} | {:.2f} | "
                       "{:.2f}% | {:.1f}% |\n",
                       row.decider, size, size, 100.0 * row.wins() / std::max(games, 1), 100 * lo, 100 * hi, red, blue,
                       row.draws(), row.losses(), row.mean(&cc::GameFigures::reward), row.mean(&cc::GameFigures::shots_d),
                       row.mean(&cc::GameFigures::switches_per_min), row.mean(&cc::GameFigures::oscillations),
                       100 * row.mean(&cc::GameFigures::deadlock), 100 * row.mean(&cc::GameFigures::overridden));
    spdlog::info("{:8} {:2}v{:<2}: win {:3.0f}% ({:.0f}-{:.0f}%), as red {}, as blue {}, draws {}, losses {}, {:.1f} "
                 "switches/min",
                 row.decider, size, size, 100.0 * row.wins() / std::max(games, 1), 100 * lo, 100 * hi, red, blue,
                 row.draws(), row.losses(), row.mean(&cc::GameFigures::switches_per_min));
  }

  // The paired comparison of the two players' rows of one size: printed, and kept for results.md.
  void compare(const cc::EvalRow& a, const cc::EvalRow& b) {
    const auto t = cc::paired_counts(a, b);
    const int n = t.games();
    const auto d = ag::paired_difference(t);
    const double p = ag::mcnemar_exact_p(t.only_a, t.only_b);
    auto [la, ha] = ag::wilson(t.wins_a(), n);
    auto [lb, hb] = ag::wilson(t.wins_b(), n);
    const double nn = std::max(n, 1);
    std::printf("compare %dv%d, %d games (same seeds and sides): A %s wins %d (%.0f%%, 95%% CI %.0f-%.0f%%); B %s wins %d "
                "(%.0f%%, 95%% CI %.0f-%.0f%%); A - B %+.1f points (95%% CI %+.1f to %+.1f, Newcombe paired); won by A "
                "only %d, by B only %d, by both %d, by neither %d; McNemar exact p = %.4g\n",
                a.team_size, a.team_size, n, a.decider.c_str(), t.wins_a(), 100 * t.wins_a() / nn, 100 * la, 100 * ha,
                b.decider.c_str(), t.wins_b(), 100 * t.wins_b() / nn, 100 * lb, 100 * hb, 100 * d.difference, 100 * d.low,
                100 * d.high, t.only_a, t.only_b, t.both, t.neither, p);
    std::fflush(stdout);
    paired_.push_back(fmt::format("| {}v{} | {} | {:.0f}% ({:.0f}-{:.0f}%) | {:.0f}% ({:.0f}-{:.0f}%) | {:+.1f} ({:+.1f} to "
                                  "{:+.1f}) | {} | {} | {} | {} | {:.4g} |",
                                  a.team_size, a.team_size, n, 100 * t.wins_a() / nn, 100 * la, 100 * ha,
                                  100 * t.wins_b() / nn, 100 * lb, 100 * hb, 100 * d.difference, 100 * d.low,
                                  100 * d.high, t.only_a, t.only_b, t.both, t.neither, p));
  }

  void close() {
    md_ << "\nwin rate: the tested player's wins / games, on whichever side it played (wins as red: wins / games as "
           "red; as blue likewise); every other figure is the tested side's. mean reward: per agent and game "
           "(deploy/train/ppo.yaml's weights); oscillations: A->B->A within 1 s, per agent; deadlock: the share of alive "
           "time spent, beyond 1 s, not reacting (holding a state the rules would leave for another successor than the "
           "one they advised when it was chosen); overridden: the share spent holding a state the rules would leave, "
           "whatever they advised (docs/pfsm.md).\n";
    if (!paired_.empty()) {
      md_ << "\n## Paired comparison\n\nA = " << x_.tested[0].label << " (" << x_.tested[0].runs << "), B = "
          << x_.tested[1].label << " (" << x_.tested[1].runs
          << "), on the same games (seeds and sides). Difference A - B in points of win rate, with its 95% interval "
             "for paired proportions (Newcombe 1998, method 10); McNemar: the exact two-sided binomial test on the "
             "games only one of them won.\n\n"
          << "| size | games | A win rate (95% CI) | B win rate (95% CI) | A - B (95% CI) | won by A only | won by B only | "
             "won by both | won by neither | McNemar exact p |\n"
          << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
      for (const auto& line : paired_) md_ << line << "\n";
    }
    md_.close();
    csv_.close();
    spdlog::info("tables: {}/results.md, {}/games.csv", o_.out_dir, o_.out_dir);
  }

 private:
  const Options& o_;
  const Setup& x_;
  std::ofstream csv_, md_;
  std::vector<std::string> paired_;
};

// The game of the state timeline: the first decided game of the first player in the first
// size where it played red (the timeline draws it in red), else its first decided game, else
// its first game.
struct TimelineGame {
  std::uint64_t seed;
  Team side;
};

TimelineGame timeline_game(const cc::EvalRow& row) {
  for (const auto& g : row.games)
    if (g.result != cc::Result::draw && g.side == Team::red) return {g.seed, g.side};
  for (const auto& g : row.games)
    if (g.result != cc::Result::draw) return {g.seed, g.side};
  return {row.games.front().seed, row.games.front().side};
}

// Every player in every size, in process or through DDS, into the report (and the paired
// comparison per size). Returns the timeline's game.
TimelineGame play_all(const Options& o, const Setup& x, const swarm::sim::Scenario& s, Report& report) {
  TimelineGame timeline{o.seed, cc::side_of_game(x.eval.sides, 0)};
  for (int size : o.sizes) {
    std::vector<cc::EvalRow> rows;
    for (std::size_t i = 0; i < x.tested.size(); ++i) {
      auto row = o.dds ? dds_row(o, x, i, size) : cc::evaluate(s, x.tested[i], x.eval, size, o.games, o.seed);
      if (size == o.sizes.front() && i == 0 && !row.games.empty()) timeline = timeline_game(row);
      report.add(row);
      rows.push_back(std::move(row));
    }
    if (x.compare) report.compare(rows[0], rows[1]);
  }
  return timeline;
}

// One match's state timeline (the paper's Fig. 9 c-d): the first player, smallest size.
void write_state_timeline(const Options& o, const Setup& x, const swarm::sim::Scenario& s, TimelineGame game) {
  auto t = s;
  t.red.count = t.blue.count = o.sizes.front();
  std::vector<ag::MatchOptions::StateSample> states;
  cc::GameOptions g;
  g.seed = game.seed;
  g.decision_period_s = o.period_s;
  g.reward = x.eval.reward;
  g.states = &states;
  const bool red = game.side == Team::red;
  cc::play_game(t, red ? x.tested[0] : x.eval.enemy, red ? x.eval.enemy : x.tested[0], g);
  std::ofstream tl(o.out_dir + "/timeline.csv");
  tl << "time_s,vehicle,team,state,seed,tested\n";
  for (const auto& v : states)
    tl << fmt::format("{:.2f},{},{},{},{},{}\n", v.time_s, v.id, v.id <= t.red.count ? "red" : "blue",
                      ag::index(v.state) + 1, game.seed, cc::side_name(game.side));
}

// The report's plots (the data folder's plots/report.py, command_center/plots/ in the source):
// exit 1 when the script fails.
int plot(const Options& o) {
  const std::string script = swarm::data::find("plots/report.py");
  std::string cmd = "/usr/bin/python3 '" + script + "' '" + o.out_dir + "'";
  if (!o.train_logs.empty()) cmd += " --train-logs " + fmt::format("'{}'", fmt::join(o.train_logs, "' '"));
  if (!o.linear_logs.empty()) cmd += " --linear-logs " + fmt::format("'{}'", fmt::join(o.linear_logs, "' '"));
  if (std::system(cmd.c_str()) != 0) {
    spdlog::error("the plots failed ({}); the tables are written", cmd);
    return swarm::cli::kExitFailed;
  }
  spdlog::info("plots: {}/*.png", o.out_dir);
  return swarm::cli::kExitOk;
}

int run(const Options& o) {
  swarm::cli::setup_logging(o.log_level);
  torch::set_num_threads(1);
  auto s = o.scenario.load();
  cc::PlayerLoader loader;
  const auto setup = make_setup(o, loader);
  Report report(o, setup, s);
  const auto timeline = play_all(o, setup, s, report);
  write_state_timeline(o, setup, s, timeline);
  report.close();
  if (o.no_plots) return swarm::cli::kExitOk;
  return plot(o);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reproduces the paper's ablation in process: each player against the enemy with colours alternated, win "
               "rates overall and per side, reward, jitter, deadlock, plots; --compare A B: a paired comparison.",
               "swarm eval"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&] { return run(o); });
}
