// `swarm train`: PPO on the compound network (or the linear PFSM-RL policy) in process,
// against the FSM enemy. Checkpoints after every episode (resume with --resume), a progress
// line per episode, a CSV log.
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>

#include "swarm/cc/distributed.hpp"
#include "swarm/cc/learners.hpp"
#include "swarm/cc/trainer.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"

namespace {

struct Options {
  std::string config_file, out = "runs/model.pt", log_file, linear_out, model_out, log_level = "info";
  int episodes = 0, threads = 0, matches = 0, workers = 0, learners = 1, rank = 0;
  std::string store = "127.0.0.1:29500", learner_interface = "lo";
  double worker_timeout_s = 5, wait_s = 120;
  swarm::cli::DdsFlags dds;
  std::vector<int> sizes;
  std::uint64_t seed = 0;
  bool resume = false, linear = false;
  swarm::cli::ScenarioFlags scenario;

  void add(CLI::App& app) {
    app.add_option("--config", config_file, "training config (default: train/ppo.yaml)")
        ->transform(swarm::cli::data_file());
    app.add_option("-o,--output", out, "checkpoint to write after every episode")->capture_default_str();
    app.add_option("--log", log_file, "per-episode CSV log (default: OUTPUT with .csv)");
    app.add_option("--episodes", episodes, "episodes (overrides the config)")
        ->check(swarm::cli::in_range(swarm::limits::kEpisodes));
    app.add_option("--matches", matches, "matches per episode (overrides the config)")
        ->check(swarm::cli::in_range(swarm::limits::kMatches));
    app.add_option("--sizes", sizes, "team sizes, one per episode in turn (overrides the config)")
        ->check(swarm::cli::in_range(swarm::limits::kTeamSize));
    app.add_option("--seed", seed, "seed (overrides the config)");
    app.add_option("--threads", threads, "torch threads (overrides the config)")
        ->check(swarm::cli::in_range(swarm::limits::kThreads));
    app.add_flag("--resume", resume, "continue from OUTPUT if it exists");
    app.add_flag("--linear", linear, "train PFSM-RL's linear policy instead of the network");
    app.add_option("--export-model", model_out,
                   "also write the network alone (no optimiser state: smaller) at the end");
    app.add_option("--export-linear", linear_out, "with --linear: also write the policy for `swarm agent --policy`");
    app.add_option("--workers", workers,
                   "play the matches on rollout workers (`swarm rollout`, on this host or others) over DDS: wait for "
                   "this many before the first episode (0: in process)")
        ->check(swarm::cli::in_range(swarm::limits::kWorkers));
    app.add_option("--worker-timeout", worker_timeout_s,
                   "with --workers: seconds without a heartbeat after which a worker is dead")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kWorkerTimeoutS));
    app.add_option("--wait", wait_s,
                   "with --workers: seconds to wait for the first workers, or for any when none is left")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kDurationS));
    app.add_option("--learners", learners,
                   "data-parallel learners: this many `swarm train` processes (one per --rank) share each update's "
                   "gradients (c10d, Gloo)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kLearners));
    app.add_option("--rank", rank,
                   "with --learners: this process's rank (0: the lead, which plays or has workers play, "
                   "writes the checkpoint and the log)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::Range<int>{0, swarm::limits::kLearners.hi - 1}));
    app.add_option("--store", store, "with --learners: HOST:PORT of the rendezvous store (rank 0 serves it)")
        ->capture_default_str();
    app.add_option("--learner-interface", learner_interface,
                   "with --learners: the network interface the gradients travel on")
        ->capture_default_str();
    scenario.add(app);
    swarm::cli::add_dds_flags(app, dds);
    swarm::cli::add_log_flag(app, log_level);
  }
};

