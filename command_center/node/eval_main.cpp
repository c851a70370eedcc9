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

// Key-value pairs of the lines of `file` that start with `head` ("match 1 seed 1 outcome ...").
std::vector<std::map<std::string, std::string>> lines_of(const std::string& file, const std::string& head) {
  std::vector<std::map<std::string, std::string>> v;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string k, val;
    if (!(ss >> k) || k != head) continue;
    std::map<std::string, std::string> m;
    ss >> val;
    m[head] = val;
    while (ss >> k >> val) m[k] = val;
    v.push_back(std::move(m));
  }
  return v;
}

// The same games through the DDS processes: `swarm launch` of a generated manifest (lockstep).
cc::EvalRow dds_row(const std::string& decider, int size, int games, std::uint64_t seed, const std::string& model,
                    const std::string& policy, const std::string& enemy, double period_s, const std::string& scenario,
                    const std::string& dir, int domain) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  auto manifest = dir + "/manifest.yaml";
  std::ofstream m(manifest);
  m << "name: eval-" << decider << "-" << size << "\nscenario: " << scenario << "\nteam_size: " << size
    << "\nmatches: " << games << "\nseed: " << seed << "\nlockstep: true\nbackend: cyclone\ndecision_period_s: " << period_s
    << "\nred: {decider: " << decider;
  if (decider == "pfsm-drl" && !model.empty()) m << ", model: " << fs::absolute(model).string();
  if (decider == "pfsm-rl" && !policy.empty()) m << ", policy: " << fs::absolute(policy).string();
  m << "}\nblue: {decider: " << enemy << "}\n";
  m.close();
  auto bin = fs::read_symlink("/proc/self/exe").parent_path();
  auto cmd = fmt::format("'{}' '{}' --run-dir '{}/run' --domain {} --log-level warn > '{}/launch.out' 2>&1",
                         (bin / "swarm-launch").string(), manifest, dir, domain, dir);
  if (std::system(cmd.c_str()) != 0) throw swarm::Error(fmt::format("--dds: {} failed (see {}/launch.out)", cmd, dir));
  cc::EvalRow row;
  row.decider = decider;
  row.team_size = size;
  std::map<std::string, std::vector<std::map<std::string, std::string>>> figures;
  for (int i = 1; i <= size; ++i)
    for (auto& f : lines_of(fmt::format("{}/run/agent-{:02d}.log", dir, i), "figures")) figures[f["figures"]].push_back(f);
  for (auto& x : lines_of(dir + "/run/bridge.log", "match")) {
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
    const auto& fs_ = figures[x["match"]];
    for (const auto& f : fs_) {
      g.switches_per_min += std::stod(f.at("switches_per_min")) / static_cast<double>(fs_.size());
      g.oscillations += std::stod(f.at("oscillations")) / static_cast<double>(fs_.size());
      g.deadlock += std::stod(f.at("deadlock")) / static_cast<double>(fs_.size());
    }
    row.games.push_back(g);
  }
  if (static_cast<int>(row.games.size()) != games)
    throw swarm::Error(fmt::format("--dds: {} of {} matches reported (see {}/run/bridge.log)", row.games.size(), games, dir));
  return row;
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
  bool no_plots = false, dds = false;
  int domain = 60;
  swarm::cli::ScenarioFlags scenario;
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
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    torch::set_num_threads(1);
    auto s = scenario.load();
    const std::string cfg = config_file.empty() ? swarm::cli::project_file("deploy/train/ppo.yaml") : config_file;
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
    md << "# Ablation: red's decider against the " << enemy << " (blue), " << games << " games each"
       << (dds ? ", through the DDS processes (lockstep)" : ", in process") << "\n\n"
       << "Scenario " << s.name << "; model " << (model_file.empty() ? "none (P^t)" : model_file) << " (version "
       << (model ? model->version : 0) << "); linear policy " << (linear_file.empty() ? "none (P^t)" : linear_file)
       << "; seeds " << seed << ".." << seed + static_cast<std::uint64_t>(games) - 1 << ".\n\n"
       << "| decider | size | win rate | 95% CI | draws | losses | mean reward | shots | switches/min | oscillations/agent | deadlock |\n"
       << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    std::uint64_t timeline_seed = seed;
    for (int size : sizes)
      for (const auto& d : deciders) {
        auto kind = ag::parse_decider(d);
        auto row = dds ? dds_row(d, size, games, seed, model_file, linear_file, enemy, period_s,
                                 scenario.file.empty() ? "deploy/scenarios/paper-3v3.yaml" : scenario.file,
                                 fmt::format("{}/dds/{}-{}", out_dir, d, size), domain)
                       : cc::evaluate(s, kind, setup, size, games, seed);
        if (size == sizes.front() && d == deciders.front())
          for (const auto& g : row.games)
            if (g.outcome != swarm::msg::MatchOutcome::draw) {  // a decided match shows more states
              timeline_seed = g.seed;
              break;
            }
        auto [lo, hi] = ag::wilson(row.wins(), games);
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
      o.seed = timeline_seed;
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
      tl << "time_s,vehicle,team,state,seed\n";
      for (const auto& x : states)
        tl << fmt::format("{:.2f},{},{},{},{}\n", x.time_s, x.id, x.id <= t.red.count ? "red" : "blue", ag::index(x.state) + 1,
                          timeline_seed);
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
