// draw_frame on synthetic snapshots, checked pixel by pixel: the arena-to-pixel transform,
// vehicles in team colour where their pose says, obstacles filled, destroyed vehicles not in
// team colour, the attack wedge ahead and not behind, PFSM labels only when known, shots.
#include "swarm/render/frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swarm::render {
namespace {

sim::Scenario scenario() {
  sim::Scenario s;  // 22 m x 15 m, r_d 2 m, r_s 1.5 m, 80 degrees, vehicle radius 0.2 m
  s.obstacles.push_back(sim::Polygon::box({{9.5, 6.0}, {12.5, 9.0}}));
  s.obstacles.push_back(sim::Polygon({{16.0, 2.0}, {19.0, 2.0}, {17.5, 4.5}}));
  return s;
}

VehicleView vehicle(std::uint16_t id, msg::Team team, double x, double y, double yaw = 0) {
  VehicleView v;
  v.id = id;
  v.team = team;
  v.x_m = x;
  v.y_m = y;
  v.yaw_rad = yaw;
  return v;
}

cv::Vec3b colour_of(const cv::Scalar& s) {
  return {static_cast<std::uint8_t>(s[0]), static_cast<std::uint8_t>(s[1]), static_cast<std::uint8_t>(s[2])};
}

cv::Vec3b at(const cv::Mat& img, cv::Point2d p) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
}

// Pixels of exactly `c` inside `r`.
int count(const cv::Mat& img, const cv::Scalar& c, cv::Rect r = {}) {
  if (r.area() == 0) r = {0, 0, img.cols, img.rows};
  r &= cv::Rect(0, 0, img.cols, img.rows);
  int n = 0;
  auto want = colour_of(c);
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) n += img.at<cv::Vec3b>(y, x) == want;
  return n;
}

TEST(ArenaView, MapsTheArenaCornersToTheMarginsWithYUp) {
  FrameStyle style;  // 1280 px wide, margin 16, header 44
  ArenaView v(22, 15, style);
  const double k = (1280 - 32) / 22.0;
  EXPECT_DOUBLE_EQ(v.px_per_m(), k);
  EXPECT_NEAR(v.to_pixel(0, 15).x, 16, 1e-9);
  EXPECT_NEAR(v.to_pixel(0, 15).y, 44 + 16, 1e-9);  // top left of the arena
  EXPECT_NEAR(v.to_pixel(22, 0).x, 1280 - 16, 1e-9);
  EXPECT_NEAR(v.to_pixel(22, 0).y, 60 + 15 * k, 1e-9);  // bottom right
  EXPECT_NEAR(v.to_pixel(11, 7.5).y, 60 + 7.5 * k, 1e-9);
  EXPECT_EQ(v.frame_size().width % 2, 0);
  EXPECT_EQ(v.frame_size().height % 2, 0);
  EXPECT_GE(v.frame_size().height, static_cast<int>(60 + 15 * k + 16));
}

TEST(Frame, IsNotBlankAndHasTheViewsSize) {
  auto sc = scenario();
  Snapshot snap;
  snap.vehicles = {vehicle(1, msg::Team::red, 3, 4), vehicle(4, msg::Team::blue, 18, 11, 3.14)};
  FrameStyle style;
  auto img = draw_frame(sc, snap, style);
  EXPECT_EQ(img.size(), ArenaView(22, 15, style).frame_size());
  EXPECT_EQ(img.type(), CV_8UC3);
  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);
  EXPECT_GT(count(img, style.red), 100);
  EXPECT_GT(count(img, style.blue), 100);
  EXPECT_GT(count(img, style.obstacle), 1000);
}

TEST(Frame, VehiclesAreDrawnInTeamColourWhereTheirPoseSays) {
  auto sc = scenario();
  FrameStyle style;
  style.width_px = 880;  // another scale than the default
  ArenaView view(sc.width_m, sc.height_m, style);
  Snapshot snap;
  snap.vehicles = {vehicle(1, msg::Team::red, 3.3, 4.2, 0.7), vehicle(5, msg::Team::blue, 18.6, 12.1, -2.0)};
  auto img = draw_frame(sc, snap, style);
  EXPECT_EQ(at(img, view.to_pixel(3.3, 4.2)), colour_of(style.red));
  EXPECT_EQ(at(img, view.to_pixel(18.6, 12.1)), colour_of(style.blue));
  // The same pixels computed by hand: 848 px for 22 m, origin at the arena's bottom left.
  const double k = (880 - 2 * 16) / 22.0;
  EXPECT_EQ(at(img, {16 + 3.3 * k, 60 + (15 - 4.2) * k}), colour_of(style.red));
  EXPECT_EQ(at(img, {16 + 18.6 * k, 60 + (15 - 12.1) * k}), colour_of(style.blue));
  // The whole inner disc (radius 0.2 m, less the anti-aliased outline and rounding) is team colour...
  const double r_px = 0.2 * view.px_per_m() - 2.5;
  for (double a = 0; a < 6.28; a += 0.5) {
    auto p = view.to_pixel(3.3, 4.2) + cv::Point2d(r_px * std::cos(a), r_px * std::sin(a));
    EXPECT_EQ(at(img, p), colour_of(style.red)) << "angle " << a;
  }
  // ...and where the poses do not put a vehicle there is none (y is not mirrored, x not swapped).
  EXPECT_NE(at(img, view.to_pixel(3.3, 15 - 4.2)), colour_of(style.red));
  EXPECT_NE(at(img, view.to_pixel(22 - 3.3, 4.2)), colour_of(style.red));
}

