// `swarm eval`: the paper's ablation. PFSM-DRL (the network), PFSM-RL (the linear policy),
// FSM and if-else, each as red against the FSM, in 3v3, 5v5 and 10v10, N games each with
// distinct seeds; writes a report folder (results.md, games.csv, timeline.csv and the plots).
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "scenario_flags.hpp"
#include "swarm/cc/evaluate.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/dds/error.hpp"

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reproduces the paper's ablation in process: win rates, reward, jitter, deadlock, plots.", "swarm eval"};
  std::string model_file, linear_file, out_dir = "runs/report", enemy = "fsm", log_level = "info", config_file;
  std::vector<std::string> deciders{"pfsm-drl", "pfsm-rl", "fsm", "ifelse"}, train_logs, linear_logs;
  std::vector<int> sizes{3, 5, 10};
  int games = 50;
  std::uint64_t seed = 100000;
  double period_s = 0.2;
  bool no_plots = false;
  swarm::sim::ScenarioFlags scenario;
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
  scenario.add(app);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    torch::set_num_threads(1);
    auto s = scenario.load();
    std::string cfg = config_file;
    if (cfg.empty()) {
      cfg = "deploy/train/ppo.yaml";
      if (!std::ifstream(cfg)) cfg = std::string(SWARM_SOURCE_DIR) + "/" + cfg;
    }
    cc::EvalSetup setup;
    setup.reward = cc::load_train_config(cfg).reward;
    setup.enemy = ag::parse_decider(enemy);
    setup.decision_period_s = period_s;
    std::optional<cc::LoadedModel> model;
    if (!model_file.empty()) {
      model = cc::load_model(model_file);
      setup.network = &model->net;
    }
    if (!linear_file.empty()) setup.linear = ag::load_linear_policy(linear_file);
    for (const auto& d : deciders) ag::parse_decider(d);  // names checked before any game
    std::filesystem::create_directories(out_dir);
    std::ofstream csv(out_dir + "/games.csv");
    if (!csv) throw swarm::Error(out_dir + "/games.csv: cannot write");
    csv << "decider,team_size,seed,outcome,ticks,reward,shots,red_alive,blue_alive,switches_per_min,oscillations,deadlock,"
           "cooperate,support\n";
    std::ofstream md(out_dir + "/results.md");
    md << "# Ablation: red's decider against the " << enemy << " (blue), " << games << " games each\n\n"
       << "Scenario " << s.name << "; model " << (model_file.empty() ? "none (P^t)" : model_file) << " (version "
       << (model ? model->version : 0) << "); linear policy " << (linear_file.empty() ? "none (P^t)" : linear_file)
       << "; seeds " << seed << ".." << seed + static_cast<std::uint64_t>(games) - 1 << ".\n\n"
       << "| decider | size | win rate | 95% CI | draws | losses | mean reward | shots | switches/min | oscillations/agent | deadlock |\n"
       << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (int size : sizes)
      for (const auto& d : deciders) {
        auto kind = ag::parse_decider(d);
        auto row = cc::evaluate(s, kind, setup, size, games, seed);
        auto [lo, hi] = cc::wilson(row.wins(), games);
        for (const auto& g : row.games)
          csv << fmt::format("{},{},{},{},{},{:.4f},{},{},{},{:.3f},{:.3f},{:.5f},{:.4f},{:.4f}\n", d, size, g.seed,
                             outcome_name(g.outcome), g.ticks, g.reward, g.shots, g.red_alive, g.blue_alive,
                             g.switches_per_min, g.oscillations, g.deadlock, g.cooperate, g.support);
        md << fmt::format("| {} | {}v{} | {:.0f}% | {:.0f}-{:.0f}% | {} | {} | {:.2f} | {:.1f} | {:.1f} | {:.2f} | {:.2f}% |\n", d,
                          size, size, 100.0 * row.wins() / games, 100 * lo, 100 * hi, row.draws(), row.losses(),
                          row.mean(&cc::GameFigures::reward), row.mean(&cc::GameFigures::shots_d),
                          row.mean(&cc::GameFigures::switches_per_min), row.mean(&cc::GameFigures::oscillations),
                          100 * row.mean(&cc::GameFigures::deadlock));
        spdlog::info("{:8} {:2}v{:<2}: win {:3.0f}% ({:.0f}-{:.0f}%), draws {}, losses {}, {:.1f} switches/min", d, size, size,
                     100.0 * row.wins() / games, 100 * lo, 100 * hi, row.draws(), row.losses(),
                     row.mean(&cc::GameFigures::switches_per_min));
      }
    // One match's state timeline (the paper's Fig. 9 c-d): the first decider, smallest size.
    {
      auto t = s;
      t.red.count = t.blue.count = sizes.front();
      ag::MatchOptions o;
      o.seed = seed;
      o.red.decider = ag::parse_decider(deciders.front());
      o.red.decision_period_s = o.blue.decision_period_s = period_s;
      if (o.red.decider == ag::DeciderKind::pfsm_rl) o.red.decider_config.policy = setup.linear;
      o.blue.decider = setup.enemy;
      cc::RolloutServer server(swarm::msg::Team::red, setup.reward,
                               o.red.decider == ag::DeciderKind::pfsm_drl ? setup.network : nullptr, false, seed);
      o.red_server = &server;
      std::vector<ag::MatchOptions::StateSample> states;
      o.states = &states;
      ag::play_match(t, o);
      std::ofstream tl(out_dir + "/timeline.csv");
      tl << "time_s,vehicle,team,state\n";
      for (const auto& x : states)
        tl << fmt::format("{:.2f},{},{},{}\n", x.time_s, x.id, x.id <= t.red.count ? "red" : "blue", ag::index(x.state) + 1);
    }
    md << "\nwin rate: red wins / games; mean reward: red's per agent and game (deploy/train/ppo.yaml's weights); "
          "oscillations: A->B->A within 1 s; deadlock: the share of alive time spent in a state the rules would leave.\n";
    md.close();
    csv.close();
    spdlog::info("tables: {}/results.md, {}/games.csv", out_dir, out_dir);
    if (no_plots) return swarm::cli::kExitOk;
    std::string script = std::string(SWARM_SOURCE_DIR) + "/command_center/plots/report.py";
    std::string cmd = "/usr/bin/python3 '" + script + "' '" + out_dir + "'";
    if (!train_logs.empty()) cmd += " --train-logs " + fmt::format("'{}'", fmt::join(train_logs, "' '"));
    if (!linear_logs.empty()) cmd += " --linear-logs " + fmt::format("'{}'", fmt::join(linear_logs, "' '"));
    if (std::system(cmd.c_str()) != 0) {
      spdlog::error("the plots failed ({}); the tables are written", cmd);
      return swarm::cli::kExitFailed;
    }
    spdlog::info("plots: {}/*.png", out_dir);
    return swarm::cli::kExitOk;
  });
}
