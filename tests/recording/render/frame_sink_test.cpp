// FrameSink and output_kind: which -o names are videos, folders or refused; PNG frames
// numbered and read back equal; .avi (MJPG) and .mp4 (mp4v) read back with their frame
// count and size.
#include "swarm/render/frame_sink.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include "render_test_files.hpp"
#include "swarm/core/error.hpp"

namespace swarm::render {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

cv::Mat test_frame(int i, cv::Size size = {320, 240}) {
  cv::Mat m(size, CV_8UC3, cv::Scalar(250, 250, 250));
  cv::circle(m, {40 + 20 * i, 120}, 30, cv::Scalar(40, 40, 215), cv::FILLED);
  return m;
}

TEST(OutputKind, VideosByExtensionFoldersOtherwise) {
  TempDir d;
  EXPECT_EQ(output_kind(d.file("a.mp4")), OutputKind::mp4);
  EXPECT_EQ(output_kind(d.file("a.AVI")), OutputKind::avi);
  EXPECT_EQ(output_kind(d.file("frames")), OutputKind::png_folder);
  fs::create_directories(d.file("frames.d"));
  EXPECT_EQ(output_kind(d.file("frames.d")), OutputKind::png_folder);  // an existing folder, whatever its name
}

TEST(OutputKind, BadNamesAreRefusedNamingTheFlag) {
  TempDir d;
  auto e = error_of([&] { output_kind(d.file("out.mkv")); });
  EXPECT_NE(e.find("-o " + d.file("out.mkv")), std::string::npos) << e;
  EXPECT_NE(e.find(".avi"), std::string::npos) << e;
  test::write_all(d.file("plain"), {1, 2, 3});
  e = error_of([&] { output_kind(d.file("plain")); });
  EXPECT_NE(e.find("not a folder"), std::string::npos) << e;
  fs::create_directories(d.file("dir.mp4"));
  EXPECT_NE(error_of([&] { output_kind(d.file("dir.mp4")); }), "");
  EXPECT_NE(error_of([&] { output_kind(""); }), "");
}

TEST(FrameSink, WritesNumberedPngFramesIntoANewFolder) {
  TempDir d;
  auto dir = d.file("out/frames");  // parents created too
  FrameSink sink(dir, 10, {320, 240});
  for (int i = 0; i < 3; ++i) sink.write(test_frame(i));
  sink.close();
  EXPECT_EQ(sink.frames(), 3u);
  for (int i = 0; i < 3; ++i) {
    auto path = dir + "/frame_00000" + std::to_string(i) + ".png";
    auto back = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(back.empty()) << path;
    EXPECT_EQ(cv::norm(back, test_frame(i), cv::NORM_INF), 0.0) << path;
  }
  EXPECT_FALSE(fs::exists(dir + "/frame_000003.png"));
}

TEST(FrameSink, RefusesAFrameOfAnotherSize) {
  TempDir d;
  FrameSink sink(d.file("f"), 10, {320, 240});
  auto e = error_of([&] { sink.write(test_frame(0, {322, 240})); });
  EXPECT_NE(e.find("322x240"), std::string::npos) << e;
}

TEST(FrameSink, VideoInAMissingFolderIsRefused) {
  TempDir d;
  auto e = error_of([&] { FrameSink(d.file("nowhere/out.avi"), 10, {320, 240}); });
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

void expect_video(const std::string& path, int frames) {
  {
    FrameSink sink(path, 10, {320, 240});
    for (int i = 0; i < frames; ++i) sink.write(test_frame(i));
    sink.close();
  }
  ASSERT_GT(fs::file_size(path), 1000u);
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened()) << path;
  int n = 0;
  cv::Mat f, first;
  while (cap.read(f)) {
    EXPECT_EQ(f.size(), cv::Size(320, 240));
    if (n == 0) first = f.clone();
    ++n;
  }
  EXPECT_EQ(n, frames) << path;
  ASSERT_FALSE(first.empty());
  // Lossy codecs: the red disc is still red where it was drawn, the floor still light.
  auto disc = first.at<cv::Vec3b>(120, 40);
  EXPECT_GT(disc[2], 150);
  EXPECT_LT(disc[0], 100);
  EXPECT_GT(first.at<cv::Vec3b>(20, 300)[0], 200);
}

TEST(FrameSink, AviMjpgReadsBack) {
  TempDir d;
  expect_video(d.file("out.avi"), 5);
}

TEST(FrameSink, Mp4Mp4vReadsBack) {
  TempDir d;
  expect_video(d.file("out.mp4"), 5);
}

}  // namespace
}  // namespace swarm::render
