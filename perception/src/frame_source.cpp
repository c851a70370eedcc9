#include "swarm/perception/frame_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "swarm/core/error.hpp"
#include "swarm/perception/frame_message.hpp"

namespace swarm::perception {
namespace {

namespace fs = std::filesystem;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class CaptureSource : public FrameSource {
 public:
  explicit CaptureSource(const std::string& what) : what_(what) {
    bool index = !what.empty() && std::all_of(what.begin(), what.end(), [](char c) { return c >= '0' && c <= '9'; });
    bool device = index || what.rfind("/dev/", 0) == 0;
    std::error_code ec;
    if (!index && !fs::exists(what, ec)) throw Error(fmt::format("camera {}: no such device or file", what));
    bool opened = index ? cap_.open(std::stoi(what), cv::CAP_V4L2) : cap_.open(what, device ? cv::CAP_V4L2 : cv::CAP_FFMPEG);
    if (!opened || !cap_.isOpened()) throw Error(fmt::format("camera {}: OpenCV cannot open it", what));
  }
  std::optional<Frame> next(std::chrono::milliseconds) override {
    Frame f;
    if (done_ || !cap_.read(f.image) || f.image.empty()) {
      done_ = true;
      return std::nullopt;
    }
    f.stamp_ns = wall_ns();
    f.sequence = seq_++;
    return f;
  }
  bool finished() const override { return done_; }
  std::string describe() const override { return fmt::format("capture {}", what_); }

 private:
  std::string what_;
  cv::VideoCapture cap_;
  std::uint32_t seq_ = 0;
  bool done_ = false;
};

class FolderSource : public FrameSource {
 public:
  FolderSource(const std::string& dir, double rate_hz) : dir_(dir), period_ns_(static_cast<std::int64_t>(1e9 / rate_hz)) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw Error(fmt::format("camera folder {}: not a folder", dir));
    for (const auto& e : fs::directory_iterator(dir)) {
      auto ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".bmp"))
        files_.push_back(e.path().string());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw Error(fmt::format("camera folder {}: no images (.png, .jpg, .pgm, .bmp)", dir));
  }
  std::optional<Frame> next(std::chrono::milliseconds) override {
    if (i_ >= files_.size()) return std::nullopt;
    Frame f;
    f.sequence = static_cast<std::uint32_t>(i_);
    f.stamp_ns = static_cast<std::int64_t>(i_) * period_ns_;  // the folder's own time line
    f.image = cv::imread(files_[i_], cv::IMREAD_UNCHANGED);
    if (f.image.empty()) f.error = fmt::format("{}: not a readable image", files_[i_]);
    else if (f.image.depth() != CV_8U || (f.image.channels() != 1 && f.image.channels() != 3))
      f.error = fmt::format("{}: not an 8-bit grey or colour image", files_[i_]);
    ++i_;
    return f;
  }
  bool finished() const override { return i_ >= files_.size(); }
  std::string describe() const override { return fmt::format("folder {} ({} images)", dir_, files_.size()); }

 private:
  std::string dir_;
  std::int64_t period_ns_;
  std::vector<std::string> files_;
  std::size_t i_ = 0;
};

class TopicSource : public FrameSource {
 public:
  TopicSource(dds::Participant& p, int camera_id) : camera_id_(camera_id) {
    reader_ = p.reader<msg::CameraFrame>(dds::topic::kCameraImage, {}, [this](const msg::CameraFrame& m, const dds::SampleInfo& info) {
      if (m.camera_id != camera_id_) return;
      Frame f;
      f.stamp_ns = m.stamp_ns;
      f.sequence = m.sequence_number;
      f.sent_ns = info.source_timestamp_ns;
      auto v = view_of(m);
      f.error = v.error;
      if (v.error.empty()) f.image = v.image.clone();
      std::lock_guard lock(m_);
      if (queue_.size() >= 2) {  // a slow consumer gets the newest frames, as a camera driver
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(f));
      cv_.notify_all();
    });
  }
  ~TopicSource() override { reader_ = {}; }
  std::optional<Frame> next(std::chrono::milliseconds timeout) override {
    std::unique_lock lock(m_);
    if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return std::nullopt;
    Frame f = std::move(queue_.front());
    queue_.pop_front();
    return f;
  }
  bool finished() const override { return false; }
  std::string describe() const override {
    return fmt::format("topic {} camera {}", dds::topic::kCameraImage, camera_id_);
  }

 private:
  int camera_id_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Frame> queue_;
  std::uint64_t dropped_ = 0;
  dds::Reader<msg::CameraFrame> reader_;
};

}  // namespace

std::unique_ptr<FrameSource> open_capture(const std::string& what) { return std::make_unique<CaptureSource>(what); }
std::unique_ptr<FrameSource> open_folder(const std::string& dir, double rate_hz) {
  return std::make_unique<FolderSource>(dir, rate_hz);
}
std::unique_ptr<FrameSource> open_topic(dds::Participant& p, int camera_id) { return std::make_unique<TopicSource>(p, camera_id); }

std::unique_ptr<FrameSource> open_source(const std::string& spec, dds::Participant* p, double folder_rate_hz) {
  if (spec == "topic" || spec.rfind("topic:", 0) == 0) {
    if (!p) throw Error("camera topic: no DDS participant");
    int id = 0;
    if (spec.size() > 6) {
      try {
        id = std::stoi(spec.substr(6));
      } catch (const std::exception&) {
        throw Error(fmt::format("--camera {}: expected topic:ID with a number", spec));
      }
    }
    return open_topic(*p, id);
  }
  if (spec.rfind("folder:", 0) == 0) return open_folder(spec.substr(7), folder_rate_hz);
  if (spec.rfind("device:", 0) == 0) return open_capture(spec.substr(7));
  std::error_code ec;
  if (fs::is_directory(spec, ec)) return open_folder(spec, folder_rate_hz);
  return open_capture(spec);
}

}  // namespace swarm::perception
