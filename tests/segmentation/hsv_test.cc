// Tests of HsvRange (hue wrap-around, validation) and the colour picker pickHsvRange.
#include <gtest/gtest.h>
#include <hotrack/segmentation.h>

#include <limits>
#include <string>
#include <vector>

#include "segmentation/synthetic_scene.h"

namespace {

using hotrack::HsvPickOptions;
using hotrack::HsvRange;

HsvRange range(int h0, int h1, int s0 = 0, int s1 = 255, int v0 = 0, int v1 = 255) {
  HsvRange r;
  r.h_low = h0, r.h_high = h1, r.s_low = s0, r.s_high = s1, r.v_low = v0, r.v_high = v1;
  return r;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A w × h BGR image of one colour.
struct Image {
  Image(int w, int h, std::uint8_t b, std::uint8_t g, std::uint8_t r)
      : width(w), height(h), bgr(std::size_t(w) * h * 3) {
    for (std::size_t i = 0; i < bgr.size(); i += 3) bgr[i] = b, bgr[i + 1] = g, bgr[i + 2] = r;
  }
  void set(int x, int y, std::uint8_t b, std::uint8_t g, std::uint8_t r) {
    std::uint8_t* p = &bgr[(std::size_t(y) * width + x) * 3];
    p[0] = b, p[1] = g, p[2] = r;
  }
  hotrack::ColorImageView view() const { return {bgr.data(), width, height, 0}; }
  int width, height;
  std::vector<std::uint8_t> bgr;
};

TEST(HsvRange, PlainAndWrappedHue) {
  const HsvRange plain = range(100, 125);
  EXPECT_TRUE(plain.contains(100, 10, 10));
  EXPECT_TRUE(plain.contains(125, 10, 10));
  EXPECT_FALSE(plain.contains(99, 10, 10));
  EXPECT_FALSE(plain.contains(126, 10, 10));
  // h_low > h_high: red, through 179 → 0.
  const HsvRange red = range(170, 10);
  for (int h : {170, 175, 179, 0, 5, 10}) EXPECT_TRUE(red.contains(h, 0, 0)) << h;
  for (int h : {11, 100, 169}) EXPECT_FALSE(red.contains(h, 0, 0)) << h;
  const HsvRange sv = range(0, 179, 50, 60, 70, 80);
  EXPECT_TRUE(sv.contains(3, 55, 75));
  EXPECT_FALSE(sv.contains(3, 49, 75));
  EXPECT_FALSE(sv.contains(3, 55, 81));
}

TEST(HsvRange, ValidateNamesTheField) {
  EXPECT_TRUE(HsvRange{}.validate().ok());
  EXPECT_TRUE(range(170, 10).validate().ok());  // wrapping hue is fine
  const std::vector<std::pair<HsvRange, std::string>> cases = {
      {range(180, 10), "hsv.h_low = 180: must be 0 to 179"},
      {range(0, -1), "hsv.h_high = -1"},
      {range(0, 10, 300), "hsv.s_low = 300"},
      {range(0, 10, 0, 256), "hsv.s_high = 256"},
      {range(0, 10, 0, 255, -3), "hsv.v_low = -3"},
      {range(0, 10, 200, 100), "hsv.s_low = 200: must be <= s_high = 100"},
      {range(0, 10, 0, 255, 90, 80), "hsv.v_low = 90: must be <= v_high = 80"},
  };
  for (const auto& [r, expected] : cases) {
    const hotrack::Status s = r.validate();
    EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument) << expected;
    EXPECT_TRUE(has(s.message(), expected)) << s.message();
  }
}

TEST(HsvPickOptions, ValidateNamesTheField) {
  EXPECT_TRUE(HsvPickOptions{}.validate().ok());
  HsvPickOptions o;
  o.outlier_fraction = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(has(o.validate().message(), "pick.outlier_fraction = nan"));
  o = {};
  o.outlier_fraction = 0.5;
  EXPECT_TRUE(has(o.validate().message(), "pick.outlier_fraction = 0.5"));
  o = {};
  o.hue_margin = -1;
  EXPECT_TRUE(has(o.validate().message(), "pick.hue_margin = -1"));
  o = {};
  o.value_margin = 256;
  EXPECT_TRUE(has(o.validate().message(), "pick.value_margin = 256"));
}

TEST(PickHsvRange, SinglePixel) {
  // BGR (200, 70, 30): V = 200; S = 170/200·255 = 216.75 → 217;
  // H = (240 + 60·(30 − 70)/170)/2 = 112.94 → 113. Margins 6, 50, 150 (clamped to 0–255).
  const Image img(4, 4, 200, 70, 30);
  const hotrack::Expected<HsvRange> r = hotrack::pickHsvRange(img.view(), 1, 2);
  ASSERT_TRUE(r.ok()) << r.status().toString();
  EXPECT_EQ(r->h_low, 107);
  EXPECT_EQ(r->h_high, 119);
  EXPECT_EQ(r->s_low, 167);
  EXPECT_EQ(r->s_high, 255);
  EXPECT_EQ(r->v_low, 50);
  EXPECT_EQ(r->v_high, 255);
  // Margins are options.
  HsvPickOptions tight;
  tight.hue_margin = 0, tight.saturation_margin = 0, tight.value_margin = 10;
  const hotrack::Expected<HsvRange> t = hotrack::pickHsvRange(img.view(), 1, 2, tight);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->h_low, 113);
  EXPECT_EQ(t->h_high, 113);
  EXPECT_EQ(t->s_low, 217);
  EXPECT_EQ(t->v_low, 190);
  EXPECT_EQ(t->v_high, 210);
}

