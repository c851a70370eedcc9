#include "swarm/render/timeline.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "swarm/render/frame.hpp"

namespace swarm::render {
namespace {

constexpr auto kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk{40, 40, 40};
const cv::Scalar kDead{200, 200, 200};
const cv::Scalar kRule{225, 225, 225};

cv::Scalar tint(const cv::Scalar& c, double k) {  // k of the colour, the rest white
  return {c[0] * k + 255 * (1 - k), c[1] * k + 255 * (1 - k), c[2] * k + 255 * (1 - k)};
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour, int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

// A tick step giving at most ~10 ticks over `span_s`.
double tick_step(double span_s) {
  for (double step : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0, 1800.0, 3600.0})
    if (span_s / step <= 10) return step;
  return std::ceil(span_s / 10 / 3600) * 3600;
}

constexpr std::array<msg::PfsmState, 5> kStates{msg::PfsmState::search, msg::PfsmState::track, msg::PfsmState::escape,
                                                msg::PfsmState::cooperate, msg::PfsmState::support};

}  // namespace

cv::Size timeline_size(std::size_t rows, const TimelineStyle& style) {
  return {style.width_px, style.top_px + static_cast<int>(rows) * style.row_height_px + style.bottom_px};
}

std::vector<std::uint16_t> timeline_agents(const Replay& replay) {
  std::vector<std::pair<msg::Team, std::uint16_t>> keyed;
  for (const auto& [id, states] : replay.states)
    if (!states.empty()) keyed.emplace_back(states.front().msg.team, id);
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint16_t> ids;
  for (const auto& [team, id] : keyed) ids.push_back(id);
  return ids;
}

cv::Mat draw_timeline(const Replay& replay, const TimelineStyle& style) {
  return draw_timeline(replay, TimeAxis(replay, TimeBase::log), style);
}

cv::Mat draw_timeline(const Replay& replay, const TimeAxis& axis, const TimelineStyle& style) {
  const auto agents = timeline_agents(replay);
  cv::Mat img(timeline_size(agents.size(), style), CV_8UC3, style.background);
  const FrameStyle colours;
  const int x0 = style.left_px, x1 = style.width_px - style.right_px;
  const double span_s = std::max(axis.span_s(), 1e-3);
  auto x_of = [&](std::uint64_t t_ns) {
    return x0 + static_cast<int>(std::lround(std::min(axis.at(t_ns), span_s) / span_s * (x1 - x0)));
  };

  std::string title = "PFSM state per agent";
  if (!replay.source.empty()) title += " - " + std::filesystem::path(replay.source).filename().string();
  text(img, title, {x0, style.top_px - 14}, 0.55, kInk);

  const int rows_top = style.top_px;
  for (std::size_t row = 0; row < agents.size(); ++row) {
    const auto id = agents[row];
    const auto& states = replay.states.at(id);
    const int top = rows_top + static_cast<int>(row) * style.row_height_px;
    const int band_top = top + 4, band_bottom = top + style.row_height_px - 4;
    const auto team = states.front().msg.team;
    text(img, fmt::format("{}{}", team == msg::Team::red ? 'R' : 'B', id), {8, (band_top + band_bottom) / 2 + 6}, 0.6,
         team_colour(colours, team), 2);
    cv::line(img, {x0, top + style.row_height_px - 1}, {x1, top + style.row_height_px - 1}, kRule, 1);
    // The level of state s (1..5) inside the band, 5 at the top.
    auto level_y = [&](msg::PfsmState s) {
      double level = static_cast<double>(static_cast<int>(s)) + 0.5;  // 0.5 .. 4.5
      return band_bottom - static_cast<int>(std::lround(level / 5.0 * (band_bottom - band_top)));
    };
    std::optional<cv::Point> prev;  // end of the previous step, for the riser
    for (std::size_t i = 0; i < states.size(); ++i) {
      const auto& st = states[i].msg;
      const int xa = x_of(states[i].log_time_ns);
      const int xb = i + 1 < states.size() ? x_of(states[i + 1].log_time_ns) : x1;
      const int w = std::max(xb - xa, 1);
      if (!st.alive) {
        cv::rectangle(img, cv::Rect(xa, band_top, w, band_bottom - band_top), kDead, cv::FILLED);
        prev.reset();
        continue;
      }
      cv::rectangle(img, cv::Rect(xa, band_top, w, band_bottom - band_top), tint(state_colour(st.state), 0.45),
                    cv::FILLED);
      const int y = level_y(st.state);
      if (prev) cv::line(img, *prev, {xa, y}, kInk, 2);
      cv::line(img, {xa, y}, {xa + w, y}, kInk, 2);
      prev = cv::Point{xa + w, y};
    }
  }
  if (agents.empty())
    text(img, "no AgentState recorded (swarm/agent/state): no PFSM states to plot", {x0, rows_top + 20}, 0.5, kInk);

  // Time axis.
  const int axis_y = rows_top + static_cast<int>(agents.size()) * style.row_height_px + 4;
  cv::line(img, {x0, axis_y}, {x1, axis_y}, kInk, 1);
  const double step = tick_step(span_s);
  for (double t = 0; t <= span_s + 1e-9; t += step) {
    int x = x0 + static_cast<int>(std::lround(t / span_s * (x1 - x0)));
    cv::line(img, {x, axis_y}, {x, axis_y + 5}, kInk, 1);
    auto label = fmt::format("{:g}", std::round(t * 10) / 10);
    int base = 0;
    auto size = cv::getTextSize(label, kFont, 0.4, 1, &base);
    text(img, label, {x - size.width / 2, axis_y + 20}, 0.4, kInk);
  }
  text(img, axis.base() == TimeBase::sim ? "sim time (s)" : "recording time (s)", {(x0 + x1) / 2 - 70, axis_y + 40},
       0.45, kInk);

  // Legend: level and name of every state, and the destroyed band.
  int lx = x0;
  const int ly = axis_y + 56;
  for (auto s : kStates) {
    cv::rectangle(img, cv::Rect(lx, ly, 16, 12), tint(state_colour(s), 0.45), cv::FILLED);
    cv::rectangle(img, cv::Rect(lx, ly, 16, 12), kInk, 1);
    auto label = fmt::format("{} {}", static_cast<int>(s) + 1, state_name(s));
    text(img, label, {lx + 22, ly + 11}, 0.45, kInk);
    int base = 0;
    lx += 22 + cv::getTextSize(label, kFont, 0.45, 1, &base).width + 18;
  }
  cv::rectangle(img, cv::Rect(lx, ly, 16, 12), kDead, cv::FILLED);
  text(img, "destroyed", {lx + 22, ly + 11}, 0.45, kInk);
  return img;
}

}  // namespace swarm::render
