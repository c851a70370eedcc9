// draw_timeline on a synthetic recording with PFSM states: size, one coloured band per
// agent, the step line at the state's level, destroyed spans grey, red rows first.
#include "swarm/render/timeline.hpp"

#include <gtest/gtest.h>

#include "render_test_files.hpp"

namespace swarm::render {
namespace {

using test::TempDir;

bool is_background(const cv::Vec3b& p, const TimelineStyle& s) {
  return p == cv::Vec3b(static_cast<std::uint8_t>(s.background[0]), static_cast<std::uint8_t>(s.background[1]),
                        static_cast<std::uint8_t>(s.background[2]));
}

struct Layout {
  TimelineStyle style;
  double span_s;
  int x(double t_s) const {
    return style.left_px + static_cast<int>(t_s / span_s * (style.width_px - style.left_px - style.right_px));
  }
  int row_top(int row) const { return style.top_px + row * style.row_height_px; }
};

// The topmost pixel of the step line (dark) in column x of a row's band, or -1.
int step_line_y(const cv::Mat& img, const Layout& l, int row, int x) {
  for (int y = l.row_top(row) + 4; y < l.row_top(row) + l.style.row_height_px - 4; ++y) {
    auto p = img.at<cv::Vec3b>(y, x);
    if (p[0] < 80 && p[1] < 80 && p[2] < 80) return y;
  }
  return -1;
}

class Timeline : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_duel(d_.file("duel.mcap"));
    replay_ = load_replay(d_.file("duel.mcap"));
  }
  TempDir d_;
  Replay replay_;
};

TEST_F(Timeline, HasTheSizeOfItsRows) {
  TimelineStyle style;
  style.width_px = 900;
  style.row_height_px = 50;
  auto img = draw_timeline(replay_, style);
  EXPECT_EQ(img.cols, 900);
  EXPECT_EQ(img.rows, style.top_px + 2 * 50 + style.bottom_px);
  EXPECT_EQ(img.size(), timeline_size(2, style));
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(timeline_agents(replay_), (std::vector<std::uint16_t>{1, 2}));  // red 1, then blue 2
}

TEST_F(Timeline, EveryAgentHasANonBackgroundBandAcrossTheMatch) {
  Layout l{{}, replay_.duration_s()};
  auto img = draw_timeline(replay_, l.style);
  for (int row = 0; row < 2; ++row) {
    int y = l.row_top(row) + l.style.row_height_px / 2;
    int coloured = 0, total = 0;
    for (int x = l.x(0.05); x < l.x(3.95); ++x, ++total) coloured += !is_background(img.at<cv::Vec3b>(y, x), l.style);
    EXPECT_EQ(coloured, total) << "row " << row;
  }
  // Outside the plot (right margin) it is background.
  EXPECT_TRUE(is_background(img.at<cv::Vec3b>(l.row_top(0) + 10, l.style.width_px - 5), l.style));
}

TEST_F(Timeline, StepLineRisesWithTheStateLevelAndBandsChangeColour) {
  Layout l{{}, replay_.duration_s()};
  auto img = draw_timeline(replay_, l.style);
  // Agent 1: search (1) until 1 s, track (2) until 3 s, support (5) after.
  int y_search = step_line_y(img, l, 0, l.x(0.5));
  int y_track = step_line_y(img, l, 0, l.x(2.0));
  int y_support = step_line_y(img, l, 0, l.x(3.5));
  ASSERT_GT(y_search, 0);
  ASSERT_GT(y_track, 0);
  ASSERT_GT(y_support, 0);
  EXPECT_LT(y_track, y_search);  // higher level, higher in the image
  EXPECT_LT(y_support, y_track);
  auto band = [&](int row, double t) { return img.at<cv::Vec3b>(l.row_top(row) + 5, l.x(t)); };
  EXPECT_NE(band(0, 0.5), band(0, 2.0));
  EXPECT_EQ(band(0, 0.5), band(1, 0.5));  // both search
  // Agent 2 is destroyed from 2 s: a grey band and no step line.
  auto dead = band(1, 3.0);
  EXPECT_EQ(dead[0], dead[1]);
  EXPECT_EQ(dead[1], dead[2]);
  EXPECT_FALSE(is_background(dead, l.style));
  EXPECT_EQ(step_line_y(img, l, 1, l.x(3.0)), -1);
}

TEST(TimelineEmpty, WithoutAgentStatesHasNoRows) {
  Replay r;
  r.end_ns = 1'000'000'000;
  TimelineStyle style;
  auto img = draw_timeline(r, style);
  EXPECT_EQ(img.size(), timeline_size(0, style));
  EXPECT_TRUE(timeline_agents(r).empty());
}

}  // namespace
}  // namespace swarm::render
