// `swarm render FILE -o OUT`: draws a recording as a video or PNG frames, and the agents'
// PFSM state timeline (--timeline). Reads the file, the scenario and nothing else.
#include <spdlog/spdlog.h>

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "swarm/cli/cli.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/render/frame.hpp"
#include "swarm/render/frame_sink.hpp"
#include "swarm/render/replay.hpp"
#include "swarm/render/timeline.hpp"

namespace {

namespace fs = std::filesystem;
using swarm::Error;

// --scenario, else the scenario the recording names (scenarios/NAME.yaml in the data folders),
// else the default paper-3v3.
std::string scenario_path(const std::string& flag, const std::string& recorded) {
  if (!flag.empty()) return flag;
  const std::string name = recorded.empty() ? "paper-3v3" : recorded;
  const std::string relative = "scenarios/" + name + ".yaml";
  auto p = swarm::data::find(relative);
  if (std::ifstream(p)) return p;
  throw Error(fmt::format("the recording's scenario '{}' is not found ({} in {}): pass --scenario YAML", name, relative,
                          swarm::data::search_text()));
}

struct Options {
  std::string file, out, scenario_file, timeline, time, log_level = "info";
  double fps = 10, start_s = 0, duration_s = 0;
  bool start_given = false;  // --start (else frames begin when every vehicle has a pose)
  int width_px = 1280;
  swarm::render::LoadOptions load;

