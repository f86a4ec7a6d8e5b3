// The two-layer classifier on hand-made forests whose answers are known: how the layers
// combine, viewpoint selection, mirroring for a left hand, object pixels, and load errors.
#include "hotrack/forest_classifier.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "forest/forest.h"
#include "forest/forest_io.h"
#include "support/test_support.h"

namespace hotrack {
namespace {

using internal::DecisionTree;
using internal::Forest;
using internal::ForestLayer;

// One leaf with distribution `probs`.
DecisionTree constantTree(const std::vector<float>& probs) {
  DecisionTree t;
  t.ux = t.uy = t.vx = t.vy = t.threshold = {0.0f};
  t.child = {-1};
  t.leaf_probs = probs;
  return t;
}

// A stump on D(x + u/d) − d: left leaf `below`, right leaf `above`.
DecisionTree stump(float ux, float threshold, const std::vector<float>& below,
                   const std::vector<float>& above) {
  DecisionTree t;
  t.ux = {ux, 0, 0};
  t.uy = t.vx = t.vy = {0, 0, 0};
  t.threshold = {threshold, 0, 0};
  t.child = {1, -1, -2};
  t.leaf_probs = below;
  t.leaf_probs.insert(t.leaf_probs.end(), above.begin(), above.end());
  return t;
}

Forest forestOf(ForestLayer layer, int viewpoint, DecisionTree tree) {
  Forest f;
  f.layer = layer;
  f.viewpoint = viewpoint;
  f.trees = {std::move(tree)};
  return f;
}

std::vector<float> partOnly(int part /* 1 … 6 */) {
  std::vector<float> p(internal::kPartClasses, 0.0f);
  p[std::size_t(part)] = 1.0f;
  return p;
}

const char* const kFiles[] = {"parts_front.htf", "parts_back.htf", "parts_thumb.htf",
                              "parts_little.htf", "parts_any.htf"};

// hand_arm: always hand (0.8) / arm (0.2); parts_<v>: always part v + 1 (front → palm, back →
// thumb, thumb side → index, little side → middle), parts_any → ring.
void writeForests(const std::string& dir, const DecisionTree& hand_arm) {
  ASSERT_TRUE(
      internal::saveForest(forestOf(ForestLayer::kHandArm, -1, hand_arm), dir + "/hand_arm.htf")
          .ok());
  for (int slot = 0; slot < 5; ++slot) {
    const int viewpoint = slot == 4 ? -1 : slot;
    const int part = slot == 4 ? 5 : slot + 1;
    ASSERT_TRUE(
        internal::saveForest(forestOf(ForestLayer::kParts, viewpoint, constantTree(partOnly(part))),
                             dir + "/" + kFiles[slot])
            .ok());
  }
}

struct Scene {
  static constexpr int kW = 40, kH = 30;
  CameraIntrinsics camera;
  std::vector<std::uint16_t> raw = std::vector<std::uint16_t>(kW * kH, 0);
  std::vector<float> depth = std::vector<float>(kW * kH, 0.0f);
  std::vector<std::uint8_t> mask = std::vector<std::uint8_t>(kW * kH, 0);
  Scene() {
    camera.width = kW;
    camera.height = kH;
    camera.fx = camera.fy = 40;
    camera.cx = kW / 2.0;
    camera.cy = kH / 2.0;
    // A 10 × 10 patch at 500 mm, an object pixel beside it.
    for (int y = 10; y < 20; ++y)
      for (int x = 10; x < 20; ++x) depth[std::size_t(y) * kW + x] = 500, raw[y * kW + x] = 500;
    mask[std::size_t(15) * kW + 25] = 255;
  }
  PartClassifierInput input() const {
    PartClassifierInput in;
    in.frame.depth = DepthImageView{raw.data(), kW, kH, 0};
    in.hand_depth = DepthMmView{depth.data(), kW, kH};
    in.roi = PixelRect{0, 0, kW, kH};
    in.object_mask = mask.data();
    in.camera = camera;
    in.frame_index = 0;
    return in;
  }
};

TEST(ForestClassifier, CombinesLayersAndMarksObjectPixels) {
  hotrack_test::TempDir dir("forest_classifier_combine");
  writeForests(dir.path(), constantTree({0.0f, 0.2f, 0.8f}));
  ForestClassifierOptions options;
  options.model_dir = dir.path();
  auto classifier = ForestClassifier::load(options);
  ASSERT_TRUE(classifier.ok()) << classifier.status().toString();
  Scene scene;
  PartHistograms out;
  (*classifier)->forceViewpoint(HandViewpoint::kBack);
  ASSERT_TRUE((*classifier)->classify(scene.input(), &out).ok());
  const float* b = out.pixel(12, 12);
  EXPECT_FLOAT_EQ(b[int(PartLabel::kArm)], 0.2f);
  EXPECT_FLOAT_EQ(b[int(PartLabel::kThumb)], 0.8f);  // the back forest says thumb
  EXPECT_FLOAT_EQ(b[int(PartLabel::kPalm)], 0.0f);
  EXPECT_FLOAT_EQ(out.pixel(25, 15)[int(PartLabel::kObject)], 1.0f);
  EXPECT_FLOAT_EQ(out.pixel(2, 2)[int(PartLabel::kBackground)], 0.0f);  // not foreground
  EXPECT_EQ((*classifier)->lastViewpoint(), int(HandViewpoint::kBack));
  EXPECT_EQ((*classifier)->lastPixels(), 100);
}

TEST(ForestClassifier, ViewpointFromThePreviousRotationOrAnyWithoutSelection) {
  hotrack_test::TempDir dir("forest_classifier_viewpoint");
  writeForests(dir.path(), constantTree({0.0f, 0.0f, 1.0f}));
  ForestClassifierOptions options;
  options.model_dir = dir.path();
  auto classifier = ForestClassifier::load(options);
  ASSERT_TRUE(classifier.ok()) << classifier.status().toString();
  Scene scene;
  PartClassifierInput in = scene.input();
  PartHistograms out;
  // Identity rotation: the palm's +z points away from a camera in front of it (the hand is at
  // +z), so the back faces the camera; a half turn about y shows the palm.
  in.previous_hand_rotation = Eigen::Matrix3d::Identity();
  ASSERT_TRUE((*classifier)->classify(in, &out).ok());
  EXPECT_EQ((*classifier)->lastViewpoint(), int(HandViewpoint::kBack));
  in.previous_hand_rotation =
      Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ASSERT_TRUE((*classifier)->classify(in, &out).ok());
  EXPECT_EQ((*classifier)->lastViewpoint(), int(HandViewpoint::kFront));
  EXPECT_FLOAT_EQ(out.pixel(12, 12)[int(PartLabel::kPalm)], 1.0f);

  options.viewpoint_selection = false;
  auto any = ForestClassifier::load(options);
  ASSERT_TRUE(any.ok());
  ASSERT_TRUE((*any)->classify(in, &out).ok());
  EXPECT_EQ((*any)->lastViewpoint(), 4);
  EXPECT_FLOAT_EQ(out.pixel(12, 12)[int(PartLabel::kRing)], 1.0f);
}

TEST(ForestClassifier, LeftHandUsesTheMirroredFeatures) {
  // The probe 10 mm to the right (u = +10, 0.8 px at 500 mm → 1 px) leaves the patch at its
  // right column only; mirrored, at its left column only.
  hotrack_test::TempDir dir("forest_classifier_mirror");
  writeForests(dir.path(), stump(12.5f, 1000.0f, {0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f}));
  Scene scene;
  PartHistograms out;
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    ForestClassifierOptions options;
    options.model_dir = dir.path();
    auto classifier = ForestClassifier::load(options, side);
    ASSERT_TRUE(classifier.ok());
    EXPECT_EQ((*classifier)->handSide(), side);
    ASSERT_TRUE((*classifier)->classify(scene.input(), &out).ok());
    const int arm_column = side == HandSide::kRight ? 19 : 10;
    const int hand_column = side == HandSide::kRight ? 10 : 19;
    EXPECT_FLOAT_EQ(out.pixel(arm_column, 12)[int(PartLabel::kArm)], 1.0f);
    EXPECT_FLOAT_EQ(out.pixel(hand_column, 12)[int(PartLabel::kArm)], 0.0f);
  }
}

// Changing the side re-reads the forests mirrored: the result equals a classifier loaded for
// that side; with the files gone it fails, naming the file, and keeps the forests it had.
TEST(ForestClassifier, SetHandSideRereadsMirroredForests) {
  hotrack_test::TempDir dir("forest_classifier_side");
  writeForests(dir.path(), stump(12.5f, 1000.0f, {0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f}));
  Scene scene;
  ForestClassifierOptions options;
  options.model_dir = dir.path();
  auto classifier = ForestClassifier::load(options);
  ASSERT_TRUE(classifier.ok());
  auto arm_at = [&](int column) {
    PartHistograms out;
    EXPECT_TRUE((*classifier)->classify(scene.input(), &out).ok());
    return out.pixel(column, 12)[int(PartLabel::kArm)];
  };
  EXPECT_FLOAT_EQ(arm_at(19), 1.0f);
  ASSERT_TRUE((*classifier)->setHandSide(HandSide::kLeft).ok());
  EXPECT_EQ((*classifier)->handSide(), HandSide::kLeft);
  EXPECT_FLOAT_EQ(arm_at(10), 1.0f);
  EXPECT_FLOAT_EQ(arm_at(19), 0.0f);
  std::filesystem::remove(dir.path() + "/parts_back.htf");
  const Status gone = (*classifier)->setHandSide(HandSide::kRight);
  EXPECT_FALSE(gone.ok());
  EXPECT_NE(gone.message().find("parts_back.htf"), std::string::npos) << gone.message();
  EXPECT_EQ((*classifier)->handSide(), HandSide::kLeft);
  EXPECT_FLOAT_EQ(arm_at(10), 1.0f);
}

// Forearm-frame part forests (forest_frame.h) turn their offsets by the forearm's direction;
// without an arm in view it comes from the foreground on the image's border, else from the
// previous pose's hand axis. Here every part forest probes 37.5 mm "up" in its frame (3 px at
// 500 mm): palm while the probe stays on the foreground, thumb once it leaves it. Layer one
// says hand everywhere (no arm). A vertical bar of hand, x 17…22; at its bottom row (y 19) the
// probe "up" stays on the bar in the image's axes and leaves it when up is turned to point down.
TEST(ForestClassifier, TheForearmFrameFallsBackToTheBorderThenThePreviousPose) {
  hotrack_test::TempDir dir("forest_classifier_frame");
  ASSERT_TRUE(
      internal::saveForest(forestOf(ForestLayer::kHandArm, -1, constantTree({0.0f, 0.0f, 1.0f})),
                           dir.path() + "/hand_arm.htf")
          .ok());
  DecisionTree up;
  up.ux = {0, 0, 0}, up.uy = {-37.5f, 0, 0}, up.vx = {0, 0, 0}, up.vy = {0, 0, 0};
  up.threshold = {1000.0f, 0, 0};
  up.child = {1, -1, -2};
  up.leaf_probs = partOnly(1);  // palm: the probe read the bar
  const std::vector<float> thumb = partOnly(2);
  up.leaf_probs.insert(up.leaf_probs.end(), thumb.begin(), thumb.end());
  for (int slot = 0; slot < 5; ++slot) {
    Forest f = forestOf(ForestLayer::kParts, slot == 4 ? -1 : slot, up);
    f.forearm_frame = true;
    ASSERT_TRUE(internal::saveForest(f, dir.path() + "/" + kFiles[slot]).ok());
  }
  ForestClassifierOptions options;
  options.model_dir = dir.path();
  auto partAtTheBottom = [&](int top, std::optional<Eigen::Matrix3d> previous) {
    auto classifier = ForestClassifier::load(options);
    EXPECT_TRUE(classifier.ok());
    Scene scene;
    std::fill(scene.depth.begin(), scene.depth.end(), 0.0f);
    std::fill(scene.raw.begin(), scene.raw.end(), 0);
    std::fill(scene.mask.begin(), scene.mask.end(), 0);
    for (int y = top; y < 20; ++y)
      for (int x = 17; x < 23; ++x) scene.depth[std::size_t(y) * Scene::kW + x] = 500;
    PartClassifierInput in = scene.input();
    in.previous_hand_rotation = previous;
    (*classifier)->forceViewpoint(HandViewpoint::kFront);
    PartHistograms out;
    EXPECT_TRUE((*classifier)->classify(in, &out).ok());
    const float* b = out.pixel(19, 19);
    return b[int(PartLabel::kThumb)] > b[int(PartLabel::kPalm)] ? PartLabel::kThumb
                                                                : PartLabel::kPalm;
  };
  // Not on the border, no previous pose: the image's axes (up is up), the probe stays on.
  EXPECT_EQ(partAtTheBottom(5, std::nullopt), PartLabel::kPalm);
  // The bar enters from the top border: the forearm comes from there, up points down.
  EXPECT_EQ(partAtTheBottom(0, std::nullopt), PartLabel::kThumb);
  // The previous pose's hand axis (its y, wrist to fingers): identity points down the image.
  EXPECT_EQ(partAtTheBottom(5, Eigen::Matrix3d::Identity()), PartLabel::kThumb);
  EXPECT_EQ(partAtTheBottom(
                5, Eigen::Matrix3d(Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitZ()))),
            PartLabel::kPalm);
}

