#include "swarm/perception/camera_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>

#include "swarm/core/error.hpp"

namespace swarm::perception {

cv::Matx33d rotation_from_rpy_deg(double roll_deg, double pitch_deg, double yaw_deg) {
  const double r = roll_deg * CV_PI / 180, p = pitch_deg * CV_PI / 180, y = yaw_deg * CV_PI / 180;
  cv::Matx33d rx(1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r));
  cv::Matx33d ry(std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p));
  cv::Matx33d rz(std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1);
  return rz * ry * rx;
}

Intrinsics load_calibration(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("calibration {}: cannot open the file", path));
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw Error(fmt::format("calibration {}: cannot read the file", path));
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("calibration {}: malformed: {}", path, e.msg));
  }
  auto fail = [&](const char* field, const std::string& why) -> Error {
    return Error(fmt::format("calibration {}: field '{}': {}", path, field, why));
  };
  Intrinsics in;
  for (auto [field, out] : {std::pair{"image_width", &in.width_px}, std::pair{"image_height", &in.height_px}}) {
    auto n = fs[field];
    if (n.empty()) throw fail(field, "missing");
    if (!n.isInt() || static_cast<int>(n) < 1 || static_cast<int>(n) > 65535) throw fail(field, "must be an integer in [1, 65535]");
    *out = static_cast<int>(n);
  }
  cv::Mat k, d;
  for (auto [field, out] : {std::pair{"camera_matrix", &k}, std::pair{"distortion_coefficients", &d}}) {
    try {
      fs[field] >> *out;
    } catch (const cv::Exception& e) {
      throw fail(field, fmt::format("malformed matrix ({})", e.err));
    }
  }
  if (fs["camera_matrix"].empty()) throw fail("camera_matrix", "missing");
  if (k.rows != 3 || k.cols != 3) throw fail("camera_matrix", fmt::format("must be 3x3, got {}x{}", k.rows, k.cols));
  k.convertTo(k, CV_64F);
  in.k = cv::Matx33d(k.ptr<double>());
  if (!(in.k(0, 0) > 0 && in.k(1, 1) > 0)) throw fail("camera_matrix", "fx and fy must be positive");
  if (!d.empty()) {
    if (d.total() != 4 && d.total() != 5 && d.total() != 8 && d.total() != 12 && d.total() != 14)
      throw fail("distortion_coefficients", fmt::format("expected 4, 5, 8, 12 or 14 values, got {}", d.total()));
    d.convertTo(d, CV_64F);
    in.distortion.assign(d.ptr<double>(), d.ptr<double>() + d.total());
  }
  return in;
}

bool CameraModel::project(const cv::Vec3d& arena_m, cv::Point2d& pixel) const {
  cv::Vec3d c = pose.rotation.t() * (arena_m - pose.position_m);
  if (c[2] <= 1e-9) return false;
  std::vector<cv::Point3d> obj{{c[0], c[1], c[2]}};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(intrinsics.k), intrinsics.distortion, img);
  pixel = img[0];
  return true;
}

bool CameraModel::ground_point(const cv::Point2d& pixel, double height_m, cv::Vec3d& arena_m) const {
  std::vector<cv::Point2d> in{pixel}, out;
  cv::undistortPoints(in, out, cv::Mat(intrinsics.k), intrinsics.distortion);
  cv::Vec3d d = pose.rotation * cv::Vec3d(out[0].x, out[0].y, 1);
  if (std::abs(d[2]) < 1e-12) return false;
  double t = (height_m - pose.position_m[2]) / d[2];
  if (t <= 0) return false;
  arena_m = pose.position_m + t * d;
  return true;
}

}  // namespace swarm::perception
