#include "swarm/perception/localiser.hpp"

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <opencv2/imgproc.hpp>

#include "swarm/core/error.hpp"

namespace swarm::perception {

Localiser::Localiser(PerceptionConfig c) : config_(std::move(c)), detector_(config_.detector) {
  if (config_.onboard) throw Error("an onboard camera (camera_to_vehicle) needs the wall tags and its vehicle's id");
}

Localiser::Localiser(PerceptionConfig c, std::vector<Landmark> landmarks, int vehicle_id)
    : config_(std::move(c)), landmarks_(std::move(landmarks)), vehicle_id_(vehicle_id), detector_(config_.detector) {
  if (!config_.onboard) throw Error("wall tags localise an onboard camera (camera_to_vehicle), not a fixed one");
  if (landmarks_.empty()) throw Error("an onboard camera needs wall tags to localise from (the scenario has none)");
  if (vehicle_id_ < 1) throw Error(fmt::format("an onboard camera's vehicle id must be positive, got {}", vehicle_id_));
}

FrameResult Localiser::process(const cv::Mat& frame) {
  using Clock = std::chrono::steady_clock;
  FrameResult r;
  const auto& in = config_.camera.intrinsics;
  if (frame.cols != in.width_px || frame.rows != in.height_px) {
    r.error = fmt::format("frame is {}x{}, the calibration {} is {}x{}", frame.cols, frame.rows, config_.calibration,
                          in.width_px, in.height_px);
    return r;
  }
  if (frame.type() != CV_8UC1 && frame.type() != CV_8UC3) {
    r.error = fmt::format("frame type {} is neither 8-bit grey nor 8-bit BGR", frame.type());
    return r;
  }
  const cv::Mat* grey = &frame;
  if (frame.type() == CV_8UC3) {
    cv::cvtColor(frame, grey_, cv::COLOR_BGR2GRAY);
    grey = &grey_;
  }
  auto t0 = Clock::now();
  auto tags = detector_.detect(*grey);
  auto t1 = Clock::now();
  r.tags = static_cast<int>(tags.size());
  std::map<int, VehicleEstimate> best;
  if (config_.onboard) {
    auto e = estimate_from_landmarks(tags, landmarks_, config_.camera.intrinsics, config_.mount);
    if (e && e->quality >= config_.min_quality) best.emplace(vehicle_id_, *e);
  } else {
    for (const auto& t : tags) {
      auto e = estimate_pose(t, config_.camera, config_.tag, config_.method);
      if (!e || e->quality < config_.min_quality) continue;
      auto [it, fresh] = best.emplace(t.id + config_.id_offset, *e);
      if (!fresh && e->quality > it->second.quality) it->second = *e;
    }
  }
  for (const auto& [id, e] : best) r.vehicles.push_back({id, e});
  auto t2 = Clock::now();
  r.detect_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  r.pose_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return r;
}

}  // namespace swarm::perception
