#include "swarm/render/frame_sink.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>

#include "swarm/core/error.hpp"

namespace swarm::render {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& out) {
  auto ext = fs::path(out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

OutputKind output_kind(const std::string& out) {
  if (out.empty()) throw Error("-o: empty output name");
  std::error_code ec;
  const auto ext = lower_extension(out);
  if (ext == ".mp4" || ext == ".avi") {
    if (fs::is_directory(out, ec))
      throw Error(fmt::format("-o {}: is a folder; a video needs a file name", out));
    return ext == ".mp4" ? OutputKind::mp4 : OutputKind::avi;
  }
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw Error(fmt::format("-o {}: exists and is not a folder (give a .mp4 or .avi file, or a folder for PNG frames)", out));
  if (!ext.empty() && !fs::is_directory(out, ec))
    throw Error(fmt::format("-o {}: unknown extension '{}' (give a .mp4 or .avi file, or a folder for PNG frames)", out, ext));
  return OutputKind::png_folder;
}

FrameSink::FrameSink(const std::string& out, double fps, cv::Size frame_size)
    : out_(out), kind_(output_kind(out)), size_(frame_size) {
  std::error_code ec;
  if (kind_ == OutputKind::png_folder) {
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
      throw Error(fmt::format("-o {}: cannot create the folder: {}", out, ec ? ec.message() : "not a folder"));
    return;
  }
  const auto parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw Error(fmt::format("-o {}: the folder {} does not exist", out, parent.string()));
  const bool mp4 = kind_ == OutputKind::mp4;
  const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  bool opened = false;
  try {
    opened = video_.open(out, fourcc, fps, size_, true);
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("-o {}: OpenCV cannot open a video writer ({}): {}", out, mp4 ? "mp4v" : "MJPG", e.what()));
  }
  if (!opened || !video_.isOpened())
    throw Error(fmt::format("-o {}: OpenCV cannot open a video writer with codec {} at {} fps, {}x{}; {}", out,
                            mp4 ? "mp4v" : "MJPG", fps, size_.width, size_.height,
                            mp4 ? "try -o NAME.avi (MJPG) or a folder for PNG frames"
                                : "try a folder for PNG frames"));
}

FrameSink::~FrameSink() {
  if (!closed_ && video_.isOpened()) video_.release();
}

void FrameSink::write(const cv::Mat& frame) {
  if (frame.size() != size_ || frame.type() != CV_8UC3)
    throw Error(fmt::format("-o {}: frame {} is {}x{} (type {}), expected {}x{} BGR", out_, frames_, frame.cols, frame.rows,
                            frame.type(), size_.width, size_.height));
  if (kind_ == OutputKind::png_folder) {
    auto path = (fs::path(out_) / fmt::format("frame_{:06}.png", frames_)).string();
    bool ok = false;
    try {
      ok = cv::imwrite(path, frame);
    } catch (const cv::Exception& e) {
      throw Error(fmt::format("{}: cannot write: {}", path, e.what()));
    }
    if (!ok) throw Error(fmt::format("{}: cannot write the PNG", path));
  } else {
    video_.write(frame);
  }
  ++frames_;
}

void FrameSink::close() {
  if (closed_) return;
  closed_ = true;
  if (kind_ == OutputKind::png_folder) return;
  video_.release();
  std::error_code ec;
  auto size = fs::file_size(out_, ec);
  if (frames_ > 0 && (ec || size == 0))
    throw Error(fmt::format("-o {}: the video writer produced no file (or an empty one); try -o NAME.avi or a folder",
                            out_));
}

std::string FrameSink::describe() const {
  switch (kind_) {
    case OutputKind::mp4: return out_ + " (mp4v)";
    case OutputKind::avi: return out_ + " (MJPG)";
    case OutputKind::png_folder: return out_ + "/ (PNG frames)";
  }
  return out_;
}

}  // namespace swarm::render
