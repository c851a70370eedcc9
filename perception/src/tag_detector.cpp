#include "swarm/perception/tag_detector.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cmath>

namespace swarm::perception {
namespace {
constexpr double kOffset = -0.5;
}  // namespace

struct TagDetector::Impl {
  DetectorConfig config;
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
};

TagDetector::TagDetector(const DetectorConfig& c) : impl_(std::make_unique<Impl>()) {
  impl_->config = c;
  impl_->family = tag36h11_create();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, c.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(c.decimate);
  impl_->detector->quad_sigma = static_cast<float>(c.sigma);
  impl_->detector->nthreads = c.threads;
  impl_->detector->refine_edges = c.refine_edges;
  impl_->detector->decode_sharpening = c.sharpening;
  impl_->detector->qtp.min_white_black_diff = c.min_white_black_diff;
}

TagDetector::~TagDetector() {
  apriltag_detector_destroy(impl_->detector);
  tag36h11_destroy(impl_->family);
}

std::vector<TagObservation> TagDetector::detect(const cv::Mat& grey) {
  CV_Assert(grey.type() == CV_8UC1);
  image_u8_t im{grey.cols, grey.rows, static_cast<std::int32_t>(grey.step[0]), const_cast<std::uint8_t*>(grey.data)};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &im);
  std::vector<TagObservation> out;
  out.reserve(static_cast<std::size_t>(zarray_size(found)));
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    if (d->decision_margin < impl_->config.min_decision_margin) continue;
    TagObservation o;
    o.id = d->id;
    o.hamming = d->hamming;
    o.decision_margin = d->decision_margin;
    cv::Matx33d h;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h(r, c) = MATD_EL(d->H, r, c);
    // libapriltag puts a pixel's centre at +0.5, OpenCV (and our camera model) at 0
    o.homography = cv::Matx33d(1, 0, kOffset, 0, 1, kOffset, 0, 0, 1) * h;
    o.center = {d->c[0] + kOffset, d->c[1] + kOffset};
    out.push_back(o);
  }
  apriltag_detections_destroy(found);
  return out;
}

cv::Point2d TagObservation::pixel(double tx, double ty) const {
  cv::Vec3d p = homography * cv::Vec3d(tx, ty, 1);
  return {p[0] / p[2], p[1] / p[2]};
}

double TagObservation::side_px() const {
  cv::Point2d c[4] = {pixel(-1, -1), pixel(1, -1), pixel(1, 1), pixel(-1, 1)};
  double sum = 0;
  for (int i = 0; i < 4; ++i) sum += cv::norm(c[i] - c[(i + 1) % 4]);
  return sum / 4;
}

}  // namespace swarm::perception