TEST(ForestClassifier, LoadErrorsNameTheFile) {
  hotrack_test::TempDir dir("forest_classifier_errors");
  ForestClassifierOptions options;
  options.model_dir = dir.path() + "/nowhere";
  auto missing_dir = ForestClassifier::load(options);
  ASSERT_FALSE(missing_dir.ok());
  EXPECT_NE(missing_dir.status().message().find("nowhere"), std::string::npos);

  writeForests(dir.path(), constantTree({0.0f, 0.0f, 1.0f}));
  options.model_dir = dir.path();
  std::filesystem::remove(dir.path() + "/parts_thumb.htf");
  auto missing = ForestClassifier::load(options);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("parts_thumb.htf"), std::string::npos);

  // A part forest where the hand-arm forest belongs.
  std::filesystem::copy_file(dir.path() + "/parts_front.htf", dir.path() + "/parts_thumb.htf");
  std::filesystem::copy_file(dir.path() + "/parts_front.htf", dir.path() + "/hand_arm.htf",
                             std::filesystem::copy_options::overwrite_existing);
  auto wrong = ForestClassifier::load(options);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("hand_arm.htf"), std::string::npos);

  { std::ofstream(dir.path() + "/hand_arm.htf") << "not a forest"; }
  auto corrupt = ForestClassifier::load(options);
  ASSERT_FALSE(corrupt.ok());
  EXPECT_NE(corrupt.status().message().find("hand_arm.htf"), std::string::npos);

  options.threads = 3;
  auto bad = ForestClassifier::load(options);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("forest.threads"), std::string::npos);

  options.threads = 2;
  auto bad_side = ForestClassifier::load(options, static_cast<HandSide>(7));
  ASSERT_FALSE(bad_side.ok());
  EXPECT_NE(bad_side.status().message().find("hand side"), std::string::npos)
      << bad_side.status().message();
}

