// `swarm perception`: one camera's AprilTag localisation as its own DDS participant. Frames
// from the camera topic (the sim bridge's synthetic camera), a V4L2 device, a video file or
// a folder of images; each vehicle's pose (an onboard camera's, `--vehicle N`: its own
// vehicle's, from the scenario's wall tags) out on swarm/perception/pose (source camera, the
// pose quality, stamped with the frame's capture time, so a reader's latency is its clock
// minus stamp_ns). A bad frame is logged and skipped; a camera that does not open is bad
// input (exit 2); no frame within --timeout is exit 1.
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include "swarm/cli/scenario_flags.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/perception/frame_source.hpp"
#include "swarm/perception/localiser.hpp"
#include "swarm/perception/scenario_landmarks.hpp"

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

struct Options {
  swarm::cli::DdsFlags dds;
  swarm::cli::ScenarioFlags scenario;
  std::string log_level = "info", camera = "topic", config_file, calibration, method;
  int threads = 0, count = 0, vehicle = 0;
  double decimate = 0, folder_rate_hz = 10, timeout_s = 0, run_s = 0;

  void add(CLI::App& app) {
    app.add_option("--camera", camera,
                   "topic[:ID] (the camera topic), a V4L2 device (/dev/video0, device:PATH or an index), a video file, "
                   "or a folder of images (folder:DIR)")
        ->capture_default_str();
    app.add_option("--config", config_file,
                   "perception config (default: the --scenario's camera config if it has one, else "
                   "perception/sim-overhead.yaml)")->transform(swarm::cli::data_file());
    app.add_option("--calibration", calibration, "camera calibration in OpenCV's format (overrides the config's)")->transform(swarm::cli::data_file());
    app.add_option("--threads", threads, "detector threads (overrides the config)")->check(CLI::Range(1, 64));
    app.add_option("--decimate", decimate, "detector quad decimation (overrides the config)")->check(CLI::Range(1.0, 8.0));
    app.add_option("--method", method, "pose method: plane or pnp (overrides the config)");
    app.add_option("--vehicle", vehicle,
                   "an onboard camera: the vehicle carrying it, localised from the scenario's wall tags (default config: "
                   "the scenario's onboard_camera's, camera: topic:ID of that vehicle's camera)")
        ->check(CLI::Range(1, 65535));
    app.add_option("--folder-rate", folder_rate_hz, "a folder's frames: their time stamps' rate in Hz")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kRateHz));
    app.add_option("--count", count, "stop after this many frames (0: no limit)")
        ->check(swarm::cli::in_range(swarm::limits::kCount));
    app.add_option("--duration", run_s, "stop after this many seconds (0: until Ctrl-C or the end of the source)")
        ->check(swarm::cli::in_range(swarm::limits::kDurationS));
    app.add_option("--timeout", timeout_s, "exit 1 when no frame comes for this many seconds (0: wait)")
        ->check(swarm::cli::in_range(swarm::limits::kDurationS));
    scenario.add(app);
    swarm::cli::add_dds_flags(app, dds);
    swarm::cli::add_log_flag(app, log_level);
  }
};

