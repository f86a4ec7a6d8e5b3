// Hand-worked quadtrees (§5, "Input Depth Data") on small synthetic depth maps: leaf counts and
// sizes, μ and σ against numbers worked out in the comments.
//
// Camera for most cases: 8×8 pixels, fx = fy = 100, principal point (3.5, 3.5), i.e. the centre
// of the one 8×8 block. For a leaf of side s px at mean depth z̄ and centre of gravity (ū, v̄):
//   a = s·z̄/100, σ = a/2, p = ((ū − 3.5)·z̄/100, (v̄ − 3.5)·z̄/100, z̄), μ = p·(1 + a/|p|).
#include <gtest/gtest.h>
#include <hotrack/data_mixture.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace {

using hotrack::CameraIntrinsics;
using hotrack::DataMixture;
using hotrack::DepthMmView;
using hotrack::PixelRect;
using hotrack::QuadtreeOptions;

CameraIntrinsics camera(int w, int h, double c) {
  CameraIntrinsics cam;
  cam.width = w;
  cam.height = h;
  cam.fx = cam.fy = 100;
  cam.cx = cam.cy = c;
  return cam;
}

struct Depth {
  Depth(int w, int h, float value) : width(w), height(h), mm(std::size_t(w) * h, value) {}
  float& at(int x, int y) { return mm[std::size_t(y) * width + x]; }
  DepthMmView view() const { return {mm.data(), width, height}; }
  PixelRect all() const { return {0, 0, width, height}; }
  int width, height;
  std::vector<float> mm;
};

DataMixture build(const Depth& d, const CameraIntrinsics& cam, const QuadtreeOptions& options = {},
                  const hotrack::PartHistogramView* hist = nullptr) {
  DataMixture m;
  const hotrack::Status s =
      hotrack::buildDataMixture(d.view(), d.all(), cam, options, hist, hotrack::kDataLabelHand, &m);
  EXPECT_TRUE(s.ok()) << s.toString();
  return m;
}

// Leaves per side length 1, 2, 4, 8.
std::vector<int> sideCounts(const DataMixture& m) {
  std::vector<int> count(4, 0);
  for (int i = 0; i < m.size(); ++i) {
    const int side = m.sidePx()[i];
    ++count[side == 1 ? 0 : side == 2 ? 1 : side == 4 ? 2 : 3];
  }
  return count;
}

int findLeaf(const DataMixture& m, float u, float v) {
  for (int i = 0; i < m.size(); ++i)
    if (std::abs(m.u()[i] - u) < 1e-4f && std::abs(m.v()[i] - v) < 1e-4f) return i;
  return -1;
}

TEST(Quadtree, FrontoParallelPlaneGivesOneLeafPerBlock) {
  // One 8×8 block at z = 500 mm, centred on the optical axis:
  //   a = 8·500/100 = 40 mm, σ = 20 mm, p = (0, 0, 500), μ = (0, 0, 500 + 40) = (0, 0, 540).
  const Depth d(8, 8, 500.0f);
  const DataMixture m = build(d, camera(8, 8, 3.5));
  ASSERT_EQ(m.size(), 1);
  EXPECT_EQ(m.sidePx()[0], 8);
  EXPECT_EQ(m.pixelCount()[0], 64);
  EXPECT_FLOAT_EQ(m.u()[0], 3.5f);
  EXPECT_FLOAT_EQ(m.v()[0], 3.5f);
  EXPECT_NEAR(m.x()[0], 0.0f, 1e-4);
  EXPECT_NEAR(m.y()[0], 0.0f, 1e-4);
  EXPECT_NEAR(m.z()[0], 540.0f, 1e-3);
  EXPECT_NEAR(m.sigma()[0], 20.0f, 1e-4);
  EXPECT_NEAR(m.sigma2()[0], 400.0f, 1e-2);
  EXPECT_EQ(m.weight()[0], 1.0f);
  EXPECT_EQ(m.label()[0], hotrack::kDataLabelHand);
  EXPECT_EQ(m.probability()[0], 1.0f);
}

