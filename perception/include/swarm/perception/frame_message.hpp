// Camera frames between OpenCV and the camera topic (swarm/camera/image, CameraFrame).
#pragma once

#include <opencv2/core.hpp>

#include <string>

#include "swarm/msg/camera.hpp"

namespace swarm::perception {

// Copies an 8-bit grey or BGR image into a message. Throws swarm::Error for other types or
// an image larger than the topic's bound (1280x720 BGR, 2.76 MB).
msg::CameraFrame to_message(const cv::Mat& image, std::uint16_t camera_id, std::uint32_t sequence, std::int64_t stamp_ns);

struct FrameView {
  cv::Mat image;      // shares the message's bytes (valid while it lives)
  std::string error;  // non-empty: the sample is inconsistent (sizes, step, format)
};
FrameView view_of(const msg::CameraFrame& f);

}  // namespace swarm::perception