TEST(ForestClassifier, BadInputGivesAnErrorAndStaysUsable) {
  hotrack_test::TempDir dir("forest_classifier_input");
  writeForests(dir.path(), constantTree({0.0f, 0.0f, 1.0f}));
  ForestClassifierOptions options;
  options.model_dir = dir.path();
  auto classifier = ForestClassifier::load(options);
  ASSERT_TRUE(classifier.ok());
  Scene scene;
  PartHistograms out;
  PartClassifierInput in = scene.input();
  in.hand_depth.data = nullptr;
  EXPECT_FALSE((*classifier)->classify(in, &out).ok());
  EXPECT_FALSE((*classifier)->classify(scene.input(), nullptr).ok());
  EXPECT_TRUE((*classifier)->classify(scene.input(), &out).ok());
}

// HandLikelihood: layer one's P(hand) of the pixels asked for; bad input is an error that
// names it and changes nothing.
TEST(ForestClassifier, HandProbabilityIsLayerOnesHandAndChecksItsInput) {
  hotrack_test::TempDir dir("forest_classifier_likelihood");
  writeForests(dir.path(), constantTree({0.1f, 0.3f, 0.6f}));
  ForestClassifierOptions options;
  options.model_dir = dir.path();
  auto classifier = ForestClassifier::load(options);
  ASSERT_TRUE(classifier.ok()) << classifier.status().toString();
  Scene scene;
  HandLikelihood& likelihood = **classifier;
  const int xs[2] = {12, 15}, ys[2] = {12, 18};
  float p[2] = {-1, -1};
  ASSERT_TRUE(likelihood.handProbability(scene.depth.data(), scene.camera, xs, ys, 2, p).ok());
  EXPECT_FLOAT_EQ(p[0], 0.6f);
  EXPECT_FLOAT_EQ(p[1], 0.6f);
  EXPECT_TRUE(likelihood.handProbability(scene.depth.data(), scene.camera, xs, ys, 0, p).ok());
  const int outside[1] = {Scene::kW};
  Status s = likelihood.handProbability(scene.depth.data(), scene.camera, outside, ys, 1, p);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("outside"), std::string::npos) << s.toString();
  s = likelihood.handProbability(nullptr, scene.camera, xs, ys, 2, p);
  EXPECT_NE(s.message().find("null"), std::string::npos) << s.toString();
  s = likelihood.handProbability(scene.depth.data(), scene.camera, xs, ys, -1, p);
  EXPECT_NE(s.message().find("negative"), std::string::npos) << s.toString();
  CameraIntrinsics bad = scene.camera;
  bad.fx = -1;
  EXPECT_FALSE(likelihood.handProbability(scene.depth.data(), bad, xs, ys, 2, p).ok());
  // Still usable.
  EXPECT_TRUE(likelihood.handProbability(scene.depth.data(), scene.camera, xs, ys, 2, p).ok());
}

}  // namespace
}  // namespace hotrack
