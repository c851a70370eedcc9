#include "swarm/render/frame.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarm::render {
namespace {

// Sub-pixel drawing: OpenCV takes fixed-point coordinates with this many fractional bits.
constexpr int kShift = 4;
constexpr double kOne = 1 << kShift;

cv::Point fixed(cv::Point2d p) { return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))}; }
int fixed(double v) { return static_cast<int>(std::lround(v * kOne)); }

cv::Scalar darker(const cv::Scalar& c, double k = 0.6) { return {c[0] * k, c[1] * k, c[2] * k}; }

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour, int thickness = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

// Blends `overlay` into `img` with opacity `alpha` (both the same size).
void blend(cv::Mat& img, const cv::Mat& overlay, double alpha) { cv::addWeighted(overlay, alpha, img, 1 - alpha, 0, img); }

std::string outcome_text(const msg::MatchStatus& st) {
  switch (st.outcome) {
    case msg::MatchOutcome::red_win: return "red wins";
    case msg::MatchOutcome::blue_win: return "blue wins";
    case msg::MatchOutcome::draw: return "draw";
    case msg::MatchOutcome::none: break;
  }
  switch (st.phase) {
    case msg::MatchPhase::waiting: return "waiting";
    case msg::MatchPhase::running: return "running";
    case msg::MatchPhase::finished: return "finished";
  }
  return "";
}

}  // namespace

cv::Scalar team_colour(const FrameStyle& style, msg::Team team) { return team == msg::Team::red ? style.red : style.blue; }

cv::Scalar state_colour(msg::PfsmState s) {
  switch (s) {
    case msg::PfsmState::search: return {90, 160, 60};      // green
    case msg::PfsmState::track: return {20, 130, 240};      // orange
    case msg::PfsmState::escape: return {160, 60, 170};     // purple
    case msg::PfsmState::cooperate: return {170, 160, 0};   // teal
    case msg::PfsmState::support: return {0, 185, 215};     // gold
  }
  return {0, 0, 0};
}

ArenaView::ArenaView(double width_m, double height_m, const FrameStyle& style)
    : height_m_(height_m), left_px_(style.margin_px), top_px_(style.header_px + style.margin_px) {
  int w = std::max(style.width_px, 2 * style.margin_px + 16);
  w += w % 2;
  scale_ = (w - 2 * style.margin_px) / std::max(width_m, 1e-9);
  int h = top_px_ + static_cast<int>(std::ceil(height_m * scale_)) + style.margin_px;
  h += h % 2;
  size_ = {w, h};
}

cv::Point2d ArenaView::to_pixel(double x_m, double y_m) const {
  return {left_px_ + x_m * scale_, top_px_ + (height_m_ - y_m) * scale_};
}

namespace {

// Draws one frame's layers, in the order they overlap. Sectors, detection circles, headings
// and shots reach past the arena's edge: they are drawn into the arena's part of the frame
// (`arena_`, a view into the frame), which clips them.
class FramePainter {
 public:
  FramePainter(const sim::Scenario& sc, const FrameStyle& style, cv::Mat& out)
      : sc_(sc), style_(style), view_(sc.width_m, sc.height_m, style), out_(out) {
    k_ = view_.px_per_m();
    radius_px_ = std::max<double>(sc.vehicle_radius_m * k_, style.min_vehicle_radius_px);
    out.create(view_.frame_size(), CV_8UC3);
    out.setTo(style.background);
    top_left_ = px(0, sc.height_m);
    bottom_right_ = px(sc.width_m, 0);
    const cv::Rect arena_rect(cv::Point(static_cast<int>(std::lround(top_left_.x)), static_cast<int>(std::lround(top_left_.y))),
                              cv::Point(static_cast<int>(std::lround(bottom_right_.x)) + 1,
                                        static_cast<int>(std::lround(bottom_right_.y)) + 1));
    arena_ = out(arena_rect & cv::Rect(0, 0, out.cols, out.rows));
    origin_ = cv::Point2d(arena_rect.x, arena_rect.y);
  }

