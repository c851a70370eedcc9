#include "swarm/perception/frame_message.hpp"

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::perception {

msg::CameraFrame to_message(const cv::Mat& image, std::uint16_t camera_id, std::uint32_t sequence, std::int64_t stamp_ns) {
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3) throw Error("camera frame: only 8-bit grey or BGR images");
  msg::CameraFrame f;
  f.camera_id = camera_id;
  f.sequence_number = sequence;
  f.stamp_ns = stamp_ns;
  f.width_px = static_cast<std::uint16_t>(image.cols);
  f.height_px = static_cast<std::uint16_t>(image.rows);
  f.format = image.channels() == 1 ? msg::PixelFormat::mono8 : msg::PixelFormat::bgr8;
  f.step_bytes = static_cast<std::uint32_t>(image.cols * image.channels());
  const std::size_t bytes = static_cast<std::size_t>(f.step_bytes) * static_cast<std::size_t>(image.rows);
  if (bytes > 2764800 || image.cols > 65535 || image.rows > 65535)
    throw Error(fmt::format("camera frame: {}x{}x{} is over the topic's bound of 2764800 bytes", image.cols, image.rows,
                            image.channels()));
  f.data.resize(bytes);
  for (int r = 0; r < image.rows; ++r)
    std::copy(image.ptr<std::uint8_t>(r), image.ptr<std::uint8_t>(r) + f.step_bytes, f.data.data() + r * f.step_bytes);
  return f;
}

FrameView view_of(const msg::CameraFrame& f) {
  FrameView v;
  const int channels = f.format == msg::PixelFormat::mono8 ? 1 : 3;
  const std::size_t need = static_cast<std::size_t>(f.step_bytes) * f.height_px;
  if (f.width_px == 0 || f.height_px == 0) v.error = "an empty frame";
  else if (f.step_bytes < static_cast<std::uint32_t>(f.width_px) * static_cast<std::uint32_t>(channels))
    v.error = fmt::format("step {} bytes is under {} pixels x {} channels", f.step_bytes, f.width_px, channels);
  else if (f.data.size() != need)
    v.error = fmt::format("{} bytes of data, {}x{} with step {} needs {}", f.data.size(), f.width_px, f.height_px, f.step_bytes, need);
  if (!v.error.empty()) return v;
  v.image = cv::Mat(f.height_px, f.width_px, channels == 1 ? CV_8UC1 : CV_8UC3, const_cast<std::uint8_t*>(f.data.data()),
                    f.step_bytes);
  return v;
}

}  // namespace swarm::perception
