// `swarm demo`: the quick check that DDS works here. It starts a talker on Fast DDS and a
// listener (`swarm echo`) on Cyclone DDS as two processes, prints what the listener
// receives, and stops both. `swarm demo talk` is the talker alone.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/sensing.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;

int talk(const swarm::cli::DdsFlags& dds, int count, double rate_hz) {
  auto participant = swarm::dds::Participant::create(dds.options("swarm-demo-talker"));
  auto writer = participant.writer<swarm::msg::VehiclePose>(swarm::dds::topic::kMocapPose);
  for (std::uint16_t id = 1; id <= 3; ++id) {  // each vehicle's pose has a partition of its own
    swarm::msg::VehiclePose key;
    key.vehicle_id = id;
    writer.register_instance(key);
  }
  spdlog::info("talker: {}", participant.describe());
  // Best effort: what is written before the listener has matched is lost. Wait (bounded).
  if (!writer.wait_matched(1, std::chrono::seconds(10))) spdlog::warn("talker: no listener after 10 s; publishing anyway");
  auto period = std::chrono::duration<double>(1.0 / rate_hz);
  for (int i = 0; (count == 0 || i < count) && !swarm::cli::g_stop; ++i) {
    swarm::msg::VehiclePose pose;
    pose.vehicle_id = static_cast<std::uint16_t>(1 + i % 3);
    pose.team = pose.vehicle_id % 2 ? swarm::msg::Team::red : swarm::msg::Team::blue;
    double t = i * period.count();
    pose.motion = {static_cast<float>(11 + 5 * std::cos(t)), static_cast<float>(7.5 + 5 * std::sin(t)),
                   static_cast<float>(-5 * std::sin(t)), static_cast<float>(5 * std::cos(t))};
    pose.yaw_rad = static_cast<float>(t + M_PI / 2);
    pose.quality = 1;
    pose.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::system_clock::now().time_since_epoch()).count();
    writer.write(pose);
    std::this_thread::sleep_for(period);
  }
  return 0;
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw swarm::Error("cannot start " + args[0]);
  return pid;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Two participants on different DDS vendors talking: a talker publishes vehicle "
               "poses, `swarm echo` on the other vendor prints them.",
               "swarm demo"};
  swarm::cli::DdsFlags dds;
  std::string log_level = "info";
  int count = 5;
  double timeout_s = 20;
  std::string talker_backend = "fast", listener_backend = "cyclone";
  app.add_option("--count", count, "samples the listener must print")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kSamples));
  app.add_option("--timeout", timeout_s, "seconds before giving up")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_option("--talker", talker_backend, "talker's backend")->capture_default_str();
  app.add_option("--listener", listener_backend, "listener's backend")->capture_default_str();
  swarm::cli::add_log_flag(app, log_level);
  auto* talk_cmd = app.add_subcommand("talk", "publish vehicle poses on swarm/mocap/pose");
  int talk_count = 0;
  double rate_hz = 10;
  talk_cmd->add_option("--count", talk_count, "samples to publish (0: until Ctrl-C)")
      ->check(swarm::cli::in_range(swarm::limits::kCount));
  talk_cmd->add_option("--rate", rate_hz, "samples per second")
      ->capture_default_str()
      ->check(swarm::cli::in_range(swarm::limits::kRateHz));
  swarm::cli::add_dds_flags(*talk_cmd, dds);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    if (*talk_cmd) return talk(dds, talk_count, rate_hz);
    swarm::dds::parse_backend(talker_backend);
    swarm::dds::parse_backend(listener_backend);
    std::error_code ec;
    auto dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
    spdlog::info("demo: talker on {}, listener on {}, loopback only", talker_backend, listener_backend);
    pid_t listener = spawn({(dir / "swarm-echo").string(), "swarm/mocap/pose", "--backend", listener_backend,
                            "--count", std::to_string(count), "--timeout", std::to_string(timeout_s)});
    pid_t talker = spawn({(dir / "swarm-demo").string(), "--log-level", log_level, "talk", "--backend",
                          talker_backend, "--rate", "10"});
    int status = 0;
    waitpid(listener, &status, 0);
    kill(talker, SIGTERM);
    int talker_status = 0;
    waitpid(talker, &talker_status, 0);
    bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (ok) {
      spdlog::info("demo: the {} listener received {} samples from the {} talker", listener_backend, count,
                   talker_backend);
      return swarm::cli::kExitOk;
    }
    spdlog::error("demo: the listener did not receive {} samples within {} s", count, timeout_s);
    return swarm::cli::kExitFailed;
  });
}
