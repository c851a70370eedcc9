// The synthetic camera: renders what a calibrated camera over the arena sees of the
// vehicles' tag36h11 tags at their true poses (a perspective warp of each tag's bitmap,
// supersampled so edges are anti-aliased), on a floor with the obstacles, then the optional
// exposure change, blur and sensor noise. A camera that moves (onboard a vehicle, `set_pose`)
// sees the wall tags (landmarks) that face it and that no obstacle hides, on a plain
// background (its floor is not drawn: `ImagingOptions::floor` off). Pure: the poses and the noise seed are arguments,
// no clock. Allocates the frame; not thread safe (it keeps its noise generator).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "swarm/perception/camera_model.hpp"
#include "swarm/perception/tag_mount.hpp"

namespace swarm::perception {

struct ImagingOptions {
  double exposure = 1.0;       // gain on every pixel (0.3: dark, 2: washed out)
  double blur_sigma_px = 0;    // Gaussian blur (motion, focus)
  double noise_sigma = 0;      // Gaussian sensor noise, grey levels
  std::uint64_t seed = 1;
  bool floor = true;           // draw the floor and the obstacles on it (a fixed camera looking down)
};

struct TagInView {
  int tag_id = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;  // the vehicle's pose
};

class SyntheticCamera {
 public:
  // `obstacles`: polygons in the arena frame (drawn on the floor, and hiding the wall tags
  // behind them); `vehicle_radius_m`: the disc drawn under each tag.
  SyntheticCamera(perception::CameraModel camera, perception::TagMount mount, ImagingOptions imaging,
                  const std::vector<std::vector<cv::Point2d>>& obstacles = {}, double vehicle_radius_m = 0.2);
  // A CV_8UC1 frame of the calibration's size: the landmarks, far to near, then the vehicles.
  cv::Mat render(std::span<const TagInView> tags, std::span<const Landmark> landmarks = {});
  // Moves the camera (the floor drawn at construction stays as it was).
  void set_pose(const CameraPose& pose) { camera_.pose = pose; }
  const perception::CameraModel& camera() const { return camera_; }

 private:
  void draw_tag(cv::Mat& frame, const TagInView& t);
  // Warps tag `id`'s whole bitmap (white ring included) onto the image quadrilateral `img`.
  void warp_bitmap(cv::Mat& frame, int id, const cv::Point2f (&img)[4]);
  bool hidden(const Landmark& l) const;

  perception::CameraModel camera_;
  perception::TagMount mount_;
  ImagingOptions imaging_;
  double vehicle_radius_m_;
  std::vector<std::vector<cv::Point2d>> obstacles_;
  cv::Mat background_;
  cv::RNG rng_;
};

}  // namespace swarm::perception