// The config the flags name (--config, else the scenario's synthetic camera's, else the
// default) with the flags' overrides; the scenario's camera also becomes the default source.
sp::PerceptionConfig resolve_config(Options& o, const swarm::sim::Scenario& s) {
  if (o.vehicle > 0) {
    if (o.vehicle > s.vehicle_count())
      throw swarm::Error(fmt::format("--vehicle {}: scenario {} has vehicles 1 to {}", o.vehicle, s.name, s.vehicle_count()));
    if (o.config_file.empty() && !s.onboard_camera.enabled)
      throw swarm::Error(fmt::format("--vehicle {}: scenario {} has no onboard_camera section; name the camera's config "
                                     "with --config",
                                     o.vehicle, s.name));
    if (o.config_file.empty()) o.config_file = s.onboard_camera.config;
    // the bridge's frames of this vehicle's camera, when the scenario has it carry one
    const auto& carriers = s.onboard_camera.vehicles;
    if (s.onboard_camera.enabled && o.camera == "topic") {
      if (std::find(carriers.begin(), carriers.end(), o.vehicle) == carriers.end())
        throw swarm::Error(fmt::format("--vehicle {}: it carries no onboard camera in scenario {} (onboard_camera.vehicles: "
                                       "{})",
                                       o.vehicle, s.name, fmt::join(carriers, ", ")));
      o.camera = fmt::format("topic:{}", s.onboard_camera.camera_of(o.vehicle));
    }
  }
  if (o.config_file.empty() && s.camera.enabled) {
    o.config_file = s.camera.config;  // the scenario's synthetic camera: the file it renders from
    if (o.camera == "topic") o.camera = fmt::format("topic:{}", s.camera.camera_id);
  }
  if (o.config_file.empty()) {
    o.config_file = swarm::data::find("perception/sim-overhead.yaml");
  }
  auto config = sp::load_perception_config(o.config_file);
  if (!o.calibration.empty()) {
    config.calibration = o.calibration;
    config.camera.intrinsics = sp::load_calibration(o.calibration);
  }
  if (o.threads > 0) config.detector.threads = o.threads;
  if (o.decimate > 0) config.detector.decimate = o.decimate;
  if (!o.method.empty()) {
    if (o.method != "plane" && o.method != "pnp") throw swarm::Error("--method: expected plane or pnp, got '" + o.method + "'");
    config.method = o.method == "pnp" ? sp::PoseMethod::pnp : sp::PoseMethod::plane;
    if (config.onboard && config.method != sp::PoseMethod::pnp)
      throw swarm::Error(fmt::format("--method plane: {} is an onboard camera's (camera_to_vehicle): it localises with pnp",
                                     o.config_file));
  }
  if (config.onboard && o.vehicle == 0)
    throw swarm::Error(fmt::format("{} is an onboard camera's (camera_to_vehicle): name the vehicle carrying it with --vehicle",
                                   o.config_file));
  if (!config.onboard && o.vehicle > 0)
    throw swarm::Error(fmt::format("--vehicle {}: {} is a fixed camera's (camera_to_arena), not an onboard one", o.vehicle,
                                   o.config_file));
  if (config.onboard && s.wall_tags.empty())
    throw swarm::Error(fmt::format("--vehicle {}: scenario {} has no wall_tags to localise from", o.vehicle, s.name));
  return config;
}

// Publishes a frame's vehicle fixes as poses; the velocity is the difference to the same
// vehicle's previous pose when that is under 1 s old.
class PosePublisher {
 public:
  PosePublisher(swarm::dds::Participant& p, int red_count)
      : writer_(p.writer<msg::VehiclePose>(swarm::dds::topic::kPerceptionPose)), red_count_(red_count) {}

  // Returns the number of poses written.
  std::uint64_t publish(const std::vector<sp::VehicleFix>& fixes, std::int64_t stamp_ns) {
    for (const auto& fix : fixes) {
      msg::VehiclePose pose;
      pose.vehicle_id = static_cast<std::uint16_t>(fix.vehicle_id);
      pose.team = fix.vehicle_id <= red_count_ ? msg::Team::red : msg::Team::blue;
      pose.source = msg::PoseSource::camera;
      pose.motion.x_m = static_cast<float>(fix.estimate.x_m);
      pose.motion.y_m = static_cast<float>(fix.estimate.y_m);
      pose.yaw_rad = static_cast<float>(fix.estimate.yaw_rad);
      pose.quality = static_cast<float>(fix.estimate.quality);
      pose.stamp_ns = stamp_ns;
      if (auto it = last_.find(fix.vehicle_id); it != last_.end()) {
        const double dt = static_cast<double>(stamp_ns - it->second.stamp_ns) * 1e-9;
        if (dt > 1e-6 && dt < 1.0) {
          pose.motion.vx_mps = static_cast<float>((pose.motion.x_m - it->second.motion.x_m) / dt);
          pose.motion.vy_mps = static_cast<float>((pose.motion.y_m - it->second.motion.y_m) / dt);
        }
      }
      last_[fix.vehicle_id] = pose;
      writer_.write(pose);
    }
    return fixes.size();
  }

