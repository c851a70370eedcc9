// `swarm eval`: the paper's ablation. PFSM-DRL (the network), PFSM-RL (the linear policy),
// FSM and if-else, each as red against the FSM, in 3v3, 5v5 and 10v10, N games each with
// distinct seeds; writes a report folder (results.md, games.csv, timeline.csv and the plots).
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <filesystem>
#include <fstream>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/cc/evaluate.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

namespace {

namespace ag = swarm::agent;
namespace cc = swarm::cc;

std::string outcome_name(swarm::msg::MatchOutcome o) {
  switch (o) {
    case swarm::msg::MatchOutcome::red_win: return "red";
    case swarm::msg::MatchOutcome::blue_win: return "blue";
    case swarm::msg::MatchOutcome::draw: return "draw";
    default: return "none";
  }
}

struct Options {
  std::string model_file, linear_file, out_dir = "runs/report", enemy = "fsm", log_level = "info", config_file;
  std::vector<std::string> deciders{"pfsm-drl", "pfsm-rl", "fsm", "ifelse"}, train_logs, linear_logs;
  std::vector<int> sizes{3, 5, 10};
  int games = 50;
  std::uint64_t seed = 100000;
  double period_s = 0.2;
  bool no_plots = false, dds = false;
  int domain = 60;
  swarm::cli::ScenarioFlags scenario;

