#include "swarm/perception/pose_estimator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/calib3d.hpp>

namespace swarm::perception {
namespace {

constexpr std::array<std::array<double, 2>, 4> kCorners{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The tag's centre and heading in the arena -> the vehicle's pose.
VehicleEstimate from_tag(int id, const cv::Vec3d& centre, double tag_yaw, const TagMount& m) {
  VehicleEstimate e;
  e.tag_id = id;
  e.yaw_rad = wrap(tag_yaw - m.yaw_deg * CV_PI / 180);
  const double c = std::cos(e.yaw_rad), s = std::sin(e.yaw_rad);
  e.x_m = centre[0] - (c * m.x_m - s * m.y_m);
  e.y_m = centre[1] - (s * m.x_m + c * m.y_m);
  return e;
}

}  // namespace

std::optional<VehicleEstimate> estimate_pose(const TagObservation& tag, const CameraModel& camera, const TagMount& mount,
                                             PoseMethod method) {
  VehicleEstimate e;
  double sq = 0;  // squared reprojection errors: the fit
  if (method == PoseMethod::plane) {
    std::array<cv::Vec3d, 4> p;
    for (std::size_t i = 0; i < 4; ++i)
      if (!camera.ground_point(tag.pixel(kCorners[i][0], kCorners[i][1]), mount.z_m, p[i])) return std::nullopt;
    cv::Vec3d centre;
    if (!camera.ground_point(tag.pixel(0, 0), mount.z_m, centre)) return std::nullopt;
    // forward (towards the top edge) and right (towards tx = 1), averaged as headings
    cv::Vec3d fwd = (p[0] + p[1]) - (p[2] + p[3]), right = (p[1] + p[2]) - (p[0] + p[3]);
    cv::Vec2d v(fwd[0] - right[1], fwd[1] + right[0]);  // right turned +90 degrees is forward
    e = from_tag(tag.id, centre, std::atan2(v[1], v[0]), mount);
    // the square this pose describes, projected back into the image
    for (const auto& c : kCorners) {
      cv::Point2d px;
      if (!camera.project(tag_point_in_arena(mount, e.x_m, e.y_m, e.yaw_rad, c[0], c[1]), px)) return std::nullopt;
      cv::Point2d d = px - tag.pixel(c[0], c[1]);
      sq += d.dot(d);
    }
  } else {
    const double h = mount.size_m / 2;
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    for (const auto& c : kCorners) {
      obj.emplace_back(c[0] * h, -c[1] * h, 0);  // tag frame: x right, y forward, z up
      img.push_back(tag.pixel(c[0], c[1]));
    }
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(obj, img, cv::Mat(camera.intrinsics.k), camera.intrinsics.distortion, rvec, tvec, false,
                      cv::SOLVEPNP_IPPE_SQUARE))
      return std::nullopt;
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    cv::Vec3d centre = camera.pose.rotation * tvec + camera.pose.position_m;
    cv::Vec3d fwd = camera.pose.rotation * (r * cv::Vec3d(0, 1, 0));
    e = from_tag(tag.id, centre, std::atan2(fwd[1], fwd[0]), mount);
    e.height_error_m = centre[2] - mount.z_m;
    std::vector<cv::Point2d> back;
    cv::projectPoints(obj, rvec, tvec, cv::Mat(camera.intrinsics.k), camera.intrinsics.distortion, back);
    for (std::size_t i = 0; i < 4; ++i) sq += (back[i] - img[i]).dot(back[i] - img[i]);
  }
  e.reprojection_px = std::sqrt(sq / 4);
  e.side_px = tag.side_px();
  const double margin = std::clamp(tag.decision_margin / 100.0, 0.0, 1.0);
  const double fit = 1 / (1 + (e.reprojection_px / 0.5) * (e.reprojection_px / 0.5));
  e.quality = margin * fit * (tag.hamming == 0 ? 1.0 : 0.5);
  return e;
}

}  // namespace swarm::perception