// The training config `path` with the flags' overrides.
swarm::cc::TrainConfig train_config(const Options& o, const std::string& path) {
  auto config = swarm::cc::load_train_config(path);
  if (o.episodes > 0) config.episodes = o.episodes;
  if (o.matches > 0) config.matches_per_episode = o.matches;
  if (!o.sizes.empty()) config.team_sizes = o.sizes;
  if (o.seed > 0) config.seed = o.seed;
  if (o.threads > 0) config.threads = o.threads;
  if (o.linear) config.linear = true;
  if (!o.linear_out.empty() && !config.linear) throw swarm::Error("--export-linear: needs --linear (or linear: true)");
  return config;
}

// The per-episode CSV log, appended to when resuming a run that has both files.
std::ofstream open_log(const Options& o) {
  const bool append = o.resume && std::filesystem::exists(o.out) && std::filesystem::exists(o.log_file);
  std::ofstream csv(o.log_file, append ? std::ios::app : std::ios::trunc);
  if (!csv) throw swarm::Error(o.log_file + ": cannot write the log");
  if (!append)
    csv << "episode,team_size,matches,wins,draws,losses,win_rate,mean_reward,policy_loss,value_loss,entropy,"
           "template_distance,approx_kl,minibatches,samples,inference_ms,seconds,update_seconds,rollout_seconds,"
           "decisions_per_s,centre_win_rate\n";
  return csv;
}

// An episode's row of the CSV log and its progress line on stderr.
void log_episode(std::ofstream& csv, const swarm::cc::EpisodeLog& e, int episodes, double total_s) {
  const double win = static_cast<double>(e.wins) / e.matches;
  csv << fmt::format(
      "{},{},{},{},{},{},{:.4f},{:.4f},{:.5f},{:.5f},{:.4f},{:.5f},{:.6f},{},{},{:.4f},{:.3f},{:.3f},{:.3f},{:.0f},{}"
      "\n",
      e.episode, e.team_size, e.matches, e.wins, e.draws, e.losses, win, e.mean_reward, e.update.policy_loss,
      e.update.value_loss, e.update.entropy, e.update.template_distance, e.update.approx_kl, e.update.minibatches,
      e.update.samples, e.inference_ms, e.seconds, e.update_seconds, e.rollout_seconds, e.decisions_per_s(),
      e.centre_matches ? fmt::format("{:.4f}", static_cast<double>(e.centre_wins) / e.centre_matches) : "");
  csv.flush();
  const int done = e.episode + 1, width = 30;
  const int filled = width * done / episodes;
  const auto centre =
      e.centre_matches ? fmt::format("  centre win {:3.0f}%", 100.0 * e.centre_wins / e.centre_matches) : std::string();
  std::fprintf(
      stderr,
      "\r[%s%s] %d/%d  %dv%d  win %3.0f%%  draw %3.0f%%%s  reward %+6.2f  %.1f s/episode  %.0f decisions/s  %s   ",
      std::string(static_cast<std::size_t>(filled), '#').c_str(),
      std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, episodes, e.team_size, e.team_size,
      100 * win, 100.0 * e.draws / e.matches, centre.c_str(), e.mean_reward, e.seconds, e.decisions_per_s(),
      fmt::format("{:.0f} s", total_s).c_str());
  std::fflush(stderr);
}

// With --workers: per worker its rate in this episode (the decisions the learner used from it
// per second of the rollout time it reported for those orders), what it used in all, the
// model version it holds (its heartbeat) and the lag behind the episode's, the sum, and what
// was dropped.
void log_workers(const swarm::cc::RemoteRollout& remote, const swarm::cc::EpisodeLog& e,
                 std::map<std::uint64_t, std::pair<std::uint64_t, double>>& last) {
  std::string per;
  double total = 0;
  for (const auto& w : remote.workers()) {
    if (w.refused) continue;
    auto& [d0, s0] = last[w.id];
    const double rate = w.used_s > s0 ? static_cast<double>(w.used - d0) / (w.used_s - s0) : 0;
    d0 = w.used;
    s0 = w.used_s;
    total += rate;
    per += fmt::format("{}{} {:.0f}/s used {} (v{}, lag {}{})", per.empty() ? "" : ", ", w.name, rate, w.used,
                       w.model_version, static_cast<int>(e.episode) - static_cast<int>(w.model_version),
                       w.alive ? "" : ", dead");
  }
  std::fprintf(stderr, "\n");  // below the progress line
  spdlog::info(
      "episode {}: {} decisions in {:.2f} s of rollout ({:.0f}/s); workers: {}; sum of their rates {:.0f}/s; "
      "stale trajectories dropped {}, orders reassigned {}",
      e.episode, e.decisions, e.rollout_seconds, e.decisions_per_s(), per, total, remote.stale(), remote.reassigned());
}