TEST(Frame, ObstacleInteriorsHaveTheObstacleColour) {
  auto sc = scenario();
  FrameStyle style;
  ArenaView view(sc.width_m, sc.height_m, style);
  auto img = draw_frame(sc, Snapshot{}, style);
  EXPECT_EQ(at(img, view.to_pixel(11, 7.5)), colour_of(style.obstacle));
  EXPECT_EQ(at(img, view.to_pixel(9.7, 6.2)), colour_of(style.obstacle));
  EXPECT_EQ(at(img, view.to_pixel(17.5, 3.0)), colour_of(style.obstacle));  // the triangle
  EXPECT_NE(at(img, view.to_pixel(16.3, 4.0)), colour_of(style.obstacle));  // beside the triangle
  EXPECT_NE(at(img, view.to_pixel(9.0, 7.5)), colour_of(style.obstacle));   // left of the box
  EXPECT_EQ(at(img, view.to_pixel(5.5, 12.5)), colour_of(style.arena));     // open floor
}

TEST(Frame, DestroyedVehicleIsNotDrawnInTeamColour) {
  auto sc = scenario();
  FrameStyle style;
  ArenaView view(sc.width_m, sc.height_m, style);
  Snapshot snap;
  auto dead = vehicle(2, msg::Team::red, 6.5, 8.5);
  dead.alive = false;
  snap.vehicles = {dead};
  auto img = draw_frame(sc, snap, style);
  auto c = view.to_pixel(6.5, 8.5);
  const int box = static_cast<int>(3 * 0.2 * view.px_per_m());
  cv::Rect around(static_cast<int>(c.x) - box, static_cast<int>(c.y) - box, 2 * box, 2 * box);
  EXPECT_EQ(count(img, style.red, around), 0);
  EXPECT_NE(at(img, c), colour_of(style.red));
  EXPECT_GT(count(img, style.kill_mark, around) + count(img, style.dead, around), 10);  // the X and the ring
  // No sector or detection circle for it: 1 m ahead is plain floor.
  EXPECT_EQ(at(img, view.to_pixel(7.5, 8.5)), colour_of(style.arena));

  snap.vehicles[0].alive = true;  // the same vehicle alive is red
  img = draw_frame(sc, snap, style);
  EXPECT_EQ(at(img, c), colour_of(style.red));
  EXPECT_GT(count(img, style.red, around), 50);
}

TEST(Frame, AttackSectorIsAheadOfTheHeadingNotBehind) {
  auto sc = scenario();
  FrameStyle style;
  ArenaView view(sc.width_m, sc.height_m, style);
  Snapshot snap;
  snap.vehicles = {vehicle(1, msg::Team::red, 4.5, 4.5, std::numbers::pi / 2)};  // heading +y (up)
  auto img = draw_frame(sc, snap, style);
  auto floor = colour_of(style.arena);
  auto ahead = at(img, view.to_pixel(4.5, 5.5));   // 1 m ahead: inside r_s = 1.5
  auto behind = at(img, view.to_pixel(4.5, 3.5));  // 1 m behind
  auto side = at(img, view.to_pixel(5.5, 4.5));    // 1 m to the right: outside +-40 degrees
  EXPECT_NE(ahead, floor);
  EXPECT_GT(ahead[2], ahead[0] + 20) << "the wedge is tinted red";
  EXPECT_EQ(behind, floor);
  EXPECT_EQ(side, floor);
  EXPECT_EQ(at(img, view.to_pixel(4.5, 6.3)), floor);  // past r_s
}

TEST(Frame, PfsmStateLabelOnlyWhenTheStateIsKnown) {
  auto sc = scenario();
  FrameStyle style;
  Snapshot snap;
  snap.vehicles = {vehicle(1, msg::Team::red, 5, 5)};
  auto without = draw_frame(sc, snap, style);
  snap.vehicles[0].state = msg::PfsmState::escape;
  auto with = draw_frame(sc, snap, style);
  EXPECT_EQ(count(without, state_colour(msg::PfsmState::escape)), 0);
  EXPECT_GT(count(with, state_colour(msg::PfsmState::escape)), 30);
}

TEST(Frame, ShotIsALineFromShooterToTargetThatFades) {
  auto sc = scenario();
  FrameStyle style;
  ArenaView view(sc.width_m, sc.height_m, style);
  Snapshot snap;
  // Mid-way (6.3, 11.5) is outside both sectors and off the detection circles and grid lines.
  snap.vehicles = {vehicle(1, msg::Team::red, 3, 11.5), vehicle(4, msg::Team::blue, 9, 11.5, 3.14)};
  ShotView shot{1, 4, msg::Team::red, 3, 11.5, 9, 11.5, 0.0};
  snap.shots = {shot};
  auto fresh = draw_frame(sc, snap, style);
  EXPECT_EQ(at(fresh, view.to_pixel(6.3, 11.5)), colour_of(style.shot));
  snap.shots[0].age_s = 0.25;
  auto half = at(draw_frame(sc, snap, style), view.to_pixel(6.3, 11.5));
  EXPECT_NE(half, colour_of(style.shot));
  EXPECT_NE(half, colour_of(style.arena));
  snap.shots[0].age_s = 0.5;
  EXPECT_EQ(at(draw_frame(sc, snap, style), view.to_pixel(6.3, 11.5)), colour_of(style.arena));
}

}  // namespace
}  // namespace swarm::render
