// The tag36h11 bitmaps, drawn from libapriltag's family codes (no vendored images): one
// cell a pixel, 10x10 for tag36h11 (the white outer ring, the black border, 6x6 data bits).
#pragma once

#include <opencv2/core.hpp>

namespace swarm::perception {

// Number of codes in tag36h11 (587).
int tag36h11_count();
// Cells across the whole bitmap (10) and across the black border square (8): the tag's
// size in metres is the black square's edge.
int tag36h11_total_cells();
int tag36h11_border_cells();
// The bitmap of tag `id` (0 black, 255 white), CV_8UC1. Throws swarm::Error for an id
// outside the family. Allocates.
cv::Mat tag36h11_bitmap(int id);

}  // namespace swarm::perception