TEST(Quadtree, PlaneOverFourBlocksOffAxis) {
  // 16×16 at 500 mm, principal point (7.5, 7.5): four 8×8 leaves centred at (3.5 | 11.5)².
  // Top-left: p = ((3.5 − 7.5)·5, (3.5 − 7.5)·5, 500) = (−20, −20, 500), |p| = 500.79936,
  // a = 40, μ = p·(1 + 40/500.79936) = (−21.59745, −21.59745, 539.93615), σ = 20.
  const Depth d(16, 16, 500.0f);
  const DataMixture m = build(d, camera(16, 16, 7.5));
  ASSERT_EQ(m.size(), 4);
  EXPECT_EQ(sideCounts(m), (std::vector<int>{0, 0, 0, 4}));
  const int tl = findLeaf(m, 3.5f, 3.5f), br = findLeaf(m, 11.5f, 11.5f);
  ASSERT_GE(tl, 0);
  ASSERT_GE(br, 0);
  EXPECT_NEAR(m.x()[tl], -21.59745f, 1e-3);
  EXPECT_NEAR(m.y()[tl], -21.59745f, 1e-3);
  EXPECT_NEAR(m.z()[tl], 539.93615f, 1e-3);
  EXPECT_NEAR(m.x()[br], 21.59745f, 1e-3);
  EXPECT_NEAR(m.sigma()[br], 20.0f, 1e-4);
  // The displacement is along the viewing ray: μ and p are parallel, |μ| − |p| = a.
  const hotrack::DataGaussian g = m.at(tl);
  EXPECT_NEAR(g.gaussian.mean.norm() - 500.79936, 40.0, 1e-3);
}

TEST(Quadtree, DepthStepSplitsLeavesAlongIt) {
  // Columns 0–2 at 500 mm, 3–7 at 600 mm (a 100 mm step between columns 2 and 3).
  //  * 8×8 root: std = 100·sqrt(3/8·5/8) = 48.4 mm >= 30 → split.
  //  * 4×4 nodes on columns 4–7: flat → 2 leaves of 4×4.
  //  * 4×4 nodes on columns 0–3: std = 100·sqrt(¾·¼) = 43.3 → split; their 2×2 children on
  //    columns 0–1 are flat (4 leaves of 2×2), those on columns 2–3 have std 50 → split into
  //    16 pixels.
  // Total 2 + 4 + 16 = 22 leaves, and none straddles the step.
  Depth d(8, 8, 600.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 3; ++x) d.at(x, y) = 500.0f;
  const DataMixture m = build(d, camera(8, 8, 3.5));
  ASSERT_EQ(m.size(), 22);
  EXPECT_EQ(sideCounts(m), (std::vector<int>{16, 4, 2, 0}));
  for (int i = 0; i < m.size(); ++i) {
    const float half = 0.5f * (m.sidePx()[i] - 1);
    const bool left = m.u()[i] + half<2.5f, right = m.u()[i] - half> 2.5f;
    EXPECT_TRUE(left || right) << "leaf " << i << " at u = " << m.u()[i] << " straddles the step";
  }
  // Pixel (3, 0), a 1×1 leaf at 600 mm: a = 6, σ = 3, p = (−0.5·6, −3.5·6, 600) = (−3, −21,
  // 600), |p| = 600.37488, μ = p·(1 + 6/600.37488) = (−3.02998, −21.20987, 605.99625).
  const int k = findLeaf(m, 3.0f, 0.0f);
  ASSERT_GE(k, 0);
  EXPECT_EQ(m.sidePx()[k], 1);
  EXPECT_NEAR(m.sigma()[k], 3.0f, 1e-4);
  EXPECT_NEAR(m.x()[k], -3.02998f, 1e-3);
  EXPECT_NEAR(m.y()[k], -21.20987f, 1e-3);
  EXPECT_NEAR(m.z()[k], 605.99625f, 1e-3);
  // The 4×4 leaf at columns 4–7, rows 0–3: centre (5.5, 1.5), a = 4·600/100 = 24, σ = 12.
  const int q = findLeaf(m, 5.5f, 1.5f);
  ASSERT_GE(q, 0);
  EXPECT_EQ(m.sidePx()[q], 4);
  EXPECT_NEAR(m.sigma()[q], 12.0f, 1e-4);
}

TEST(Quadtree, ThresholdIsAStandardDeviationByDefaultOrAVariance) {
  // A 40 mm step at the same place: root std = 40·sqrt(15/64) = 19.4 mm < 30 → one leaf, at the
  // mean depth 500 + 40·5/8 = 525 mm (a = 8·525/100 = 42, σ = 21).
  Depth d(8, 8, 540.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 3; ++x) d.at(x, y) = 500.0f;
  const DataMixture by_std = build(d, camera(8, 8, 3.5));
  ASSERT_EQ(by_std.size(), 1);
  EXPECT_NEAR(by_std.sigma()[0], 21.0f, 1e-3);
  EXPECT_NEAR(by_std.z()[0], 525.0f + 42.0f, 1e-2);
  // Read as a variance, 30 mm² is a std of 5.5 mm: the step splits exactly like the 100 mm one.
  QuadtreeOptions variance;
  variance.spread_measure = hotrack::DepthSpreadMeasure::kVariance;
  const DataMixture by_var = build(d, camera(8, 8, 3.5), variance);
  EXPECT_EQ(by_var.size(), 22);
  // And a tighter standard deviation does the same: 19.4 mm >= 15 mm.
  QuadtreeOptions tight;
  tight.cluster_threshold = 15;
  EXPECT_EQ(build(d, camera(8, 8, 3.5), tight).size(), 22);
}

