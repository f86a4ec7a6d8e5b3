// Colour-based object segmentation (§3) on synthetic scenes built pixel by pixel: IoU against
// the true object mask, clean and noisy, hue wrap-around, clean-up, hand depth without object.
//
// The same check on rendered frames is in rendered_segmentation_test.cc.
#include <gtest/gtest.h>
#include <hotrack/segmentation.h>

#include <string>
#include <vector>

#include "segmentation/synthetic_scene.h"

namespace {

using hotrack::HsvRange;
using hotrack::ObjectSegmentationOptions;
using hotrack::SegmentedFrame;
using hotrack_test::BallColor;
using hotrack_test::iou;
using hotrack_test::makeScene;

HsvRange blue() {
  HsvRange r;
  r.h_low = 100, r.h_high = 125, r.s_low = 120, r.v_low = 50;
  return r;
}
HsvRange red() {  // wraps through 179 → 0; S >= 160 keeps skin (S ≈ 112) out
  HsvRange r;
  r.h_low = 170, r.h_high = 10, r.s_low = 160, r.v_low = 50;
  return r;
}

ObjectSegmentationOptions colors(std::vector<HsvRange> ranges, bool morphology = true) {
  ObjectSegmentationOptions o;
  o.colors = std::move(ranges);
  if (!morphology) o.open_radius_px = o.close_radius_px = 0;
  return o;
}

TEST(ObjectSegmentation, CleanImageIsExact) {
  const hotrack_test::SyntheticScene scene = makeScene(160, 120);
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({blue()}, false)).ok());
  EXPECT_EQ(iou(seg.objectMask(), scene.object_mask), 1.0);
  EXPECT_EQ(seg.objectPixelCount(), scene.objectPixels());
  // With the default opening and closing only the corners of the finger's bite can change.
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({blue()})).ok());
  EXPECT_GE(iou(seg.objectMask(), scene.object_mask), 0.98);
}

TEST(ObjectSegmentation, NoisyImage) {
  hotrack_test::SyntheticScene scene = makeScene(160, 120);
  // Colour noise σ = 10 per channel, 2 % random-colour speckle, 1 % depth holes.
  hotrack_test::addNoise(&scene, 10.0, 0.02, 0.01);
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({blue()})).ok());
  const double with_cleanup = iou(seg.objectMask(), scene.object_mask);
  EXPECT_GE(with_cleanup, 0.9);
  // The clean-up is what gets it there: without it speckle and holes cost more.
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({blue()}, false)).ok());
  EXPECT_LT(iou(seg.objectMask(), scene.object_mask), with_cleanup);
}

TEST(ObjectSegmentation, RedObjectNeedsTheWrappedHue) {
  hotrack_test::SyntheticScene scene = makeScene(160, 120, BallColor::kRed);
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({red()}, false)).ok());
  EXPECT_EQ(iou(seg.objectMask(), scene.object_mask), 1.0);
  hotrack_test::addNoise(&scene, 10.0, 0.02, 0.01);
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({red()})).ok());
  EXPECT_GE(iou(seg.objectMask(), scene.object_mask), 0.9);
  // Only the low side of the wrap (170..179) finds much less of the ball: its hue is 179/0.
  HsvRange half = red();
  half.h_high = 179;
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({half})).ok());
  EXPECT_LT(iou(seg.objectMask(), scene.object_mask), 0.9);
}

TEST(ObjectSegmentation, ObjectPixelsAreRemovedFromTheHandDepth) {
  const hotrack_test::SyntheticScene scene = makeScene(160, 120);
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({blue()})).ok());
  int kept = 0;
  for (std::size_t i = 0; i < scene.depth.size(); ++i) {
    const bool in_range = scene.depth[i] >= 150 && scene.depth[i] <= 1000;
    kept += in_range;
    const bool object = seg.objectMask()[i] != 0;
    EXPECT_EQ(seg.handDepthMm()[i], in_range && !object ? float(scene.depth[i]) : 0.0f) << i;
    EXPECT_EQ(seg.objectDepthMm()[i], object ? float(scene.depth[i]) : 0.0f) << i;
  }
  EXPECT_EQ(seg.handPixelCount() + seg.objectPixelCount(), kept);
  EXPECT_GT(seg.handPixelCount(), 0);
  // Without colours, every kept pixel is the hand's.
  ASSERT_TRUE(seg.compute(scene.view(), {}, {}).ok());
  EXPECT_EQ(seg.objectPixelCount(), 0);
  EXPECT_EQ(seg.handPixelCount(), kept);
}

