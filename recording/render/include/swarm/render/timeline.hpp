// The PFSM state timeline of a recording (the paper's Fig. 9 c-d): time on the x axis
// (sim or recording time, s: a TimeAxis), one row per agent (red first, then blue, by id); in each row a band
// coloured by the state held and a step line at the state's level 1..5 (1 search ..
// 5 support); grey where the agent is destroyed; a legend with the state names below.
// Drawn with OpenCV primitives into memory; no files.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>

#include "swarm/render/replay.hpp"

namespace swarm::render {

struct TimelineStyle {
  int width_px = 1280;
  int row_height_px = 40;
  int left_px = 64;    // agent labels
  int right_px = 24;
  int top_px = 36;     // title
  int bottom_px = 84;  // time axis and legend
  cv::Scalar background{255, 255, 255};
};

// width_px x (top_px + rows * row_height_px + bottom_px).
cv::Size timeline_size(std::size_t rows, const TimelineStyle& style);

// The agents (vehicles with at least one AgentState), in row order.
std::vector<std::uint16_t> timeline_agents(const Replay& replay);

// With no AgentState in the replay the image has no rows and says so. `axis` places the
// states (default: the recording's log time).
cv::Mat draw_timeline(const Replay& replay, const TimelineStyle& style = {});
cv::Mat draw_timeline(const Replay& replay, const TimeAxis& axis, const TimelineStyle& style = {});

}  // namespace swarm::render
