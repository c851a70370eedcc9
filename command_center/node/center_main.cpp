// `swarm center`: a team's command center. It takes the team's observations, runs the
// network on each batch that arrives together, and publishes each agent's P with the model
// version; it reloads the model file when it changes, without stopping.
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "swarm/agent/match.hpp"
#include "swarm/agent/pfsm.hpp"
#include "swarm/cc/ppo.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = swarm::msg;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Observations of a whole team from real matches (FSM vs FSM, in process): each agent's
// window, teammates and enemies as a decision sees them.
class Collector final : public swarm::agent::MatrixServer {
 public:
  void serve(const std::vector<msg::Observation>& obs, std::vector<std::optional<swarm::agent::Matrix>>&) override {
    if (obs.size() == want && batches.size() < 200) batches.push_back(obs);
  }
  std::size_t want = 0;
  std::vector<std::vector<msg::Observation>> batches;
};

int run_bench(const std::string& model_file) {
  auto model = swarm::cc::load_model(model_file);
  auto s = swarm::sim::load_scenario(swarm::data::find("scenarios/paper-3v3.yaml"));
  std::printf("batched inference of %s (version %u): one call per team decision, ms\n", model_file.c_str(), model.version);
  std::printf("%-6s %-8s %8s %8s %8s %9s\n", "team", "threads", "median", "p99", "max", "enemies");
  for (int n : {3, 5, 10, 20}) {
    s.red.count = s.blue.count = n;
    Collector c;
    c.want = static_cast<std::size_t>(n);
    swarm::agent::MatchOptions o;
    o.red.decider = swarm::agent::DeciderKind::pfsm_drl;
    o.blue.decider = swarm::agent::DeciderKind::fsm;
    o.red_server = &c;
    for (std::uint64_t seed = 1; c.batches.size() < 200 && seed < 50; ++seed) {
      o.seed = seed;
      swarm::agent::play_match(s, o);
    }
    double enemies = 0, count = 0;
    for (const auto& b : c.batches)
      for (const auto& x : b) enemies += static_cast<double>(x.enemies.size()), count += 1;
    for (int threads : {1, 2}) {
      torch::set_num_threads(threads);
      std::vector<double> ms;
      for (int rep = 0; rep < 3; ++rep)
        for (const auto& b : c.batches) {
          std::vector<const msg::Observation*> ptrs;
          for (const auto& x : b) ptrs.push_back(&x);
          auto t0 = std::chrono::steady_clock::now();
          torch::NoGradGuard g;
          auto out = model.net->forward(swarm::cc::make_batch(ptrs, model.net->normaliser()));
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
      std::printf("%-6s %-8d %8.3f %8.3f %8.3f %9.2f\n", fmt::format("{}v{}", n, n).c_str(), threads, percentile(ms, 0.5),
                  percentile(ms, 0.99), percentile(ms, 1.0), count > 0 ? enemies / count : 0.0);
    }
  }
  return swarm::cli::kExitOk;
}

struct Options {
  swarm::cli::DdsFlags dds;
  std::string team_name, model_file, log_level = "info", partition;
  int threads = 1;
  double window_ms = 2, reload_s = 1, run_s = 0, stats_s = 10;
  bool bench = false;

  void add(CLI::App& app) {
    app.add_option("--team", team_name, "red or blue (required unless --bench)");
    app.add_flag("--bench", bench, "measure batched inference for teams of 3, 5, 10 and 20 (1 and 2 threads) and exit");
    app.add_option("--model", model_file, "checkpoint written by swarm train")->required()->transform(swarm::cli::data_file());
    app.add_option("--batch-window", window_ms, "milliseconds to gather a batch after its first observation")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kWaitMs));
    app.add_option("--reload-period", reload_s, "seconds between checks of the model file for a new version")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kPeriodS));
    app.add_option("--threads", threads, "torch threads")->capture_default_str()->check(swarm::cli::in_range(swarm::limits::kThreads));
    app.add_option("--stats-period", stats_s, "seconds between inference-latency log lines")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kPeriodS));
    app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C)")
        ->check(swarm::cli::in_range(swarm::limits::kDurationS));
    app.add_option("--partition", partition, "DDS partition of the team's topics (default: the team's name)");
    swarm::cli::add_dds_flags(app, dds);
    swarm::cli::add_log_flag(app, log_level);
  }
};

std::chrono::milliseconds millis(double s) { return std::chrono::milliseconds(static_cast<long>(s * 1000)); }

// The node: takes the team's observations, runs the network on each batch that arrives
// together and publishes each agent's P; reloads the model file when it changes.
class Center {
 public:
  // Loads --model, then joins the team's topics (throws swarm::Error when either fails).
  explicit Center(const Options& o)
      : o_(o), model_(swarm::cc::load_model(o.model_file)), stamp_(std::filesystem::last_write_time(o.model_file)) {
    spdlog::info("center {}: model {} version {} ({})", o.team_name, o.model_file, model_.version,
                 model_.net->linear() ? "linear" : "compound network");
    participant_ = swarm::dds::Participant::create(o.dds.options("swarm-center-" + o.team_name));
    swarm::dds::EndpointOptions mine;
    mine.partition = o.partition.empty() ? o.team_name : o.partition;
    obs_r_ = participant_.reader<msg::Observation>(swarm::dds::topic::kObservation, mine);
    p_w_ = participant_.writer<msg::TransitionMatrix>(swarm::dds::topic::kTransition, mine);
    spdlog::info("center {}: {}", o.team_name, participant_.describe());
  }