TEST(ObjectSegmentation, SmallBlobsAreDropped) {
  // A 5×5 object-coloured patch on the palm (25 pixels): dropped by min_blob_pixels 40, kept by
  // 20. Opening and closing are off so only the blob size decides.
  hotrack_test::SyntheticScene scene = makeScene(160, 120);
  for (int y = 80; y < 85; ++y)
    for (int x = 40; x < 45; ++x) {
      std::uint8_t* c = &scene.color[(std::size_t(y) * 160 + x) * 3];
      c[0] = 200, c[1] = 70, c[2] = 30;
    }
  ObjectSegmentationOptions o = colors({blue()}, false);
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(scene.view(), {}, o).ok());
  EXPECT_EQ(seg.objectMask()[82 * 160 + 42], 0);
  EXPECT_EQ(seg.objectPixelCount(), scene.objectPixels());
  o.min_blob_pixels = 20;
  ASSERT_TRUE(seg.compute(scene.view(), {}, o).ok());
  EXPECT_EQ(seg.objectMask()[82 * 160 + 42], 255);
  EXPECT_EQ(seg.objectPixelCount(), scene.objectPixels() + 25);
}

TEST(ObjectSegmentation, SeveralRanges) {
  // A two-coloured object: the blue ball and a red patch next to it on the palm.
  hotrack_test::SyntheticScene scene = makeScene(160, 120);
  for (int y = 75; y < 90; ++y)
    for (int x = 45; x < 60; ++x) {
      std::uint8_t* c = &scene.color[(std::size_t(y) * 160 + x) * 3];
      c[0] = 30, c[1] = 25, c[2] = 210;
      scene.object_mask[std::size_t(y) * 160 + x] = 1;
    }
  SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({blue(), red()}, false)).ok());
  EXPECT_EQ(iou(seg.objectMask(), scene.object_mask), 1.0);
  ASSERT_TRUE(seg.compute(scene.view(), {}, colors({blue()}, false)).ok());
  EXPECT_LT(iou(seg.objectMask(), scene.object_mask), 0.9);
}

TEST(ObjectSegmentation, ColourOfAnotherSizeNamesBothSizes) {
  const hotrack_test::SyntheticScene scene = makeScene(160, 120);
  hotrack::RgbdFrameView view = scene.view();
  view.color.height = 100;
  SegmentedFrame seg;
  const hotrack::Status s = seg.compute(view, {}, colors({blue()}));
  EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("160x100"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("160x120"), std::string::npos) << s.message();
  EXPECT_EQ(seg.objectPixelCount(), 0);
  EXPECT_TRUE(seg.roi().empty());
}

TEST(ObjectSegmentation, ColoursWithoutAColourImageIsAnError) {
  const hotrack_test::SyntheticScene scene = makeScene(64, 48);
  hotrack::RgbdFrameView view = scene.view();
  view.color = {};
  SegmentedFrame seg;
  const hotrack::Status s = seg.compute(view, {}, colors({blue()}));
  EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("no colour image"), std::string::npos) << s.message();
  EXPECT_TRUE(seg.compute(view, {}, {}).ok());
}

TEST(ObjectSegmentationOptions, ValidateNamesTheField) {
  EXPECT_TRUE(ObjectSegmentationOptions{}.validate().ok());
  ObjectSegmentationOptions o = colors({blue(), blue()});
  o.colors[1].h_low = 200;
  EXPECT_NE(o.validate().message().find("object.colors[1].h_low = 200"), std::string::npos);
  o = colors(std::vector<HsvRange>(9, blue()));
  EXPECT_NE(o.validate().message().find("at most 8"), std::string::npos);
  o = {};
  o.open_radius_px = -1;
  EXPECT_NE(o.validate().message().find("object.open_radius_px = -1"), std::string::npos);
  o = {};
  o.close_radius_px = 16;
  EXPECT_NE(o.validate().message().find("object.close_radius_px = 16"), std::string::npos);
  o = {};
  o.min_blob_pixels = -2;
  EXPECT_NE(o.validate().message().find("object.min_blob_pixels = -2"), std::string::npos);
}

}  // namespace
