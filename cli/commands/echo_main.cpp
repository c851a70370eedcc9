// `swarm echo TOPIC`: print a topic's samples as YAML, like `ros2 topic echo`.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

using namespace std::chrono_literals;

int main(int argc, char** argv) {
  CLI::App app{"Print the samples of a topic as YAML, one document per sample.", "swarm echo"};
  swarm::cli::DdsFlags dds;
  std::string topic, partition, log_level = "warn";
  int count = 0;
  double timeout_s = 0;
  app.add_option("topic", topic, "topic name (swarm topics lists them)")->required();
  app.add_option("--partition", partition,
                 "DDS partition or pattern (default: every one; team topics red, blue or '*', per-vehicle topics "
                 "vehicle/<id>)");
  app.add_option("--count", count, "exit after this many samples (0: until Ctrl-C)")
      ->check(swarm::cli::in_range(swarm::limits::kCount));
  app.add_option("--timeout", timeout_s, "give up after this many seconds (0: never); exit 1 if --count was not reached")
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    const auto* info = swarm::dds::find_topic(topic);
    if (!info) throw swarm::Error("unknown topic '" + topic + "' (swarm topics lists them)");
    auto participant = swarm::dds::Participant::create(dds.options("swarm-echo"));
    swarm::dds::EndpointOptions eo;
    eo.partition = partition.empty() && info->per_team ? "*" : partition;  // per-vehicle: every vehicle
    auto reader = participant.raw_reader(topic, *info->type, eo);
    spdlog::info("echo {} ({}) on {}", topic, info->type->name, participant.describe());
    auto deadline = std::chrono::steady_clock::now() +
                    std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
    int received = 0;
    std::vector<std::uint8_t> cdr;
    void* msg = info->type->create();
    while (!swarm::cli::g_stop && (count == 0 || received < count)) {
      if (timeout_s > 0 && std::chrono::steady_clock::now() >= deadline) break;
      if (!reader.wait(100ms)) continue;
      while (reader.take_cdr(cdr) && (count == 0 || received < count)) {
        auto why = info->type->decode(cdr, msg);
        if (!why.empty()) {
          spdlog::error("{}: malformed sample skipped: {}", topic, why);
          continue;
        }
        std::printf("%s---\n", info->type->to_text(msg).c_str());
        std::fflush(stdout);
        ++received;
      }
    }
    info->type->destroy(msg);
    if (count > 0 && received < count) {
      std::fprintf(stderr, "swarm echo: got %d of %d samples on %s before the timeout\n", received, count,
                   topic.c_str());
      return swarm::cli::kExitFailed;
    }
    return swarm::cli::kExitOk;
  });
}
