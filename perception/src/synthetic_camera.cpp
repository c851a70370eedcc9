#include "swarm/perception/synthetic_camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "swarm/perception/tag_bitmap.hpp"

namespace swarm::perception {
namespace {

constexpr int kSupersample = 4;   // sub-pixels per pixel along each axis
constexpr int kCellPx = 8;        // bitmap pixels per tag cell before the warp
constexpr std::uint8_t kFloor = 150, kObstacle = 90, kVehicle = 60;

// The whole bitmap's corners (white ring included) in tag coordinates: [-1.25, 1.25]^2.
std::array<cv::Point2d, 4> bitmap_corners() {
  const double h = static_cast<double>(perception::tag36h11_total_cells()) / perception::tag36h11_border_cells();
  return {{{-h, -h}, {h, -h}, {h, h}, {-h, h}}};
}

double cross(cv::Point2d a, cv::Point2d b) { return a.x * b.y - a.y * b.x; }

// Segments ab and cd cross (touching ends do not count).
bool crosses(cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

}  // namespace

SyntheticCamera::SyntheticCamera(perception::CameraModel camera, perception::TagMount mount, ImagingOptions imaging,
                                 const std::vector<std::vector<cv::Point2d>>& obstacles, double vehicle_radius_m)
    : camera_(std::move(camera)), mount_(mount), imaging_(imaging), vehicle_radius_m_(vehicle_radius_m),
      obstacles_(obstacles), rng_(imaging.seed) {
  const auto& in = camera_.intrinsics;
  background_ = cv::Mat(in.height_px, in.width_px, CV_8UC1, cv::Scalar(kFloor));
  for (const auto& poly : imaging.floor ? obstacles : std::vector<std::vector<cv::Point2d>>{}) {
    std::vector<cv::Point> px;
    for (const auto& p : poly) {
      cv::Point2d q;
      if (camera_.project({p.x, p.y, 0}, q)) px.emplace_back(cvRound(q.x), cvRound(q.y));
    }
    if (px.size() >= 3) cv::fillPoly(background_, std::vector<std::vector<cv::Point>>{px}, cv::Scalar(kObstacle), cv::LINE_AA);
  }
}

void SyntheticCamera::draw_tag(cv::Mat& frame, const TagInView& t) {
  if (t.tag_id < 0 || t.tag_id >= perception::tag36h11_count()) return;
  // The vehicle's body: a disc at the tag's height (seen around the tag)
  cv::Point2d c, edge;
  if (camera_.project({t.x_m, t.y_m, mount_.z_m}, c) && camera_.project({t.x_m + vehicle_radius_m_, t.y_m, mount_.z_m}, edge))
    cv::circle(frame, cv::Point(cvRound(c.x * 16), cvRound(c.y * 16)), cvRound(cv::norm(edge - c) * 16), cv::Scalar(kVehicle),
               cv::FILLED, cv::LINE_AA, 4);
  const auto corner = bitmap_corners();
  cv::Point2f img[4];
  for (int i = 0; i < 4; ++i) {
    cv::Point2d p;
    if (!camera_.project(perception::tag_point_in_arena(mount_, t.x_m, t.y_m, t.yaw_rad, corner[i].x, corner[i].y), p))
      return;
    img[i] = p;
  }
  warp_bitmap(frame, t.tag_id, img);
}

void SyntheticCamera::warp_bitmap(cv::Mat& frame, int id, const cv::Point2f (&img)[4]) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& p : img) {
    x0 = std::min<double>(x0, p.x), y0 = std::min<double>(y0, p.y);
    x1 = std::max<double>(x1, p.x), y1 = std::max<double>(y1, p.y);
  }
  if (x1 < -2 || y1 < -2 || x0 > frame.cols + 2 || y0 > frame.rows + 2) return;
  cv::Rect roi(static_cast<int>(std::floor(x0)) - 2, static_cast<int>(std::floor(y0)) - 2,
               static_cast<int>(std::ceil(x1 - x0)) + 5, static_cast<int>(std::ceil(y1 - y0)) + 5);
  roi &= cv::Rect(0, 0, frame.cols, frame.rows);
  if (roi.empty()) return;
  // Pixel centres are integers in both images: a bitmap pixel u covers [u - 0.5, u + 0.5],
  // and output pixel x covers sub-pixels (x - roi.x + 0.5) * S - 0.5 +- S / 2.
  const int cells = perception::tag36h11_total_cells();
  cv::Mat bitmap;
  cv::resize(perception::tag36h11_bitmap(id), bitmap, {}, kCellPx, kCellPx, cv::INTER_NEAREST);
  const float n = static_cast<float>(cells * kCellPx) - 0.5f;
  cv::Point2f src[4] = {{-0.5f, -0.5f}, {n, -0.5f}, {n, n}, {-0.5f, n}};
  cv::Point2f dst[4];
  for (int i = 0; i < 4; ++i)
    dst[i] = {(img[i].x - static_cast<float>(roi.x) + 0.5f) * kSupersample - 0.5f,
              (img[i].y - static_cast<float>(roi.y) + 0.5f) * kSupersample - 0.5f};
  cv::Mat fine;
  cv::resize(frame(roi), fine, {}, kSupersample, kSupersample, cv::INTER_NEAREST);
  cv::warpPerspective(bitmap, fine, cv::getPerspectiveTransform(src, dst), fine.size(), cv::INTER_LINEAR,
                      cv::BORDER_TRANSPARENT);
  cv::resize(fine, frame(roi), roi.size(), 0, 0, cv::INTER_AREA);
}

