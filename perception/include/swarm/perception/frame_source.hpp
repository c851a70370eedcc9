// Where frames come from, behind one interface: a V4L2 device or a video file (OpenCV's
// VideoCapture), a folder of images (in name order), or the camera topic. A source that
// cannot open throws swarm::Error naming it; a bad frame later is returned with `error` set
// (the caller logs it and goes on). Each source is used from one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "swarm/dds/participant.hpp"

namespace swarm::perception {

struct Frame {
  cv::Mat image;               // grey or BGR, owned
  std::int64_t stamp_ns = 0;   // time of capture: the sim clock for the camera topic, else the wall clock
  std::uint32_t sequence = 0;
  std::int64_t sent_ns = 0;    // the topic's source timestamp (system clock), 0 when not known
  std::string error;           // non-empty: this frame is unusable, the source goes on
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame, waiting up to `timeout`; nullopt when none came (or finished()).
  virtual std::optional<Frame> next(std::chrono::milliseconds timeout) = 0;
  // No frame will come any more (the end of a file or folder).
  virtual bool finished() const = 0;
  virtual std::string describe() const = 0;
};

std::unique_ptr<FrameSource> open_capture(const std::string& device_or_file);
std::unique_ptr<FrameSource> open_folder(const std::string& dir, double rate_hz);
std::unique_ptr<FrameSource> open_topic(dds::Participant& p, int camera_id);

// `spec`: "topic" or "topic:ID" (the camera topic; needs `p`), "folder:DIR" or an existing
// folder, "device:PATH", a device path (/dev/video0) or index ("0"), else a video file.
std::unique_ptr<FrameSource> open_source(const std::string& spec, dds::Participant* p, double folder_rate_hz = 10);

}  // namespace swarm::perception
