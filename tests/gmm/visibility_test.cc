// The visibility factors f_i (§5) and occlusion weights f̂_i (§7, Eq. 11) of VisibilityMap.
//
// Camera: 64×64, fx = fy = 100, principal point (31.5, 31.5), so a Gaussian on the optical axis
// projects to the corner shared by pixels 31 and 32 and its disc is symmetric. A Gaussian of σ
// at depth z has a disc of radius 100·σ/z px.
#include <gtest/gtest.h>
#include <hotrack/visibility.h>

#include <limits>
#include <string>
#include <vector>

namespace {

using hotrack::IsotropicGaussian;
using hotrack::VisibilityMap;
using hotrack::VisibilityOptions;

hotrack::CameraIntrinsics camera() {
  hotrack::CameraIntrinsics cam;
  cam.width = cam.height = 64;
  cam.fx = cam.fy = 100;
  cam.cx = cam.cy = 31.5;
  return cam;
}

IsotropicGaussian gaussian(double x, double y, double z, double sigma) {
  IsotropicGaussian g;
  g.mean = Eigen::Vector3d(x, y, z);
  g.sigma = sigma;
  return g;
}

VisibilityMap compute(const std::vector<IsotropicGaussian>& hand,
                      const std::vector<IsotropicGaussian>& object,
                      const VisibilityOptions& options = {}) {
  VisibilityMap map;
  const hotrack::Status s = map.compute(camera(), hand.data(), int(hand.size()), object.data(),
                                        int(object.size()), options);
  EXPECT_TRUE(s.ok()) << s.toString();
  return map;
}

TEST(Visibility, LoneGaussianIsFullyVisible) {
  // σ = 50 at 500 mm: a disc of radius 10 px, all inside the image.
  const VisibilityMap map = compute({gaussian(0, 0, 500, 50)}, {});
  ASSERT_EQ(map.visibility().size(), 1u);
  EXPECT_EQ(map.handVisibility(0), 1.0f);
  EXPECT_EQ(map.occlusionWeights()[0], 1.0f);
  // Its disc is in the map: the centre pixel and one 9 px away, not one 11 px away.
  EXPECT_EQ(map.map()[31 * 64 + 31], 0);
  EXPECT_EQ(map.map()[31 * 64 + 40], 0);
  EXPECT_EQ(map.map()[31 * 64 + 43], -1);
}

TEST(Visibility, GaussianBehindALargerOneIsHidden) {
  // Object ball: σ = 60 at 400 mm (radius 15 px); a fingertip σ = 10 at 600 mm (radius 1.7 px)
  // right behind it.
  const VisibilityMap map = compute({gaussian(0, 0, 600, 10)}, {gaussian(0, 0, 400, 60)});
  EXPECT_NEAR(map.handVisibility(0), 0.0f, 1e-6);
  EXPECT_EQ(map.objectVisibility(0), 1.0f);
  EXPECT_NEAR(map.occlusionWeights()[0], 0.0f, 1e-6);  // hidden by the object: f̂ = 0 too
  // In front of it instead, the fingertip is seen and the ball only loses the fingertip's disc.
  const VisibilityMap front = compute({gaussian(0, 0, 300, 10)}, {gaussian(0, 0, 400, 60)});
  EXPECT_EQ(front.handVisibility(0), 1.0f);
  EXPECT_GT(front.objectVisibility(0), 0.95f);
  EXPECT_LT(front.objectVisibility(0), 1.0f);
}

TEST(Visibility, HalfCoveredIsAboutHalfVisible) {
  // Target: σ = 60 at 600 mm, radius 10 px, centred at u = 31.5. Occluder: a huge disc (σ = 300
  // at 300 mm, radius 100 px) whose right edge passes through u = 31.5 on the centre row
  // (centre 100 px to the left: x = −100·300/100 = −300 mm). The edge bows a little, so slightly
  // more than half of the target stays visible.
  const VisibilityMap map = compute({gaussian(0, 0, 600, 60), gaussian(-300, 0, 300, 300)}, {});
  EXPECT_NEAR(map.handVisibility(0), 0.5f, 0.05f);
  EXPECT_GE(map.handVisibility(0), 0.5f);
  // Hand occluding hand: E_o's f̂ ignores it (default: object occluders only)…
  EXPECT_EQ(map.occlusionWeights()[0], 1.0f);
  // …unless asked to count every occluder, when f̂ = f.
  VisibilityOptions all;
  all.prior_occluders = hotrack::OcclusionPriorOccluders::kAll;
  const VisibilityMap same =
      compute({gaussian(0, 0, 600, 60), gaussian(-300, 0, 300, 300)}, {}, all);
  EXPECT_EQ(same.occlusionWeights()[0], same.handVisibility(0));
  // The same occluder as an object Gaussian does lower f̂.
  const VisibilityMap by_object = compute({gaussian(0, 0, 600, 60)}, {gaussian(-300, 0, 300, 300)});
  EXPECT_NEAR(by_object.occlusionWeights()[0], map.handVisibility(0), 1e-6);
}

TEST(Visibility, DiscPartlyOutsideTheImageCountsTheOutsideAsHidden) {
  // Centred on the left image edge (u = −0.5 ⇔ x = −32·500/100 = −160 mm), radius 10 px: every
  // row of pixel centres is symmetric about u = −0.5, so exactly half of them have u >= 0.
  const VisibilityMap map = compute({gaussian(-160, 0, 500, 50)}, {});
  EXPECT_FLOAT_EQ(map.handVisibility(0), 0.5f);
  EXPECT_NEAR(map.occlusionWeights()[0], map.handVisibility(0), 1e-6);
  // Out of view or behind the camera: 0.
  const VisibilityMap away =
      compute({gaussian(5000, 0, 500, 50), gaussian(0, 0, -200, 50), gaussian(0, 0, 0.5, 50)}, {});
  for (int i = 0; i < 3; ++i) EXPECT_EQ(away.handVisibility(i), 0.0f) << i;
}

TEST(Visibility, EqualDepthGoesToTheLowerIndex) {
  const VisibilityMap map = compute({gaussian(0, 0, 500, 50), gaussian(0, 0, 500, 50)}, {});
  EXPECT_EQ(map.handVisibility(0), 1.0f);
  EXPECT_EQ(map.handVisibility(1), 0.0f);
}

TEST(Visibility, SubPixelDiscIsItsNearestPixel) {
  // σ = 1 at 1000 mm: radius 0.1 px around (31.5, 31.5), which holds no pixel centre: the disc
  // is one pixel, seen.
  const VisibilityMap map = compute({gaussian(0, 0, 1000, 1)}, {});
  EXPECT_EQ(map.handVisibility(0), 1.0f);
}

TEST(Visibility, HugeDiscNearTheCamera) {
  // σ = 50 at 2 mm: radius 2500 px, far larger than the image; only a sliver is in view.
  const VisibilityMap map = compute({gaussian(0, 0, 2, 50)}, {});
  EXPECT_GT(map.handVisibility(0), 0.0f);
  EXPECT_LT(map.handVisibility(0), 0.001f);
}

TEST(Visibility, ReducedResolutionGivesTheSameFactors) {
  VisibilityOptions half;
  half.resolution_scale = 0.5;
  const std::vector<IsotropicGaussian> hand = {gaussian(0, 0, 600, 60),
                                               gaussian(-300, 0, 300, 300)};
  const VisibilityMap map = compute(hand, {}, half);
  EXPECT_EQ(map.mapWidth(), 32);
  EXPECT_EQ(map.mapHeight(), 32);
  EXPECT_NEAR(map.handVisibility(0), 0.5f, 0.1f);
  const VisibilityMap lone = compute({gaussian(0, 0, 500, 50)}, {}, half);
  EXPECT_EQ(lone.handVisibility(0), 1.0f);
}

TEST(Visibility, ReuseForgetsTheLastCall) {
  VisibilityMap map;
  const std::vector<IsotropicGaussian> big = {gaussian(0, 0, 200, 100)};
  const std::vector<IsotropicGaussian> small = {gaussian(0, 0, 600, 30)};
  ASSERT_TRUE(map.compute(camera(), big.data(), 1, nullptr, 0).ok());
  ASSERT_TRUE(map.compute(camera(), small.data(), 1, nullptr, 0).ok());
  EXPECT_EQ(map.handVisibility(0), 1.0f);
  EXPECT_EQ(map.map()[0], -1);  // the big disc of the first call covered the corner
  ASSERT_TRUE(map.compute(camera(), nullptr, 0, nullptr, 0).ok());
  EXPECT_TRUE(map.visibility().empty());
}

TEST(Visibility, BadInputNamesWhatIsWrong) {
  VisibilityMap map;
  auto message = [&](const std::vector<IsotropicGaussian>& hand,
                     const std::vector<IsotropicGaussian>& object,
                     const VisibilityOptions& options) {
    const hotrack::Status s = map.compute(camera(), hand.data(), int(hand.size()), object.data(),
                                          int(object.size()), options);
    EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument);
    EXPECT_TRUE(map.visibility().empty());
    return s.message();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message({gaussian(0, 0, 500, 10), gaussian(0, 0, 500, nan)}, {}, {})
                .find("hand[1].sigma = nan"),
            std::string::npos);
  EXPECT_NE(message({}, {gaussian(0, 0, 500, -2)}, {}).find("object[0].sigma = -2"),
            std::string::npos);
  EXPECT_NE(message({}, {gaussian(nan, 0, 500, 2)}, {}).find("object[0].mean"), std::string::npos);
  VisibilityOptions bad;
  bad.resolution_scale = 0;
  EXPECT_NE(message({}, {}, bad).find("visibility.resolution_scale = 0"), std::string::npos);
  bad.resolution_scale = nan;
  EXPECT_NE(message({}, {}, bad).find("visibility.resolution_scale = nan"), std::string::npos);
  EXPECT_FALSE(map.compute(camera(), nullptr, 3, nullptr, 0).ok());
  EXPECT_FALSE(map.compute(camera(), nullptr, -1, nullptr, 0).ok());
  EXPECT_FALSE(map.compute(hotrack::CameraIntrinsics{}, nullptr, 0, nullptr, 0).ok());
}

}  // namespace
