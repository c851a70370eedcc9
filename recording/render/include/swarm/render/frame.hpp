// Draws one frame of a match with OpenCV: the arena and its obstacles, the vehicles (team
// colour, id, heading, detection circle r_d, attack sector r_s +-theta_s/2 as a translucent
// wedge, PFSM state), shots, kills, and a header with the clocks and the match status.
// Pure: the scenario and the snapshot in, pixels out (BGR, 8 bits); no files.
#pragma once

#include <opencv2/core.hpp>

#include <string_view>

#include "swarm/msg/common.hpp"
#include "swarm/render/replay.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::render {

// Colours are BGR.
struct FrameStyle {
  int width_px = 1280;  // the frame's width; its height follows from the arena's aspect ratio
  int margin_px = 16;   // around the arena
  int header_px = 44;   // the strip above the arena with clock and status
  cv::Scalar background{228, 228, 228};
  cv::Scalar arena{250, 250, 250};
  cv::Scalar grid{236, 236, 236};  // 1 m grid
  cv::Scalar border{40, 40, 40};
  cv::Scalar obstacle{105, 105, 105};
  cv::Scalar red{40, 40, 215};
  cv::Scalar blue{205, 110, 25};
  cv::Scalar dead{150, 150, 150};  // a destroyed vehicle's outline
  cv::Scalar kill_mark{25, 25, 25};
  cv::Scalar shot{0, 150, 255};
  cv::Scalar text{30, 30, 30};
  double sector_alpha = 0.22;      // opacity of the attack wedge
  double shot_fade_s = 0.5;        // a shot's line fades out over this long
  int min_vehicle_radius_px = 5;   // so that small vehicles stay visible on small frames
};

cv::Scalar team_colour(const FrameStyle& style, msg::Team team);
// The colour of PFSM state s (also the timeline's); its names are in replay.hpp.
cv::Scalar state_colour(msg::PfsmState s);

// Arena metres to frame pixels: x to the right, y up in the arena (down in the image); the
// arena fills the frame's width less the margins, below the header.
class ArenaView {
 public:
  ArenaView(double width_m, double height_m, const FrameStyle& style);
  cv::Point2d to_pixel(double x_m, double y_m) const;
  double px_per_m() const { return scale_; }
  // Both even: video codecs want that.
  cv::Size frame_size() const { return size_; }

 private:
  double height_m_, scale_;
  int left_px_, top_px_;
  cv::Size size_;
};

// Draws into `out` (reallocated to the frame size if needed).
void draw_frame(const sim::Scenario& scenario, const Snapshot& snapshot, const FrameStyle& style, cv::Mat& out);
cv::Mat draw_frame(const sim::Scenario& scenario, const Snapshot& snapshot, const FrameStyle& style = {});

}  // namespace swarm::render