// Behind the camera's back, turned away from it, or behind an obstacle (seen from the
// camera's place on the floor plan; obstacles are walls of any height).
bool SyntheticCamera::hidden(const Landmark& l) const {
  const auto& c = camera_.pose.position_m;
  const cv::Vec3d centre(l.x_m, l.y_m, l.z_m);
  const cv::Vec3d out = landmark_rotation(l) * cv::Vec3d(0, 0, 1);
  if ((c - centre).dot(out) <= 0) return true;
  // from the camera to 2 cm in front of the tag (the face it is on does not hide it)
  const cv::Point2d a(c[0], c[1]), b(l.x_m + 0.02 * out[0], l.y_m + 0.02 * out[1]);
  for (const auto& poly : obstacles_)
    for (std::size_t i = 0; i < poly.size(); ++i)
      if (crosses(a, b, poly[i], poly[(i + 1) % poly.size()])) return true;
  return false;
}

cv::Mat SyntheticCamera::render(std::span<const TagInView> tags, std::span<const Landmark> landmarks) {
  cv::Mat frame = background_.clone();
  std::vector<std::pair<double, const Landmark*>> seen;  // by distance, far first
  for (const auto& l : landmarks)
    if (l.tag_id >= 0 && l.tag_id < perception::tag36h11_count() && !hidden(l))
      seen.emplace_back(-cv::norm(camera_.pose.position_m - cv::Vec3d(l.x_m, l.y_m, l.z_m)), &l);
  std::sort(seen.begin(), seen.end());
  const auto corner = bitmap_corners();
  for (const auto& [d, l] : seen) {
    cv::Point2f img[4];
    bool in_front = true;
    for (int i = 0; i < 4 && in_front; ++i) {
      cv::Point2d p;
      in_front = camera_.project(landmark_point(*l, corner[i].x, corner[i].y), p);
      img[i] = p;
    }
    if (in_front) warp_bitmap(frame, l->tag_id, img);
  }
  for (const auto& t : tags) draw_tag(frame, t);
  if (imaging_.exposure != 1.0) frame.convertTo(frame, -1, imaging_.exposure, 0);
  if (imaging_.blur_sigma_px > 0) cv::GaussianBlur(frame, frame, cv::Size(), imaging_.blur_sigma_px);
  if (imaging_.noise_sigma > 0) {
    cv::Mat noise(frame.size(), CV_16SC1);
    rng_.fill(noise, cv::RNG::NORMAL, 0, imaging_.noise_sigma);
    cv::Mat wide;
    frame.convertTo(wide, CV_16SC1);
    wide += noise;
    wide.convertTo(frame, CV_8UC1);
  }
  return frame;
}

}  // namespace swarm::perception
