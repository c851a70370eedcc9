// `swarm perception`: one camera's AprilTag localisation as its own DDS participant. Frames
// from the camera topic (the sim bridge's synthetic camera), a V4L2 device, a video file or
// a folder of images; each vehicle's pose out on swarm/perception/pose (source camera, the
// pose quality, stamped with the frame's capture time, so a reader's latency is its clock
// minus stamp_ns). A bad frame is logged and skipped; a camera that does not open is bad
// input (exit 2); no frame within --timeout is exit 1.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/perception/frame_source.hpp"
#include "swarm/perception/localiser.hpp"

namespace {

namespace msg = swarm::msg;
namespace sp = swarm::perception;
using Clock = std::chrono::steady_clock;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Logs the 1st, 10th, 100th, ... occurrence only.
bool worth_logging(std::uint64_t n) {
  while (n >= 10 && n % 10 == 0) n /= 10;
  return n == 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AprilTag localisation of one camera: vehicle poses on swarm/perception/pose.", "swarm perception"};
  swarm::cli::DdsFlags dds;
  swarm::cli::ScenarioFlags scenario;
  std::string log_level = "info", camera = "topic", config_file, calibration, method;
  int threads = 0, count = 0;
  double decimate = 0, folder_rate_hz = 10, timeout_s = 0, run_s = 0;
  app.add_option("--camera", camera,
                 "topic[:ID] (the camera topic), a V4L2 device (/dev/video0, device:PATH or an index), a video file, "
                 "or a folder of images (folder:DIR)")
      ->capture_default_str();
  app.add_option("--config", config_file,
                 "perception config (default: the --scenario's camera config if it has one, else "
                 "deploy/perception/sim-overhead.yaml)");
  app.add_option("--calibration", calibration, "camera calibration in OpenCV's format (overrides the config's)");
  app.add_option("--threads", threads, "detector threads (overrides the config)")->check(CLI::Range(1, 64));
  app.add_option("--decimate", decimate, "detector quad decimation (overrides the config)")->check(CLI::Range(1.0, 8.0));
  app.add_option("--method", method, "pose method: plane or pnp (overrides the config)");
  app.add_option("--folder-rate", folder_rate_hz, "a folder's frames: their time stamps' rate in Hz")->capture_default_str();
  app.add_option("--count", count, "stop after this many frames (0: no limit)");
  app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C or the end of the source)");
  app.add_option("--timeout", timeout_s, "exit 1 when no frame comes for this many seconds (0: wait)");
  scenario.add(app);
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(log_level);
    auto s = scenario.load();  // the teams: ids 1..red are red
    if (config_file.empty() && s.camera.enabled) {
      config_file = s.camera.config;  // the scenario's synthetic camera: the file it renders from
      if (camera == "topic") camera = fmt::format("topic:{}", s.camera.camera_id);
    }
    if (config_file.empty()) {
      config_file = "deploy/perception/sim-overhead.yaml";
#ifdef SWARM_SOURCE_DIR
      if (!std::ifstream(config_file)) config_file = std::string(SWARM_SOURCE_DIR) + "/" + config_file;
#endif
    }
    auto config = sp::load_perception_config(config_file);
    if (!calibration.empty()) {
      config.calibration = calibration;
      config.camera.intrinsics = sp::load_calibration(calibration);
    }
    if (threads > 0) config.detector.threads = threads;
    if (decimate > 0) config.detector.decimate = decimate;
    if (!method.empty()) {
      if (method != "plane" && method != "pnp") throw swarm::Error("--method: expected plane or pnp, got '" + method + "'");
      config.method = method == "pnp" ? sp::PoseMethod::pnp : sp::PoseMethod::plane;
    }
    auto p = swarm::dds::Participant::create(dds.options("swarm-perception"));
    auto source = sp::open_source(camera, &p, folder_rate_hz);
    auto writer = p.writer<msg::VehiclePose>(swarm::dds::topic::kPerceptionPose);
    sp::Localiser localiser(config);
    spdlog::info("perception: {}, {}x{} ({}), {} threads, decimate {}, {} pose; {}", source->describe(),
                 config.camera.intrinsics.width_px, config.camera.intrinsics.height_px, config.calibration,
                 config.detector.threads, config.detector.decimate, config.method == sp::PoseMethod::plane ? "plane" : "pnp",
                 p.describe());

