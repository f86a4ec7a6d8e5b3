// forest.h — the per-pixel random forests of §3 (Sridhar et al., ECCV 2016), after Shotton et
// al. 2011 (the paper's [26]): the trees, the depth-difference feature, and the scalar
// traversal that every faster path (forest_inference.h) must agree with.
//
// Feature. For pixel x = (px, py) with depth d (mm) and a split's offsets u, v (world mm,
// camera-independent: the forest trained at one focal length works at another),
//   f(x) = D(x + round(fx·u/d)) − D(x + round(fy·v/d))      (per axis, see probeIndex)
// where D reads the foreground depth (hand_depth in mm): a pixel outside the image, with no
// reading (0), or not in the foreground reads kBackgroundMm. A unary feature has v = (0, 0), so
// that its second probe reads the pixel itself: f = D(x + u/d) − d.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace hotrack::internal {

/// What a probe outside the foreground reads: far behind anything a sensor sees, so that
/// "the probe left the hand" is one clean side of every threshold.
inline constexpr float kBackgroundMm = 10000.0f;

/// The two layers of §3.
enum class ForestLayer : std::uint8_t {
  kHandArm = 0,  ///< classes: 0 background, 1 arm, 2 hand
  kParts = 1,    ///< classes: 0 not hand, 1 palm, 2 thumb, 3 index, 4 middle, 5 ring, 6 little
};
inline constexpr int kHandArmClasses = 3;
inline constexpr int kPartClasses = 7;
inline int classCount(ForestLayer layer) {
  return layer == ForestLayer::kHandArm ? kHandArmClasses : kPartClasses;
}

/// Viewpoint of a part forest: 0 front … 3 little side (HandViewpoint), or kAnyViewpoint for a
/// forest trained on all viewpoints (and for the hand–arm forest).
inline constexpr int kAnyViewpoint = -1;

/// One tree, structure of arrays (the SIMD traversal gathers from these). Node 0 is the root.
/// Split node i: its children are child[i] (feature < threshold) and child[i] + 1 (>=).
/// Leaf node i: child[i] = −1 − (its leaf index), and its class distribution is
/// leaf_probs[leaf · classes … + classes), summing to 1.
struct DecisionTree {
  std::vector<float> ux, uy, vx, vy;  // offsets, world mm (0 for a leaf)
  std::vector<float> threshold;       // mm (0 for a leaf)
  std::vector<std::int32_t> child;
  std::vector<float> leaf_probs;

  int nodeCount() const { return static_cast<int>(child.size()); }
  int leafCount() const;
  int depth() const;  ///< the longest root-to-leaf path in edges (0: the root is a leaf)
};

/// How a forest was made, kept in its file so that it can be reproduced.
struct ForestProvenance {
  std::uint64_t seed = 0;
  std::int64_t images = 0;   ///< training images used, all trees together
  std::int64_t samples = 0;  ///< training pixels used, all trees together
  std::string training_set;  ///< e.g. "synth training --count 3000 --seed 7"
};

/// A forest of one layer (and viewpoint): the mean of its trees' leaf distributions.
struct Forest {
  ForestLayer layer = ForestLayer::kHandArm;
  int viewpoint = kAnyViewpoint;
  /// The offsets are in the forearm's frame (forest_frame.h): inference turns them by the
  /// image's forearm direction. False: the camera's image axes.
  bool forearm_frame = false;
  std::vector<DecisionTree> trees;
  ForestProvenance provenance;

  int classes() const { return classCount(layer); }
};

/// The turn from a forest's offset axes to the image's: an offset (u_x, u_y) in mm is probed
/// along (c·u_x − s·u_y, s·u_x + c·u_y) in the image. Identity (c 1, s 0) for a forest in the
/// image's axes; a forest in the forearm's frame gets the frame's turn (forest_frame.h).
struct ProbeFrame {
  float c = 1.0f;
  float s = 0.0f;
  bool identity() const { return c == 1.0f && s == 0.0f; }
};

/// Px per mm of offset at one pixel, the turn folded in: probe x = x + (xx·u_x + xy·u_y),
/// probe y = y + (yx·u_x + yy·u_y). Computed once per pixel, in this order, everywhere.
struct ProbeScales {
  float xx, xy, yx, yy;
};
inline ProbeScales probeScales(float fx, float fy, float d, ProbeFrame frame) {
  const float sx = fx / d, sy = fy / d;
  return {sx * frame.c, -(sx * frame.s), sy * frame.s, sy * frame.c};
}

/// The one rounding both training and inference use: the probe's pixel coordinate along one
/// axis, floor(pixel + (a·u + b·v) + 0.5) in float, products not fused. With the identity
/// frame b is ±0 and this is exactly floor(pixel + a·u + 0.5), the unturned probe.
inline int probeIndex(int pixel, float a, float u, float b, float v) {
  return static_cast<int>(std::floor(static_cast<float>(pixel) + (a * u + b * v) + 0.5f));
}
/// The unturned probe (identity frame): floor(pixel + scale·offset + 0.5), what the 5-argument
/// form gives with b = ±0.
inline int probeIndex(int pixel, float scale, float offset_mm) {
  return static_cast<int>(std::floor(static_cast<float>(pixel) + scale * offset_mm + 0.5f));
}
inline int probeX(int x, const ProbeScales& k, float ux, float uy) {
  return probeIndex(x, k.xx, ux, k.xy, uy);
}
inline int probeY(int y, const ProbeScales& k, float ux, float uy) {
  return probeIndex(y, k.yx, ux, k.yy, uy);
}

/// A view of the foreground depth: width × height floats, mm, 0 = not foreground.
struct ForestDepth {
  const float* mm = nullptr;
  int width = 0;
  int height = 0;
  float fx = 0;  ///< px, the camera's focal lengths
  float fy = 0;
  ProbeFrame frame;  ///< the turn of the offsets (identity unless a forearm-frame forest reads)

  float read(int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return kBackgroundMm;
    const float d = mm[static_cast<std::size_t>(y) * width + x];
    return d > 0 ? d : kBackgroundMm;
  }
};

/// The feature of split node `node` at foreground pixel (x, y) of depth d > 0.
inline float splitFeature(const DecisionTree& tree, int node, const ForestDepth& depth, int x,
                          int y, float d) {
  const ProbeScales k = probeScales(depth.fx, depth.fy, d, depth.frame);
  const auto i = static_cast<std::size_t>(node);
  const float a =
      depth.read(probeX(x, k, tree.ux[i], tree.uy[i]), probeY(y, k, tree.ux[i], tree.uy[i]));
  const float b =
      depth.read(probeX(x, k, tree.vx[i], tree.vy[i]), probeY(y, k, tree.vx[i], tree.vy[i]));
  return a - b;
}

/// The leaf index that pixel (x, y) (a foreground pixel, depth d > 0) reaches in `tree`.
int findLeaf(const DecisionTree& tree, const ForestDepth& depth, int x, int y, float d);

/// The forest's class distribution at pixel (x, y) into probs[0 … classes) (the mean over its
/// trees). Precondition: (x, y) is a foreground pixel. Returns the node visits it took.
int classifyPixel(const Forest& forest, const ForestDepth& depth, int x, int y, float* probs);

/// ok-or-message check of a forest's structure (used by the loader and the trainer's tests):
/// sizes agree, children in range and after their parent (no cycles), leaf distributions finite,
/// >= 0 and summing to 1 within 1e-3, offsets and thresholds finite. Empty string when valid.
std::string checkForest(const Forest& forest);

}  // namespace hotrack::internal