  // Serves until `stop` or --duration.
  void run(const std::atomic<bool>& stop) {
    const auto start = std::chrono::steady_clock::now();
    const auto end = start + millis(o_.run_s);
    next_reload_ = start;
    next_stats_ = start + millis(o_.stats_s);
    while (!stop && (o_.run_s <= 0 || std::chrono::steady_clock::now() < end)) {
      auto now = std::chrono::steady_clock::now();
      if (now >= next_reload_) {
        next_reload_ = now + millis(o_.reload_s);
        reload_if_changed();
      }
      if (now >= next_stats_ && !latency_ms_.empty()) {
        next_stats_ = now + millis(o_.stats_s);
        spdlog::info("center {}: {} P served in {} batches; inference median {:.2f} ms, p99 {:.2f} ms; {} rejected",
                     o_.team_name, served_, batches_, percentile(latency_ms_, 0.5), percentile(latency_ms_, 0.99),
                     rejected_);
        latency_ms_.clear();
      }
      if (!obs_r_.wait(100ms)) continue;
      gather_batch();
      if (!batch_.empty()) serve_batch();
    }
    spdlog::info("center {}: {} P served in {} batches; {} rejected", o_.team_name, served_, batches_, rejected_);
  }

 private:
  // A model file that fails to load keeps the running version.
  void reload_if_changed() {
    std::error_code ec;
    auto t = std::filesystem::last_write_time(o_.model_file, ec);
    if (ec || t == stamp_) return;
    stamp_ = t;
    try {
      auto fresh = swarm::cc::load_model(o_.model_file);
      spdlog::info("center {}: reloaded {}: version {} -> {}", o_.team_name, o_.model_file, model_.version, fresh.version);
      model_ = std::move(fresh);
    } catch (const std::exception& e) {
      spdlog::error("center {}: keeping version {}: {}", o_.team_name, model_.version, e.what());
    }
  }

  // The team decides together: gather what arrives within the window.
  void gather_batch() {
    batch_.clear();
    auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long>(o_.window_ms * 1000));
    do {
      while (auto o = obs_r_.take()) batch_.push_back(std::move(*o));
    } while (std::chrono::steady_clock::now() < until && obs_r_.wait(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                              until - std::chrono::steady_clock::now()) + 1ms));
  }

  // One forward pass for the batch; each agent's P published unless it is not a valid matrix.
  void serve_batch() {
    std::vector<const msg::Observation*> ptrs;
    for (const auto& o : batch_) ptrs.push_back(&o);
    auto t0 = std::chrono::steady_clock::now();
    torch::Tensor P;
    {
      torch::NoGradGuard no_grad;
      P = model_.net->forward(swarm::cc::make_batch(ptrs, model_.net->normaliser())).p.contiguous();
    }
    latency_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++batches_;
    const float* pp = P.data_ptr<float>();
    for (std::size_t i = 0; i < batch_.size(); ++i) {
      msg::TransitionMatrix m;
      m.vehicle_id = batch_[i].vehicle_id;
      std::copy(pp + i * 25, pp + i * 25 + 25, m.p.begin());
      swarm::agent::Matrix check;
      std::copy(m.p.begin(), m.p.end(), check.begin());
      if (auto why = swarm::agent::check_matrix(check); !why.empty()) {
        ++rejected_;
        spdlog::error("center {}: the network's P for vehicle {} is not valid ({}): not sent", o_.team_name, m.vehicle_id,
                      why);
        continue;
      }
      m.model_version = model_.version;
      m.tick = batch_[i].tick;
      m.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
      p_w_.write(m);
      ++served_;
    }
  }

  const Options& o_;
  swarm::cc::LoadedModel model_;
  std::filesystem::file_time_type stamp_;
  swarm::dds::Participant participant_;  // before the endpoints: they go first
  swarm::dds::Reader<msg::Observation> obs_r_;
  swarm::dds::Writer<msg::TransitionMatrix> p_w_;
  std::vector<msg::Observation> batch_;
  std::vector<double> latency_ms_;  // since the last stats line
  std::uint64_t served_ = 0, rejected_ = 0, batches_ = 0;
  std::chrono::steady_clock::time_point next_reload_, next_stats_;
};

int run(const Options& o) {
  swarm::cli::setup_logging(o.log_level);
  if (o.bench) return run_bench(o.model_file);
  if (o.team_name != "red" && o.team_name != "blue")
    throw swarm::Error("--team: expected red or blue, got '" + o.team_name + "'");
  torch::set_num_threads(o.threads);
  Center center(o);
  swarm::cli::install_signal_handlers();
  center.run(swarm::cli::g_stop);
  return swarm::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A team's command center: serves each agent's transition matrix P from the network.", "swarm center"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&] { return run(o); });
}
