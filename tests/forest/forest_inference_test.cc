// The fast forest inference (forest/forest_inference.h) against the scalar reference
// (classifyPixel, findLeaf): the same leaf in every tree and bitwise the same probabilities on
// every pixel, on every compiled SIMD target this processor runs (and the scalar one), on
// rendered depth with forests of depth 15–20; probes placed where a fused multiply-add would
// round to another pixel; probes far outside the image, pixels on its border, counts that are
// not a multiple of the lanes, trees that are one leaf, images too large for the SIMD index;
// the two-thread runner; no heap allocation per call in the steady state.
#include "forest/forest_inference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "energy/pair_kernels.h"
#include "support/inference_random_forest.h"
#include "support/allocation_counter.h"

namespace hotrack::internal {
namespace {

// Rendered training images (default camera, 320×240) and their foreground depth.
struct Images {
  std::vector<std::vector<float>> mm;
  std::vector<ForestDepth> depth;
  std::vector<std::vector<std::uint8_t>> labels;
};

const Images& images() {
  static const Images* images = [] {
    auto* out = new Images;
    TrainingSetOptions options;
    options.count = 6;
    options.seed = 11;
    auto generator = TrainingImageGenerator::create(options);
    EXPECT_TRUE(generator.ok()) << generator.status().toString();
    out->mm.resize(6);
    for (int i = 0; i < 6; ++i) {
      TrainingImage image;
      const Status s = generator->generate(i, &image);
      EXPECT_TRUE(s.ok()) << s.toString();
      out->depth.push_back(foregroundDepth(image, options.camera, &out->mm[std::size_t(i)]));
      out->labels.push_back(image.labels);
    }
    return out;
  }();
  return *images;
}

struct Pixels {
  std::vector<std::int32_t> xs, ys;
  int count() const { return static_cast<int>(xs.size()); }
};

Pixels foregroundPixels(const ForestDepth& d) {
  Pixels p;
  for (int y = 0; y < d.height; ++y) {
    for (int x = 0; x < d.width; ++x) {
      if (d.mm[std::size_t(y) * d.width + x] > 0) p.xs.push_back(x), p.ys.push_back(y);
    }
  }
  return p;
}

// A forest grown with random splits on the foreground pixels of images 0–2 (so that images 3–5
// are new to it).
Forest grownForest(ForestLayer layer, int max_depth, std::uint64_t seed) {
  const Images& im = images();
  std::vector<ForestSample> samples;
  std::mt19937 rng(static_cast<unsigned>(seed));
  for (int i = 0; i < 3; ++i) {
    const Pixels p = foregroundPixels(im.depth[std::size_t(i)]);
    for (int k = 0; k < p.count(); ++k) {
      if (rng() % 3 != 0) continue;  // about 2000 of 6000 pixels per image
      const std::size_t at =
          std::size_t(p.ys[std::size_t(k)]) * 320 + std::size_t(p.xs[std::size_t(k)]);
      samples.push_back({i, p.xs[std::size_t(k)], p.ys[std::size_t(k)],
                         layerClass(layer, im.labels[std::size_t(i)][at])});
    }
  }
  RandomForestOptions options;
  options.layer = layer;
  options.max_depth = max_depth;
  options.seed = seed;
  return growRandomForest(std::vector<ForestDepth>(im.depth.begin(), im.depth.begin() + 3), samples,
                          options);
}

// A tree of random shape and random splits, not fitted to any data: offsets up to ±scale mm
// (probes far outside the image when scale is large), thresholds anywhere in ±12000 mm and
// some exactly 0 or ±kBackgroundMm (features there: background − background, pixel − background).
DecisionTree wildTree(std::mt19937& rng, int max_depth, float scale) {
  DecisionTree t;
  std::uniform_real_distribution<float> offset(-scale, scale), threshold(-12000.0f, 12000.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  struct Pending {
    std::size_t node;
    int depth;
  };
  std::vector<Pending> queue{{0, 0}};
  auto add = [&t] {
    for (auto* a : {&t.ux, &t.uy, &t.vx, &t.vy, &t.threshold}) a->push_back(0);
    t.child.push_back(0);
  };
  add();
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const Pending p = queue[q];
    // Split with probability 0.8 (always near the root): about 2^depth·0.8^depth leaves.
    if (p.depth >= max_depth || (p.depth > 2 && unit(rng) > 0.8f) || t.child.size() > 60000) {
      t.child[p.node] = -1 - t.leafCount();
      t.leaf_probs.push_back(unit(rng));
      t.leaf_probs.push_back(1.0f - t.leaf_probs.back());
      t.leaf_probs.push_back(0.0f);
      continue;
    }
    t.ux[p.node] = offset(rng), t.uy[p.node] = offset(rng);
    const bool unary = unit(rng) < 0.3f;
    t.vx[p.node] = unary ? 0.0f : offset(rng), t.vy[p.node] = unary ? 0.0f : offset(rng);
    const float r = unit(rng);
    t.threshold[p.node] = r < 0.1f    ? 0.0f
                          : r < 0.15f ? kBackgroundMm
                          : r < 0.2f  ? -kBackgroundMm
                                      : threshold(rng);
    const std::size_t c = t.child.size();
    t.child[p.node] = static_cast<std::int32_t>(c);
    add();
    add();
    queue.push_back({c, p.depth + 1});
    queue.push_back({c + 1, p.depth + 1});
  }
  return t;
}

Forest wildForest(std::uint64_t seed, float scale) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  Forest f;
  f.layer = ForestLayer::kHandArm;
  for (int i = 0; i < 3; ++i) f.trees.push_back(wildTree(rng, 18, scale));
  return f;
}

ForestEvaluator compile(const Forest& forest) {
  auto e = ForestEvaluator::create(forest);
  EXPECT_TRUE(e.ok()) << e.status().toString();
  return e.ok() ? std::move(*e) : ForestEvaluator();
}

// Checks classify and findLeaves against classifyPixel and findLeaf on `pixels`; returns the
// node visits of the reference.
std::int64_t expectSameAsReference(const Forest& forest, const ForestEvaluator& e,
                                   const ForestDepth& depth, const Pixels& pixels,
                                   const std::string& what) {
  const int n = pixels.count(), classes = forest.classes(), trees = int(forest.trees.size());
  std::vector<float> probs(std::size_t(n) * classes, -1.0f), want(classes);
  std::vector<std::int32_t> leaves(std::size_t(n) * trees, -1);
  const std::int64_t classify_visits =
      e.classify(depth, pixels.xs.data(), pixels.ys.data(), n, probs.data());
  const std::int64_t leaf_visits =
      e.findLeaves(depth, pixels.xs.data(), pixels.ys.data(), n, leaves.data());
  std::int64_t visits = 0;
  int wrong_leaves = 0, wrong_probs = 0;
  for (int i = 0; i < n; ++i) {
    const int x = pixels.xs[std::size_t(i)], y = pixels.ys[std::size_t(i)];
    const float d = depth.mm[std::size_t(y) * depth.width + x];
    visits += classifyPixel(forest, depth, x, y, want.data());
    for (int t = 0; t < trees; ++t) {
      const int leaf = findLeaf(forest.trees[std::size_t(t)], depth, x, y, d);
      if (leaves[std::size_t(i) * trees + t] != leaf && ++wrong_leaves <= 5) {
        ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") tree " << t << ": leaf "
                      << leaves[std::size_t(i) * trees + t] << ", reference " << leaf;
      }
    }
    if (std::memcmp(&probs[std::size_t(i) * classes], want.data(), sizeof(float) * classes) != 0 &&
        ++wrong_probs <= 5) {
      ADD_FAILURE() << what << ": pixel (" << x << ", " << y << "): probabilities differ";
    }
  }
  EXPECT_EQ(classify_visits, visits) << what;
  EXPECT_EQ(leaf_visits, visits) << what;
  EXPECT_EQ(wrong_leaves, 0) << what;
  EXPECT_EQ(wrong_probs, 0) << what;
  return visits;
}

// Runs `check` once per available target (forced), then restores the best one.
template <class F>
void forEachTarget(F check) {
  const std::vector<std::int64_t> targets = availableKernelTargets();
  ASSERT_FALSE(targets.empty());
  for (const std::int64_t target : targets) {
    forceKernelTarget(target);
    const std::string name = kernelTargetName(target);
    EXPECT_EQ(name, activeForestTarget());
    SCOPED_TRACE(name);
    check(name);
  }
  forceKernelTarget(0);
}

TEST(ForestInference, TargetsIncludeScalarAndTheLanesAreTheInt32Width) {
  std::vector<std::string> names;
  for (const std::int64_t t : availableKernelTargets()) names.push_back(kernelTargetName(t));
  EXPECT_TRUE(std::find(names.begin(), names.end(), "SCALAR") != names.end() ||
              std::find(names.begin(), names.end(), "EMU128") != names.end());
  forEachTarget([](const std::string& name) {
    const int lanes = forestLanes();
    int want = 0;
    if (name == "AVX3" || name == "AVX3_DL" || name == "AVX3_ZEN4") want = 16;
    if (name == "AVX2") want = 8;
    if (name == "SSE4" || name == "SSSE3" || name == "EMU128") want = 4;
    if (name == "SCALAR") want = 1;
    if (want != 0) {
      EXPECT_EQ(lanes, want) << name;
    }
  });
}

TEST(ForestInference, SameLeavesAsTheReferenceOnRenderedDepth) {
  const Forest hand_arm = grownForest(ForestLayer::kHandArm, 20, 3);
  const Forest parts = grownForest(ForestLayer::kParts, 16, 4);
  ASSERT_EQ(checkForest(hand_arm), "");
  ASSERT_EQ(checkForest(parts), "");
  EXPECT_GE(hand_arm.trees[0].depth(), 15);
  const ForestEvaluator e_hand_arm = compile(hand_arm), e_parts = compile(parts);
  forEachTarget([&](const std::string& name) {
    for (int image = 3; image < 6; ++image) {
      const ForestDepth& depth = images().depth[std::size_t(image)];
      const Pixels pixels = foregroundPixels(depth);
      ASSERT_GT(pixels.count(), 1000);
      const std::int64_t visits = expectSameAsReference(
          hand_arm, e_hand_arm, depth, pixels, name + " hand-arm image " + std::to_string(image));
      // Paths as long as a trained forest's: about 10 to 20 nodes per tree.
      EXPECT_GT(double(visits) / pixels.count() / 3, 8.0);
      expectSameAsReference(parts, e_parts, depth, pixels,
                            name + " parts image " + std::to_string(image));
    }
  });
}

// A forearm-frame forest reads its offsets turned by the frame (forest_frame.h): the turned
// traversal agrees with the reference at any turn, including ones near the identity.
TEST(ForestInference, SameLeavesAsTheReferenceInATurnedFrame) {
  const Forest parts = grownForest(ForestLayer::kParts, 16, 4);
  const ForestEvaluator e = compile(parts);
  forEachTarget([&](const std::string& name) {
    for (const double degrees : {90.0, -33.0, 181.5, 1e-5}) {
      ForestDepth depth = images().depth[4];
      depth.frame.c = static_cast<float>(std::cos(degrees * M_PI / 180.0));
      depth.frame.s = static_cast<float>(std::sin(degrees * M_PI / 180.0));
      ASSERT_FALSE(depth.frame.identity());
      const Pixels pixels = foregroundPixels(depth);
      expectSameAsReference(parts, e, depth, pixels,
                            name + " turned " + std::to_string(degrees) + "°");
    }
  });
}

// A quarter turn of the frame reads what the unturned frame reads at the offsets turned by
// hand: (u_x, u_y) probed along (−u_y, u_x).
TEST(ForestInference, AQuarterTurnIsTheOffsetsTurned) {
  Forest parts = grownForest(ForestLayer::kParts, 12, 6);
  Forest turned = parts;
  for (DecisionTree& tree : turned.trees) {
    for (std::size_t k = 0; k < tree.ux.size(); ++k) {
      const float ux = tree.ux[k], uy = tree.uy[k], vx = tree.vx[k], vy = tree.vy[k];
      tree.ux[k] = -uy, tree.uy[k] = ux, tree.vx[k] = -vy, tree.vy[k] = vx;
    }
  }
  ForestDepth plain = images().depth[5];
  ForestDepth quarter = plain;
  quarter.frame.c = 0.0f, quarter.frame.s = 1.0f;
  const Pixels pixels = foregroundPixels(plain);
  const int n = pixels.count();
  std::vector<float> a(std::size_t(n) * kPartClasses), b(a.size());
  compile(turned).classify(plain, pixels.xs.data(), pixels.ys.data(), n, a.data());
  compile(parts).classify(quarter, pixels.xs.data(), pixels.ys.data(), n, b.data());
  EXPECT_EQ(a, b);
}

// Probes far outside the image, thresholds at the background's values, and every pixel of the
// border made foreground (with holes of depth 0 inside the image).
TEST(ForestInference, SameLeavesWithFarProbesAndOnTheBorder) {
  std::vector<float> mm = images().mm[3];
  ForestDepth depth = images().depth[3];
  depth.mm = mm.data();
  std::mt19937 rng(5);
  for (int x = 0; x < depth.width; ++x) mm[std::size_t(x)] = 400.0f + float(x);
  for (int x = 0; x < depth.width; ++x)
    mm[std::size_t(depth.height - 1) * depth.width + x] = 900.0f;
  for (int y = 0; y < depth.height; ++y) {
    mm[std::size_t(y) * depth.width] = 160.0f;
    mm[std::size_t(y) * depth.width + depth.width - 1] = 999.5f;
  }
  for (int k = 0; k < 2000; ++k) mm[rng() % mm.size()] = 0.0f;  // holes: read as background
  const Pixels pixels = foregroundPixels(depth);
  for (const float scale : {150.0f, 3000.0f, 1e6f}) {
    const Forest forest = wildForest(7 + std::uint64_t(scale), scale);
    ASSERT_EQ(checkForest(forest), "");
    const ForestEvaluator e = compile(forest);
    forEachTarget([&](const std::string& name) {
      expectSameAsReference(forest, e, depth, pixels,
                            name + " offsets ±" + std::to_string(scale) + " mm");
    });
  }
}

// The probes' rounding decides the leaf only where pixel + scale·u + 0.5 falls within an ulp
// of an integer: about 3 probes in a million, too rarely for the rendered images to show a fused
// multiply-add or another rounding slip. Here each of 256 one-split trees has an offset chosen
// so that, at one pixel, an FMA would round its probe to the neighbouring pixel, and the depth
// image is random, so that the neighbour reads another depth and flips the split about half of
// the time.
TEST(ForestInference, RoundsProbesExactlyAsProbeIndex) {
  const int w = 320, h = 240;
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> mm_value(300, 900), px(0, w - 1), py(0, h - 1);
  std::uniform_int_distribution<int> shift(-60, 60);
  std::vector<float> mm(std::size_t(w) * h);
  for (float& v : mm) v = static_cast<float>(mm_value(rng));
  ForestDepth depth;
  depth.mm = mm.data(), depth.width = w, depth.height = h;
  depth.fx = 224.502f, depth.fy = 230.494f;
  Forest forest;
  Pixels pixels;
  int sensitive = 0;
  for (int t = 0; t < ForestEvaluator::kMaxTrees; ++t) {
    const int x = px(rng), y = py(rng);
    const bool along_x = t % 2 == 0;
    const int pixel = along_x ? x : y;
    const float scale = (along_x ? depth.fx : depth.fy) / mm[std::size_t(y) * w + x];
    // An offset putting the probe on a rounding boundary, then a float within a few ulps of it
    // at which an FMA rounds differently (trying other boundaries until one has such a float).
    float u = 0.0f;
    bool found = false;
    for (int attempt = 0; attempt < 100 && !found; ++attempt) {
      const int boundary = pixel + shift(rng);
      const float u0 = static_cast<float>((boundary - 0.5 - pixel) / double(scale));
      std::int32_t bits;
      std::memcpy(&bits, &u0, sizeof bits);
      for (std::int32_t delta = -8; delta <= 8 && !found; ++delta) {
        const std::int32_t b = bits + delta;
        std::memcpy(&u, &b, sizeof u);
        const float fused = std::floor(std::fma(scale, u, float(pixel)) + 0.5f);
        found = probeIndex(pixel, scale, u) != static_cast<int>(fused);
      }
    }
    sensitive += found ? 1 : 0;
    DecisionTree tree;
    tree.ux = {along_x ? u : 0.0f, 0, 0}, tree.uy = {along_x ? 0.0f : u, 0, 0};
    tree.vx = {0, 0, 0}, tree.vy = {0, 0, 0}, tree.threshold = {0, 0, 0};
    tree.child = {1, -1, -2};
    tree.leaf_probs = {1, 0, 0, 0, 1, 0};
    forest.trees.push_back(tree);
    pixels.xs.push_back(x), pixels.ys.push_back(y);
  }
  EXPECT_GT(sensitive, 200);
  ASSERT_EQ(checkForest(forest), "");
  const ForestEvaluator e = compile(forest);
  forEachTarget(
      [&](const std::string& name) { expectSameAsReference(forest, e, depth, pixels, name); });
}

TEST(ForestInference, CountsThatAreNotAMultipleOfTheLanesAndCountZero) {
  const Forest forest = grownForest(ForestLayer::kHandArm, 18, 8);
  const ForestEvaluator e = compile(forest);
  const ForestDepth& depth = images().depth[4];
  const Pixels all = foregroundPixels(depth);
  forEachTarget([&](const std::string& name) {
    for (const int n : {1, 2, 3, 5, 7, 8, 9, 15, 16, 17, 31, 33, 682, 683, 1365, 2049}) {
      Pixels p;
      // Every 7th pixel, so that neighbouring lanes hold distant pixels.
      for (int k = 0; k < n; ++k) {
        const std::size_t at = std::size_t(k) * 7 % all.xs.size();
        p.xs.push_back(all.xs[at]), p.ys.push_back(all.ys[at]);
      }
      expectSameAsReference(forest, e, depth, p, name + " count " + std::to_string(n));
    }
    float untouched = 42.0f;
    std::int32_t leaf = 42;
    e.classify(depth, all.xs.data(), all.ys.data(), 0, &untouched);
    e.findLeaves(depth, all.xs.data(), all.ys.data(), 0, &leaf);
    e.classify(depth, nullptr, nullptr, 0, nullptr);
    EXPECT_EQ(untouched, 42.0f);
    EXPECT_EQ(leaf, 42);
  });
}

TEST(ForestInference, TreesWhoseRootIsALeaf) {
  Forest forest = grownForest(ForestLayer::kHandArm, 15, 9);
  DecisionTree stump;
  stump.ux = stump.uy = stump.vx = stump.vy = stump.threshold = {0.0f};
  stump.child = {-1};
  stump.leaf_probs = {0.25f, 0.25f, 0.5f};
  forest.trees.insert(forest.trees.begin() + 1, stump);
  forest.trees.push_back(stump);
  ASSERT_EQ(checkForest(forest), "");
  const ForestEvaluator e = compile(forest);
  EXPECT_EQ(e.treeCount(), 5);
  const ForestDepth& depth = images().depth[5];
  forEachTarget([&](const std::string& name) {
    expectSameAsReference(forest, e, depth, foregroundPixels(depth), name);
  });
  Forest stumps;
  stumps.trees = {stump, stump};
  const ForestEvaluator s = compile(stumps);
  expectSameAsReference(stumps, s, depth, foregroundPixels(depth), "stumps only");
}

// A broken precondition (pixels outside the image or without depth) must not crash; the
// result is then a valid distribution.
TEST(ForestInference, PixelsOutsideTheForegroundDoNotCrash) {
  const Forest forest = wildForest(21, 500.0f);
  const ForestEvaluator e = compile(forest);
  const ForestDepth& depth = images().depth[3];
  const std::vector<std::int32_t> xs = {-1, 0, 319, 320, 100000, -100000, 5, 0};
  const std::vector<std::int32_t> ys = {0, -1, 239, 240, 7, 3, 100000, 0};
  std::vector<float> probs(xs.size() * 3);
  forEachTarget([&](const std::string&) {
    e.classify(depth, xs.data(), ys.data(), int(xs.size()), probs.data());
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const float sum = probs[3 * i] + probs[3 * i + 1] + probs[3 * i + 2];
      EXPECT_NEAR(sum, 1.0f, 1e-5f);
    }
  });
  ForestDepth none;  // no image at all: every read is background
  none.fx = none.fy = 200.0f;
  e.classify(none, xs.data(), ys.data(), int(xs.size()), probs.data());
  EXPECT_NEAR(probs[0] + probs[1] + probs[2], 1.0f, 1e-5f);
}

