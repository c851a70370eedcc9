#include "swarm/perception/camera_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "swarm/core/error.hpp"
#include "swarm/core/yaml.hpp"

namespace swarm::perception {

cv::Matx33d rotation_from_rpy_deg(double roll_deg, double pitch_deg, double yaw_deg) {
  const double r = roll_deg * CV_PI / 180, p = pitch_deg * CV_PI / 180, y = yaw_deg * CV_PI / 180;
  cv::Matx33d rx(1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r));
  cv::Matx33d ry(std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p));
  cv::Matx33d rz(std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1);
  return rz * ry * rx;
}

CameraPose camera_on_vehicle(const CameraPose& mount, double x, double y, double yaw) {
  const auto turn = rotation_from_rpy_deg(0, 0, yaw * 180 / CV_PI);
  return {turn * mount.rotation, turn * mount.position_m + cv::Vec3d(x, y, 0)};
}

namespace {

using Fail = std::function<void(const char* field, const std::string& why)>;  // throws

// The checks on a calibration, whichever format it was read from.
Intrinsics checked(int width_px, int height_px, cv::Mat k, cv::Mat d, const Fail& fail) {
  Intrinsics in;
  for (auto [field, v] : {std::pair{"image_width", width_px}, std::pair{"image_height", height_px}})
    if (v < 1 || v > 65535) fail(field, "must be an integer in [1, 65535]");
  in.width_px = width_px;
  in.height_px = height_px;
  if (k.rows != 3 || k.cols != 3) fail("camera_matrix", fmt::format("must be 3x3, got {}x{}", k.rows, k.cols));
  k.convertTo(k, CV_64F);
  in.k = cv::Matx33d(k.ptr<double>());
  if (!(in.k(0, 0) > 0 && in.k(1, 1) > 0)) fail("camera_matrix", "fx and fy must be positive");
  if (!d.empty()) {
    if (d.total() != 4 && d.total() != 5 && d.total() != 8 && d.total() != 12 && d.total() != 14)
      fail("distortion_coefficients", fmt::format("expected 4, 5, 8, 12 or 14 values, got {}", d.total()));
    d.convertTo(d, CV_64F);
    in.distortion.assign(d.ptr<double>(), d.ptr<double>() + d.total());
  }
  return in;
}

// OpenCV's YAML (%YAML:1.0, !!opencv-matrix) through the project's reader: errors with line:col.
Intrinsics read_yaml(const std::string& path) {
  yaml::Fields f(yaml::load_file(path, "calibration"), path);
  f.allow_unknown();  // calibration tools write more (calibration_time, avg_reprojection_error, ...)
  auto matrix = [&](const yaml::Value& v) {
    auto m = v.fields("{rows, cols, dt, data}");
    int rows = m.integer("rows", 1, 64), cols = m.integer("cols", 1, 64);
    m.text("dt");  // any element type: read as doubles
    constexpr double kAny = std::numeric_limits<double>::infinity();
    auto data = m.get("data").numbers(static_cast<std::size_t>(rows * cols), -kAny, kAny);
    m.finish();
    return cv::Mat(data, true).reshape(1, rows);
  };
  int width_px = f.integer("image_width", 1, 65535), height_px = f.integer("image_height", 1, 65535);
  auto k = matrix(f.get("camera_matrix"));
  auto d = f.find("distortion_coefficients");
  return checked(width_px, height_px, k, d ? matrix(*d) : cv::Mat(),
                 [&](const char* field, const std::string& why) { f.get(field).fail(why); });
}

// XML and JSON through cv::FileStorage.
Intrinsics read_opencv(const std::string& path) {
  std::error_code ec;  // (a name too long for the system is an error code, not an exception)
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fmt::format("calibration {}: cannot open the file", path));
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw Error(fmt::format("calibration {}: cannot read the file", path));
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("calibration {}: malformed: {}", path, e.msg));
  }
  Fail fail = [&](const char* field, const std::string& why) {
    throw Error(fmt::format("calibration {}: field '{}': {}", path, field, why));
  };
  int size_px[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const char* field = i == 0 ? "image_width" : "image_height";
    auto n = fs[field];
    if (n.empty()) fail(field, "missing");
    size_px[i] = n.isInt() ? static_cast<int>(n) : 0;
  }
  cv::Mat k, d;
  for (auto [field, out] : {std::pair{"camera_matrix", &k}, std::pair{"distortion_coefficients", &d}}) {
    try {
      fs[field] >> *out;
    } catch (const cv::Exception& e) {
      fail(field, fmt::format("malformed matrix ({})", e.err));
    }
  }
  if (fs["camera_matrix"].empty()) fail("camera_matrix", "missing");
  return checked(size_px[0], size_px[1], k, d, fail);
}

}  // namespace

Intrinsics load_calibration(const std::string& path) {
  auto ext = std::filesystem::path(path).extension();
  return ext == ".yaml" || ext == ".yml" ? read_yaml(path) : read_opencv(path);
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
