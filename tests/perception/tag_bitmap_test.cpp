// The tag36h11 bitmaps we draw from the family's codes are libapriltag's own images.
extern "C" {  // (common/image_u8.h has no C++ guard)
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}
#include <gtest/gtest.h>

#include <cstdlib>

#include "swarm/core/error.hpp"
#include "swarm/perception/tag_bitmap.hpp"

namespace sp = swarm::perception;

TEST(TagBitmap, EqualsLibapriltagsImageForEveryCode) {
  apriltag_family_t* f = tag36h11_create();
  ASSERT_EQ(sp::tag36h11_count(), static_cast<int>(f->ncodes));
  for (int id = 0; id < sp::tag36h11_count(); ++id) {
    image_u8_t* ref = apriltag_to_image(f, id);
    cv::Mat ours = sp::tag36h11_bitmap(id);
    ASSERT_EQ(ours.cols, ref->width);
    ASSERT_EQ(ours.rows, ref->height);
    for (int y = 0; y < ref->height; ++y)
      for (int x = 0; x < ref->width; ++x)
        ASSERT_EQ(ours.at<std::uint8_t>(y, x) != 0, ref->buf[y * ref->stride + x] != 0) << "tag " << id << " cell " << x << "," << y;
    // image_u8_destroy is not exported: the image and its pixels are two calloc'd blocks
    std::free(ref->buf);
    std::free(ref);
  }
  tag36h11_destroy(f);
}

TEST(TagBitmap, BlackBorderInsideAWhiteRing) {
  cv::Mat b = sp::tag36h11_bitmap(7);
  ASSERT_EQ(b.cols, 10);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(b.at<std::uint8_t>(0, i), 255);
    EXPECT_EQ(b.at<std::uint8_t>(i, 9), 255);
  }
  for (int i = 1; i < 9; ++i) {
    EXPECT_EQ(b.at<std::uint8_t>(1, i), 0);
    EXPECT_EQ(b.at<std::uint8_t>(i, 8), 0);
  }
}

TEST(TagBitmap, RefusesIdsOutsideTheFamily) {
  EXPECT_THROW(sp::tag36h11_bitmap(-1), swarm::Error);
  EXPECT_THROW(sp::tag36h11_bitmap(sp::tag36h11_count()), swarm::Error);
}