TEST(Quadtree, InvalidPixelSplitsItsNodesByDefault) {
  // A hole at (0, 0): the root, its top-left 4×4 and that one's top-left 2×2 hold it and split.
  // Leaves: 3 of 4×4, 3 of 2×2, 3 pixels = 9, covering the 63 valid pixels.
  Depth d(8, 8, 500.0f);
  d.at(0, 0) = 0.0f;
  const DataMixture m = build(d, camera(8, 8, 3.5));
  EXPECT_EQ(m.size(), 9);
  EXPECT_EQ(sideCounts(m), (std::vector<int>{3, 3, 3, 0}));
  int pixels = 0;
  for (int i = 0; i < m.size(); ++i) pixels += m.pixelCount()[i];
  EXPECT_EQ(pixels, 63);
  EXPECT_EQ(findLeaf(m, 0.0f, 0.0f), -1);
}

TEST(Quadtree, MinValidFractionLetsLeavesCoverHoles) {
  // With min_valid_fraction = 0.75 the 2×2 with the hole merges (3 of 4 valid), then every
  // level: one 8×8 leaf of 63 pixels whose centre of gravity leaves out (0, 0):
  //   ū = v̄ = (64·3.5 − 0)/63 = 3.55556; p = (0.27778, 0.27778, 500), a = 40,
  //   μ = p·(1 + 40/|p|) ≈ (0.3, 0.3, 540).
  Depth d(8, 8, 500.0f);
  d.at(0, 0) = 0.0f;
  QuadtreeOptions options;
  options.min_valid_fraction = 0.75;
  const DataMixture m = build(d, camera(8, 8, 3.5), options);
  ASSERT_EQ(m.size(), 1);
  EXPECT_EQ(m.pixelCount()[0], 63);
  EXPECT_NEAR(m.u()[0], 3.55556f, 1e-4);
  EXPECT_NEAR(m.x()[0], 0.3f, 1e-4);
  EXPECT_NEAR(m.z()[0], 540.0f, 1e-3);
  // 0.9 asks for all 4 pixels of the 2×2, so nothing changes from the default.
  options.min_valid_fraction = 0.9;
  EXPECT_EQ(build(d, camera(8, 8, 3.5), options).size(), 9);
}

TEST(Quadtree, MaxDepthLimitsTheLeafSize) {
  const Depth d(8, 8, 500.0f);
  QuadtreeOptions options;
  for (int depth = 1; depth <= 4; ++depth) {
    options.max_depth = depth;
    const int side = 1 << (depth - 1);
    const DataMixture m = build(d, camera(8, 8, 3.5), options);
    EXPECT_EQ(m.size(), 64 / (side * side)) << "max_depth " << depth;
    EXPECT_EQ(m.sidePx()[0], side);
  }
}

TEST(Quadtree, PartialBlocksAtTheImageEdge) {
  // 10×9: block (0,0) whole; block (8,0) has columns 8–9 only → four 2×2 leaves; block (0,8)
  // has row 8 only → 8 pixels; block (8,8) → 2 pixels. 1 + 4 + 8 + 2 = 15 leaves, 90 pixels.
  const Depth d(10, 9, 500.0f);
  const DataMixture m = build(d, camera(10, 9, 4.5));
  EXPECT_EQ(m.size(), 15);
  EXPECT_EQ(sideCounts(m), (std::vector<int>{10, 4, 0, 1}));
}

TEST(Quadtree, RoiIgnoresPixelsOutsideIt) {
  const Depth d(16, 16, 500.0f);
  DataMixture m;
  ASSERT_TRUE(hotrack::buildDataMixture(d.view(), PixelRect{8, 0, 8, 8}, camera(16, 16, 7.5), {},
                                        nullptr, hotrack::kDataLabelHand, &m)
                  .ok());
  ASSERT_EQ(m.size(), 1);
  EXPECT_FLOAT_EQ(m.u()[0], 11.5f);
  EXPECT_FLOAT_EQ(m.v()[0], 3.5f);
  // A roi off the block grid cuts blocks: columns 4–11 of rows 0–7 give two 4×4 leaves.
  ASSERT_TRUE(hotrack::buildDataMixture(d.view(), PixelRect{4, 0, 8, 8}, camera(16, 16, 7.5), {},
                                        nullptr, hotrack::kDataLabelHand, &m)
                  .ok());
  EXPECT_EQ(sideCounts(m), (std::vector<int>{0, 0, 4, 0}));
}