// Images of more than 2^23 pixels (beyond the SIMD index's float range) take a scalar walk over
// the same layout: the same leaves.
TEST(ForestInference, SameLeavesOnAnImageTooLargeForTheSimdIndex) {
  const ForestDepth& small = images().depth[3];
  ForestDepth big = small;
  big.width = 4097;
  big.height = 2048;
  std::vector<float> mm(std::size_t(big.width) * big.height, 0.0f);
  for (int y = 0; y < small.height; ++y) {
    for (int x = 0; x < small.width; ++x) {
      mm[std::size_t(y) * big.width + x] = small.mm[std::size_t(y) * small.width + x];
      // A second copy against the right border.
      mm[std::size_t(y + 1000) * big.width + big.width - small.width + x] =
          small.mm[std::size_t(y) * small.width + x];
    }
  }
  big.mm = mm.data();
  const Forest forest = grownForest(ForestLayer::kHandArm, 16, 14);
  expectSameAsReference(forest, compile(forest), big, foregroundPixels(big), "4097 x 2048");
}

TEST(ForestInference, CreateRejectsAnInvalidForest) {
  Forest empty;
  auto e = ForestEvaluator::create(empty);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("no trees"), std::string::npos);
  Forest bad = wildForest(3, 100.0f);
  bad.trees[1].child[0] = 0;  // its own child
  e = ForestEvaluator::create(bad);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("tree 1"), std::string::npos);
  ForestEvaluator nothing;
  float p = 1.0f;
  const std::int32_t x = 0;
  nothing.classify(images().depth[0], &x, &x, 1, &p);
  EXPECT_EQ(p, 1.0f);
}

