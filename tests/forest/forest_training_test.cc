// Forest training (forest_training.h): the samples read like the full image, the trained
// forest is valid, learns (well above chance on its pixels, above chance on held-out images),
// does not depend on the thread count, respects its limits, and options name their bad field.
#include "forest/forest_training.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "forest/forest.h"
#include "forest/forest_frame.h"
#include "forest/training_split.h"
#include "hotrack/segmentation.h"
#include "hotrack/synth.h"
#include "support/test_support.h"

using namespace hotrack;
using namespace hotrack::internal;

namespace {

// A 160×120 camera (the default's field of view at half the resolution): four times fewer
// pixels to render and sample.
TrainingSetOptions smallSet() {
  TrainingSetOptions o;
  o.count = 1000;
  o.seed = 11;
  o.camera = defaultSynthCamera();
  o.camera.width = 160;
  o.camera.height = 120;
  o.camera.fx /= 2;
  o.camera.fy /= 2;
  o.camera.cx = 80;
  o.camera.cy = 60;
  return o;
}

SampleOptions sampleOptions() {
  SampleOptions o;
  o.pixels_per_image = 600;
  o.seed = 3;
  return o;
}

ForestTrainingOptions quickTraining() {
  ForestTrainingOptions o;
  o.candidates = 30;
  o.thresholds = 15;
  o.max_depth = 12;
  o.min_samples = 20;
  o.seed = 9;
  return o;
}

// Images 0 … 95 for training, 200 … 215 held out; made once for the whole suite.
const TrainingSamples& trainingSamples() {
  static const TrainingSamples samples = [] {
    auto s = generateTrainingSamples(smallSet(), 0, 96, sampleOptions());
    EXPECT_TRUE(s.ok()) << s.status().toString();
    return s.ok() ? *s : TrainingSamples();
  }();
  return samples;
}

const TrainingSamples& heldOutSamples() {
  static const TrainingSamples samples = [] {
    auto s = generateTrainingSamples(smallSet(), 200, 16, sampleOptions());
    EXPECT_TRUE(s.ok()) << s.status().toString();
    return s.ok() ? *s : TrainingSamples();
  }();
  return samples;
}

// The share of the most frequent class among the samples: the accuracy of a constant guess.
double chance(const TrainingSamples& samples, ForestLayer layer, int viewpoint) {
  std::vector<std::int64_t> counts(std::size_t(classCount(layer)), 0);
  for (const SampleImage& im : samples.images) {
    if (viewpoint != kAnyViewpoint && im.viewpoint != viewpoint) continue;
    for (const SamplePixel& p : im.pixels(layer)) ++counts[p.cls];
  }
  std::int64_t total = 0;
  for (std::int64_t c : counts) total += c;
  return double(*std::max_element(counts.begin(), counts.end())) /
         double(std::max<std::int64_t>(total, 1));
}

bool sameTree(const DecisionTree& a, const DecisionTree& b) {
  return a.ux == b.ux && a.uy == b.uy && a.vx == b.vx && a.vy == b.vy &&
         a.threshold == b.threshold && a.child == b.child && a.leaf_probs == b.leaf_probs;
}

// The foreground of a training image as the tracker's segmentation gives it (hand_depth):
// readings in the depth cut, minus the object's pixels (by label here).
std::vector<float> foregroundMm(const TrainingImage& image) {
  const int w = image.frame.width(), h = image.frame.height();
  SegmentedFrame segmented;
  EXPECT_TRUE(
      segmented.compute(image.frame.view(), DepthRangeOptions(), ObjectSegmentationOptions()).ok());
  std::vector<float> mm(segmented.handDepthMm(), segmented.handDepthMm() + std::size_t(w) * h);
  for (std::size_t p = 0; p < mm.size(); ++p)
    if (image.labels[p] == static_cast<std::uint8_t>(PartLabel::kObject)) mm[p] = 0;
  return mm;
}

}  // namespace