    std::map<int, msg::VehiclePose> last;  // by vehicle id: for the velocity
    std::vector<double> frame_ms, latency_ms;
    std::uint64_t frames = 0, bad = 0, poses = 0, tags = 0;
    const auto started = Clock::now();
    auto last_frame = Clock::now();
    int rc = swarm::cli::kExitOk;
    while (!swarm::cli::g_stop && (count <= 0 || frames < static_cast<std::uint64_t>(count)) &&
           (run_s <= 0 || Clock::now() - started < std::chrono::duration<double>(run_s))) {
      auto f = source->next(std::chrono::milliseconds(100));
      if (!f) {
        if (source->finished()) break;
        if (timeout_s > 0 && Clock::now() - last_frame > std::chrono::duration<double>(timeout_s)) {
          spdlog::error("perception: no frame from {} for {} s", source->describe(), timeout_s);
          rc = swarm::cli::kExitFailed;
          break;
        }
        continue;
      }
      last_frame = Clock::now();
      ++frames;
      auto r = f->error.empty() ? localiser.process(f->image) : sp::FrameResult{{}, 0, 0, 0, f->error};
      if (!r.error.empty()) {
        if (worth_logging(++bad)) spdlog::warn("perception: frame {} skipped: {} ({} bad frames)", f->sequence, r.error, bad);
        continue;
      }
      tags += static_cast<std::uint64_t>(r.tags);
      frame_ms.push_back(r.detect_ms + r.pose_ms);
      for (const auto& fix : r.vehicles) {
        msg::VehiclePose pose;
        pose.vehicle_id = static_cast<std::uint16_t>(fix.vehicle_id);
        pose.team = fix.vehicle_id <= s.red.count ? msg::Team::red : msg::Team::blue;
        pose.source = msg::PoseSource::camera;
        pose.motion.x_m = static_cast<float>(fix.estimate.x_m);
        pose.motion.y_m = static_cast<float>(fix.estimate.y_m);
        pose.yaw_rad = static_cast<float>(fix.estimate.yaw_rad);
        pose.quality = static_cast<float>(fix.estimate.quality);
        pose.stamp_ns = f->stamp_ns;
        if (auto it = last.find(fix.vehicle_id); it != last.end()) {
          const double dt = static_cast<double>(f->stamp_ns - it->second.stamp_ns) * 1e-9;
          if (dt > 1e-6 && dt < 1.0) {
            pose.motion.vx_mps = static_cast<float>((pose.motion.x_m - it->second.motion.x_m) / dt);
            pose.motion.vy_mps = static_cast<float>((pose.motion.y_m - it->second.motion.y_m) / dt);
          }
        }
        last[fix.vehicle_id] = pose;
        writer.write(pose);
        ++poses;
      }
      if (f->sent_ns > 0) latency_ms.push_back(static_cast<double>(wall_ns() - f->sent_ns) * 1e-6);
      spdlog::debug("perception: frame {}: {} tags, {} poses, {:.2f} ms", f->sequence, r.tags, r.vehicles.size(),
                    r.detect_ms + r.pose_ms);
    }
    const double good = static_cast<double>(frame_ms.size());
    spdlog::info("perception: {} frames ({} bad), {:.2f} tags and {:.2f} poses a frame; detect+pose median {:.2f} ms, p99 "
                 "{:.2f} ms; frame publication to pose publication median {:.2f} ms, p99 {:.2f} ms",
                 frames, bad, good ? static_cast<double>(tags) / good : 0.0, good ? static_cast<double>(poses) / good : 0.0,
                 quantile(frame_ms, 0.5), quantile(frame_ms, 0.99), quantile(latency_ms, 0.5), quantile(latency_ms, 0.99));
    // One machine-readable line (tests and the benchmark read it).
    std::printf("perception frames %llu bad %llu poses %llu frame_ms_median %.3f frame_ms_p99 %.3f latency_ms_median %.3f "
                "latency_ms_p99 %.3f\n",
                static_cast<unsigned long long>(frames), static_cast<unsigned long long>(bad),
                static_cast<unsigned long long>(poses), quantile(frame_ms, 0.5), quantile(frame_ms, 0.99),
                quantile(latency_ms, 0.5), quantile(latency_ms, 0.99));
    std::fflush(stdout);
    return rc;
  });
}