  void add(CLI::App& app) {
    app.add_option("file", file, "the .mcap recording")->required();
    app.add_option("-o,--output", out, "OUT.mp4 (codec mp4v), OUT.avi (MJPG) or a folder for frame_000000.png ...");
    app.add_option("--scenario", scenario_file,
                   "scenario YAML (default: deploy/scenarios/NAME.yaml for the scenario the match status names, "
                   "else paper-3v3)");
    app.add_option("--time", time,
                   "the time frames and the timeline follow: sim (the recorded sim clock: a lockstep match at its "
                   "simulated length; without the clock the match status's ticks) or log (the recorder's receive "
                   "time). Default: sim when the recording has either, else log");
    app.add_option("--fps", fps, "frames per second of that time")->capture_default_str()->check(CLI::Range(0.1, 240.0));
    app.add_option("--width", width_px, "frame width in pixels (height follows the arena)")
        ->capture_default_str()
        ->check(CLI::Range(320, 7680));
    app.add_option("--start", start_s, "seconds of that time into the recording of the first frame (default: when every "
                                       "vehicle has a pose)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--duration", duration_s, "seconds of that time to draw (0: to the end)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    app.add_option("--timeline", timeline, "also draw the PFSM state timeline per agent into this .png");
    app.add_option("--pose-topic", load.pose_topic, "the VehiclePose topic to draw")->capture_default_str();
    app.add_flag("--allow-truncated", load.allow_truncated,
                 "draw what a cut-off or corrupt file holds instead of refusing it");
    swarm::cli::add_log_flag(app, log_level);
  }
};

// Refuses a bad -o or --timeline before anything is read.
void check_outputs(const Options& o) {
  if (o.out.empty() && o.timeline.empty()) throw Error("nothing to draw: give -o OUT and/or --timeline PNG");
  if (!o.out.empty()) swarm::render::output_kind(o.out);
  if (o.timeline.empty()) return;
  auto ext = fs::path(o.timeline).extension().string();
  if (ext != ".png" && ext != ".PNG") throw Error(fmt::format("--timeline {}: must end in .png", o.timeline));
  swarm::cli::check_output_file(o.timeline, "--timeline");
}

// The recording, with warnings for what could not be read; refused where it lacks what the
// flags ask to draw.
swarm::render::Replay load_checked_replay(const Options& o) {
  auto replay = swarm::render::load_replay(o.file, o.load);
  if (!replay.read_status.ok) spdlog::warn("{} (drawing what was read)", replay.read_status.message);
  if (replay.undecodable)
    spdlog::warn("{}: {} messages did not decode and are skipped; the first: {}", o.file, replay.undecodable,
                 replay.first_decode_error);
  if (!o.timeline.empty() && replay.states.empty())
    throw Error(fmt::format("--timeline {}: {} has no AgentState (swarm/agent/state): no PFSM states to plot",
                            o.timeline, o.file));
  return replay;
}

// --time, or sim when the recording has the sim clock; --start checked against the axis.
swarm::render::TimeAxis time_axis(const Options& o, const swarm::render::Replay& replay) {
  using swarm::render::TimeBase;
  const bool has_sim = !replay.clocks.empty() || !replay.statuses.empty();
  const auto base = !o.time.empty() ? swarm::render::parse_time_base(o.time, "--time")
                    : has_sim       ? TimeBase::sim
                                    : TimeBase::log;
  if (base == TimeBase::sim && !has_sim)
    throw Error(fmt::format("--time sim: {} has no sim clock (swarm/sim/clock) or match status (swarm/world/status): "
                            "use --time log",
                            o.file));
  swarm::render::TimeAxis axis(replay, base);
  if (!o.out.empty() && o.start_s > axis.span_s())
    throw Error(fmt::format("--start {}: past the end of {} ({:.3f} s of {} time)", o.start_s, o.file, axis.span_s(),
                            swarm::render::to_string(base)));
  return axis;
}

void write_timeline(const Options& o, const swarm::render::Replay& replay, const swarm::render::TimeAxis& axis) {
  swarm::render::TimelineStyle ts;
  ts.width_px = o.width_px;
  auto img = swarm::render::draw_timeline(replay, axis, ts);
  if (!cv::imwrite(o.timeline, img)) throw Error(fmt::format("--timeline {}: cannot write the PNG", o.timeline));
  std::printf("render: timeline of %zu agents (%dx%d) -> %s\n", swarm::render::timeline_agents(replay).size(), img.cols,
              img.rows, o.timeline.c_str());
}

// Draws the frames into -o: exit 1 when Ctrl-C cut it short.
int write_frames(const Options& o, const swarm::render::Replay& replay, const swarm::render::TimeAxis& axis,
                 const swarm::sim::Scenario& scenario) {
  swarm::render::FrameStyle style;
  style.width_px = o.width_px;
  const swarm::render::ArenaView view(scenario.width_m, scenario.height_m, style);
  swarm::render::FrameSink sink(o.out, o.fps, view.frame_size());
  // Without --start, frames begin once every vehicle has a pose: before, there is little to draw.
  // Frame k shows axis time first_s + k / fps (sim time: the tick then, see TimeAxis::log_at).
  const double first_s = o.start_given ? o.start_s : axis.at(replay.first_poses_ns());
  const double last_s = o.duration_s > 0 ? std::min(axis.span_s(), first_s + o.duration_s) : axis.span_s();
  const auto t0 = std::chrono::steady_clock::now();
  cv::Mat frame;
  for (std::uint64_t k = 0;; ++k) {
    const double t = first_s + static_cast<double>(k) / o.fps;
    if (t > last_s + 1e-9 || swarm::cli::g_stop) break;
    swarm::render::draw_frame(scenario, swarm::render::snapshot_at(replay, axis.log_at(t), style.shot_fade_s), style,
                              frame);
    sink.write(frame);
  }
  sink.close();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("render: %zu frames %dx%d at %g fps (%.2f s of %s time from %.2f s) -> %s in %.2f s\n", sink.frames(),
              view.frame_size().width, view.frame_size().height, o.fps, std::max(0.0, last_s - first_s),
              std::string(swarm::render::to_string(axis.base())).c_str(), first_s, sink.describe().c_str(), wall_s);
  return swarm::cli::g_stop ? swarm::cli::kExitFailed : swarm::cli::kExitOk;
}

int run(const Options& o) {
  swarm::cli::setup_logging(o.log_level);
  check_outputs(o);
  const auto replay = load_checked_replay(o);
  const auto recorded = replay.scenario_name();
  const auto spath = scenario_path(o.scenario_file, recorded);
  const auto scenario = swarm::sim::load_scenario(spath);
  if (!recorded.empty() && recorded != scenario.name)
    spdlog::warn("{} was recorded on scenario '{}', drawing it on '{}' ({})", o.file, recorded, scenario.name, spath);
  const auto axis = time_axis(o, replay);
  if (!o.timeline.empty()) write_timeline(o, replay, axis);
  if (o.out.empty()) return swarm::cli::kExitOk;
  return write_frames(o, replay, axis, scenario);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Draw a recording (MCAP) as a video (-o OUT.mp4 or OUT.avi) or PNG frames (-o FOLDER): the arena, "
               "obstacles, vehicles with heading, detection circle and attack sector, PFSM states (when AgentState "
               "is recorded), shots, kills, clocks and match status. Frames are taken at a fixed rate of sim time "
               "(the recorded sim clock, so a lockstep match renders at its simulated length) or of recording time "
               "(--time log); each shows every vehicle's latest pose at or before it. --timeline draws the agents' PFSM "
               "states over time as a PNG.",
               "swarm render"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&] {
    o.start_given = app.count("--start") > 0;
    return run(o);
  });
}
