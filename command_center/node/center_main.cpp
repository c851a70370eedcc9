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
  auto s = swarm::sim::load_scenario(swarm::cli::project_file("deploy/scenarios/paper-3v3.yaml"));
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A team's command center: serves each agent's transition matrix P from the network.", "swarm center"};
  swarm::cli::DdsFlags dds;
  std::string team_name, model_file, log_level = "info", partition;
  int threads = 1;
  double window_ms = 2, reload_s = 1, run_s = 0, stats_s = 10;
  bool bench = false;
  app.add_option("--team", team_name, "red or blue (required unless --bench)");
  app.add_flag("--bench", bench, "measure batched inference for teams of 3, 5, 10 and 20 (1 and 2 threads) and exit");
  app.add_option("--model", model_file, "checkpoint written by swarm train")->required();
  app.add_option("--batch-window", window_ms, "milliseconds to gather a batch after its first observation")->capture_default_str();
  app.add_option("--reload-period", reload_s, "seconds between checks of the model file for a new version")->capture_default_str();
  app.add_option("--threads", threads, "torch threads")->capture_default_str();
  app.add_option("--stats-period", stats_s, "seconds between inference-latency log lines")->capture_default_str();
  app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C)");
  app.add_option("--partition", partition, "DDS partition of the team's topics (default: the team's name)");
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    if (bench) return run_bench(model_file);
    if (team_name != "red" && team_name != "blue") throw swarm::Error("--team: expected red or blue, got '" + team_name + "'");
    torch::set_num_threads(threads);
    auto model = swarm::cc::load_model(model_file);
    auto stamp = std::filesystem::last_write_time(model_file);
    spdlog::info("center {}: model {} version {} ({})", team_name, model_file, model.version,
                 model.net->linear() ? "linear" : "compound network");
    auto p = swarm::dds::Participant::create(dds.options("swarm-center-" + team_name));
    swarm::dds::EndpointOptions mine;
    mine.partition = partition.empty() ? team_name : partition;
    auto obs_r = p.reader<msg::Observation>(swarm::dds::topic::kObservation, mine);
    auto p_w = p.writer<msg::TransitionMatrix>(swarm::dds::topic::kTransition, mine);
    spdlog::info("center {}: {}", team_name, p.describe());
    swarm::cli::install_signal_handlers();
    std::vector<double> latency_ms;
    std::uint64_t served = 0, rejected = 0, batches = 0;
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(run_s * 1000));
    auto next_reload = std::chrono::steady_clock::now(), next_stats = next_reload + std::chrono::milliseconds(static_cast<long>(stats_s * 1000));
    std::vector<msg::Observation> batch;
    while (!swarm::cli::g_stop && (run_s <= 0 || std::chrono::steady_clock::now() < end)) {
      auto now = std::chrono::steady_clock::now();
      if (now >= next_reload) {
        next_reload = now + std::chrono::milliseconds(static_cast<long>(reload_s * 1000));
        std::error_code ec;
        auto t = std::filesystem::last_write_time(model_file, ec);
        if (!ec && t != stamp) {
          stamp = t;
          try {
            auto fresh = swarm::cc::load_model(model_file);
            spdlog::info("center {}: reloaded {}: version {} -> {}", team_name, model_file, model.version, fresh.version);
            model = std::move(fresh);
          } catch (const std::exception& e) {
            spdlog::error("center {}: keeping version {}: {}", team_name, model.version, e.what());
          }
        }
      }
      if (now >= next_stats && !latency_ms.empty()) {
        next_stats = now + std::chrono::milliseconds(static_cast<long>(stats_s * 1000));
        spdlog::info("center {}: {} P served in {} batches; inference median {:.2f} ms, p99 {:.2f} ms; {} rejected", team_name,
                     served, batches, percentile(latency_ms, 0.5), percentile(latency_ms, 0.99), rejected);
        latency_ms.clear();
      }
      if (!obs_r.wait(100ms)) continue;
      // The team decides together: gather what arrives within the window.
      batch.clear();
      auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long>(window_ms * 1000));
      do {
        while (auto o = obs_r.take()) batch.push_back(std::move(*o));
      } while (std::chrono::steady_clock::now() < until && obs_r.wait(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                                until - std::chrono::steady_clock::now()) + 1ms));
      if (batch.empty()) continue;
      std::vector<const msg::Observation*> ptrs;
      for (const auto& o : batch) ptrs.push_back(&o);
      auto t0 = std::chrono::steady_clock::now();
      torch::Tensor P;
      {
        torch::NoGradGuard no_grad;
        P = model.net->forward(swarm::cc::make_batch(ptrs, model.net->normaliser())).p.contiguous();
      }
      latency_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      ++batches;
      const float* pp = P.data_ptr<float>();
      for (std::size_t i = 0; i < batch.size(); ++i) {
        msg::TransitionMatrix m;
        m.vehicle_id = batch[i].vehicle_id;
        std::copy(pp + i * 25, pp + i * 25 + 25, m.p.begin());
        swarm::agent::Matrix check;
        std::copy(m.p.begin(), m.p.end(), check.begin());
        if (auto why = swarm::agent::check_matrix(check); !why.empty()) {
          ++rejected;
          spdlog::error("center {}: the network's P for vehicle {} is not valid ({}): not sent", team_name, m.vehicle_id, why);
          continue;
        }
        m.model_version = model.version;
        m.tick = batch[i].tick;
        m.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
        p_w.write(m);
        ++served;
      }
    }
    spdlog::info("center {}: {} P served in {} batches; {} rejected", team_name, served, batches, rejected);
    return swarm::cli::kExitOk;
  });
}