  // Arena, 1 m grid, obstacles (the border comes after the shots, over them).
  void arena() {
    cv::rectangle(out_, top_left_, bottom_right_, style_.arena, cv::FILLED);
    for (int x = 1; x < sc_.width_m; ++x) cv::line(out_, px(x, 0), px(x, sc_.height_m), style_.grid, 1);
    for (int y = 1; y < sc_.height_m; ++y) cv::line(out_, px(0, y), px(sc_.width_m, y), style_.grid, 1);
    for (const auto& poly : sc_.obstacles) {
      std::vector<cv::Point> pts;
      for (const auto& v : poly.vertices()) pts.push_back(fixed(px(v.x, v.y)));
      cv::fillPoly(out_, std::vector<std::vector<cv::Point>>{pts}, style_.obstacle, cv::LINE_AA, kShift);
      cv::polylines(out_, std::vector<std::vector<cv::Point>>{pts}, true, darker(style_.obstacle), 1, cv::LINE_AA, kShift);
    }
  }

  // Attack sectors, all on one overlay (translucent).
  void sectors(const Snapshot& snap) {
    const double half_sector = sc_.attack_sector_deg * std::numbers::pi / 360.0;
    cv::Mat overlay = arena_.clone();
    for (const auto& v : snap.vehicles) {
      if (!v.alive) continue;
      std::vector<cv::Point> wedge{fixed(apx(v.x_m, v.y_m))};
      constexpr int kSteps = 24;
      for (int i = 0; i <= kSteps; ++i) {
        double a = v.yaw_rad - half_sector + 2 * half_sector * i / kSteps;
        wedge.push_back(fixed(apx(v.x_m + sc_.attack_radius_m * std::cos(a), v.y_m + sc_.attack_radius_m * std::sin(a))));
      }
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{wedge}, team_colour(style_, v.team), cv::LINE_AA, kShift);
    }
    blend(arena_, overlay, style_.sector_alpha);
  }

  // Detection circles and heading lines (under the discs).
  void sensing(const Snapshot& snap) {
    for (const auto& v : snap.vehicles) {
      if (!v.alive) continue;
      const auto c = apx(v.x_m, v.y_m);
      const auto colour = team_colour(style_, v.team);
      cv::circle(arena_, fixed(c), fixed(sc_.detection_radius_m * k_), colour, 1, cv::LINE_AA, kShift);
      const double len = radius_px_ + std::max(8.0, 0.4 * k_);
      cv::Point2d tip{c.x + len * std::cos(v.yaw_rad), c.y - len * std::sin(v.yaw_rad)};
      cv::line(arena_, fixed(c), fixed(tip), darker(colour), 2, cv::LINE_AA, kShift);
    }
  }

  // Shots: shooter -> target, fading with age; then the arena's border.
  void shots(const Snapshot& snap) {
    for (const auto& s : snap.shots) {
      double alpha = 1.0 - std::clamp(s.age_s / std::max(style_.shot_fade_s, 1e-9), 0.0, 1.0);
      if (alpha <= 0) continue;
      cv::Mat layer = arena_.clone();
      cv::line(layer, fixed(apx(s.from_x_m, s.from_y_m)), fixed(apx(s.to_x_m, s.to_y_m)), style_.shot, 3, cv::LINE_AA,
               kShift);
      cv::circle(layer, fixed(apx(s.to_x_m, s.to_y_m)), fixed(radius_px_ + 4), style_.shot, 2, cv::LINE_AA, kShift);
      blend(arena_, layer, alpha);
    }
    cv::rectangle(out_, top_left_, bottom_right_, style_.border, 2);
  }

