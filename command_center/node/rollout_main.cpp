// `swarm rollout`: a rollout worker of `swarm train --workers N`. It takes the learner's model
// (swarm/train/model) and orders (swarm/train/order), plays the ordered matches with the same
// vectorised rollout as `swarm train`, and publishes each agent's trajectory.
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include "swarm/cc/distributed.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"

namespace {

struct Options {
  swarm::cli::DdsFlags dds;
  std::string config_file, name, log_level = "info";
  int threads = 0;
  double duration_s = 0, heartbeat_s = 0.5;
  bool exit_with_learner = false;
  swarm::cli::ScenarioFlags scenario;

  void add(CLI::App& app) {
    app.add_option("--config", config_file, "training config: the learner's (default: train/ppo.yaml)")
        ->transform(swarm::cli::data_file());
    app.add_option("--name", name, "the worker's name in the learner's log (default: host:pid)");
    app.add_option("--threads", threads, "torch threads (overrides the config)")
        ->check(swarm::cli::in_range(swarm::limits::kThreads));
    app.add_option("--duration", duration_s, "stop after this many seconds (0: until Ctrl-C)")
        ->check(swarm::cli::in_range(swarm::limits::kDurationS));
    app.add_option("--heartbeat", heartbeat_s,
                   "seconds between heartbeats (the learner's --worker-timeout must be longer)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kHeartbeatS));
    app.add_flag("--exit-with-learner", exit_with_learner, "exit once the learner says its run is over");
    scenario.add(app);
    swarm::cli::add_dds_flags(app, dds);
    swarm::cli::add_log_flag(app, log_level);
  }
};

int run(Options& o) {
  swarm::cli::setup_logging(o.log_level);
  const std::string path = o.config_file.empty() ? swarm::data::find("train/ppo.yaml") : o.config_file;
  auto config = swarm::cc::load_train_config(path);
  if (o.threads > 0) config.threads = o.threads;
  if (!config.scenario.empty() && o.scenario.file.empty()) o.scenario.file = config.scenario;
  if (config.es.population > 0)
    throw swarm::Error(path + ": es: the evolution strategy trains in process only (no workers)");
  auto s = o.scenario.load();
  torch::set_num_threads(config.threads);
  swarm::cc::WorkerOptions w;
  w.name = o.name;
  w.heartbeat_s = o.heartbeat_s;
  w.exit_with_learner = o.exit_with_learner;
  w.duration_s = o.duration_s;
  swarm::cc::RolloutWorker worker(config, s, o.dds.options("swarm-rollout"), w);
  spdlog::info("rollout: {}", worker.describe());
  swarm::cli::install_signal_handlers();
  worker.run(swarm::cli::g_stop);
  return swarm::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A rollout worker of `swarm train --workers N`: plays the learner's matches and sends the trajectories.",
               "swarm rollout"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&] { return run(o); });
}