TEST(ForestInference, OptionsNameTheField) {
  ForestInferenceOptions o;
  EXPECT_TRUE(o.validate().ok());
  o.threads = 3;
  EXPECT_NE(o.validate().message().find("threads"), std::string::npos);
  EXPECT_FALSE(ForestRunner::create(o).ok());
  o = ForestInferenceOptions();
  o.min_pixels_per_thread = -1;
  EXPECT_NE(o.validate().message().find("min_pixels_per_thread"), std::string::npos);
}

TEST(ForestInference, RunnerGivesTheSameResultsOnOneAndTwoThreads) {
  const Forest forest = grownForest(ForestLayer::kParts, 18, 12);
  const ForestEvaluator e = compile(forest);
  const ForestDepth& depth = images().depth[3];
  const Pixels p = foregroundPixels(depth);
  std::vector<float> want(std::size_t(p.count()) * 7), got(want.size() + 7);
  e.classify(depth, p.xs.data(), p.ys.data(), p.count(), want.data());
  for (const int threads : {1, 2}) {
    ForestInferenceOptions o;
    o.threads = threads;
    o.min_pixels_per_thread = 16;
    auto runner = ForestRunner::create(o);
    ASSERT_TRUE(runner.ok());
    for (const int n : {0, 1, 31, 32, 33, p.count()}) {
      std::fill(got.begin(), got.end(), -1.0f);
      (*runner)->classify(e, depth, p.xs.data(), p.ys.data(), n, got.data());
      EXPECT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * 7 * std::size_t(n)), 0)
          << threads << " threads, " << n << " pixels";
      EXPECT_EQ(got[std::size_t(n) * 7], -1.0f) << "wrote past the end";
    }
  }
}

