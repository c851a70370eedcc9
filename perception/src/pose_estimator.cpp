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

// quality: the decode's margin (up to 100) times the fit, halved for a corrected bit error
double quality_of(double decision_margin, double reprojection_px, bool corrected) {
  const double margin = std::clamp(decision_margin / 100.0, 0.0, 1.0);
  const double fit = 1 / (1 + (reprojection_px / 0.5) * (reprojection_px / 0.5));
  return margin * fit * (corrected ? 0.5 : 1.0);
}

// A tag's corners in the order IPPE's square wants, in its own frame (x right, y up, z out
// of the face) and as libapriltag's tag coordinates.
std::array<cv::Point3d, 4> square(double size_m) {
  const double h = size_m / 2;
  std::array<cv::Point3d, 4> obj;
  for (std::size_t i = 0; i < 4; ++i) obj[i] = {kCorners[i][0] * h, -kCorners[i][1] * h, 0};
  return obj;
}

// Reprojection residuals (pixels, x then y per point) of arena points seen by a camera on a
// vehicle at (x, y, yaw) on the floor.
void residuals(const std::vector<cv::Point3d>& world, const std::vector<cv::Point2d>& image, const Intrinsics& camera,
               const CameraPose& mount, const cv::Vec3d& pose, std::vector<double>& out) {
  const auto c = camera_on_vehicle(mount, pose[0], pose[1], pose[2]);
  const cv::Matx33d r_cw = c.rotation.t();
  cv::Vec3d rvec;
  cv::Rodrigues(r_cw, rvec);
  std::vector<cv::Point2d> back;
  cv::projectPoints(world, rvec, cv::Vec3d(-(r_cw * c.position_m)), cv::Mat(camera.k), camera.distortion, back);
  out.resize(2 * back.size());
  for (std::size_t i = 0; i < back.size(); ++i) out[2 * i] = back[i].x - image[i].x, out[2 * i + 1] = back[i].y - image[i].y;
}

double rms_of(const std::vector<double>& r) {
  double sq = 0;
  for (double v : r) sq += v * v;
  return std::sqrt(2 * sq / static_cast<double>(r.size()));  // per point
}

// J^T J and J^T r of the residuals at `pose` (a numeric Jacobian, one column a parameter).
void normal_equations(const std::vector<cv::Point3d>& world, const std::vector<cv::Point2d>& image, const Intrinsics& camera,
                      const CameraPose& mount, const cv::Vec3d& pose, const std::vector<double>& r, cv::Matx33d& jtj,
                      cv::Vec3d& jtr) {
  std::array<std::vector<double>, 3> jac;
  constexpr double kStep[3] = {1e-6, 1e-6, 1e-7};
  for (int k = 0; k < 3; ++k) {
    cv::Vec3d q = pose;
    q[k] += kStep[k];
    residuals(world, image, camera, mount, q, jac[k]);
    for (std::size_t i = 0; i < r.size(); ++i) jac[k][i] = (jac[k][i] - r[i]) / kStep[k];
  }
  jtj = cv::Matx33d::zeros();
  jtr = cv::Vec3d::zeros();
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b)
      for (std::size_t i = 0; i < r.size(); ++i) jtj(a, b) += jac[a][i] * jac[b][i];
    for (std::size_t i = 0; i < r.size(); ++i) jtr[a] += jac[a][i] * r[i];
  }
}

struct FloorFit {
  double rms_px = INFINITY;
  cv::Matx33d jtj;  // at the fitted pose: its inverse times the pixel noise's variance is the pose's covariance
};

// Levenberg-Marquardt over the vehicle's (x, y, yaw), the camera fixed on it: a ground vehicle
// has no other freedom. Starts at `pose`, leaves the best pose found there.
FloorFit refine_on_floor(const std::vector<cv::Point3d>& world, const std::vector<cv::Point2d>& image,
                         const Intrinsics& camera, const CameraPose& mount, cv::Vec3d& pose) {
  std::vector<double> r, moved;
  residuals(world, image, camera, mount, pose, r);
  FloorFit fit;
  fit.rms_px = rms_of(r);
  double lambda = 1e-3;
  cv::Vec3d jtr;
  for (int iter = 0; iter < 30; ++iter) {
    normal_equations(world, image, camera, mount, pose, r, fit.jtj, jtr);
    bool improved = false, converged = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      cv::Matx33d damped = fit.jtj;
      for (int a = 0; a < 3; ++a) damped(a, a) *= 1 + lambda;
      cv::Vec3d step;
      if (!cv::solve(damped, -jtr, step, cv::DECOMP_CHOLESKY)) break;
      residuals(world, image, camera, mount, pose + step, moved);
      const double c = rms_of(moved);
      if (c < fit.rms_px) {
        converged = fit.rms_px - c < 1e-9 * (1 + fit.rms_px);
        pose += step, r.swap(moved), fit.rms_px = c, lambda = std::max(lambda / 10, 1e-9), improved = true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved || converged) break;
  }
  normal_equations(world, image, camera, mount, pose, r, fit.jtj, jtr);
  return fit;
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
    const auto corners = square(mount.size_m);  // tag frame: x right, y forward, z up
    std::vector<cv::Point3d> obj(corners.begin(), corners.end());
    std::vector<cv::Point2d> img;
    for (const auto& c : kCorners) img.push_back(tag.pixel(c[0], c[1]));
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
  e.quality = quality_of(tag.decision_margin, e.reprojection_px, tag.hamming != 0);
  return e;
}