  void add(CLI::App& app) {
    app.add_option("--model", model_file, "pfsm-drl's network (swarm train's checkpoint); P^t without one");
    app.add_option("--policy", linear_file, "pfsm-rl's linear policy (swarm train --linear --export-linear); P^t without one");
    app.add_option("--deciders", deciders, "red's deciders to evaluate")->delimiter(',')->capture_default_str();
    app.add_option("--sizes", sizes, "team sizes")->delimiter(',')->capture_default_str();
    app.add_option("--games", games, "games per decider and size (seeds SEED, SEED+1, ...)")->capture_default_str();
    app.add_option("--seed", seed, "first game's seed")->capture_default_str();
    app.add_option("--enemy", enemy, "blue's decider")->capture_default_str();
    app.add_option("--decision-period", period_s, "seconds between decisions")->capture_default_str();
    app.add_option("--train-logs", train_logs, "swarm train CSV logs of pfsm-drl (one per training seed) for the curves")->delimiter(',');
    app.add_option("--linear-logs", linear_logs, "the same for pfsm-rl")->delimiter(',');
    app.add_option("--config", config_file, "training config whose reward weights score the games (default: deploy/train/ppo.yaml)");
    app.add_option("-o,--output", out_dir, "report folder")->capture_default_str();
    app.add_flag("--no-plots", no_plots, "write the tables only");
    app.add_flag("--dds", dds, "play through the DDS processes (swarm launch, lockstep) instead of in process");
    app.add_option("--domain", domain, "--dds: the DDS domain id")->capture_default_str();
    scenario.add(app);
    swarm::cli::add_log_flag(app, log_level);
  }
};

// A lockstep manifest for `swarm launch` of the games of `decider` in `size`v`size`; its path.
std::string write_manifest(const Options& o, const std::string& decider, int size, const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string scenario = o.scenario.file.empty() ? "deploy/scenarios/paper-3v3.yaml" : o.scenario.file;
  auto manifest = dir + "/manifest.yaml";
  std::ofstream m(manifest);
  m << "name: eval-" << decider << "-" << size << "\nscenario: " << scenario << "\nteam_size: " << size
    << "\nmatches: " << o.games << "\nseed: " << o.seed << "\nlockstep: true\nbackend: cyclone\ndecision_period_s: "
    << o.period_s << "\nred: {decider: " << decider;
  if (decider == "pfsm-drl" && !o.model_file.empty()) m << ", model: " << fs::absolute(o.model_file).string();
  if (decider == "pfsm-rl" && !o.linear_file.empty()) m << ", policy: " << fs::absolute(o.linear_file).string();
  m << "}\nblue: {decider: " << o.enemy << "}\n";
  return manifest;
}

// One game from the bridge's `match` line and the agents' `figures` lines of that match.
cc::GameFigures game_of(std::map<std::string, std::string>& x, const std::vector<std::map<std::string, std::string>>& figures) {
  cc::GameFigures g;
  g.seed = std::stoull(x["seed"]);
  auto o = x["outcome"];
  g.outcome = o == "OUTCOME_RED_WIN" ? swarm::msg::MatchOutcome::red_win
              : o == "OUTCOME_BLUE_WIN" ? swarm::msg::MatchOutcome::blue_win : swarm::msg::MatchOutcome::draw;
  g.ticks = static_cast<std::uint32_t>(std::stoul(x["ticks"]));
  g.shots = std::stoi(x["red_shots"]);
  g.shots_d = g.shots;
  g.red_alive = std::stoi(x["red_alive"]);
  g.blue_alive = std::stoi(x["blue_alive"]);
  g.reward = std::nan("");  // the reward needs the in-process referee's events per agent
  for (const auto& f : figures) {
    g.switches_per_min += std::stod(f.at("switches_per_min")) / static_cast<double>(figures.size());
    g.oscillations += std::stod(f.at("oscillations")) / static_cast<double>(figures.size());
    g.deadlock += std::stod(f.at("deadlock")) / static_cast<double>(figures.size());
  }
  return g;
}

// The same games through the DDS processes: `swarm launch` of a generated manifest (lockstep).
cc::EvalRow dds_row(const Options& o, const std::string& decider, int size) {
  namespace fs = std::filesystem;
  const std::string dir = fmt::format("{}/dds/{}-{}", o.out_dir, decider, size);
  fs::create_directories(dir);
  const auto manifest = write_manifest(o, decider, size, dir);
  auto bin = fs::read_symlink("/proc/self/exe").parent_path();
  auto cmd = fmt::format("'{}' '{}' --run-dir '{}/run' --domain {} --log-level warn > '{}/launch.out' 2>&1",
                         (bin / "swarm-launch").string(), manifest, dir, o.domain, dir);
  if (std::system(cmd.c_str()) != 0) throw swarm::Error(fmt::format("--dds: {} failed (see {}/launch.out)", cmd, dir));
  cc::EvalRow row;
  row.decider = decider;
  row.team_size = size;
  std::map<std::string, std::vector<std::map<std::string, std::string>>> figures;
  for (int i = 1; i <= size; ++i)
    for (auto& f : swarm::cli::read_tagged_lines(fmt::format("{}/run/agent-{:02d}.log", dir, i), "figures")) figures[f["figures"]].push_back(f);
  for (auto& x : swarm::cli::read_tagged_lines(dir + "/run/bridge.log", "match")) row.games.push_back(game_of(x, figures[x["match"]]));
  if (static_cast<int>(row.games.size()) != o.games)
    throw swarm::Error(fmt::format("--dds: {} of {} matches reported (see {}/run/bridge.log)", row.games.size(), o.games, dir));
  return row;
}

// What the games are played with: the reward weights, the enemy, the network (kept in
// `model`) and the linear policy the flags name. Checks the deciders' names before any game.
cc::EvalSetup make_setup(const Options& o, std::optional<cc::LoadedModel>& model) {
  const std::string cfg = o.config_file.empty() ? swarm::cli::project_file("deploy/train/ppo.yaml") : o.config_file;
  cc::EvalSetup setup;
  setup.reward = cc::load_train_config(cfg).reward;
  setup.enemy = ag::parse_decider(o.enemy);
  setup.decision_period_s = o.period_s;
  if (!o.model_file.empty()) {
    model = cc::load_model(o.model_file);
    setup.network = &model->net;
  }
  if (!o.linear_file.empty()) setup.linear = ag::load_linear_policy(o.linear_file);
  for (const auto& d : o.deciders) ag::parse_decider(d);
  return setup;
}

// results.md and games.csv in the report folder: their headers, a row per decider and size,
// and results.md's closing notes.
class Report {
 public:
  Report(const Options& o, const swarm::sim::Scenario& s, const std::optional<cc::LoadedModel>& model) : o_(o) {
    std::filesystem::create_directories(o.out_dir);
    csv_.open(o.out_dir + "/games.csv");
    if (!csv_) throw swarm::Error(o.out_dir + "/games.csv: cannot write");
    csv_ << "decider,team_size,seed,outcome,ticks,reward,shots,red_alive,blue_alive,switches_per_min,oscillations,deadlock,"
            "cooperate,support\n";
    md_.open(o.out_dir + "/results.md");
    md_ << "# Ablation: red's decider against the " << o.enemy << " (blue), " << o.games << " games each"
        << (o.dds ? ", through the DDS processes (lockstep)" : ", in process") << "\n\n"
        << "Scenario " << s.name << "; model " << (o.model_file.empty() ? "none (P^t)" : o.model_file) << " (version "
        << (model ? model->version : 0) << "); linear policy " << (o.linear_file.empty() ? "none (P^t)" : o.linear_file)
        << "; seeds " << o.seed << ".." << o.seed + static_cast<std::uint64_t>(o.games) - 1 << ".\n\n"
        << "| decider | size | win rate | 95% CI | draws | losses | mean reward | shots | switches/min | oscillations/agent | deadlock |\n"
        << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  }

