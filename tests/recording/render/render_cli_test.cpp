// `swarm-render` as a process: exit code 2 with a message naming the file or flag for every
// kind of bad input (nothing written), 0 with the frames and timeline it promised.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "child_process.hpp"
#include "render_test_files.hpp"

namespace swarm::render {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_duel(d_.file("duel.mcap"));
    test::write_duel(d_.file("nostate.mcap"), /*with_states=*/false);
  }
  test::Result render(std::vector<std::string> args) {
    args.insert(args.begin(), test::bin("swarm-render"));
    args.push_back("--scenario");
    args.push_back(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper-3v3.yaml");
    return test::run(args, d_.file("out.txt"));
  }
  std::size_t files_in(const std::string& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
  }
  TempDir d_;
};

TEST_F(RenderCli, HelpDescribesTheFlags) {
  auto r = test::run({test::bin("swarm-render"), "--help"}, d_.file("out.txt"));
  EXPECT_EQ(r.rc, 0);
  for (const char* flag : {"--output", "--scenario", "--time", "--fps", "--width", "--start", "--duration", "--timeline"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag << "\n" << r.output;
}

TEST_F(RenderCli, DrawsPngFramesAtTheFrameRateOfRecordingTime) {
  auto r = render({d_.file("duel.mcap"), "-o", d_.file("frames"), "--time", "log"});
  ASSERT_EQ(r.rc, 0) << r.output;
  // 4 s of recording at 10 fps: frames at 0, 0.1, ..., 4.0 s.
  EXPECT_EQ(files_in(d_.file("frames")), 41u) << r.output;
  EXPECT_TRUE(fs::exists(d_.file("frames/frame_000040.png")));
  auto first = cv::imread(d_.file("frames/frame_000000.png"));
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.cols, 1280);

  r = render({d_.file("duel.mcap"), "-o", d_.file("part"), "--time", "log", "--fps", "5", "--start", "1", "--duration",
              "2", "--width", "640"});
  ASSERT_EQ(r.rc, 0) << r.output;
  EXPECT_EQ(files_in(d_.file("part")), 11u) << r.output;  // 1.0, 1.2, ..., 3.0 s
  EXPECT_EQ(cv::imread(d_.file("part/frame_000000.png")).cols, 640);
}

TEST_F(RenderCli, FollowsSimTimeByDefault) {
  // The duel's match status: ticks 0..40 of 0.1 s, logged 0.1 s apart; the last lasts to 4.1 s.
  auto r = render({d_.file("duel.mcap"), "-o", d_.file("frames")});
  ASSERT_EQ(r.rc, 0) << r.output;
  EXPECT_EQ(files_in(d_.file("frames")), 42u) << r.output;  // 0, 0.1, ..., 4.1 s
  EXPECT_NE(r.output.find("of sim time"), std::string::npos) << r.output;
}

TEST_F(RenderCli, WritesAVideoAndATimeline) {
  auto r = render({d_.file("duel.mcap"), "-o", d_.file("duel.avi"), "--timeline", d_.file("states.png")});
  ASSERT_EQ(r.rc, 0) << r.output;
  EXPECT_GT(fs::file_size(d_.file("duel.avi")), 10000u);
  auto t = cv::imread(d_.file("states.png"));
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.cols, 1280);
  // Without -o only the timeline is drawn.
  r = render({d_.file("duel.mcap"), "--timeline", d_.file("only.png")});
  ASSERT_EQ(r.rc, 0) << r.output;
  EXPECT_TRUE(fs::exists(d_.file("only.png")));
}

TEST_F(RenderCli, WorksWithoutAgentStates) {
  auto r = render({d_.file("nostate.mcap"), "-o", d_.file("f")});
  ASSERT_EQ(r.rc, 0) << r.output;
  EXPECT_EQ(files_in(d_.file("f")), 42u);  // sim time, as FollowsSimTimeByDefault
}

void expect_usage_error(const test::Result& r, const std::string& names) {
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find(names), std::string::npos) << "expected '" << names << "' in:\n" << r.output;
}

TEST_F(RenderCli, BadInputExitsTwoNamingTheFileOrFlag) {
  expect_usage_error(render({d_.file("missing.mcap"), "-o", d_.file("f")}), d_.file("missing.mcap"));

  test::write_all(d_.file("text.mcap"), {'n', 'o', 't', ' ', 'm', 'c', 'a', 'p', '\n'});
  expect_usage_error(render({d_.file("text.mcap"), "-o", d_.file("f")}), d_.file("text.mcap"));

  mcap::WriterOptions small_chunks;
  small_chunks.chunk_size_bytes = 2000;
  test::write_duel(d_.file("many.mcap"), true, small_chunks);
  auto bytes = test::read_all(d_.file("many.mcap"));
  bytes.resize(bytes.size() / 2);
  test::write_all(d_.file("cut.mcap"), bytes);
  expect_usage_error(render({d_.file("cut.mcap"), "-o", d_.file("f")}), d_.file("cut.mcap"));
  auto ok = render({d_.file("cut.mcap"), "-o", d_.file("cutframes"), "--allow-truncated"});
  EXPECT_EQ(ok.rc, 0) << ok.output;
  EXPECT_NE(ok.output.find("truncated"), std::string::npos) << ok.output;  // the warning
  EXPECT_GT(files_in(d_.file("cutframes")), 0u);

  expect_usage_error(render({d_.file("duel.mcap"), "-o", d_.file("f"), "--pose-topic", "swarm/nope"}), "swarm/nope");
  expect_usage_error(render({d_.file("duel.mcap"), "-o", d_.file("out.mkv")}), "-o " + d_.file("out.mkv"));
  expect_usage_error(render({d_.file("duel.mcap"), "-o", d_.file("no/such/dir/out.mp4")}), "does not exist");
  expect_usage_error(render({d_.file("duel.mcap")}), "-o");
  expect_usage_error(render({d_.file("duel.mcap"), "-o", d_.file("f"), "--fps", "0"}), "--fps");
  expect_usage_error(render({d_.file("duel.mcap"), "-o", d_.file("f"), "--width", "10"}), "--width");
  expect_usage_error(render({d_.file("duel.mcap"), "-o", d_.file("f"), "--start", "9"}), "--start");
  expect_usage_error(render({d_.file("duel.mcap"), "-o", d_.file("f"), "--time", "wall"}), "--time wall: expected sim or log");
  expect_usage_error(render({d_.file("nostate.mcap"), "--timeline", d_.file("t.png")}), "AgentState");
  expect_usage_error(render({d_.file("duel.mcap"), "--timeline", d_.file("t.jpg")}), "--timeline");
  auto r = test::run({test::bin("swarm-render"), d_.file("duel.mcap"), "-o", d_.file("f"), "--scenario",
                      d_.file("none.yaml")},
                     d_.file("out.txt"));
  expect_usage_error(r, d_.file("none.yaml"));
  // Nothing was written by the refused runs.
  EXPECT_FALSE(fs::exists(d_.file("f")));
  EXPECT_FALSE(fs::exists(d_.file("t.png")));
}

}  // namespace
}  // namespace swarm::render
