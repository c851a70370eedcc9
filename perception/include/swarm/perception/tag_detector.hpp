// AprilTag detection (libapriltag, family tag36h11) on 8-bit grey images. Owns the
// libapriltag detector and its worker threads; not thread safe (one caller at a time).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <vector>

namespace swarm::perception {

struct DetectorConfig {
  double decimate = 1.0;          // quad_decimate: >1 is faster, loses small tags
  int threads = 1;
  bool refine_edges = true;
  double sigma = 0.0;             // quad_sigma: Gaussian blur before segmentation
  double sharpening = 0.5;        // decode_sharpening (libapriltag: 0.25; more decodes blurred small tags)
  int max_hamming = 1;            // bit errors corrected (tag36h11 allows up to 3; more errors, more false hits)
  double min_decision_margin = 20;  // weaker decodes are dropped
  // Thresholding: a tile whose grey range is under this is "flat" and skipped. Sensor noise
  // over the floor otherwise makes thousands of tiny segments (libapriltag's default is 5).
  int min_white_black_diff = 30;
};

struct TagObservation {
  int id = 0;
  int hamming = 0;
  double decision_margin = 0;
  cv::Matx33d homography;  // tag coordinates (tx, ty, 1) in [-1, 1]^2 -> pixels
  cv::Point2d center;

  cv::Point2d pixel(double tx, double ty) const;
  double side_px() const;  // mean edge length in pixels
};

class TagDetector {
 public:
  explicit TagDetector(const DetectorConfig& c);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;
  // `grey` is CV_8UC1 (continuous or not). Allocates the result.
  std::vector<TagObservation> detect(const cv::Mat& grey);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::perception
