// `swarm bench perception`: milliseconds per frame for detection plus pose (Localiser::process)
// at 640x480 and 1280x720 with 1 and 2 detector threads, ten tags in view, on synthetic
// frames; then the end-to-end latency from a frame's publication on the camera topic to the
// publication of its poses by a `swarm perception` process. Prints figures, never fails on
// them.
#include "perception_bench.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include <fmt/format.h>

#include "swarm/core/error.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/msg/camera.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/perception/frame_message.hpp"
#include "swarm/perception/localiser.hpp"
#include "swarm/perception/synthetic_camera.hpp"

extern char** environ;

namespace swarm::bench {
namespace {

namespace sp = swarm::perception;
namespace sc = swarm::perception;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Ten vehicles on a 5 x 2 grid of cells inside the camera's view of the floor, random
// headings and jitter; tag ids 1..10.
std::vector<sc::TagInView> ten_in_view(const sp::CameraModel& cam, std::mt19937& rng) {
  cv::Vec3d a, b;
  cam.ground_point({0, 0}, 0, a);
  cam.ground_point({static_cast<double>(cam.intrinsics.width_px - 1), static_cast<double>(cam.intrinsics.height_px - 1)}, 0, b);
  const double x0 = std::min(a[0], b[0]), y0 = std::min(a[1], b[1]);
  const double cw = std::abs(b[0] - a[0]) / 5, ch = std::abs(b[1] - a[1]) / 2;
  std::uniform_real_distribution<double> u(0.3, 0.7), yaw(-CV_PI, CV_PI);
  std::vector<sc::TagInView> v;
  for (int k = 0; k < 10; ++k) v.push_back({k + 1, x0 + cw * (k % 5 + u(rng)), y0 + ch * (k / 5 + u(rng)), yaw(rng)});
  return v;
}

// CPU time of the whole process (every detector thread), in ms.
double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

struct Case {
  const char* name;
  int width, height;
  double height_m;  // camera height: tags of 0.3 m about 25 px (or the default camera's)
  double noise;
};

void frame_costs(const sp::PerceptionConfig& base, int frames) {
  std::printf("detect + pose per frame (Localiser::process), %d synthetic frames per row, 10 tags of %.2f m in view\n", frames,
              base.tag.size_m);
  std::printf("wall-clock ms, and the process's CPU ms (all its threads): on a shared machine the CPU time is the cost\n");
  std::printf("%-34s %7s %8s %8s %8s %8s %9s %9s %10s\n", "camera", "threads", "median", "p90", "mean", "max", "cpu med",
              "cpu mean", "tags/frame");
  const Case cases[] = {{"640x480, tags ~25 px", 640, 480, 6.0, 0},
                        {"640x480, tags ~25 px, noise 2", 640, 480, 6.0, 2},
                        {"1280x720, tags ~25 px", 1280, 720, 12.0, 0},
                        {"1280x720, tags ~25 px, noise 2", 1280, 720, 12.0, 2},
                        {"1280x720 default (whole arena)", 1280, 720, 0, 0}};
  for (const auto& c : cases) {
    sp::PerceptionConfig config = base;
    auto& in = config.camera.intrinsics;
    const double f = 1000.0 * c.width / 1280;  // the default camera's lens, scaled
    in.width_px = c.width;
    in.height_px = c.height;
    in.k = cv::Matx33d(f, 0, (c.width - 1) / 2.0, 0, f, (c.height - 1) / 2.0, 0, 0, 1);
    if (c.height_m > 0) config.camera.pose.position_m[2] = c.height_m;
    sc::ImagingOptions im;
    im.noise_sigma = c.noise;
    sc::SyntheticCamera cam(config.camera, config.tag, im);
    std::mt19937 rng(7);
    std::vector<cv::Mat> images;
    for (int i = 0; i < frames; ++i) images.push_back(cam.render(ten_in_view(config.camera, rng)));
    for (int threads : {1, 2}) {
      config.detector.threads = threads;
      sp::Localiser loc(config);
      loc.process(images[0]);  // warm-up: the worker pool, the first allocations
      std::vector<double> ms, cpu;
      double tags = 0;
      for (const auto& image : images) {
        const double c0 = cpu_ms();
        auto t0 = Clock::now();
        auto r = loc.process(image);
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        cpu.push_back(cpu_ms() - c0);
        tags += static_cast<double>(r.vehicles.size());
      }
      auto mean = [](const std::vector<double>& v) {
        double m = 0;
        for (double x : v) m += x / static_cast<double>(v.size());
        return m;
      };
      std::printf("%-34s %7d %8.2f %8.2f %8.2f %8.2f %9.2f %9.2f %10.2f\n", c.name, threads, quantile(ms, 0.5), quantile(ms, 0.9),
                  mean(ms), quantile(ms, 1), quantile(cpu, 0.5), mean(cpu), tags / frames);
    }
  }
  std::printf("(target: under 5 ms per 640x480 frame on one core with 10 tags; figures in ms)\n\n");
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int latency(const std::string& config_file, const sp::PerceptionConfig& config, int frames, int domain) {
  std::error_code ec;
  auto bin = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  std::vector<std::string> args{(bin / "swarm-perception").string(), "--camera", "topic", "--config", config_file, "--domain",
                                std::to_string(domain), "--log-level", "warn", "--count", std::to_string(frames + 20)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "bench-perception";
  auto p = dds::Participant::create(o);
  auto writer = p.writer<msg::CameraFrame>(dds::topic::kCameraImage);
  std::mutex m;
  std::map<std::int64_t, double> first_pose_ms;  // by frame stamp (its publication time)
  auto reader = p.reader<msg::VehiclePose>(dds::topic::kPerceptionPose, {}, [&](const msg::VehiclePose& pose, const dds::SampleInfo&) {
    const double ms = static_cast<double>(wall_ns() - pose.stamp_ns) * 1e-6;
    std::lock_guard lock(m);
    first_pose_ms.emplace(pose.stamp_ns, ms);
  });
  pid_t child = 0;
  if (posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), environ) != 0) throw Error("cannot start swarm-perception");
  sc::SyntheticCamera cam(config.camera, config.tag, {});
  std::mt19937 rng(11);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 20; ++i) images.push_back(cam.render(ten_in_view(config.camera, rng)));
  // Only the camera topic can match before frames flow: swarm perception writes a vehicle's pose
  // in that vehicle's partition ("vehicle/3", dds/topics.hpp), whose writer it makes on the
  // first pose, so the pose reader matches once the first frames are answered (the warm-up).
  const bool matched = writer.wait_matched(1, 15s);
  std::vector<double> got;
  std::size_t received = 0;
  if (matched) {
    std::this_thread::sleep_for(200ms);
    for (int i = 0; i < frames + 10; ++i) {  // 10 warm-up frames, then `frames` measured, at 10 Hz
      writer.write(sp::to_message(images[static_cast<std::size_t>(i) % images.size()], 0, static_cast<std::uint32_t>(i), wall_ns()));
      std::this_thread::sleep_for(100ms);
    }
    std::this_thread::sleep_for(300ms);
    std::lock_guard lock(m);
    received = first_pose_ms.size();
    int k = 0;
    for (const auto& [stamp, ms] : first_pose_ms)
      if (k++ >= 10) got.push_back(ms);
  }
  int status = 0;
  const bool exited = waitpid(child, &status, WNOHANG) == child;  // before it was asked to stop
  if (!exited) {
    kill(child, SIGTERM);
    waitpid(child, &status, 0);
  }
  auto how = [&] {
    return WIFEXITED(status) ? fmt::format("exit code {}", WEXITSTATUS(status))
                             : fmt::format("signal {}", WTERMSIG(status));
  };
  if (!matched) {
    std::printf("end-to-end latency: swarm perception's camera reader (%s) did not match the frames' writer within "
                "15 s%s\n",
                std::string(dds::topic::kCameraImage).c_str(),
                exited ? fmt::format(": it ended first ({})", how()).c_str() : " (it ran on: discovery failed)");
    return 1;
  }
  if (got.empty()) {
    std::printf("end-to-end latency: swarm perception answered none of the %d frames with a pose on %s (%s; poses "
                "received in all: %zu; reader matched: %s)\n",
                frames, std::string(dds::topic::kPerceptionPose).c_str(),
                exited ? ("it ended first, " + how()).c_str() : "it was running",
                received, reader.matched() > 0 ? "yes" : "no");
    return 1;
  }
  std::printf("end-to-end latency, frame publication -> first pose received (1280x720 default camera, 10 tags, Cyclone DDS\n"
              "loopback, swarm perception in its own process, 1 thread): %zu of %d frames answered; median %.2f ms, p90 %.2f ms,\n"
              "p99 %.2f ms, max %.2f ms\n",
              got.size(), frames, quantile(got, 0.5), quantile(got, 0.9), quantile(got, 0.99), quantile(got, 1));
  return 0;
}

}  // namespace

int run_perception_bench(const std::string& config_file, int frames, int domain) {
  auto config = sp::load_perception_config(config_file);
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {  // the figures mean little on a busy machine
    char load[64] = {};
    if (std::fgets(load, sizeof load, f)) std::printf("load average at the start: %s", load);
    std::fclose(f);
  }
  config.detector.threads = 1;
  frame_costs(config, frames);
  return latency(config_file, config, frames, domain);
}

}  // namespace swarm::bench