TEST(ForestSamples, TheCropReadsLikeTheFullImage) {
  auto generator = TrainingImageGenerator::create(smallSet());
  ASSERT_TRUE(generator.ok());
  std::mt19937 random(4);
  int images_with_object = 0;
  for (std::int64_t index : {0, 1, 2, 5}) {
    TrainingImage image;
    ASSERT_TRUE(generator->generate(index, &image).ok());
    const int w = image.frame.width(), h = image.frame.height();
    const std::vector<float> full = foregroundMm(image);
    ForestDepth depth{full.data(), w, h, float(smallSet().camera.fx),
                      float(smallSet().camera.fy), {}};
    TrainingSamples set;
    set.fx = depth.fx;
    set.fy = depth.fy;
    set.depth_scale_mm = float(image.frame.depth_scale_mm);
    set.images.push_back(sampleImage(image.frame.depthData(), image.labels.data(), w, h,
                                     image.frame.depth_scale_mm, int(image.viewpoint), index,
                                     sampleOptions()));
    const SampleImage& crop = set.images[0];
    ASSERT_GT(crop.width, 0);
    EXPECT_LE(crop.width * crop.height, w * h);
    for (const std::uint8_t l : image.labels) images_with_object += l == 8 ? 1 : 0;
    // Every pixel, and a margin beyond the image on every side.
    for (int y = -20; y < h + 20; ++y)
      for (int x = -20; x < w + 20; ++x)
        ASSERT_EQ(set.read(crop, x, y), depth.read(x, y)) << "at " << x << ", " << y;
    // Features of random splits at the sampled pixels, against splitFeature on the full image.
    DecisionTree tree;
    std::uniform_real_distribution<float> offset(-150, 150);
    for (int k = 0; k < 200; ++k) {
      tree.ux.push_back(offset(random));
      tree.uy.push_back(offset(random));
      tree.vx.push_back(k % 2 ? 0.0f : offset(random));
      tree.vy.push_back(k % 2 ? 0.0f : offset(random));
    }
    for (const SamplePixel& p : crop.hand_arm) {
      const float d = full[std::size_t(p.y) * w + p.x];
      ASSERT_GT(d, 0) << "a sampled pixel outside the foreground";
      ASSERT_EQ(set.read(crop, p.x, p.y), d);
      for (int k = 0; k < 200; ++k) {
        const float sx = depth.fx / d, sy = depth.fy / d;
        const float a = set.read(crop, probeIndex(p.x, sx, tree.ux[std::size_t(k)]),
                                 probeIndex(p.y, sy, tree.uy[std::size_t(k)]));
        const float b = set.read(crop, probeIndex(p.x, sx, tree.vx[std::size_t(k)]),
                                 probeIndex(p.y, sy, tree.vy[std::size_t(k)]));
        ASSERT_EQ(a - b, splitFeature(tree, k, depth, p.x, p.y, d));
      }
    }
  }
  EXPECT_GT(images_with_object, 0) << "no object pixel in the test images: pick others";
}

TEST(ForestSamples, PixelsAreDrawnAsAskedAndDeterministically) {
  const TrainingSamples& samples = trainingSamples();
  ASSERT_EQ(samples.images.size(), 96u);
  int full = 0;
  for (const SampleImage& im : samples.images) {
    EXPECT_LE(im.hand_arm.size(), 600u);
    EXPECT_LE(im.parts.size(), 600u);
    for (const SamplePixel& p : im.hand_arm) {
      EXPECT_LE(p.cls, 2);
      EXPECT_NE(samples.read(im, p.x, p.y), kBackgroundMm);
    }
    std::size_t non_hand = 0;
    for (const SamplePixel& p : im.parts) {
      EXPECT_LE(p.cls, 6);
      non_hand += p.cls == 0 ? 1 : 0;
    }
    // 10 % of 600 from the non-hand pixels, the rest from the hand's (when it has enough).
    EXPECT_LE(non_hand, 60u);
    if (im.parts.size() == 600u) {
      EXPECT_EQ(non_hand, 60u);
      ++full;
    }
  }
  EXPECT_GT(full, 25);
  auto again = generateTrainingSamples(smallSet(), 0, 3, sampleOptions());
  ASSERT_TRUE(again.ok());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again->images[i].raw, samples.images[i].raw);
    ASSERT_EQ(again->images[i].parts.size(), samples.images[i].parts.size());
    for (std::size_t k = 0; k < samples.images[i].parts.size(); ++k) {
      EXPECT_EQ(again->images[i].parts[k].x, samples.images[i].parts[k].x);
      EXPECT_EQ(again->images[i].parts[k].y, samples.images[i].parts[k].y);
    }
  }
}

