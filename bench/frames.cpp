#include "frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "process.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/clock.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/camera.hpp"

namespace swarm::bench {
namespace {

using namespace std::chrono_literals;
namespace sd = swarm::dds;

struct Row {
  std::string backend, network;
  int width, height;
};

}  // namespace

int run_frame_source(const std::string& backend, const std::string& network, int domain, int width, int height,
                     int frames) {
  auto p = sd::Participant::create(participant_options(sd::parse_backend(backend), domain, "bench-frames-source", network));
  auto w = p.writer<msg::CameraFrame>(sd::topic::kCameraImage);
  if (!w.wait_matched(1, 15s)) return cli::kExitFailed;
  std::this_thread::sleep_for(200ms);  // (the reader's side of the match: no condition to wait on here)
  msg::CameraFrame f;
  f.camera_id = 1;
  f.width_px = static_cast<std::uint16_t>(width);
  f.height_px = static_cast<std::uint16_t>(height);
  f.step_bytes = static_cast<std::uint32_t>(width);
  f.data.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0x80);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < frames && !cli::g_stop; ++i) {
    next += std::chrono::microseconds(33333);
    std::this_thread::sleep_until(next);
    f.sequence_number = static_cast<std::uint32_t>(i);
    f.stamp_ns = static_cast<std::int64_t>(system_now_ns());
    w.write(f);
  }
  std::this_thread::sleep_for(500ms);  // let the last frames go before the participant does
  return cli::kExitOk;
}

int run_frames(int frames, int domain) {
  std::printf("swarm bench frames: camera frames (mono8) at 30 Hz on swarm/camera/image (best effort, keep last 1),\n"
              "a source process to a reader's callback here, %d frames per row; latency = the frame's stamp\n"
              "(just before the write) to the callback, in milliseconds.\n\n",
              frames);
  std::printf("%-8s %-9s %-10s %8s %8s %8s %7s\n", "vendor", "profile", "frame", "median", "p99", "max", "lost");
  const std::vector<Row> rows{
      {"fast", "loopback", 640, 480},  {"fast", "loopback", 1280, 720},  {"cyclone", "loopback", 640, 480},
      {"cyclone", "loopback", 1280, 720}, {"fast", "shm", 640, 480},     {"fast", "shm", 1280, 720},
      {"cyclone", "shm", 640, 480},    {"cyclone", "shm", 1280, 720}};
  int d = domain;
  for (const auto& r : rows) {
    std::mutex m;
    std::vector<double> ms;
    std::vector<char> seen(static_cast<std::size_t>(frames), 0);
    auto p = sd::Participant::create(participant_options(sd::parse_backend(r.backend), d, "bench-frames", r.network));
    auto reader = p.reader<msg::CameraFrame>(sd::topic::kCameraImage, {}, [&](const msg::CameraFrame& f, const sd::SampleInfo&) {
      const double latency = (static_cast<double>(system_now_ns()) - static_cast<double>(f.stamp_ns)) / 1e6;
      std::lock_guard lock(m);
      if (f.sequence_number < seen.size() && !seen[f.sequence_number]) {
        seen[f.sequence_number] = 1;
        ms.push_back(latency);
      }
    });
    pid_t child = spawn({self_exe(), "pong", "frames", std::to_string(d), "--backend", r.backend, "--network", r.network,
                         "--size", fmt::format("{}x{}", r.width, r.height), "--expected", std::to_string(frames)});
    const int rc = reap(child, std::chrono::seconds(30 + frames / 10));
    std::lock_guard lock(m);
    const std::string frame = fmt::format("{}x{}", r.width, r.height);
    if (rc != 0 || ms.empty()) {
      std::printf("%-8s %-9s %-10s %s\n", r.backend.c_str(), r.network.c_str(), frame.c_str(),
                  rc != 0 ? "the source did not match or failed" : "no frame arrived");
    } else {
      std::sort(ms.begin(), ms.end());
      std::printf("%-8s %-9s %-10s %8.2f %8.2f %8.2f %7d\n", r.backend.c_str(), r.network.c_str(), frame.c_str(),
                  ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 99 / 100)], ms.back(),
                  frames - static_cast<int>(ms.size()));
    }
    std::fflush(stdout);
    ++d;
  }
  std::printf("\ntarget: 1280x720 under 1 ms median on shm\n");
  return cli::kExitOk;
}

}  // namespace swarm::bench
