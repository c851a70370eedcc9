// `swarm train`: PPO on the compound network (or the linear PFSM-RL policy) in process,
// against the FSM enemy. Checkpoints after every episode (resume with --resume), a progress
// line per episode, a CSV log.
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <cstdio>
#include <fstream>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/cc/trainer.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Trains the network that serves P (PPO, in process, against the FSM enemy).", "swarm train"};
  std::string config_file, out = "runs/model.pt", log_file, linear_out, model_out, log_level = "info";
  int episodes = 0, threads = 0, matches = 0;
  std::vector<int> sizes;
  std::uint64_t seed = 0;
  bool resume = false, linear = false;
  swarm::cli::ScenarioFlags scenario;
  app.add_option("--config", config_file, "training config (default: deploy/train/ppo.yaml)");
  app.add_option("-o,--output", out, "checkpoint to write after every episode")->capture_default_str();
  app.add_option("--log", log_file, "per-episode CSV log (default: OUTPUT with .csv)");
  app.add_option("--episodes", episodes, "episodes (overrides the config)");
  app.add_option("--matches", matches, "matches per episode (overrides the config)");
  app.add_option("--sizes", sizes, "team sizes, one per episode in turn (overrides the config)");
  app.add_option("--seed", seed, "seed (overrides the config)");
  app.add_option("--threads", threads, "torch threads (overrides the config)");
  app.add_flag("--resume", resume, "continue from OUTPUT if it exists");
  app.add_flag("--linear", linear, "train PFSM-RL's linear policy instead of the network");
  app.add_option("--export-model", model_out, "also write the network alone (no optimiser state: smaller) at the end");
  app.add_option("--export-linear", linear_out, "with --linear: also write the policy for `swarm agent --policy`");
  scenario.add(app);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    const std::string path = config_file.empty() ? swarm::cli::project_file("deploy/train/ppo.yaml") : config_file;
    auto config = swarm::cc::load_train_config(path);
    if (episodes > 0) config.episodes = episodes;
    if (matches > 0) config.matches_per_episode = matches;
    if (!sizes.empty()) config.team_sizes = sizes;
    if (seed > 0) config.seed = seed;
    if (threads > 0) config.threads = threads;
    if (linear) config.linear = true;
    if (!linear_out.empty() && !config.linear) throw swarm::Error("--export-linear: needs --linear (or linear: true)");
    if (!config.scenario.empty() && scenario.file.empty()) scenario.file = config.scenario;
    auto s = scenario.load();
    torch::set_num_threads(config.threads);
    if (log_file.empty()) log_file = out.substr(0, out.rfind('.')) + ".csv";
    if (auto dir = std::filesystem::path(out).parent_path(); !dir.empty()) std::filesystem::create_directories(dir);
    const bool append = resume && std::filesystem::exists(out) && std::filesystem::exists(log_file);
    std::ofstream csv(log_file, append ? std::ios::app : std::ios::trunc);
    if (!csv) throw swarm::Error(log_file + ": cannot write the log");
    if (!append)
      csv << "episode,team_size,matches,wins,draws,losses,win_rate,mean_reward,policy_loss,value_loss,entropy,"
             "template_distance,approx_kl,minibatches,samples,inference_ms,seconds,update_seconds\n";
    swarm::cc::Trainer trainer(config, s);
    spdlog::info("training {} ({}), {} episodes of {} matches, sizes {}, {} threads, against {}; checkpoint {}",
                 config.linear ? "the linear policy (pfsm-rl)" : "the compound network (pfsm-drl)", path, config.episodes,
                 config.matches_per_episode, fmt::join(config.team_sizes, ","), config.threads, config.enemy, out);
    swarm::cli::install_signal_handlers();
    double total_s = 0;
    trainer.run(out, resume, [&](const swarm::cc::EpisodeLog& e) {
      total_s += e.seconds;
      const double win = static_cast<double>(e.wins) / e.matches;
      csv << fmt::format("{},{},{},{},{},{},{:.4f},{:.4f},{:.5f},{:.5f},{:.4f},{:.5f},{:.6f},{},{},{:.4f},{:.3f},{:.3f}\n", e.episode,
                         e.team_size, e.matches, e.wins, e.draws, e.losses, win, e.mean_reward, e.update.policy_loss,
                         e.update.value_loss, e.update.entropy, e.update.template_distance, e.update.approx_kl,
                         e.update.minibatches, e.update.samples, e.inference_ms, e.seconds, e.update_seconds);
      csv.flush();
      const int done = e.episode + 1, width = 30;
      const int filled = width * done / config.episodes;
      std::fprintf(stderr, "\r[%s%s] %d/%d  %dv%d  win %3.0f%%  draw %3.0f%%  reward %+6.2f  %.1f s/episode  %s   ",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, config.episodes, e.team_size,
                   e.team_size, 100 * win, 100.0 * e.draws / e.matches, e.mean_reward, e.seconds,
                   fmt::format("{:.0f} s", total_s).c_str());
      std::fflush(stderr);
    }, &swarm::cli::g_stop);
    std::fprintf(stderr, "\n");
    if (swarm::cli::g_stop) spdlog::warn("stopped at episode {}; continue with --resume", trainer.next_episode());
    if (!model_out.empty()) {
      trainer.ppo().save_model(model_out, trainer.next_episode());
      spdlog::info("model written to {}", model_out);
    }
    if (!linear_out.empty()) {
      swarm::agent::LinearPolicy p = swarm::cc::export_linear(trainer.ppo().net());
      swarm::agent::save_linear_policy(p, linear_out);
      spdlog::info("linear policy written to {}", linear_out);
    }
    spdlog::info("{} episodes in {:.0f} s; model {}, log {}", trainer.next_episode(), total_s, out, log_file);
    return swarm::cli::g_stop ? swarm::cli::kExitFailed : swarm::cli::kExitOk;
  });
}
