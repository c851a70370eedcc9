#include "swarm/perception/tag_bitmap.hpp"

#include <apriltag/tag36h11.h>
#include <fmt/format.h>

#include <memory>

#include "swarm/core/error.hpp"

namespace swarm::perception {
namespace {

struct Family {
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> f{tag36h11_create(), tag36h11_destroy};
};
const apriltag_family_t& family() {
  static const Family f;
  return *f.f;
}

}  // namespace

int tag36h11_count() { return static_cast<int>(family().ncodes); }
int tag36h11_total_cells() { return family().total_width; }
int tag36h11_border_cells() { return family().width_at_border; }

cv::Mat tag36h11_bitmap(int id) {
  const auto& f = family();
  if (id < 0 || id >= static_cast<int>(f.ncodes))
    throw Error(fmt::format("tag id {} is not in tag36h11 (0..{})", id, f.ncodes - 1));
  // Layout as the family defines it: the data bits sit at (bit_x, bit_y) inside the black
  // border square, which is centred in the white outer ring (reversed_border is false).
  const int total = f.total_width, border = f.width_at_border;
  cv::Mat im(total, total, CV_8UC1, cv::Scalar(255));
  const int start = (total - border) / 2;
  im(cv::Rect(start, start, border, border)).setTo(0);
  const std::uint64_t code = f.codes[id];
  for (std::uint32_t i = 0; i < f.nbits; ++i) {
    if (!((code >> (f.nbits - 1 - i)) & 1u)) continue;
    // bit_x/bit_y count from the black square's corner (the data starts one cell inside)
    im.at<std::uint8_t>(static_cast<int>(f.bit_y[i]) + start, static_cast<int>(f.bit_x[i]) + start) = 255;
  }
  return im;
}

}  // namespace swarm::perception