TEST(PickHsvRange, RedWrapsAroundAndExcludesSkin) {
  // Pixels whose hue straddles 0: BGR (40, 20, 210) → H = 360 − 60·20/190 = 353.7° → 177;
  // BGR (20, 40, 210) → H = 60·20/190 = 6.3° → 3. The shortest arc is 177..3 (7 wide), not
  // 3..177, so the range wraps.
  Image img(10, 10, 40, 20, 210);
  for (int y = 0; y < 10; ++y)
    for (int x = 5; x < 10; ++x) img.set(x, y, 20, 40, 210);
  const hotrack::Expected<HsvRange> r = hotrack::pickHsvRange(img.view(), {0, 0, 10, 10});
  ASSERT_TRUE(r.ok()) << r.status().toString();
  EXPECT_GT(r->h_low, r->h_high);
  EXPECT_EQ(r->h_low, 177 - 6);
  EXPECT_EQ(r->h_high, 3 + 6);
  // Skin (hue ≈ 9, saturation ≈ 112) falls in the hue range but not in the saturation range
  // (S = 190/210·255 = 231, minus the margin 50).
  EXPECT_EQ(r->s_low, 181);
}

TEST(PickHsvRange, OutliersAreLeftOut) {
  // 99 blue pixels and one green glint: with outlier_fraction 0.02 the green hue (60) is
  // outside the range; with 0 the arc must reach it.
  Image img(10, 10, 200, 70, 30);
  img.set(3, 3, 30, 200, 30);
  const hotrack::Expected<HsvRange> r = hotrack::pickHsvRange(img.view(), {0, 0, 10, 10});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->contains(60, 217, 200));
  EXPECT_TRUE(r->contains(113, 217, 200));
  HsvPickOptions strict;
  strict.outlier_fraction = 0;
  const hotrack::Expected<HsvRange> all = hotrack::pickHsvRange(img.view(), {0, 0, 10, 10}, strict);
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(all->contains(60, 217, 200));
}

TEST(PickHsvRange, FromTheSceneBallSegmentsIt) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(160, 120);
  // A rectangle inside the ball, away from the finger (the ball is centred at (88, 54), r 22).
  const hotrack::Expected<HsvRange> r = hotrack::pickHsvRange(scene.view().color, {80, 62, 10, 8});
  ASSERT_TRUE(r.ok()) << r.status().toString();
  hotrack::ObjectSegmentationOptions options;
  options.colors = {*r};
  hotrack::SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(scene.view(), {}, options).ok());
  EXPECT_GE(hotrack_test::iou(seg.objectMask(), scene.object_mask), 0.95);
}

TEST(PickHsvRange, BadInputNamesWhatIsWrong) {
  const Image img(8, 6, 200, 70, 30);
  const hotrack::ColorImageView empty;
  EXPECT_TRUE(has(hotrack::pickHsvRange(empty, 0, 0).status().message(), "empty"));
  const hotrack::Status outside = hotrack::pickHsvRange(img.view(), {4, 2, 5, 2}).status();
  EXPECT_EQ(outside.code(), hotrack::StatusCode::kInvalidArgument);
  EXPECT_TRUE(has(outside.message(), "not inside the 8x6 image")) << outside.message();
  EXPECT_FALSE(hotrack::pickHsvRange(img.view(), {0, 0, 0, 3}).ok());
  EXPECT_FALSE(hotrack::pickHsvRange(img.view(), -1, 0).ok());
  HsvPickOptions bad;
  bad.saturation_margin = -5;
  EXPECT_TRUE(has(hotrack::pickHsvRange(img.view(), 0, 0, bad).status().message(),
                  "pick.saturation_margin = -5"));
}

}  // namespace