  // The games to games.csv, the row to results.md and the log.
  void add(const std::string& d, int size, const cc::EvalRow& row) {
    const int games = o_.games;
    auto [lo, hi] = ag::wilson(row.wins(), games);
    for (const auto& g : row.games)
      csv_ << fmt::format("{},{},{},{},{},{:.4f},{},{},{},{:.3f},{:.3f},{:.5f},{:.4f},{:.4f}\n", d, size, g.seed,
                          outcome_name(g.outcome), g.ticks, g.reward, g.shots, g.red_alive, g.blue_alive,
                          g.switches_per_min, g.oscillations, g.deadlock, g.cooperate, g.support);
    md_ << fmt::format("| {} | {}v{} | {:.0f}% | {:.0f}-{:.0f}% | {} | {} | {:.2f} | {:.1f} | {:.1f} | {:.2f} | {:.2f}% |\n", d,
                       size, size, 100.0 * row.wins() / games, 100 * lo, 100 * hi, row.draws(), row.losses(),
                       row.mean(&cc::GameFigures::reward), row.mean(&cc::GameFigures::shots_d),
                       row.mean(&cc::GameFigures::switches_per_min), row.mean(&cc::GameFigures::oscillations),
                       100 * row.mean(&cc::GameFigures::deadlock));
    spdlog::info("{:8} {:2}v{:<2}: win {:3.0f}% ({:.0f}-{:.0f}%), draws {}, losses {}, {:.1f} switches/min", d, size, size,
                 100.0 * row.wins() / games, 100 * lo, 100 * hi, row.draws(), row.losses(),
                 row.mean(&cc::GameFigures::switches_per_min));
  }

  void close() {
    md_ << "\nwin rate: red wins / games; mean reward: red's per agent and game (deploy/train/ppo.yaml's weights); "
           "oscillations: A->B->A within 1 s; deadlock: the share of alive time spent in a state the rules would leave.\n";
    md_.close();
    csv_.close();
    spdlog::info("tables: {}/results.md, {}/games.csv", o_.out_dir, o_.out_dir);
  }

 private:
  const Options& o_;
  std::ofstream csv_, md_;
};

// Every decider in every size, in process or through DDS, into the report. Returns the seed
// of the state timeline: the first decided game of the first decider in the first size (a
// decided match shows more states), else the first seed.
std::uint64_t play_all(const Options& o, const swarm::sim::Scenario& s, const cc::EvalSetup& setup, Report& report) {
  std::uint64_t timeline_seed = o.seed;
  for (int size : o.sizes)
    for (const auto& d : o.deciders) {
      auto kind = ag::parse_decider(d);
      auto row = o.dds ? dds_row(o, d, size) : cc::evaluate(s, kind, setup, size, o.games, o.seed);
      if (size == o.sizes.front() && d == o.deciders.front())
        for (const auto& g : row.games)
          if (g.outcome != swarm::msg::MatchOutcome::draw) {
            timeline_seed = g.seed;
            break;
          }
      report.add(d, size, row);
    }
  return timeline_seed;
}

// One match's state timeline (the paper's Fig. 9 c-d): the first decider, smallest size.
void write_state_timeline(const Options& o, const swarm::sim::Scenario& s, const cc::EvalSetup& setup,
                          std::uint64_t timeline_seed) {
  auto t = s;
  t.red.count = t.blue.count = o.sizes.front();
  ag::MatchOptions m;
  m.seed = timeline_seed;
  m.red.decider = ag::parse_decider(o.deciders.front());
  m.red.decision_period_s = m.blue.decision_period_s = o.period_s;
  if (m.red.decider == ag::DeciderKind::pfsm_rl) m.red.decider_config.policy = setup.linear;
  m.blue.decider = setup.enemy;
  cc::RolloutServer server(swarm::msg::Team::red, setup.reward,
                           m.red.decider == ag::DeciderKind::pfsm_drl ? setup.network : nullptr, false, o.seed);
  m.red_server = &server;
  std::vector<ag::MatchOptions::StateSample> states;
  m.states = &states;
  ag::play_match(t, m);
  std::ofstream tl(o.out_dir + "/timeline.csv");
  tl << "time_s,vehicle,team,state,seed\n";
  for (const auto& x : states)
    tl << fmt::format("{:.2f},{},{},{},{}\n", x.time_s, x.id, x.id <= t.red.count ? "red" : "blue", ag::index(x.state) + 1,
                      timeline_seed);
}

// The report's plots (command_center/plots/report.py): exit 1 when the script fails.
int plot(const Options& o) {
  std::string script = std::string(SWARM_SOURCE_DIR) + "/command_center/plots/report.py";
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
  std::optional<cc::LoadedModel> model;
  const auto setup = make_setup(o, model);
  Report report(o, s, model);
  const auto timeline_seed = play_all(o, s, setup, report);
  write_state_timeline(o, s, setup, timeline_seed);
  report.close();
  if (o.no_plots) return swarm::cli::kExitOk;
  return plot(o);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reproduces the paper's ablation in process: win rates, reward, jitter, deadlock, plots.", "swarm eval"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&] { return run(o); });
}
