// forest/forest_inference.cc — the compiled forest, its SIMD traversal (compiled once per target
// by Highway's foreach_target, which re-includes this file, and dispatched at run time) and the
// two-thread runner.
//
// Cost model (benchmarks/forest_bench.cc, AVX3 on this project's 2-core AMD EPYC test machine):
// a traversal step of N lanes costs 8 gathers — a node's three 64-bit field pairs for each half
// of the lanes (6 gathers of N/2 elements) and 2 depths (of N elements) — and about 55 other
// vector instructions. The processor gathers about one element per cycle, no faster than
// scalar loads, so the 80 elements of a 16-lane step bound it; the traversal runs at about 2x
// the gathers alone (gather_floor), the rest being the probe arithmetic, the refills (scalar,
// a few nanoseconds per path) and lanes idling at their leaf until a refill.
#include "forest/forest_inference.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <system_error>

#include "core/option_check.h"

// Shared by every target's code and the plain code below; foreach_target re-includes this file,
// hence the guard.
#ifndef HOTRACK_FOREST_INFERENCE_SHARED
#define HOTRACK_FOREST_INFERENCE_SHARED
namespace hotrack::internal {
namespace {

// Jobs ((pixel, tree) pairs) per chunk of the pixel list: the chunk's leaves and pixels live on
// the stack (8 and up to 32 KB), and the lanes idle only while a chunk's last paths finish
// (about one path per lane per chunk).
constexpr int kChunkJobs = 2048;

// A pixel as the traversal needs it: its coordinates as floats and its probe scales
// (probeScales: fx / d and fy / d with the depth's frame folded in).
struct PixelScales {
  float x, y;
  ProbeScales k;
};

// The reference reads the raw depth d of a foreground pixel; a pixel outside the image or
// without a reading (a broken precondition) reads kBackgroundMm instead of crashing, and so
// does one whose scales would not be finite (d subnormal), so that no probe is NaN.
PixelScales pixelScales(const ForestDepth& depth, int x, int y) {
  float d = depth.read(x, y);
  ProbeScales k = probeScales(depth.fx, depth.fy, d, depth.frame);
  if (!std::isfinite(k.xx) || !std::isfinite(k.xy) || !std::isfinite(k.yx) ||
      !std::isfinite(k.yy)) {
    d = kBackgroundMm;
    k = probeScales(depth.fx, depth.fy, d, depth.frame);
  }
  return {static_cast<float>(x), static_cast<float>(y), k};
}

}  // namespace
}  // namespace hotrack::internal
#endif  // HOTRACK_FOREST_INFERENCE_SHARED

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "forest/forest_inference.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
// foreach_target must come before this.
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace hotrack {
namespace internal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Vectors of lanes that step together (see Traverse): on AVX3 two were about 15 % faster than
// one, three or four no faster than two.
constexpr int kGroups = 2;
// Lanes are refilled once a quarter of them have finished their path (the others idle at their
// leaf meanwhile): about 10 % faster on AVX3 than refilling after every path, as each refill
// round costs a fixed few hundred cycles besides the work per lane.
constexpr std::size_t kRefillShare = 4;

// The int64 words of a node (ForestEvaluator::Node): (ux, uy), (vx, vy), (threshold, child).
constexpr int kUxUy = 0, kVxVy = 1, kThresholdChild = 2;

// v, opaque to the optimiser: a product passed through it is not fused with the addition that
// consumes it (GCC contracts a·b + c into an FMA across statements on FMA targets, and the
// fused result rounds differently from probeIndex's float product and sum).
template <class V>
HWY_INLINE V Unfused(V v) {
#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
#if HWY_ARCH_X86
  asm("" : "+v"(v.raw));
#elif HWY_ARCH_ARM_A64
  asm("" : "+w"(v.raw));
#endif
#endif
  return v;
}

// The probe coordinate of probeIndex along one axis, as an integral float:
// floor(pixel + scale·offset + 0.5).
template <class V>
HWY_INLINE V ProbeAxis(V pixel, V scale, V offset, V half) {
  return hn::Floor(hn::Add(hn::Add(pixel, Unfused(hn::Mul(scale, offset))), half));
}

// The turned probe of probeIndex's 5-argument form: floor(pixel + (a·u + b·v) + 0.5).
template <class V>
HWY_INLINE V ProbeAxis(V pixel, V a, V u, V b, V v, V half) {
  const V sum = hn::Add(Unfused(hn::Mul(a, u)), Unfused(hn::Mul(b, v)));
  return hn::Floor(hn::Add(hn::Add(pixel, sum), half));
}

// The image's size and the constants of ReadDepth, as vectors.
template <class DF>
struct DepthVectors {
  hn::Vec<DF> x_max, y_max, width, zero, background, two_pow_23;
  const float* mm;
};

// ForestDepth::read at the integral float coordinates (x, y): the coordinates are clamped into
// the image (so that the gather stays inside it), and a lane whose clamped coordinates differ
// from its own, or that reads 0, gets kBackgroundMm. x, y are never NaN (finite scales, finite
// offsets); ±inf clamp to the border and read the background.
// The row-major index is formed in float, exact below 2^23 (width · height <= kMaxSimdPixels,
// checked by the caller), and turned into an int by adding 2^23, which puts the integer in the
// mantissa bits: two instructions where a conversion takes five (with its overflow fix-up).
template <class DF, class V = hn::Vec<DF>>
HWY_INLINE V ReadDepth(DF df, const DepthVectors<DF>& c, V x, V y) {
  const hn::RebindToSigned<DF> di;
  const V cx = hn::Min(hn::Max(x, c.zero), c.x_max);
  const V cy = hn::Min(hn::Max(y, c.zero), c.y_max);
  const auto inside = hn::And(hn::Eq(cx, x), hn::Eq(cy, y));
  const V shifted = hn::Add(hn::Add(hn::Mul(cy, c.width), cx), c.two_pow_23);
  const auto index = hn::And(hn::BitCast(di, shifted), hn::Set(di, 0x7FFFFF));
  const V d = hn::GatherIndex(df, c.mm, index);
  return hn::IfThenElse(hn::And(inside, hn::Gt(d, c.zero)), d, c.background);
}

// A node's fields, for the lanes of `node` (global node indices).
template <class DI>
struct NodeFields {
  hn::Vec<hn::RebindToFloat<DI>> ux, uy, vx, vy, threshold;
  hn::Vec<DI> child;
};

#if HWY_TARGET == HWY_SCALAR
template <class DI>
HWY_INLINE NodeFields<DI> GatherNode(DI di, const std::int64_t* nodes, hn::Vec<DI> node) {
  const hn::RebindToFloat<DI> df;
  ForestEvaluator::Node r;
  std::memcpy(&r, nodes + std::size_t(hn::GetLane(node)) * ForestEvaluator::kNodeWords, sizeof r);
  return {hn::Set(df, r.ux), hn::Set(df, r.uy),        hn::Set(df, r.vx),
          hn::Set(df, r.vy), hn::Set(df, r.threshold), hn::Set(di, r.child)};
}
#else
// Two 32-bit fields stored side by side (one int64 word of each node) for the lanes whose
// 64-bit word indices are lo (the lower half of the lanes) and hi: first and second.
template <class DI, class D64, class VI = hn::Vec<DI>>
HWY_INLINE void GatherPair(DI di, D64 d64, const std::int64_t* words, hn::Vec<D64> lo,
                           hn::Vec<D64> hi, VI& first, VI& second) {
  const VI a = hn::BitCast(di, hn::GatherIndex(d64, words, lo));
  const VI b = hn::BitCast(di, hn::GatherIndex(d64, words, hi));
  first = hn::ConcatEven(di, b, a);
  second = hn::ConcatOdd(di, b, a);
}

// Per node three 64-bit gathers (of N/2 lanes each, twice) instead of six 32-bit ones: the
// processor's gathers cost about one cycle per element, whatever its width.
template <class DI>
HWY_INLINE NodeFields<DI> GatherNode(DI di, const std::int64_t* nodes, hn::Vec<DI> node) {
  const hn::RebindToFloat<DI> df;
  const hn::Half<DI> dh;
  const hn::Rebind<std::int64_t, decltype(dh)> d64;
  const hn::Vec<DI> word = hn::ShiftLeft<2>(node);  // kNodeWords = 4
  const auto lo = hn::PromoteTo(d64, hn::LowerHalf(dh, word));
  const auto hi = hn::PromoteTo(d64, hn::UpperHalf(dh, word));
  hn::Vec<DI> ux, uy, vx, vy, threshold, child;
  GatherPair(di, d64, nodes + kUxUy, lo, hi, ux, uy);
  GatherPair(di, d64, nodes + kVxVy, lo, hi, vx, vy);
  GatherPair(di, d64, nodes + kThresholdChild, lo, hi, threshold, child);
  return {hn::BitCast(df, ux), hn::BitCast(df, uy),        hn::BitCast(df, vx),
          hn::BitCast(df, vy), hn::BitCast(df, threshold), child};
}
#endif

// The per-lane state of the traversal, kept in memory between refills: kGroups vectors of
// lanes, lane l of group g at index g · N + l.
struct Lanes {
  static constexpr std::size_t kMax = kGroups * HWY_MAX_BYTES / sizeof(std::int32_t);
  HWY_ALIGN std::int32_t node[kMax];
  HWY_ALIGN std::int32_t child[kMax];  // the node's child field, stored at each refill
  HWY_ALIGN std::int32_t job[kMax];    // index into the chunk's leaves, −1: parked
  HWY_ALIGN float x[kMax];
  HWY_ALIGN float y[kMax];
  HWY_ALIGN float xx[kMax];  // ProbeScales: fx / d turned by the depth's frame
  HWY_ALIGN float xy[kMax];
  HWY_ALIGN float yx[kMax];
  HWY_ALIGN float yy[kMax];
};

// The jobs of a chunk: (pixel i, tree t) is job t · n + i, taken in that order (tree-major, so
// that the lanes walking at one time share the upper nodes of one tree).
struct JobQueue {
  const std::int32_t* roots;       // per tree
  const std::int32_t* root_child;  // per tree: its root's child field
  const PixelScales* pixels;       // per pixel of the chunk
  std::int32_t* leaves;
  int n;
  int total;
  int next = 0, tree = 0, pixel = 0;
  std::int64_t root_leaf_visits = 0;  // jobs whose root is a leaf: one visit each

  // Puts the next job whose root is a split into lane l; records those whose root is a leaf
  // (one-node trees). False, and the lane parked at `park_node` (a leaf), when none is left.
  bool fill(Lanes& lanes, std::size_t l, std::int32_t park_node) {
    while (next < total) {
      const int job = next++;
      const int t = tree, i = pixel;
      if (++pixel == n) pixel = 0, ++tree;
      if (root_child[t] < 0) {
        leaves[job] = -1 - root_child[t];
        ++root_leaf_visits;
        continue;
      }
      const PixelScales& p = pixels[i];
      lanes.node[l] = roots[t];
      lanes.job[l] = job;
      lanes.x[l] = p.x, lanes.y[l] = p.y;
      lanes.xx[l] = p.k.xx, lanes.xy[l] = p.k.xy, lanes.yx[l] = p.k.yx, lanes.yy[l] = p.k.yy;
      return true;
    }
    lanes.node[l] = park_node;
    lanes.job[l] = -1;
    lanes.x[l] = lanes.y[l] = 0.0f;
    lanes.xx[l] = lanes.xy[l] = lanes.yx[l] = lanes.yy[l] = 0.0f;
    return false;
  }
};

// The leaves (global leaf indices) of n pixels in every tree, tree-major: leaves[t · n + i].
// Returns the node visits as classifyPixel counts them: every step of a lane that is not parked
// visits one node (the leaf included). kGroups independent vectors of lanes step together, so
// that one group's gathers overlap the other's arithmetic (a step of one group is a chain of
// dependent gathers and arithmetic).
// kTurned: the depth's frame is not the identity, and each probe takes both offset components
// (ProbeAxis's 5-argument form); otherwise xy and yx are ±0 and the 3-argument form gives the
// same probe with half the arithmetic.
template <bool kTurned>
std::int64_t Traverse(const std::int64_t* nodes, const std::int32_t* roots, int trees,
                      std::int32_t park_node, const ForestDepth& depth, const std::int32_t* xs,
                      const std::int32_t* ys, int n, std::int32_t* leaves) {
  using DI = hn::ScalableTag<std::int32_t>;
  using DF = hn::RebindToFloat<DI>;
  const DI di;
  const DF df;
  using VI = hn::Vec<DI>;
  using VF = hn::Vec<DF>;
  const std::size_t lanes_n = hn::Lanes(di);
  const std::size_t all = kGroups * lanes_n;

  DepthVectors<DF> c;
  c.x_max = hn::Set(df, static_cast<float>(depth.width - 1));
  c.y_max = hn::Set(df, static_cast<float>(depth.height - 1));
  c.width = hn::Set(df, static_cast<float>(depth.width));
  c.zero = hn::Zero(df);
  c.background = hn::Set(df, kBackgroundMm);
  c.two_pow_23 = hn::Set(df, 8388608.0f);
  c.mm = depth.mm;
  const VF half = hn::Set(df, 0.5f);
  const VI zero_i = hn::Zero(di);

  PixelScales pixels[kChunkJobs];  // n <= kChunkJobs / trees
  for (int i = 0; i < n; ++i) pixels[i] = pixelScales(depth, xs[i], ys[i]);
  std::int32_t root_child[ForestEvaluator::kMaxTrees];
  for (int t = 0; t < trees; ++t) {
    ForestEvaluator::Node r;
    std::memcpy(&r, nodes + std::size_t(roots[t]) * ForestEvaluator::kNodeWords, sizeof r);
    root_child[t] = r.child;
  }
  Lanes lanes;
  JobQueue queue{roots, root_child, pixels, leaves, n, n * trees};
  std::size_t parked = 0;
  for (std::size_t l = 0; l < all; ++l) parked += queue.fill(lanes, l, park_node) ? 0 : 1;
  std::int64_t visits = 0;

  while (parked < all) {
    VI node[kGroups];
    VF x[kGroups], y[kGroups], xx[kGroups], xy[kGroups], yx[kGroups], yy[kGroups];
    for (int g = 0; g < kGroups; ++g) {
      const std::size_t at = g * lanes_n;
      node[g] = hn::Load(di, lanes.node + at);
      x[g] = hn::Load(df, lanes.x + at), y[g] = hn::Load(df, lanes.y + at);
      xx[g] = hn::Load(df, lanes.xx + at), yy[g] = hn::Load(df, lanes.yy + at);
      if constexpr (kTurned)
        xy[g] = hn::Load(df, lanes.xy + at), yx[g] = hn::Load(df, lanes.yx + at);
    }
    // Steps until `wanted` lanes that are not parked stand on a leaf. A lane that reaches its
    // leaf visits it (classifyPixel counts it: its fields are 0, its probes read the pixel,
    // nothing moves) and then idles until the refill, visiting nothing.
    const std::size_t batch = std::max<std::size_t>(1, all / kRefillShare);
    const std::size_t wanted = parked + std::min(batch, all - parked);
    std::size_t before = parked;  // lanes at a leaf before this step
    std::uint64_t leaf_bits[kGroups];
    for (;;) {
      visits += static_cast<std::int64_t>(all - before);
      VI child[kGroups];
      hn::Mask<DI> leaf[kGroups];
      std::size_t at_leaf = 0;
      for (int g = 0; g < kGroups; ++g) {
        const NodeFields<DI> f = GatherNode(di, nodes, node[g]);
        VF a, b;
        if constexpr (kTurned) {
          a = ReadDepth(df, c, ProbeAxis(x[g], xx[g], f.ux, xy[g], f.uy, half),
                        ProbeAxis(y[g], yx[g], f.ux, yy[g], f.uy, half));
          b = ReadDepth(df, c, ProbeAxis(x[g], xx[g], f.vx, xy[g], f.vy, half),
                        ProbeAxis(y[g], yx[g], f.vx, yy[g], f.vy, half));
        } else {
          a = ReadDepth(df, c, ProbeAxis(x[g], xx[g], f.ux, half),
                        ProbeAxis(y[g], yy[g], f.uy, half));
          b = ReadDepth(df, c, ProbeAxis(x[g], xx[g], f.vx, half),
                        ProbeAxis(y[g], yy[g], f.vy, half));
        }
        const auto right = hn::RebindMask(di, hn::Ge(hn::Sub(a, b), f.threshold));
        child[g] = f.child;
        leaf[g] = hn::Lt(f.child, zero_i);
        // child + 1 on the right: a true mask is −1 as a vector.
        node[g] = hn::IfThenElse(leaf[g], node[g], hn::Sub(f.child, hn::VecFromMask(di, right)));
        at_leaf += hn::CountTrue(di, leaf[g]);
      }
      if (at_leaf >= wanted) {
        for (int g = 0; g < kGroups; ++g) {
          hn::Store(child[g], di, lanes.child + g * lanes_n);
          std::uint8_t bytes[8] = {};
          hn::StoreMaskBits(di, leaf[g], bytes);
          std::memcpy(&leaf_bits[g], bytes, sizeof leaf_bits[g]);
        }
        break;
      }
      before = at_leaf;
    }
    for (int g = 0; g < kGroups; ++g) {
      hn::Store(node[g], di, lanes.node + g * lanes_n);
      for (std::uint64_t bits = leaf_bits[g]; bits != 0; bits &= bits - 1) {
        const std::size_t l = g * lanes_n + hwy::Num0BitsBelowLS1Bit_Nonzero64(bits);
        if (lanes.job[l] < 0) continue;  // parked
        leaves[lanes.job[l]] = -1 - lanes.child[l];
        parked += queue.fill(lanes, l, park_node) ? 0 : 1;
      }
    }
  }
  return visits + queue.root_leaf_visits;
}

std::int64_t ChunkLeavesImpl(const std::int64_t* nodes, const std::int32_t* roots, int trees,
                             std::int32_t park_node, const ForestDepth& depth,
                             const std::int32_t* xs, const std::int32_t* ys, int n,
                             std::int32_t* leaves) {
  if (depth.frame.identity())
    return Traverse<false>(nodes, roots, trees, park_node, depth, xs, ys, n, leaves);
  return Traverse<true>(nodes, roots, trees, park_node, depth, xs, ys, n, leaves);
}

// See gatherFloor in the header: per N recorded visits, the node gathers and the 2 depth
// gathers of one traversal step, independent of each other.
std::int64_t GatherFloorImpl(const std::int64_t* nodes, const float* mm,
                             const std::int32_t* visit_node, const std::int32_t* visit_a,
                             const std::int32_t* visit_b, std::int64_t visits) {
  using DI = hn::ScalableTag<std::int32_t>;
  using DF = hn::RebindToFloat<DI>;
  const DI di;
  const DF df;
  using VI = hn::Vec<DI>;
  using VF = hn::Vec<DF>;
  const std::int64_t lanes_n = static_cast<std::int64_t>(hn::Lanes(di));
  VI acc = hn::Zero(di);
  VF acc_f = hn::Zero(df);
  for (std::int64_t i = 0; i + lanes_n <= visits; i += lanes_n) {
    const NodeFields<DI> f = GatherNode(di, nodes, hn::LoadU(di, visit_node + i));
    const VF a = hn::GatherIndex(df, mm, hn::LoadU(di, visit_a + i));
    const VF b = hn::GatherIndex(df, mm, hn::LoadU(di, visit_b + i));
    acc = hn::Add(
        acc, hn::Xor(f.child, hn::BitCast(di, hn::Add(hn::Add(f.ux, f.uy), hn::Add(f.vx, f.vy)))));
    acc_f = hn::Add(acc_f, hn::Sub(hn::Add(a, f.threshold), b));
  }
  const VI mixed = hn::Xor(acc, hn::BitCast(di, acc_f));
  HWY_ALIGN std::int32_t out[HWY_MAX_BYTES / sizeof(std::int32_t)];
  hn::Store(mixed, di, out);
  std::int64_t sum = 0;
  for (std::int64_t l = 0; l < lanes_n; ++l) sum += out[l];
  return sum;
}

std::int64_t ForestTargetImpl() { return HWY_TARGET; }
int ForestLanesImpl() { return static_cast<int>(hn::Lanes(hn::ScalableTag<std::int32_t>())); }

}  // namespace HWY_NAMESPACE
}  // namespace internal
}  // namespace hotrack
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hotrack {
namespace internal {

HWY_EXPORT(ChunkLeavesImpl);
HWY_EXPORT(GatherFloorImpl);
HWY_EXPORT(ForestTargetImpl);
HWY_EXPORT(ForestLanesImpl);

namespace {

// The traversal's row-major pixel index is computed in float (see ReadDepth): 2^23 pixels,
// e.g. 3840 × 2160, at most.
constexpr std::int64_t kMaxSimdPixels = std::int64_t(1) << 23;

}  // namespace

Expected<ForestEvaluator> ForestEvaluator::create(const Forest& forest) {
  const std::string problem = checkForest(forest);
  if (!problem.empty()) return invalidArgument("forest: " + problem);
  if (forest.trees.size() > std::size_t(kMaxTrees)) {
    return invalidArgument("forest: " + std::to_string(forest.trees.size()) +
                           " trees, more than the " + std::to_string(kMaxTrees) +
                           " the evaluator takes");
  }
  std::int64_t total_nodes = 0;
  for (const DecisionTree& tree : forest.trees) total_nodes += tree.nodeCount();
  // The traversal computes int32 word indices (node · kNodeWords).
  if (total_nodes * kNodeWords > std::int64_t(INT32_MAX)) {
    return invalidArgument("forest: " + std::to_string(total_nodes) +
                           " nodes, more than int32 indices of the layout reach");
  }
  ForestEvaluator e;
  e.classes_ = forest.classes();
  e.nodes_.assign(std::size_t(total_nodes) * kNodeWords, 0);
  std::int32_t node_base = 0, leaf_base = 0;
  bool parked = false;
  for (const DecisionTree& tree : forest.trees) {
    e.roots_.push_back(node_base);
    e.leaf_base_.push_back(leaf_base);
    for (int i = 0; i < tree.nodeCount(); ++i) {
      const std::size_t k = std::size_t(i);
      Node n{};  // a leaf's fields stay 0: its probes read the pixel
      if (tree.child[k] >= 0) {
        n.ux = tree.ux[k], n.uy = tree.uy[k], n.vx = tree.vx[k], n.vy = tree.vy[k];
        n.threshold = tree.threshold[k];
        n.child = node_base + tree.child[k];
      } else {
        n.child = -1 - (leaf_base + (-1 - tree.child[k]));
        if (!parked) e.park_node_ = node_base + i, parked = true;
      }
      std::memcpy(&e.nodes_[std::size_t(node_base + i) * kNodeWords], &n, sizeof n);
    }
    e.leaf_probs_.insert(e.leaf_probs_.end(), tree.leaf_probs.begin(), tree.leaf_probs.end());
    node_base += tree.nodeCount();
    leaf_base += tree.leafCount();
  }
  return e;
}

ForestEvaluator::Node ForestEvaluator::node(int i) const {
  Node n;
  std::memcpy(&n, &nodes_[std::size_t(i) * kNodeWords], sizeof n);
  return n;
}

std::int64_t ForestEvaluator::chunkLeaves(const ForestDepth& depth, const std::int32_t* xs,
                                          const std::int32_t* ys, int n,
                                          std::int32_t* leaves) const {
  const int trees = treeCount();
  if (depth.mm == nullptr || depth.width <= 0 || depth.height <= 0 ||
      std::int64_t(depth.width) * depth.height > kMaxSimdPixels) {
    // No image (every read is background) or one too large for the float index: the scalar
    // walk over the same layout.
    std::int64_t visits = 0;
    for (int t = 0; t < trees; ++t) {
      for (int i = 0; i < n; ++i) leaves[t * n + i] = scalarLeaf(depth, t, xs[i], ys[i], &visits);
    }
    return visits;
  }
  return HWY_DYNAMIC_DISPATCH(ChunkLeavesImpl)(nodes_.data(), roots_.data(), trees, park_node_,
                                               depth, xs, ys, n, leaves);
}

std::int32_t ForestEvaluator::scalarLeaf(const ForestDepth& depth, int tree, int x, int y,
                                         std::int64_t* visits) const {
  const PixelScales p = pixelScales(depth, x, y);
  const ProbeScales& k = p.k;
  std::int32_t at = roots_[std::size_t(tree)];
  for (;;) {
    const Node n = node(at);
    ++*visits;
    if (n.child < 0) return -1 - n.child;
    const float a = depth.read(probeX(x, k, n.ux, n.uy), probeY(y, k, n.ux, n.uy));
    const float b = depth.read(probeX(x, k, n.vx, n.vy), probeY(y, k, n.vx, n.vy));
    at = n.child + (a - b >= n.threshold ? 1 : 0);
  }
}

std::int64_t ForestEvaluator::classify(const ForestDepth& depth, const std::int32_t* xs,
                                       const std::int32_t* ys, int count, float* probs) const {
  const int trees = treeCount();
  if (count <= 0 || trees == 0) return 0;
  std::int64_t visits = 0;
  const int chunk = kChunkJobs / trees;
  const float inv = 1.0f / static_cast<float>(trees);  // as classifyPixel
  std::int32_t leaves[kChunkJobs];
  for (int start = 0; start < count; start += chunk) {
    const int n = std::min(chunk, count - start);
    visits += chunkLeaves(depth, xs + start, ys + start, n, leaves);
    for (int i = 0; i < n; ++i) {
      float* out = probs + std::size_t(start + i) * std::size_t(classes_);
      std::fill(out, out + classes_, 0.0f);
      for (int t = 0; t < trees; ++t) {
        const float* leaf = &leaf_probs_[std::size_t(leaves[t * n + i]) * std::size_t(classes_)];
        for (int k = 0; k < classes_; ++k) out[k] += leaf[k];
      }
      for (int k = 0; k < classes_; ++k) out[k] *= inv;
    }
  }
  return visits;
}

std::int64_t ForestEvaluator::findLeaves(const ForestDepth& depth, const std::int32_t* xs,
                                         const std::int32_t* ys, int count,
                                         std::int32_t* leaves) const {
  const int trees = treeCount();
  if (count <= 0 || trees == 0) return 0;
  std::int64_t visits = 0;
  const int chunk = kChunkJobs / trees;
  std::int32_t chunk_leaves[kChunkJobs];
  for (int start = 0; start < count; start += chunk) {
    const int n = std::min(chunk, count - start);
    visits += chunkLeaves(depth, xs + start, ys + start, n, chunk_leaves);
    for (int i = 0; i < n; ++i) {
      for (int t = 0; t < trees; ++t) {
        leaves[std::size_t(start + i) * std::size_t(trees) + std::size_t(t)] =
            chunk_leaves[t * n + i] - leaf_base_[std::size_t(t)];
      }
    }
  }
  return visits;
}

// ---- the runner ----

Status ForestInferenceOptions::validate() const {
  Status s = checkIntRange("forest_inference.threads", threads, 1, 2);
  if (!s.ok()) return s;
  return checkIntRange("forest_inference.min_pixels_per_thread", min_pixels_per_thread, 0,
                       1000000000);
}

Expected<std::unique_ptr<ForestRunner>> ForestRunner::create(
    const ForestInferenceOptions& options) {
  const Status s = options.validate();
  if (!s.ok()) return s;
  return std::unique_ptr<ForestRunner>(new ForestRunner(options));
}

ForestRunner::~ForestRunner() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

std::int64_t ForestRunner::classify(const ForestEvaluator& evaluator, const ForestDepth& depth,
                                    const std::int32_t* xs, const std::int32_t* ys, int count,
                                    float* probs) {
  if (options_.threads < 2 || count < 2 * std::max(1, options_.min_pixels_per_thread)) {
    return evaluator.classify(depth, xs, ys, count, probs);
  }
  if (!thread_.joinable()) {
    try {
      thread_ = std::thread([this] { loop(); });
    } catch (const std::system_error&) {
      // No thread to be had (resource limits): this call, and the next, run on the caller.
      return evaluator.classify(depth, xs, ys, count, probs);
    }
  }
  // The worker takes the second half, the caller the first.
  const int half = count / 2;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_.evaluator = &evaluator;
    job_.depth = depth;
    job_.xs = xs + half;
    job_.ys = ys + half;
    job_.count = count - half;
    job_.probs = probs + std::size_t(half) * std::size_t(evaluator.classes());
    has_job_ = true;
    busy_ = true;
  }
  wake_.notify_one();
  const std::int64_t visits = evaluator.classify(depth, xs, ys, half, probs);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !busy_; });
  return visits + worker_visits_;
}

void ForestRunner::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || has_job_; });
    if (stop_) return;
    has_job_ = false;
    const Job job = job_;
    lock.unlock();
    const std::int64_t visits =
        job.evaluator->classify(job.depth, job.xs, job.ys, job.count, job.probs);
    lock.lock();
    worker_visits_ = visits;
    busy_ = false;
    done_.notify_one();
  }
}

// ---- targets and the floor ----

const char* activeForestTarget() {
  return hwy::TargetName(HWY_DYNAMIC_DISPATCH(ForestTargetImpl)());
}

int forestLanes() { return HWY_DYNAMIC_DISPATCH(ForestLanesImpl)(); }

std::int64_t gatherFloor(const ForestEvaluator& evaluator, const ForestDepth& depth,
                         const std::int32_t* visit_node, const std::int32_t* visit_a,
                         const std::int32_t* visit_b, std::int64_t visits) {
  return HWY_DYNAMIC_DISPATCH(GatherFloorImpl)(evaluator.nodeData(), depth.mm, visit_node, visit_a,
                                               visit_b, visits);
}

}  // namespace internal
}  // namespace hotrack
#endif  // HWY_ONCE
