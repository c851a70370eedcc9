// Camera sources: a folder of images in name order (bad images reported, the source goes
// on), a camera or file that does not open, bad specs; frames to and from the topic's type.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "swarm/core/error.hpp"
#include "swarm/perception/frame_message.hpp"
#include "swarm/perception/frame_source.hpp"
#include "support/temp_files.hpp"

namespace sp = swarm::perception;
using namespace std::chrono_literals;

TEST(FrameSource, FolderInNameOrderWithBadImagesReported) {
  swarm::test::TempDir d;
  for (int i : {2, 0, 1}) cv::imwrite(d.file("f" + std::to_string(i) + ".png"), cv::Mat(48, 64, CV_8UC1, cv::Scalar(i * 10)));
  std::ofstream(d.file("f3.png")) << "not a png";
  std::ofstream(d.file("notes.txt")) << "ignored";
  auto s = sp::open_source(d.path().string(), nullptr, 20);
  std::vector<int> values;
  int errors = 0;
  while (auto f = s->next(10ms)) {
    if (!f->error.empty()) {
      ++errors;
      EXPECT_NE(f->error.find("f3.png"), std::string::npos);
      continue;
    }
    values.push_back(f->image.at<std::uint8_t>(0, 0));
    EXPECT_EQ(f->stamp_ns, static_cast<std::int64_t>(f->sequence) * 50'000'000);
  }
  EXPECT_EQ(values, (std::vector<int>{0, 10, 20}));
  EXPECT_EQ(errors, 1);
  EXPECT_TRUE(s->finished());
}

TEST(FrameSource, CameraThatDoesNotOpenIsNamed) {
  for (std::string spec : {"/dev/video-none", "device:/dev/video-none", "/tmp/no-such-video.mp4"}) {
    try {
      sp::open_source(spec, nullptr);
      ADD_FAILURE() << spec << " opened";
    } catch (const swarm::Error& e) {
      EXPECT_NE(std::string(e.what()).find(spec.substr(spec.find('/'))), std::string::npos) << e.what();
    }
  }
  swarm::test::TempDir d;
  std::ofstream(d.file("junk.mp4")) << "not a video";
  EXPECT_THROW(sp::open_source(d.file("junk.mp4"), nullptr), swarm::Error);
  EXPECT_THROW(sp::open_source("topic", nullptr), swarm::Error);
  EXPECT_THROW(sp::open_source("folder:" + d.file("none"), nullptr), swarm::Error);
  swarm::test::TempDir empty;
  EXPECT_THROW(sp::open_source(empty.path().string(), nullptr), swarm::Error);
}

TEST(FrameMessage, RoundTripAndInconsistentSamples) {
  cv::Mat grey(6, 8, CV_8UC1);
  cv::randu(grey, 0, 255);
  auto m = sp::to_message(grey, 3, 7, 123);
  EXPECT_EQ(m.width_px, 8);
  EXPECT_EQ(m.step_bytes, 8u);
  auto v = sp::view_of(m);
  ASSERT_TRUE(v.error.empty());
  EXPECT_EQ(cv::norm(v.image, grey, cv::NORM_INF), 0);
  cv::Mat bgr(6, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  auto mb = sp::to_message(bgr, 0, 0, 0);
  EXPECT_EQ(mb.format, swarm::msg::PixelFormat::bgr8);
  EXPECT_EQ(sp::view_of(mb).image.at<cv::Vec3b>(5, 7), cv::Vec3b(1, 2, 3));
  m.data.pop_back();
  EXPECT_NE(sp::view_of(m).error.find("bytes"), std::string::npos);
  m.height_px = 0;
  EXPECT_FALSE(sp::view_of(m).error.empty());
  EXPECT_THROW(sp::to_message(cv::Mat(2000, 2000, CV_8UC1), 0, 0, 0), swarm::Error);
  EXPECT_THROW(sp::to_message(cv::Mat(2, 2, CV_32FC1), 0, 0, 0), swarm::Error);
}

TEST(FrameSource, VideoFileThroughOpenCv) {
  swarm::test::TempDir d;
  const auto file = d.file("clip.avi");
  {
    cv::VideoWriter w(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(64, 48), false);
    if (!w.isOpened()) GTEST_SKIP() << "this OpenCV cannot write MJPG .avi";
    for (int i = 0; i < 5; ++i) w.write(cv::Mat(48, 64, CV_8UC1, cv::Scalar(40 * i)));
  }
  auto s = sp::open_source(file, nullptr);
  int n = 0;
  while (auto f = s->next(10ms)) {
    ASSERT_TRUE(f->error.empty());
    EXPECT_EQ(f->image.cols, 64);
    EXPECT_NEAR(cv::mean(f->image)[0], 40 * n, 6);
    EXPECT_EQ(f->sequence, static_cast<std::uint32_t>(n));
    ++n;
  }
  EXPECT_EQ(n, 5);
  EXPECT_TRUE(s->finished());
}