TEST(Quadtree, LabelFromSummedHistograms) {
  // Left half: thumb 0.8, palm 0.2; right half: index 0.6, palm 0.4. Summed over the one leaf:
  // thumb 25.6, index 19.2, palm 19.2 of 64 → thumb with p = 0.4.
  const Depth d(8, 8, 500.0f);
  std::vector<float> hist(64 * hotrack::kNumPartLabels, 0.0f);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      float* h = &hist[std::size_t(y * 8 + x) * hotrack::kNumPartLabels];
      h[int(hotrack::PartLabel::kPalm)] = x < 4 ? 0.2f : 0.4f;
      h[int(x < 4 ? hotrack::PartLabel::kThumb : hotrack::PartLabel::kIndex)] = x < 4 ? 0.8f : 0.6f;
    }
  }
  const hotrack::PartHistogramView view{hist.data(), 8, 8};
  const DataMixture m = build(d, camera(8, 8, 3.5), {}, &view);
  ASSERT_EQ(m.size(), 1);
  EXPECT_EQ(m.label()[0], static_cast<std::uint8_t>(hotrack::PartLabel::kThumb));
  EXPECT_NEAR(m.probability()[0], 0.4f, 1e-5);
  // With the right half at 600 mm the leaves split; the right ones are index with p = 0.6.
  Depth step(8, 8, 500.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 4; x < 8; ++x) step.at(x, y) = 600.0f;
  const DataMixture s = build(step, camera(8, 8, 3.5), {}, &view);
  ASSERT_EQ(s.size(), 4);
  for (int i = 0; i < s.size(); ++i) {
    const bool right = s.u()[i] > 4;
    EXPECT_EQ(s.label()[i],
              std::uint8_t(right ? hotrack::PartLabel::kIndex : hotrack::PartLabel::kThumb));
    EXPECT_NEAR(s.probability()[i], right ? 0.6f : 0.8f, 1e-5);
  }
}

TEST(Quadtree, EmptyOrAllZeroDepthGivesAnEmptyMixture) {
  const Depth zero(8, 8, 0.0f);
  const DataMixture m = build(zero, camera(8, 8, 3.5));
  EXPECT_TRUE(m.empty());
  EXPECT_EQ(m.paddedSize(), 0);
  // NaN, negative and infinite values are invalid readings, like 0.
  Depth bad(8, 8, std::numeric_limits<float>::quiet_NaN());
  bad.at(1, 1) = -5.0f;
  bad.at(2, 2) = std::numeric_limits<float>::infinity();
  bad.at(3, 3) = 400.0f;
  const DataMixture one = build(bad, camera(8, 8, 3.5));
  ASSERT_EQ(one.size(), 1);
  EXPECT_EQ(one.sidePx()[0], 1);
}

TEST(Quadtree, PaddingIsNeutral) {
  Depth d(8, 8, 600.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 3; ++x) d.at(x, y) = 500.0f;
  const DataMixture m = build(d, camera(8, 8, 3.5));
  ASSERT_EQ(m.size(), 22);
  ASSERT_EQ(m.paddedSize(), 32);
  for (int i = m.size(); i < m.paddedSize(); ++i) {
    EXPECT_EQ(m.weight()[i], 0.0f);
    EXPECT_EQ(m.sigma2()[i], 1.0f);
    EXPECT_EQ(m.probability()[i], 0.0f);
  }
  std::vector<hotrack::IsotropicGaussian> gaussians;
  m.toGaussians(&gaussians);
  ASSERT_EQ(gaussians.size(), 22u);
  EXPECT_NEAR(gaussians[3].mean.z(), m.z()[3], 1e-4);
  EXPECT_NEAR(gaussians[3].sigma, m.sigma()[3], 1e-6);
  EXPECT_EQ(gaussians[3].weight, 1.0);
}