std::optional<VehicleEstimate> estimate_from_landmarks(std::span<const TagObservation> tags,
                                                       std::span<const Landmark> landmarks, const Intrinsics& camera,
                                                       const CameraPose& mount) {
  const cv::Mat k(camera.k);
  std::vector<cv::Point3d> world;  // every landmark corner seen, and where it is in the image
  std::vector<cv::Point2d> image;
  std::vector<cv::Vec3d> rvecs, tvecs;  // the candidates: world-to-camera
  const TagObservation* largest = nullptr;
  double weakest = 1e9;
  bool corrected = false;
  for (const auto& t : tags) {
    auto l = std::find_if(landmarks.begin(), landmarks.end(), [&](const Landmark& m) { return m.tag_id == t.id; });
    if (l == landmarks.end()) continue;
    const auto local = square(l->size_m);
    std::vector<cv::Point3d> obj(local.begin(), local.end());
    std::vector<cv::Point2d> img;
    for (const auto& c : kCorners) {
      img.push_back(t.pixel(c[0], c[1]));
      world.emplace_back(landmark_point(*l, c[0], c[1]));
    }
    image.insert(image.end(), img.begin(), img.end());
    if (!largest || t.side_px() > largest->side_px()) largest = &t;
    weakest = std::min(weakest, t.decision_margin);
    corrected = corrected || t.hamming != 0;
    // The tag's solutions (tag-to-camera), carried to world-to-camera through the landmark's frame.
    std::vector<cv::Mat> rs, ts;
    if (cv::solvePnPGeneric(obj, img, k, camera.distortion, rs, ts, false, cv::SOLVEPNP_IPPE_SQUARE) < 1) continue;
    const auto r_wt = landmark_rotation(*l);
    const cv::Vec3d c_t(l->x_m, l->y_m, l->z_m);
    for (std::size_t i = 0; i < rs.size(); ++i) {
      cv::Matx33d r_ct;
      cv::Rodrigues(rs[i], r_ct);
      const cv::Matx33d r_cw = r_ct * r_wt.t();
      const cv::Vec3d t_cw = cv::Vec3d(ts[i]) - r_cw * c_t;
      cv::Vec3d rvec;
      cv::Rodrigues(r_cw, rvec);
      rvecs.push_back(rvec);
      tvecs.push_back(t_cw);
    }
  }
  if (rvecs.empty()) return std::nullopt;

  // Each candidate, carried to the vehicle (R_wv = R_wc R_vc^T, p_v = p_c - R_wv t_vc) and
  // put on the floor, is refined over every corner seen; the best fit wins. (A small or far
  // square's two solutions can reproject alike; the floor tells them apart.)
  cv::Vec3d best;
  FloorFit best_fit;
  double height = 0;
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    cv::Matx33d r_cw;
    cv::Rodrigues(rvecs[i], r_cw);
    const cv::Matx33d r_wv = r_cw.t() * mount.rotation.t();
    const cv::Vec3d p_v = -(r_cw.t() * tvecs[i]) - r_wv * mount.position_m;
    cv::Vec3d pose(p_v[0], p_v[1], std::atan2(r_wv(1, 0), r_wv(0, 0)));
    const auto f = refine_on_floor(world, image, camera, mount, pose);
    if (f.rms_px < best_fit.rms_px) best_fit = f, best = pose, height = p_v[2];
  }
  // The position's expected error: corners found to kCornerPx, the fit's covariance.
  constexpr double kCornerPx = 0.3;
  cv::Matx33d cov;
  const bool known = cv::invert(best_fit.jtj, cov, cv::DECOMP_CHOLESKY) != 0;
  const double sigma_m = known ? kCornerPx * std::sqrt(std::max(0.0, cov(0, 0) + cov(1, 1))) : INFINITY;
  VehicleEstimate e;
  e.tag_id = largest->id;
  e.x_m = best[0];
  e.y_m = best[1];
  e.yaw_rad = wrap(best[2]);
  e.height_error_m = height;
  e.reprojection_px = best_fit.rms_px;
  e.side_px = largest->side_px();
  e.sigma_m = sigma_m;
  e.quality = quality_of(weakest, e.reprojection_px, corrected) / (1 + (sigma_m / kSigmaScaleM) * (sigma_m / kSigmaScaleM));
  return e;
}

}  // namespace swarm::perception
