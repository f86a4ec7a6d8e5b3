// The depth range cut, invalid readings and the region of interest of SegmentedFrame.
#include <gtest/gtest.h>
#include <hotrack/segmentation.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace {

using hotrack::DepthRangeOptions;
using hotrack::SegmentedFrame;

struct DepthOnly {
  DepthOnly(int w, int h) : width(w), height(h), raw(std::size_t(w) * h, 0) {}
  std::uint16_t& at(int x, int y) { return raw[std::size_t(y) * width + x]; }
  hotrack::RgbdFrameView view(double scale = 1.0) const {
    hotrack::RgbdFrameView v;
    v.depth.data = raw.data();
    v.depth.width = width;
    v.depth.height = height;
    v.depth_scale_mm = scale;
    return v;
  }
  int width, height;
  std::vector<std::uint16_t> raw;
};

TEST(DepthRange, CutsNearAndFarAndKeepsTheRest) {
  DepthOnly d(20, 10);
  d.at(2, 2) = 100;  // nearer than 150: dropped
  d.at(3, 2) = 150;  // the limits are inclusive
  d.at(4, 2) = 500;
  d.at(5, 2) = 1000;
  d.at(6, 2) = 1001;  // beyond 1000: dropped
  d.at(7, 2) = 1800;
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(d.view(), {}, {}).ok());
  const float* hand = seg.handDepthMm();
  EXPECT_EQ(hand[2 * 20 + 2], 0.0f);
  EXPECT_EQ(hand[2 * 20 + 3], 150.0f);
  EXPECT_EQ(hand[2 * 20 + 4], 500.0f);
  EXPECT_EQ(hand[2 * 20 + 5], 1000.0f);
  EXPECT_EQ(hand[2 * 20 + 6], 0.0f);
  EXPECT_EQ(hand[2 * 20 + 7], 0.0f);
  EXPECT_EQ(seg.handPixelCount(), 3);
  // Options move the cut.
  DepthRangeOptions wide;
  wide.near_mm = 50;
  wide.far_mm = 2000;
  ASSERT_TRUE(seg.compute(d.view(), wide, {}).ok());
  EXPECT_EQ(seg.handPixelCount(), 6);
}

TEST(DepthRange, DepthScaleGivesMillimetres) {
  // 0.125 mm per unit (some RealSense): raw 4000 is 500 mm, raw 800 is 100 mm (too near).
  DepthOnly d(8, 8);
  d.at(1, 1) = 4000;
  d.at(2, 1) = 800;
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(d.view(0.125), {}, {}).ok());
  EXPECT_EQ(seg.handDepthMm()[8 + 1], 500.0f);
  EXPECT_EQ(seg.handDepthMm()[8 + 2], 0.0f);
  EXPECT_EQ(seg.handPixelCount(), 1);
}

TEST(DepthRange, RoiIsTheBoundingBoxGrownByTheMarginAndClipped) {
  DepthOnly d(40, 30);
  d.at(10, 12) = 500;
  d.at(20, 15) = 600;
  d.at(38, 29) = 3000;  // out of range: not in the box
  SegmentedFrame seg;
  DepthRangeOptions o;
  o.roi_margin_px = 3;
  ASSERT_TRUE(seg.compute(d.view(), o, {}).ok());
  EXPECT_EQ(seg.roi().x, 7);
  EXPECT_EQ(seg.roi().y, 9);
  EXPECT_EQ(seg.roi().width, 20 - 10 + 1 + 6);
  EXPECT_EQ(seg.roi().height, 15 - 12 + 1 + 6);
  // Near the corner the margin is clipped by the image.
  d.at(1, 0) = 500;
  ASSERT_TRUE(seg.compute(d.view(), o, {}).ok());
  EXPECT_EQ(seg.roi().x, 0);
  EXPECT_EQ(seg.roi().y, 0);
  EXPECT_EQ(seg.roi().width, 24);
  EXPECT_EQ(seg.roi().height, 19);
}

TEST(DepthRange, AllZeroDepthIsEmptyButNotAnError) {
  const DepthOnly d(16, 12);
  SegmentedFrame seg;
  const hotrack::Status s = seg.compute(d.view(), {}, {});
  EXPECT_TRUE(s.ok()) << s.toString();
  EXPECT_TRUE(seg.roi().empty());
  EXPECT_EQ(seg.handPixelCount(), 0);
  EXPECT_EQ(seg.width(), 16);
}

TEST(DepthRange, EmptyDepthIsAnError) {
  SegmentedFrame seg;
  hotrack::RgbdFrameView v;
  EXPECT_EQ(seg.compute(v, {}, {}).code(), hotrack::StatusCode::kInvalidArgument);
  std::vector<std::uint16_t> none;
  v.depth.data = none.data();
  EXPECT_EQ(seg.compute(v, {}, {}).code(), hotrack::StatusCode::kInvalidArgument);
}

TEST(DepthRange, ReusedFrameForgetsTheLastOne) {
  // A large foreground, then a small one: nothing of the first may remain outside the new roi.
  DepthOnly big(32, 32), small(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) big.at(x, y) = 500;
  small.at(30, 30) = 700;
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(big.view(), {}, {}).ok());
  ASSERT_TRUE(seg.compute(small.view(), {}, {}).ok());
  int nonzero = 0;
  for (int i = 0; i < 32 * 32; ++i) nonzero += seg.handDepthMm()[i] != 0.0f;
  EXPECT_EQ(nonzero, 1);
  EXPECT_EQ(seg.handPixelCount(), 1);
}

TEST(DepthRangeOptions, ValidateNamesTheField) {
  EXPECT_TRUE(DepthRangeOptions{}.validate().ok());
  DepthRangeOptions o;
  o.near_mm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(o.validate().message().find("depth.near_mm = nan: must be > 0"), std::string::npos);
  o = {};
  o.near_mm = -10;
  EXPECT_NE(o.validate().message().find("depth.near_mm = -10"), std::string::npos);
  o = {};
  o.far_mm = 100;
  EXPECT_NE(o.validate().message().find("depth.far_mm = 100: must be > near_mm = 150"),
            std::string::npos);
  o = {};
  o.roi_margin_px = -1;
  EXPECT_NE(o.validate().message().find("depth.roi_margin_px = -1"), std::string::npos);
  // A bad option is reported by compute too, and the outputs stay empty.
  SegmentedFrame seg;
  const DepthOnly d(8, 8);
  EXPECT_NE(seg.compute(d.view(), o, {}).message().find("depth.roi_margin_px"), std::string::npos);
}

}  // namespace