// --export-model and --export-linear.
void export_results(const Options& o, swarm::cc::Trainer& trainer) {
  if (!o.model_out.empty()) {
    trainer.ppo().save_model(o.model_out, trainer.next_episode());
    spdlog::info("model written to {}", o.model_out);
  }
  if (!o.linear_out.empty()) {
    swarm::agent::LinearPolicy p = swarm::cc::export_linear(trainer.ppo().net());
    swarm::agent::save_linear_policy(p, o.linear_out);
    spdlog::info("linear policy written to {}", o.linear_out);
  }
}

// "HOST:PORT" of --store.
std::pair<std::string, int> store_address(const std::string& text) {
  const auto colon = text.rfind(':');
  int port = -1;
  if (colon != std::string::npos && colon > 0) {
    try {
      std::size_t used = 0;
      port = std::stoi(text.substr(colon + 1), &used);
      if (used != text.size() - colon - 1) port = -1;
    } catch (const std::exception&) {
      port = -1;
    }
  }
  if (port < 1 || port > 65535)
    throw swarm::Error(fmt::format("--store: '{}' is not HOST:PORT (a port 1-65535)", text));
  return {text.substr(0, colon), port};
}

int run(Options& o) {
  swarm::cli::setup_logging(o.log_level);
  const std::string path = o.config_file.empty() ? swarm::data::find("train/ppo.yaml") : o.config_file;
  const auto config = train_config(o, path);
  const bool lead = o.rank == 0;
  if (o.rank >= o.learners)
    throw swarm::Error(fmt::format("--rank: {} is not below --learners {}", o.rank, o.learners));
  if (!lead && o.workers > 0) throw swarm::Error("--workers: only rank 0 (the lead learner) has workers");
  if ((o.workers > 0 || o.learners > 1) && config.es.population > 0)
    throw swarm::Error(path + ": es: the evolution strategy trains in one process only (no --workers, no --learners)");
  if (!config.scenario.empty() && o.scenario.file.empty()) o.scenario.file = config.scenario;
  auto s = o.scenario.load();
  torch::set_num_threads(config.threads);
  if (o.log_file.empty()) o.log_file = o.out.substr(0, o.out.rfind('.')) + ".csv";
  std::ofstream csv;
  if (lead) {
    if (auto dir = std::filesystem::path(o.out).parent_path(); !dir.empty())
      swarm::cli::make_output_dir(dir.string(), "-o");
    csv = open_log(o);
  }
  swarm::cc::Trainer trainer(config, s);
  std::unique_ptr<swarm::cc::LearnerGroup> group;
  if (o.learners > 1) {
    swarm::cc::LearnerGroupOptions go;
    std::tie(go.store_host, go.store_port) = store_address(o.store);
    go.rank = o.rank;
    go.size = o.learners;
    go.interface = o.learner_interface;
    go.timeout_s = o.wait_s;
    spdlog::info("learners: rank {} of {}, joining at {} (gradients on {})", o.rank, o.learners, o.store,
                 o.learner_interface);
    group = std::make_unique<swarm::cc::LearnerGroup>(go);
    trainer.ppo().set_sync(group.get());
    spdlog::info("learners: all {} ranks are in", o.learners);
  }
  std::unique_ptr<swarm::cc::RemoteRollout> remote;
  if (o.workers > 0) {
    swarm::cc::LearnerOptions lo;
    lo.workers = o.workers;
    lo.worker_timeout_s = o.worker_timeout_s;
    lo.wait_s = o.wait_s;
    remote = std::make_unique<swarm::cc::RemoteRollout>(config, s, o.dds.options("swarm-train"), lo);
    spdlog::info("learner: {}", remote->describe());
  }
  // Where the episodes' matches are played: on the workers, or here; the other ranks get the
  // lead's rollout.
  auto play = [&](const swarm::cc::EpisodePlan& plan, swarm::cc::PolicyNet& net) {
    if (remote) return remote->play(plan, trainer.ppo().model_bytes(plan.episode), &swarm::cli::g_stop);
    return swarm::cc::play_rollout(trainer.config(), trainer.scenario(), plan.team_size, net, plan.matches);
  };
  if (!group && remote) trainer.set_rollout_source(play);
  if (group && lead)
    trainer.set_rollout_source([&](const swarm::cc::EpisodePlan& plan, swarm::cc::PolicyNet& net) {
      auto r = play(plan, net);
      group->broadcast(swarm::cc::encode_rollout(r));
      return r;
    });
  if (group && !lead)
    trainer.set_rollout_source([&](const swarm::cc::EpisodePlan&, swarm::cc::PolicyNet&) {
      return swarm::cc::decode_rollout(group->broadcast({}));
    });
  if (lead && o.resume && std::filesystem::exists(o.out)) trainer.resume(o.out);
  if (group) {
    const auto state = group->broadcast(lead ? trainer.state() : std::string());
    if (!lead) trainer.set_state(state, "rank 0's state");
  }
  spdlog::info("training {} ({}), episodes {} to {} of {} matches, sizes {}, {} threads, against {}; checkpoint {}",
               config.linear ? "the linear policy (pfsm-rl)" : "the compound network (pfsm-drl)", path,
               trainer.next_episode(), config.episodes, config.matches_per_episode, fmt::join(config.team_sizes, ","),
               config.threads, config.enemy, lead ? o.out : "(rank 0's)");
  swarm::cli::install_signal_handlers();
  double total_s = 0;
  std::map<std::uint64_t, std::pair<std::uint64_t, double>> last;  // per worker: decisions, rollout seconds
  try {
    trainer.run(
        lead ? o.out : "", false,
        [&](const swarm::cc::EpisodeLog& e) {
          total_s += e.seconds;
          if (!lead) {
            spdlog::info("rank {}: episode {} updated in {:.2f} s ({} samples)", o.rank, e.episode, e.update_seconds,
                         e.update.samples);
            return;
          }
          log_episode(csv, e, config.episodes, total_s);
          if (group) {
            std::fprintf(stderr, "\n");
            spdlog::info("episode {}: update {:.2f} s over {} learners", e.episode, e.update_seconds, o.learners);
          }
          if (remote) log_workers(*remote, e, last);
        },
        &swarm::cli::g_stop);
  } catch (const swarm::Error& e) {
    if (!remote && !group) throw;
    // The workers' or the other learners' side failed (none came, all died, Ctrl-C while
    // waiting): the checkpoint holds every finished episode.
    std::fprintf(stderr, "\n");
    spdlog::error("{}; {} episode(s) trained{}", e.what(), trainer.next_episode(),
                  lead ? fmt::format(", in the checkpoint {}: continue with --resume", o.out) : "");
    return swarm::cli::kExitFailed;
  }
  if (lead) std::fprintf(stderr, "\n");
  if (remote) remote->finish();
  if (swarm::cli::g_stop) spdlog::warn("stopped at episode {}; continue with --resume", trainer.next_episode());
  if (lead) export_results(o, trainer);
  spdlog::info("{} episodes in {:.0f} s{}", trainer.next_episode(), total_s,
               lead ? fmt::format("; model {}, log {}", o.out, o.log_file) : "");
  return swarm::cli::g_stop ? swarm::cli::kExitFailed : swarm::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Trains the network that serves P (PPO against the FSM enemy; matches in process, or on rollout workers with "
      "--workers).",
      "swarm train"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&] { return run(o); });
}