 private:
  swarm::dds::Writer<msg::VehiclePose> writer_;
  int red_count_;
  std::map<int, msg::VehiclePose> last_;  // by vehicle id: for the velocity
};

// What the run counted and measured, and its closing log line and machine-readable line.
struct Figures {
  std::vector<double> frame_ms, latency_ms;
  std::uint64_t frames = 0, bad = 0, poses = 0, tags = 0;

  void report() const {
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
  }
};

// Localises frames from `source` until Ctrl-C, --count, --duration, the end of the source or
// --timeout without a frame (exit 1).
int localise(const Options& o, sp::FrameSource& source, sp::Localiser& localiser, PosePublisher& poses, Figures& fig) {
  const auto started = Clock::now();
  auto last_frame = Clock::now();
  while (!swarm::cli::g_stop && (o.count <= 0 || fig.frames < static_cast<std::uint64_t>(o.count)) &&
         (o.run_s <= 0 || Clock::now() - started < std::chrono::duration<double>(o.run_s))) {
    auto f = source.next(std::chrono::milliseconds(100));
    if (!f) {
      if (source.finished()) break;
      if (o.timeout_s > 0 && Clock::now() - last_frame > std::chrono::duration<double>(o.timeout_s)) {
        spdlog::error("perception: no frame from {} for {} s", source.describe(), o.timeout_s);
        return swarm::cli::kExitFailed;
      }
      continue;
    }
    last_frame = Clock::now();
    ++fig.frames;
    auto r = f->error.empty() ? localiser.process(f->image) : sp::FrameResult{{}, 0, 0, 0, f->error};
    if (!r.error.empty()) {
      if (worth_logging(++fig.bad))
        spdlog::warn("perception: frame {} skipped: {} ({} bad frames)", f->sequence, r.error, fig.bad);
      continue;
    }
    fig.tags += static_cast<std::uint64_t>(r.tags);
    fig.frame_ms.push_back(r.detect_ms + r.pose_ms);
    fig.poses += poses.publish(r.vehicles, f->stamp_ns);
    if (f->sent_ns > 0) fig.latency_ms.push_back(static_cast<double>(wall_ns() - f->sent_ns) * 1e-6);
    spdlog::debug("perception: frame {}: {} tags, {} poses, {:.2f} ms", f->sequence, r.tags, r.vehicles.size(),
                  r.detect_ms + r.pose_ms);
  }
  return swarm::cli::kExitOk;
}

int run(Options& o) {
  swarm::cli::setup_logging(o.log_level);
  auto s = o.scenario.load();  // the teams: ids 1..red are red
  const auto config = resolve_config(o, s);
  auto p = swarm::dds::Participant::create(o.dds.options("swarm-perception"));
  auto source = sp::open_source(o.camera, &p, o.folder_rate_hz);
  PosePublisher poses(p, s.red.count);
  auto localiser = config.onboard ? sp::Localiser(config, sp::landmarks_of(s), o.vehicle) : sp::Localiser(config);
  spdlog::info("perception: {}, {}x{} ({}), {} threads, decimate {}, {} pose; {}{}", source->describe(),
               config.camera.intrinsics.width_px, config.camera.intrinsics.height_px, config.calibration,
               config.detector.threads, config.detector.decimate, config.method == sp::PoseMethod::plane ? "plane" : "pnp",
               config.onboard ? fmt::format("onboard vehicle {} from {} wall tags; ", o.vehicle, s.wall_tags.size()) : "",
               p.describe());
  Figures fig;
  const int rc = localise(o, *source, localiser, poses, fig);
  fig.report();
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AprilTag localisation of one camera: vehicle poses on swarm/perception/pose.", "swarm perception"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&] { return run(o); });
}