TEST(ForestInference, NoHeapAllocationPerCallInTheSteadyState) {
  const Forest forest = grownForest(ForestLayer::kHandArm, 18, 13);
  const ForestEvaluator e = compile(forest);
  const ForestDepth& depth = images().depth[4];
  const Pixels p = foregroundPixels(depth);
  std::vector<float> probs(std::size_t(p.count()) * 3);
  std::vector<std::int32_t> leaves(std::size_t(p.count()) * 3);
  auto runner = ForestRunner::create(ForestInferenceOptions());
  ASSERT_TRUE(runner.ok());
  // The first call starts the worker thread.
  (*runner)->classify(e, depth, p.xs.data(), p.ys.data(), p.count(), probs.data());
  const long before = hotrack_test::allocationCount();
  for (int k = 0; k < 20; ++k) {
    e.classify(depth, p.xs.data(), p.ys.data(), p.count(), probs.data());
    e.findLeaves(depth, p.xs.data(), p.ys.data(), p.count(), leaves.data());
    (*runner)->classify(e, depth, p.xs.data(), p.ys.data(), p.count(), probs.data());
    (*runner)->classify(e, depth, p.xs.data(), p.ys.data(), 100, probs.data());  // caller alone
  }
  EXPECT_EQ(hotrack_test::allocationCount() - before, 0);
}

}  // namespace
}  // namespace hotrack::internal