  // A disc (alive) or a grey ring with an X (destroyed), the id and the PFSM state.
  void vehicle(const VehicleView& v) {
    const auto c = px(v.x_m, v.y_m);
    const auto colour = team_colour(style_, v.team);
    if (v.alive) {
      cv::circle(out_, fixed(c), fixed(radius_px_), colour, cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(out_, fixed(c), fixed(radius_px_), darker(colour), 1, cv::LINE_AA, kShift);
    } else {
      cv::circle(out_, fixed(c), fixed(radius_px_), style_.dead, 2, cv::LINE_AA, kShift);
      const double d = radius_px_ * 1.1;
      cv::line(out_, fixed(c + cv::Point2d(-d, -d)), fixed(c + cv::Point2d(d, d)), style_.kill_mark, 2, cv::LINE_AA, kShift);
      cv::line(out_, fixed(c + cv::Point2d(-d, d)), fixed(c + cv::Point2d(d, -d)), style_.kill_mark, 2, cv::LINE_AA, kShift);
    }
    // The id at the disc's upper right, moved to the left or below where the frame ends.
    const auto id = std::to_string(v.id);
    int id_base = 0;
    const auto id_size = cv::getTextSize(id, cv::FONT_HERSHEY_SIMPLEX, 0.5, 2, &id_base);
    cv::Point label{static_cast<int>(c.x + radius_px_ + 2), static_cast<int>(c.y - radius_px_ - 2)};
    if (label.x + id_size.width > out_.cols - 2) label.x = static_cast<int>(c.x - radius_px_ - 2) - id_size.width;
    if (label.y - id_size.height < style_.header_px) label.y = static_cast<int>(c.y + radius_px_ + 2) + id_size.height;
    text(out_, id, label, 0.5, v.alive ? darker(colour, 0.8) : style_.dead, v.alive ? 2 : 1);
    if (v.state && v.alive) {
      auto name = std::string(state_short_name(*v.state));
      int base = 0;
      auto size = cv::getTextSize(name, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base);
      cv::Point tl{static_cast<int>(c.x - size.width / 2.0 - 2), static_cast<int>(c.y + radius_px_ + 3)};
      cv::rectangle(out_, tl, tl + cv::Point(size.width + 4, size.height + 5), state_colour(*v.state), cv::FILLED);
      text(out_, name, tl + cv::Point(2, size.height + 2), 0.4, {255, 255, 255});
    }
  }

  // Header: clocks on the left, match status on the right.
  void header(const Snapshot& snap) {
    const int baseline_y = style_.header_px - 14;
    std::string clock = fmt::format("t {:.1f} s", snap.recording_time_s);
    if (snap.sim_time_s) clock += fmt::format("   sim {:.1f} s", *snap.sim_time_s);
    if (snap.tick) clock += fmt::format("   tick {}", *snap.tick);
    text(out_, clock, {style_.margin_px, baseline_y}, 0.6, style_.text, 1);
    if (!snap.status) {
      std::string right = fmt::format("{} (no match status recorded)", sc_.name);
      int base = 0;
      int w = cv::getTextSize(right, cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &base).width;
      text(out_, right, {out_.cols - style_.margin_px - w, baseline_y}, 0.6, style_.text);
      return;
    }
    const auto& st = *snap.status;
    std::string right = fmt::format("{}  match {}   ", st.scenario.empty() ? sc_.name : st.scenario, st.match_id);
    std::string red = fmt::format("red {}", st.red_alive), blue = fmt::format("blue {}", st.blue_alive);
    std::string outcome = "   " + outcome_text(st);
    int base = 0;
    auto width = [&](const std::string& s) { return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &base).width; };
    int x = out_.cols - style_.margin_px - width(right) - width(red) - width("  ") - width(blue) - width(outcome);
    text(out_, right, {x, baseline_y}, 0.6, style_.text);
    x += width(right);
    text(out_, red, {x, baseline_y}, 0.6, style_.red, 2);
    x += width(red) + width("  ");
    text(out_, blue, {x, baseline_y}, 0.6, style_.blue, 2);
    x += width(blue);
    text(out_, outcome, {x, baseline_y}, 0.6, style_.text, st.outcome == msg::MatchOutcome::none ? 1 : 2);
  }

 private:
  cv::Point2d px(double x, double y) const { return view_.to_pixel(x, y); }
  cv::Point2d apx(double x, double y) const { return px(x, y) - origin_; }  // in `arena_`

  const sim::Scenario& sc_;
  const FrameStyle& style_;
  const ArenaView view_;
  cv::Mat& out_;
  double k_ = 0;          // pixels per metre
  double radius_px_ = 0;  // a vehicle's disc
  cv::Point2d top_left_, bottom_right_, origin_;
  cv::Mat arena_;
};

}  // namespace

void draw_frame(const sim::Scenario& sc, const Snapshot& snap, const FrameStyle& style, cv::Mat& out) {
  FramePainter paint(sc, style, out);
  paint.arena();
  paint.sectors(snap);
  paint.sensing(snap);
  paint.shots(snap);
  for (const auto& v : snap.vehicles) paint.vehicle(v);
  paint.header(snap);
}

cv::Mat draw_frame(const sim::Scenario& scenario, const Snapshot& snapshot, const FrameStyle& style) {
  cv::Mat out;
  draw_frame(scenario, snapshot, style, out);
  return out;
}

}  // namespace swarm::render