TEST(Quadtree, BadArgumentsNameWhatIsWrong) {
  const Depth d(8, 8, 500.0f);
  DataMixture m;
  auto message = [&](const DepthMmView& depth, const CameraIntrinsics& cam,
                     const QuadtreeOptions& options, const hotrack::PartHistogramView* hist) {
    const hotrack::Status s = hotrack::buildDataMixture(depth, {0, 0, 8, 8}, cam, options, hist,
                                                        hotrack::kDataLabelHand, &m);
    EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument);
    EXPECT_TRUE(m.empty());
    return s.message();
  };
  EXPECT_NE(message(d.view(), camera(8, 6, 3.5), {}, nullptr).find("8x8 but the camera is 8x6"),
            std::string::npos);
  EXPECT_NE(message(DepthMmView{}, camera(8, 8, 3.5), {}, nullptr).find("empty"),
            std::string::npos);
  std::vector<float> hist(6 * 8 * 9, 0.0f);
  const hotrack::PartHistogramView small{hist.data(), 6, 8};
  EXPECT_NE(message(d.view(), camera(8, 8, 3.5), {}, &small).find("6x8"), std::string::npos);
  QuadtreeOptions nan;
  nan.cluster_threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(d.view(), camera(8, 8, 3.5), nan, nullptr).find("quadtree.cluster_threshold"),
            std::string::npos);
}

TEST(QuadtreeOptions, ValidateNamesTheField) {
  struct Case {
    QuadtreeOptions options;
    const char* field;
  };
  std::vector<Case> cases(5);
  cases[0].options.cluster_threshold = -1;
  cases[0].field = "quadtree.cluster_threshold = -1";
  cases[1].options.cluster_threshold = std::numeric_limits<double>::infinity();
  cases[1].field = "quadtree.cluster_threshold = inf";
  cases[2].options.max_depth = 5;
  cases[2].field = "quadtree.max_depth = 5";
  cases[3].options.min_valid_fraction = 0;
  cases[3].field = "quadtree.min_valid_fraction = 0";
  cases[4].options.min_valid_fraction = std::numeric_limits<double>::quiet_NaN();
  cases[4].field = "quadtree.min_valid_fraction = nan";
  EXPECT_TRUE(QuadtreeOptions{}.validate().ok());
  for (const Case& c : cases) {
    const hotrack::Status s = c.options.validate();
    EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s.message();
  }
}

}  // namespace

// A frame of depth noise (no two neighbours within the cluster threshold) makes one leaf a
// pixel; max_leaves thins it to evenly spaced leaves of the full mixture, which bounds the
// per-frame cost of everything downstream (issue 21 defect 6).
TEST(Quadtree, MaxLeavesThinsANoisyFrameEvenly) {
  Depth d(320, 240, 0.0f);
  std::uint32_t state = 12345;
  for (float& v : d.mm) {
    state = state * 1664525u + 1013904223u;
    v = 150.0f + float(state >> 8) / float(1u << 24) * 850.0f;
  }
  const CameraIntrinsics cam = camera(320, 240, 160);
  QuadtreeOptions all;
  all.max_leaves = 1000000;
  const DataMixture full = build(d, cam, all);
  ASSERT_GT(full.size(), 20000);
  const DataMixture thinned = build(d, cam);
  ASSERT_EQ(thinned.size(), QuadtreeOptions().max_leaves);
  EXPECT_EQ(thinned.paddedSize() % DataMixture::kPadding, 0);
  EXPECT_EQ(thinned.weight()[thinned.size()], 0.0f);  // the padding after the kept leaves
  // Each kept leaf is one of the full mixture's, in order; together they cover the image.
  double mean_full = 0, mean_kept = 0;
  for (int i = 0; i < full.size(); ++i) mean_full += full.u()[i];
  int j = 0;
  for (int i = 0; i < thinned.size(); ++i) {
    while (j < full.size() && !(full.u()[j] == thinned.u()[i] && full.v()[j] == thinned.v()[i])) ++j;
    ASSERT_LT(j, full.size()) << "kept leaf " << i << " is not a leaf of the full mixture";
    EXPECT_EQ(full.z()[j], thinned.z()[i]);
    mean_kept += thinned.u()[i];
  }
  EXPECT_NEAR(mean_kept / thinned.size(), mean_full / full.size(), 2.0);
  // A hand-sized mixture is untouched.
  Depth flat(320, 240, 0.0f);
  for (int y = 80; y < 160; ++y)
    for (int x = 120; x < 200; ++x) flat.at(x, y) = 500.0f;
  EXPECT_EQ(build(flat, cam).size(), build(flat, cam, all).size());
  QuadtreeOptions bad;
  bad.max_leaves = 15;
  EXPECT_NE(bad.validate().message().find("quadtree.max_leaves"), std::string::npos);
}
