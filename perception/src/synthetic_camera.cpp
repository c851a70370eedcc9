#include "swarm/perception/synthetic_camera.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "swarm/perception/tag_bitmap.hpp"

namespace swarm::perception {
namespace {

constexpr int kSupersample = 4;   // sub-pixels per pixel along each axis
constexpr int kCellPx = 8;        // bitmap pixels per tag cell before the warp
constexpr std::uint8_t kFloor = 150, kObstacle = 90, kVehicle = 60;

}  // namespace

SyntheticCamera::SyntheticCamera(perception::CameraModel camera, perception::TagMount mount, ImagingOptions imaging,
                                 const std::vector<std::vector<cv::Point2d>>& obstacles, double vehicle_radius_m)
    : camera_(std::move(camera)), mount_(mount), imaging_(imaging), vehicle_radius_m_(vehicle_radius_m),
      rng_(imaging.seed) {
  const auto& in = camera_.intrinsics;
  background_ = cv::Mat(in.height_px, in.width_px, CV_8UC1, cv::Scalar(kFloor));
  for (const auto& poly : obstacles) {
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
  // The whole bitmap (white ring included) spans tag coordinates [-1.25, 1.25]
  const int cells = perception::tag36h11_total_cells();
  const double half = static_cast<double>(cells) / perception::tag36h11_border_cells();
  const double corner[4][2] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  cv::Point2f img[4];
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (int i = 0; i < 4; ++i) {
    cv::Point2d p;
    if (!camera_.project(perception::tag_point_in_arena(mount_, t.x_m, t.y_m, t.yaw_rad, corner[i][0], corner[i][1]), p))
      return;
    img[i] = p;
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  if (x1 < -2 || y1 < -2 || x0 > frame.cols + 2 || y0 > frame.rows + 2) return;
  cv::Rect roi(static_cast<int>(std::floor(x0)) - 2, static_cast<int>(std::floor(y0)) - 2,
               static_cast<int>(std::ceil(x1 - x0)) + 5, static_cast<int>(std::ceil(y1 - y0)) + 5);
  roi &= cv::Rect(0, 0, frame.cols, frame.rows);
  if (roi.empty()) return;
  // Pixel centres are integers in both images: a bitmap pixel u covers [u - 0.5, u + 0.5],
  // and output pixel x covers sub-pixels (x - roi.x + 0.5) * S - 0.5 +- S / 2.
  cv::Mat bitmap;
  cv::resize(perception::tag36h11_bitmap(t.tag_id), bitmap, {}, kCellPx, kCellPx, cv::INTER_NEAREST);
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

cv::Mat SyntheticCamera::render(std::span<const TagInView> tags) {
  cv::Mat frame = background_.clone();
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