TEST(ForestSamples, TheDiskSetGivesTheSameSamples) {
  hotrack_test::TempDir dir("forest_training_set");
  TrainingSetOptions set = smallSet();
  set.count = 4;
  ASSERT_TRUE(writeTrainingSet(dir.path(), set).ok());
  auto from_disk = loadTrainingSamples(dir.path(), sampleOptions());
  ASSERT_TRUE(from_disk.ok()) << from_disk.status().toString();
  const TrainingSamples& generated = trainingSamples();
  ASSERT_EQ(from_disk->images.size(), 4u);
  EXPECT_EQ(from_disk->fx, generated.fx);
  for (std::size_t i = 0; i < 4; ++i) {
    const SampleImage& a = from_disk->images[i];
    const SampleImage& b = generated.images[i];
    EXPECT_EQ(a.viewpoint, b.viewpoint);
    EXPECT_EQ(a.x0, b.x0);
    EXPECT_EQ(a.raw, b.raw);
    ASSERT_EQ(a.hand_arm.size(), b.hand_arm.size());
    for (std::size_t k = 0; k < a.hand_arm.size(); ++k)
      EXPECT_EQ(a.hand_arm[k].cls, b.hand_arm[k].cls);
  }
  auto limited = loadTrainingSamples(dir.path(), sampleOptions(), 2);
  ASSERT_TRUE(limited.ok());
  EXPECT_EQ(limited->images.size(), 2u);
  EXPECT_FALSE(loadTrainingSamples(dir.file("missing"), sampleOptions()).ok());
}

TEST(ForestTraining, LearnsTheHandArmLayer) {
  const TrainingSamples& samples = trainingSamples();
  auto forest = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, quickTraining());
  ASSERT_TRUE(forest.ok()) << forest.status().toString();
  EXPECT_EQ(checkForest(*forest), "");
  EXPECT_EQ(forest->trees.size(), 3u);
  EXPECT_EQ(forest->layer, ForestLayer::kHandArm);
  EXPECT_EQ(forest->viewpoint, kAnyViewpoint);
  EXPECT_EQ(forest->provenance.images, 96);
  const ForestStats stats = forestStats(*forest);
  EXPECT_LE(stats.depth, 12);
  EXPECT_GT(stats.leaves, 30);
  // Each tree saw a third of the images: this is two thirds held out already.
  const double base = chance(samples, ForestLayer::kHandArm, kAnyViewpoint);
  const SampleAccuracy train = evaluateOnSamples(*forest, samples);
  EXPECT_GT(train.accuracy(), base + 0.2) << "chance " << base;
  const SampleAccuracy held = evaluateOnSamples(*forest, heldOutSamples());
  EXPECT_GT(held.accuracy(), chance(heldOutSamples(), ForestLayer::kHandArm, kAnyViewpoint) + 0.05);
  EXPECT_GT(held.pixels, 1000);
}

