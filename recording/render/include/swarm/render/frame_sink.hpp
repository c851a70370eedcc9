// Where rendered frames go: a video (-o ending in .mp4: codec mp4v; .avi: MJPG) through
// OpenCV's VideoWriter, or numbered PNG files frame_000000.png, frame_000001.png, ... in a
// folder (created if missing). Errors name the -o value and throw swarm::Error.
// Not thread-safe.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <cstddef>
#include <string>

namespace swarm::render {

enum class OutputKind { mp4, avi, png_folder };

// The kind `out` names. Throws swarm::Error for a name with another extension that is not an
// existing folder (e.g. out.mkv, out.png), or for an existing file that is not a folder.
OutputKind output_kind(const std::string& out);

class FrameSink {
 public:
  // Opens the video or creates the folder. Throws swarm::Error when the video's folder does
  // not exist, the writer cannot open (the message suggests .avi or a folder), or the
  // folder cannot be created.
  FrameSink(const std::string& out, double fps, cv::Size frame_size);
  ~FrameSink();
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  // `frame` must have the size given at construction (BGR, 8 bits). Throws swarm::Error when
  // a PNG cannot be written.
  void write(const cv::Mat& frame);
  // Finishes the video (also done by the destructor). Throws swarm::Error when the video
  // file is missing or empty afterwards.
  void close();

  OutputKind kind() const { return kind_; }
  std::size_t frames() const { return frames_; }
  // e.g. "out.mp4 (mp4v)" or "frames/ (PNG)".
  std::string describe() const;

 private:
  std::string out_;
  OutputKind kind_;
  cv::Size size_;
  cv::VideoWriter video_;
  std::size_t frames_ = 0;
  bool closed_ = false;
};

}  // namespace swarm::render
