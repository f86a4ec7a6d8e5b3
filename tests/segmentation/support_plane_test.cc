// The supporting plane's removal (SupportPlaneOptions) on rendered training images with and
// without a table under the hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hotrack/segmentation.h"
#include "hotrack/synth.h"

namespace hotrack {
namespace {

struct Removal {
  long long table = 0, table_removed = 0;  // labelled background, inside the depth cut
  long long hand = 0, hand_removed = 0;    // labelled hand (a part), inside the depth cut
  long long arm = 0, arm_removed = 0;      // labelled arm
  int images_with_plane = 0;
};

Removal removeFrom(double table_probability, int images) {
  TrainingSetOptions options;
  options.count = images;
  options.seed = 31;
  options.table_probability = table_probability;
  options.object_probability = 0;  // the hand and the table only
  auto generator = TrainingImageGenerator::create(options);
  EXPECT_TRUE(generator.ok());
  SupportPlaneOptions plane;
  plane.enabled = true;
  Removal r;
  SegmentedFrame plain, cut;
  for (int i = 0; i < images; ++i) {
    TrainingImage image;
    EXPECT_TRUE(generator->generate(i, &image).ok());
    EXPECT_TRUE(plain.compute(image.frame.view(), {}, {}).ok());
    EXPECT_TRUE(cut.compute(image.frame.view(), {}, {}, plane).ok());
    r.images_with_plane += cut.planePixelCount() > 0 ? 1 : 0;
    int removed = 0;
    for (std::size_t p = 0; p < image.labels.size(); ++p) {
      if (!(plain.handDepthMm()[p] > 0)) continue;
      const bool gone = !(cut.handDepthMm()[p] > 0);
      removed += gone ? 1 : 0;
      if (image.labels[p] == std::uint8_t(PartLabel::kBackground)) {
        ++r.table;
        r.table_removed += gone;
      } else if (image.labels[p] == std::uint8_t(PartLabel::kArm)) {
        ++r.arm;
        r.arm_removed += gone;
      } else {
        ++r.hand;
        r.hand_removed += gone;
      }
    }
    EXPECT_EQ(removed, cut.planePixelCount()) << "image " << i;
    EXPECT_EQ(plain.handPixelCount() - cut.planePixelCount(), cut.handPixelCount());
    // What is left lies inside the (smaller) region of interest.
    EXPECT_LE(cut.roi().area(), plain.roi().area());
    int outside = 0;
    for (int y = 0; y < image.frame.height(); ++y) {
      for (int x = 0; x < image.frame.width(); ++x) {
        const bool in = x >= cut.roi().x && x < cut.roi().x + cut.roi().width && y >= cut.roi().y &&
                        y < cut.roi().y + cut.roi().height;
        outside += !in && cut.handDepthMm()[std::size_t(y) * image.frame.width() + x] > 0;
      }
    }
    EXPECT_EQ(outside, 0) << "image " << i;
  }
  return r;
}

TEST(SupportPlane, TablesUnderTheHandAreRemovedAndTheHandIsKept) {
  const Removal r = removeFrom(1.0, 24);
  ASSERT_GT(r.table, 100000);
  EXPECT_GE(r.images_with_plane, 18) << "of 24";
  EXPECT_GT(double(r.table_removed) / r.table, 0.8) << r.table_removed << " of " << r.table;
  // Fingers resting on the table lose the pixels of their sides within the tolerance; the
  // forearm, rendered as a cylinder, may lie on it.
  EXPECT_LT(double(r.hand_removed) / r.hand, 0.01) << r.hand_removed << " of " << r.hand;
  EXPECT_LT(double(r.arm_removed) / r.arm, 0.05) << r.arm_removed << " of " << r.arm;
  std::printf(
      "tables: plane found in %d of 24 images; removed %.1f%% of table, %.2f%% of hand, "
      "%.2f%% of arm pixels\n",
      r.images_with_plane, 100.0 * r.table_removed / r.table, 100.0 * r.hand_removed / r.hand,
      100.0 * r.arm_removed / r.arm);
}

TEST(SupportPlane, WithoutATableTheHandIsKept) {
  // A hand held flat, palm or back to the camera, is a plane too: it must not be taken for a
  // table. (A wall inside the depth cut may go: it is background.)
  const Removal r = removeFrom(0.0, 24);
  ASSERT_GT(r.hand, 20000);
  EXPECT_LT(double(r.hand_removed) / r.hand, 0.005) << r.hand_removed << " of " << r.hand;
  EXPECT_LT(double(r.arm_removed) / r.arm, 0.005) << r.arm_removed << " of " << r.arm;
  std::printf(
      "no tables: plane found in %d of 24 images; removed %.2f%% of hand, %.2f%% of arm "
      "pixels\n",
      r.images_with_plane, 100.0 * r.hand_removed / r.hand, 100.0 * r.arm_removed / r.arm);
}

TEST(SupportPlane, OffWhenDisabledAndTheSameFrameGivesTheSamePlane) {
  TrainingSetOptions options;
  options.count = 4;
  options.table_probability = 1.0;
  auto generator = TrainingImageGenerator::create(options);
  ASSERT_TRUE(generator.ok());
  TrainingImage image;
  ASSERT_TRUE(generator->generate(1, &image).ok());
  SegmentedFrame a, b;
  ASSERT_TRUE(a.compute(image.frame.view(), {}, {}).ok());
  SupportPlaneOptions off;
  off.enabled = false;
  ASSERT_TRUE(b.compute(image.frame.view(), {}, {}, off).ok());
  EXPECT_EQ(b.planePixelCount(), 0);
  EXPECT_EQ(a.handPixelCount(), b.handPixelCount());
  SupportPlaneOptions on;
  on.enabled = true;
  ASSERT_TRUE(a.compute(image.frame.view(), {}, {}, on).ok());
  ASSERT_TRUE(b.compute(image.frame.view(), {}, {}, on).ok());
  EXPECT_GT(a.planePixelCount(), 0);
  EXPECT_EQ(a.planePixelCount(), b.planePixelCount());
  // The frame is reused: a frame without the plane after one with it.
  ASSERT_TRUE(a.compute(image.frame.view(), {}, {}).ok());
  EXPECT_EQ(a.planePixelCount(), 0);
  EXPECT_EQ(a.handPixelCount(), b.handPixelCount() + b.planePixelCount());
}

TEST(SupportPlaneOptions, ValidateNamesTheFieldAndLeavesTheFrameEmpty) {
  SupportPlaneOptions o;
  EXPECT_TRUE(o.validate().ok());
  struct Case {
    void (*set)(SupportPlaneOptions&);
    const char* field;
  } cases[] = {
      {[](SupportPlaneOptions& p) { p.tolerance_mm = 0; }, "plane.tolerance_mm"},
      {[](SupportPlaneOptions& p) { p.tolerance_mm = std::nan(""); }, "plane.tolerance_mm"},
      {[](SupportPlaneOptions& p) { p.min_area_fraction = 1.5; }, "plane.min_area_fraction"},
      {[](SupportPlaneOptions& p) { p.min_inlier_fraction = -1; }, "plane.min_inlier_fraction"},
      {[](SupportPlaneOptions& p) { p.max_behind_fraction = 2; }, "plane.max_behind_fraction"},
      {[](SupportPlaneOptions& p) { p.min_front_fraction = -0.1; }, "plane.min_front_fraction"},
      {[](SupportPlaneOptions& p) { p.iterations = 0; }, "plane.iterations"},
  };
  TrainingSetOptions options;
  options.count = 1;
  auto generator = TrainingImageGenerator::create(options);
  ASSERT_TRUE(generator.ok());
  TrainingImage image;
  ASSERT_TRUE(generator->generate(0, &image).ok());
  for (const Case& c : cases) {
    SupportPlaneOptions bad;
    bad.enabled = true;
    c.set(bad);
    const Status s = bad.validate();
    EXPECT_FALSE(s.ok()) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s.message();
    SegmentedFrame frame;
    EXPECT_FALSE(frame.compute(image.frame.view(), {}, {}, bad).ok());
    EXPECT_TRUE(frame.roi().empty());
    EXPECT_EQ(frame.handPixelCount(), 0);
  }
}

}  // namespace
}  // namespace hotrack