TEST(ForestTraining, LearnsThePartsOfAllViewpoints) {
  const TrainingSamples& samples = trainingSamples();
  ForestTrainingOptions o = quickTraining();
  o.trees = 2;
  auto forest = trainForest(samples, ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(forest.ok()) << forest.status().toString();
  EXPECT_EQ(checkForest(*forest), "");
  const double base = chance(samples, ForestLayer::kParts, kAnyViewpoint);
  EXPECT_GT(evaluateOnSamples(*forest, samples).accuracy(), base + 0.15) << "chance " << base;
  // 96 images are far too few for the parts to generalise well (~40 %): above a uniform guess.
  EXPECT_GT(evaluateOnSamples(*forest, heldOutSamples()).accuracy(), 2.0 / kPartClasses);
  // One tree on all the images: its own training pixels.
  o.trees = 1;
  auto one = trainForest(samples, ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(one.ok());
  EXPECT_GT(evaluateOnSamples(*one, samples).accuracy(), base + 0.2);
  // A viewpoint's forest learns from that viewpoint's images only.
  o.max_depth = 6;
  auto front = trainForest(samples, ForestLayer::kParts, 0, o);
  ASSERT_TRUE(front.ok()) << front.status().toString();
  std::int64_t front_images = 0;
  for (const SampleImage& im : samples.images) front_images += im.viewpoint == 0 ? 1 : 0;
  EXPECT_EQ(front->provenance.images, front_images);
  EXPECT_EQ(front->viewpoint, 0);
  // max_images: a random share of that size.
  o.max_images = 20;
  auto share = trainForest(samples, ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(share.ok());
  EXPECT_EQ(share->provenance.images, 20);
  EXPECT_EQ(checkForest(*share), "");
}

TEST(ForestTraining, TheSameSeedGivesTheSameForestOnAnyThreadCount) {
  const TrainingSamples& samples = trainingSamples();
  // The roots (19k samples) are big enough to share their candidates between tasks.
  ForestTrainingOptions o = quickTraining();
  o.max_depth = 9;
  o.threads = 1;
  auto one = trainForest(samples, ForestLayer::kParts, kAnyViewpoint, o);
  o.threads = 3;
  auto three = trainForest(samples, ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(one.ok() && three.ok());
  ASSERT_EQ(one->trees.size(), three->trees.size());
  for (std::size_t t = 0; t < one->trees.size(); ++t)
    EXPECT_TRUE(sameTree(one->trees[t], three->trees[t])) << "tree " << t;
  o.seed = 10;
  auto other = trainForest(samples, ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(other.ok());
  EXPECT_FALSE(sameTree(one->trees[0], other->trees[0]));
}

TEST(ForestTraining, RespectsItsLimits) {
  const TrainingSamples& samples = trainingSamples();
  ForestTrainingOptions o = quickTraining();
  o.max_depth = 3;
  auto shallow = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(shallow.ok());
  for (const DecisionTree& t : shallow->trees) {
    EXPECT_LE(t.depth(), 3);
    EXPECT_LE(t.nodeCount(), 15);
  }
  // Nothing gains 10 bits, and no node has a billion samples: a single leaf, the class shares.
  o = quickTraining();
  o.min_gain = 10;
  auto stump = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(stump.ok());
  for (const DecisionTree& t : stump->trees) EXPECT_EQ(t.nodeCount(), 1);
  o = quickTraining();
  o.min_samples = 1000000000;
  auto root = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(root.ok());
  for (const DecisionTree& t : root->trees) EXPECT_EQ(t.nodeCount(), 1);
  EXPECT_EQ(checkForest(*root), "");
  // Larger leaves, fewer nodes.
  o = quickTraining();
  o.max_depth = 9;
  auto fine = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, o);
  o.min_samples = 200;
  auto coarse = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(coarse.ok() && fine.ok());
  EXPECT_LT(forestStats(*coarse).nodes, forestStats(*fine).nodes);
  // A threshold per node: at most `thresholds` distinct values reach the split test, so with
  // one threshold per candidate the forest still trains.
  o = quickTraining();
  o.thresholds = 1;
  o.max_depth = 4;
  auto single = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(single.ok());
  EXPECT_EQ(checkForest(*single), "");
  // Many thresholds (the binary-search binning) learn too.
  o.thresholds = 100;
  auto many = trainForest(samples, ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(many.ok());
  EXPECT_EQ(checkForest(*many), "");
  EXPECT_GT(evaluateOnSamples(*many, samples).accuracy(),
            chance(samples, ForestLayer::kHandArm, kAnyViewpoint) + 0.1);
}

TEST(ForestTraining, BalancedClassesStillGiveValidForests) {
  ForestTrainingOptions o = quickTraining();
  o.balance_classes = true;
  o.trees = 1;
  o.max_depth = 8;
  auto forest = trainForest(trainingSamples(), ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(forest.ok());
  EXPECT_EQ(checkForest(*forest), "");
}

// evaluateOnSamples on image `index` (its samples of the forest's layer) against classifyPixel
// on the full image, in the image's forearm frame when the forest is a forearm-frame forest.
static void expectEvaluationAgrees(const Forest& forest, const TrainingImage& image,
                                   std::int64_t index) {
  const int w = image.frame.width(), h = image.frame.height();
  const std::vector<float> full = foregroundMm(image);
  TrainingSamples one = trainingSamples();
  one.images = {sampleImage(image.frame.depthData(), image.labels.data(), w, h,
                            image.frame.depth_scale_mm, int(image.viewpoint), index,
                            sampleOptions())};
  const SampleImage& sampled = one.images[0];
  ForestDepth depth{full.data(), w, h, trainingSamples().fx, trainingSamples().fy, {}};
  if (forest.forearm_frame) {
    ASSERT_TRUE(sampled.has_forearm);
    depth.frame = sampled.forearm;
    ASSERT_FALSE(depth.frame.identity());
  }
  const int classes = forest.classes();
  std::int64_t correct = 0;
  for (const SamplePixel& p : sampled.pixels(forest.layer)) {
    float probs[kPartClasses];
    classifyPixel(forest, depth, p.x, p.y, probs);
    correct += std::max_element(probs, probs + classes) - probs == p.cls ? 1 : 0;
  }
  const SampleAccuracy accuracy = evaluateOnSamples(forest, one, 2);
  EXPECT_EQ(accuracy.pixels, std::int64_t(sampled.pixels(forest.layer).size()));
  EXPECT_EQ(accuracy.correct, correct);
}

TEST(ForestTraining, EvaluationAgreesWithClassifyPixel) {
  auto generator = TrainingImageGenerator::create(smallSet());
  ASSERT_TRUE(generator.ok());
  TrainingImage image;
  ASSERT_TRUE(generator->generate(3, &image).ok());
  ForestTrainingOptions o = quickTraining();
  o.max_depth = 8;
  auto forest = trainForest(trainingSamples(), ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(forest.ok());
  expectEvaluationAgrees(*forest, image, 3);
}

// The forearm's frame (forest_frame.h): canonical up goes from the arm's centroid to the hand's.
TEST(ForestFrame, CentroidsGiveTheForearmsDirection) {
  auto frameOf = [](double ax, double ay, double hx, double hy, double w) {
    ForearmCentroids c;
    c.addArm(ax, ay, w);
    c.addHand(hx, hy, w);
    return c.frame();
  };
  // Hand above the arm: the identity. Up (0, −1) maps to (s, −c).
  auto up = frameOf(50, 100, 50, 40, 100);
  ASSERT_TRUE(up.has_value());
  EXPECT_FLOAT_EQ(up->c, 1.0f);
  EXPECT_NEAR(up->s, 0.0f, 1e-7);
  // Hand to the right of the arm: up maps to +x.
  auto right = frameOf(10, 50, 90, 50, 100);
  ASSERT_TRUE(right.has_value());
  EXPECT_NEAR(right->c, 0.0f, 1e-7);
  EXPECT_FLOAT_EQ(right->s, 1.0f);
  // Hand below: a half turn.
  auto down = frameOf(50, 10, 50, 90, 100);
  ASSERT_TRUE(down.has_value());
  EXPECT_FLOAT_EQ(down->c, -1.0f);
  // Too little arm or hand, or centroids on top of each other: no frame.
  EXPECT_FALSE(frameOf(50, 100, 50, 40, kMinFrameWeight - 1).has_value());
  EXPECT_FALSE(frameOf(50, 50, 51, 52, 100).has_value());
  ForearmCentroids empty;
  EXPECT_FALSE(empty.frame().has_value());
}

// Training takes each image's frame from its true labels: nearly every image has one, and it
// points along the hand's own axis (wrist to fingers) as projected, up to the wrist's bend.
TEST(ForestFrame, TrainingImagesHaveTheirForearmsFrame) {
  auto generator = TrainingImageGenerator::create(smallSet());
  ASSERT_TRUE(generator.ok());
  int with_frame = 0, images = 0;
  std::vector<double> errors;
  for (std::int64_t i = 0; i < 40; ++i) {
    TrainingImage image;
    ASSERT_TRUE(generator->generate(i, &image).ok());
    const int w = image.frame.width(), h = image.frame.height();
    const SampleImage s = sampleImage(image.frame.depthData(), image.labels.data(), w, h,
                                      image.frame.depth_scale_mm, int(image.viewpoint), i,
                                      sampleOptions());
    ++images;
    if (!s.has_forearm) continue;
    ++with_frame;
    const CameraIntrinsics& cam = smallSet().camera;
    const Eigen::Vector3d wrist = image.hand_pose.translation;
    const Eigen::Vector3d ahead = wrist + 80.0 * image.hand_pose.rotation.col(1);
    const Eigen::Vector2d axis = cam.project(ahead) - cam.project(wrist);
    if (axis.norm() < 10) continue;  // the hand points at the camera: no direction to compare
    const Eigen::Vector2d frame_up(s.forearm.s, -s.forearm.c);
    errors.push_back(std::acos(std::clamp(frame_up.dot(axis.normalized()), -1.0, 1.0)) * 180 /
                     M_PI);
  }
  EXPECT_GE(with_frame, images * 9 / 10);
  ASSERT_GE(errors.size(), 20u);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 30.0) << "median degrees";
  EXPECT_LT(errors[errors.size() * 3 / 4], 60.0) << "upper quartile, degrees";
}

// A forearm-frame part forest: evaluation on samples reads each image's frame as classifyPixel
// does with ForestDepth::frame set to it.
TEST(ForestTraining, AForearmFrameForestEvaluatesInItsImagesFrame) {
  auto generator = TrainingImageGenerator::create(smallSet());
  ASSERT_TRUE(generator.ok());
  TrainingImage image;
  ASSERT_TRUE(generator->generate(5, &image).ok());
  ForestTrainingOptions o = quickTraining();
  o.max_depth = 8;
  ASSERT_TRUE(o.forearm_frame);
  auto forest = trainForest(trainingSamples(), ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(forest.ok());
  EXPECT_TRUE(forest->forearm_frame);
  o.forearm_frame = false;
  auto plain = trainForest(trainingSamples(), ForestLayer::kParts, kAnyViewpoint, o);
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->forearm_frame);
  // The hand–arm forest stays in the image's axes whatever the option.
  o.forearm_frame = true;
  o.max_depth = 3;
  auto hand_arm = trainForest(trainingSamples(), ForestLayer::kHandArm, kAnyViewpoint, o);
  ASSERT_TRUE(hand_arm.ok());
  EXPECT_FALSE(hand_arm->forearm_frame);

  expectEvaluationAgrees(*forest, image, 5);
}

TEST(ForestTraining, ThresholdBinsAreUpperBounds) {
  std::mt19937 random(5);
  std::uniform_real_distribution<float> value(-50, 50);
  for (std::size_t nt : {1u, 7u, 40u, 64u, 65u, 100u, 1000u}) {
    std::size_t pad = 1;
    while (pad < nt + 1) pad *= 2;
    std::vector<float> t(pad, std::numeric_limits<float>::infinity());
    for (std::size_t j = 0; j < nt; ++j) t[j] = std::round(value(random));  // with repeats
    std::sort(t.begin(), t.begin() + std::ptrdiff_t(nt));
    std::vector<float> f(300);
    for (float& v : f) v = std::round(value(random) * 1.2f);  // also on and beyond the ends
    std::vector<std::int32_t> bins(f.size());
    binValues(f.data(), f.size(), t.data(), nt, bins.data());
    for (std::size_t i = 0; i < f.size(); ++i)
      ASSERT_EQ(bins[i],
                std::upper_bound(t.begin(), t.begin() + std::ptrdiff_t(nt), f[i]) - t.begin())
          << nt << " thresholds, f = " << f[i];
  }
}

TEST(ForestTraining, ErrorsNameTheField) {
  auto message = [](const ForestTrainingOptions& o) { return o.validate().message(); };
  EXPECT_TRUE(ForestTrainingOptions().validate().ok());
  ForestTrainingOptions o;
  o.trees = 0;
  EXPECT_NE(message(o).find("trees"), std::string::npos);
  o = ForestTrainingOptions();
  o.candidates = 0;
  EXPECT_NE(message(o).find("candidates"), std::string::npos);
  o = ForestTrainingOptions();
  o.thresholds = 5000;
  EXPECT_NE(message(o).find("thresholds"), std::string::npos);
  o = ForestTrainingOptions();
  o.max_offset_mm = std::nan("");
  EXPECT_NE(message(o).find("max_offset_mm"), std::string::npos);
  o = ForestTrainingOptions();
  o.unary_fraction = 1.5;
  EXPECT_NE(message(o).find("unary_fraction"), std::string::npos);
  o = ForestTrainingOptions();
  o.max_depth = 50;
  EXPECT_NE(message(o).find("max_depth"), std::string::npos);
  o = ForestTrainingOptions();
  o.min_gain = -1;
  EXPECT_NE(message(o).find("min_gain"), std::string::npos);
  o = ForestTrainingOptions();
  o.min_samples = 1;
  EXPECT_NE(message(o).find("min_samples"), std::string::npos);
  o = ForestTrainingOptions();
  o.threads = 0;
  EXPECT_NE(message(o).find("threads"), std::string::npos);
  o = ForestTrainingOptions();
  o.max_images = 2;  // fewer than the 3 trees
  EXPECT_NE(message(o).find("max_images"), std::string::npos);
  EXPECT_EQ(ForestTrainingOptions().depthFor(ForestLayer::kHandArm), 21);
  EXPECT_EQ(ForestTrainingOptions().depthFor(ForestLayer::kParts), 19);

  SampleOptions s;
  EXPECT_TRUE(s.validate().ok());
  s.pixels_per_image = 0;
  EXPECT_NE(s.validate().message().find("pixels_per_image"), std::string::npos);
  s = SampleOptions();
  s.non_hand_fraction = -0.1;
  EXPECT_NE(s.validate().message().find("non_hand_fraction"), std::string::npos);
  s = SampleOptions();
  s.depth.far_mm = 100;
  EXPECT_NE(s.validate().message().find("far_mm"), std::string::npos);

  // Training errors: bad options, too few images for the trees, bad viewpoint.
  o = quickTraining();
  o.trees = 0;
  auto bad = trainForest(trainingSamples(), ForestLayer::kHandArm, kAnyViewpoint, o);
  EXPECT_NE(bad.status().message().find("trees"), std::string::npos);
  TrainingSamples two = trainingSamples();
  two.images.resize(2);
  auto few = trainForest(two, ForestLayer::kHandArm, kAnyViewpoint, quickTraining());
  EXPECT_FALSE(few.ok());
  EXPECT_NE(few.status().message().find("fewer than trees = 3"), std::string::npos);
  EXPECT_FALSE(trainForest(trainingSamples(), ForestLayer::kParts, 4, quickTraining()).ok());
}
