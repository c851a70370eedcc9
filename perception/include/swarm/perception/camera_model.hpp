// A calibrated camera placed in the arena: intrinsics (OpenCV's pinhole model with its
// distortion coefficients) and the camera's pose in the arena frame (x east, y north, z up;
// the camera frame is OpenCV's: x right, y down, z along the optical axis). The synthetic
// camera projects with it, the pose estimator back-projects with it. Plain values.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace swarm::perception {

struct Intrinsics {
  int width_px = 1280;
  int height_px = 720;
  cv::Matx33d k = cv::Matx33d::eye();  // fx 0 cx; 0 fy cy; 0 0 1
  std::vector<double> distortion;       // k1 k2 p1 p2 [k3 ...]; empty: none
};

// The camera-to-arena transform: a point p_cam in the camera frame is at
// rotation * p_cam + position_m in the arena.
struct CameraPose {
  cv::Matx33d rotation = cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);  // straight down, image up = north
  cv::Vec3d position_m{0, 0, 10};
};

// Where a camera carried by a vehicle is in the arena: `mount` is the camera-to-vehicle
// transform (vehicle frame: x forward, y left, z up from the floor), the vehicle at (x, y)
// heading `yaw_rad`.
CameraPose camera_on_vehicle(const CameraPose& mount, double vehicle_x_m, double vehicle_y_m, double vehicle_yaw_rad);

// roll, pitch, yaw (degrees) as R = Rz(yaw) * Ry(pitch) * Rx(roll). [180, 0, 0] looks
// straight down with the image's top towards +y.
cv::Matx33d rotation_from_rpy_deg(double roll_deg, double pitch_deg, double yaw_deg);

// Reads a calibration in OpenCV's format (image_width, image_height, camera_matrix,
// distortion_coefficients): .yaml/.yml with swarm::yaml (errors with file:line:col), other
// files (XML, JSON) with cv::FileStorage. Throws swarm::Error naming the file and the field.
Intrinsics load_calibration(const std::string& path);

struct CameraModel {
  Intrinsics intrinsics;
  CameraPose pose;

  // Pixel of an arena point (with distortion); false when it is behind the camera.
  bool project(const cv::Vec3d& arena_m, cv::Point2d& pixel) const;
  // The arena point where the ray through `pixel` meets the horizontal plane z = height_m;
  // false when the ray does not reach it.
  bool ground_point(const cv::Point2d& pixel, double height_m, cv::Vec3d& arena_m) const;
};

}  // namespace swarm::perception
