// One camera's frames in, vehicle poses out: detection, pose estimation, the tag-to-vehicle
// id map and the quality threshold (an onboard camera: its own vehicle's pose from the wall tags). A frame of the wrong size or type is refused with a
// message (and nothing else changes): the caller logs it and goes on. Not thread safe.
#pragma once

#include <string>
#include <vector>

#include "swarm/perception/perception_config.hpp"

namespace swarm::perception {

struct VehicleFix {
  int vehicle_id = 0;
  VehicleEstimate estimate;
};

struct FrameResult {
  std::vector<VehicleFix> vehicles;  // one per vehicle id (the best quality wins)
  int tags = 0;                      // tags decoded, before the quality threshold
  double detect_ms = 0, pose_ms = 0;
  std::string error;                 // non-empty: the frame was refused
};

class Localiser {
 public:
  explicit Localiser(PerceptionConfig c);
  // An onboard camera (c.onboard): it finds vehicle `vehicle_id`, the one carrying it, from
  // `landmarks`. Throws swarm::Error when there are none or the id is not positive.
  Localiser(PerceptionConfig c, std::vector<Landmark> landmarks, int vehicle_id);
  const PerceptionConfig& config() const { return config_; }
  // `frame`: CV_8UC1 or CV_8UC3 (BGR) of the calibration's size.
  FrameResult process(const cv::Mat& frame);

 private:
  PerceptionConfig config_;
  std::vector<Landmark> landmarks_;
  int vehicle_id_ = 0;
  TagDetector detector_;
  cv::Mat grey_;
};

}  // namespace swarm::perception
