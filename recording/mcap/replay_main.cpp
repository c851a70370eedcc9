// `swarm replay FILE`: publish a recording with its recorded timing (like `ros2 bag play`).
#include <spdlog/spdlog.h>

#include <cstdio>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/mcap/player.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Publish the messages of an MCAP file with their recorded timing, each topic with its topic-table "
               "QoS (or the QoS recorded in the file for topics this build does not know) in its recorded "
               "partition. Waits (bounded) for a subscriber on each topic first.",
               "swarm replay"};
  swarm::cli::DdsFlags dds;
  std::string path, log_level = "info";
  swarm::mcap::PlayerOptions po;
  bool require_match = false;
  app.add_option("file", path, "the .mcap file")->required();
  app.add_option("--rate", po.rate, "playback speed factor (2: twice as fast)")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kSpeed));
  app.add_flag("--loop", po.loop, "start again at the end, until Ctrl-C");
  app.add_option("--start-offset", po.start_offset_s, "skip the first seconds of the file")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_option("--topics", po.topics, "replay only these topics");
  app.add_option("--wait-match", po.wait_match_s, "seconds to wait for a subscriber on each topic")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_option("--settle", po.settle_s,
                 "seconds to wait after the matches before the first message (matching is one-sided: "
                 "a reader may accept samples a little after the writer sees it)")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_option("--spin", po.spin_s,
                 "seconds before each message's time to stop sleeping and spin (sleeps wake late; 0: sleep only)")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_flag("--require-match", require_match, "exit 1 if a topic has no subscriber after --wait-match");
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    auto participant = swarm::dds::Participant::create(dds.options("swarm-replay"));
    swarm::mcap::Player player(participant, path, po);
    auto missing = player.wait_for_subscribers();
    for (const auto& m : missing)
      spdlog::warn("replay: no subscriber on {} after {} s{}", m, po.wait_match_s,
                   require_match ? "" : "; publishing anyway");
    if (require_match && !missing.empty()) {
      std::fprintf(stderr, "swarm replay: %zu topic(s) without a subscriber after %g s (--require-match)\n",
                   missing.size(), po.wait_match_s);
      return swarm::cli::kExitFailed;
    }
    auto status = player.play(swarm::cli::g_stop);
    std::uint64_t total = 0, failed = 0;
    for (const auto& c : player.channels()) {
      total += c.published;
      failed += c.failed;
      if (c.skipped.empty())
        std::printf("%-36s %-9s %10llu published\n", c.topic.c_str(), c.partition.empty() ? "-" : c.partition.c_str(),
                    static_cast<unsigned long long>(c.published));
    }
    std::printf("%llu messages published, %llu refused\n", static_cast<unsigned long long>(total),
                static_cast<unsigned long long>(failed));
    auto t = player.timing();
    std::printf("timing: %llu messages written late by median %.3f ms, p99 %.3f ms, max %.3f ms; %llu over 2 ms\n",
                static_cast<unsigned long long>(t.messages), t.median_late_ms, t.p99_late_ms, t.max_late_ms,
                static_cast<unsigned long long>(t.over_2ms));
    if (!status.ok) std::printf("warning: %s\n", status.message.c_str());
    return failed == 0 ? swarm::cli::kExitOk : swarm::cli::kExitFailed;
  });
}
