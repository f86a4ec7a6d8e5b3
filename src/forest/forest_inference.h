// forest/forest_inference.h — fast inference of a Forest (forest.h) over a list of foreground
// pixels (§3, issue 8 item 4): a compiled node layout, a SIMD traversal (Google Highway,
// dispatched at run time like energy/pair_kernels.h) and a two-thread runner.
//
// Exactness. The traversal reaches the same leaf as findLeaf / classifyPixel on every pixel and
// tree: it computes the probes with probeIndex's rounding in float (scale = focal / d by
// division, pixel + scale·u, then + 0.5, then floor; the product is kept from being fused into
// an FMA; with a turned frame, ForestDepth::frame, pixel + (a·u_x + b·u_y) with the scales of
// probeScales, neither product fused), reads the depth as ForestDepth::read does, and compares
// f >= threshold. The
// distributions are then summed tree by tree and scaled by 1 / trees as classifyPixel does, so
// the probabilities are bitwise equal to its output (tests/forest/forest_inference_test.cc
// checks every compiled target).
//
// Traversal. Each SIMD lane (16 int32 lanes on AVX-512, 8 on AVX2, 4 on SSE4, 1 when scalar)
// walks one (pixel, tree) path: per step it gathers its node's fields, computes both probes,
// gathers their depths and steps to a child; a lane at a leaf stays there (masked). Two such
// vectors step together, so that one's gathers overlap the other's arithmetic. Once a quarter
// of the lanes stand at their leaf, those record it and take the next (pixel, tree) of the
// list, so lanes do not idle until the longest path of a batch ends (paths of one forest range
// from a few nodes to its depth). The pixel list is taken in chunks of at most 2048 (pixel,
// tree) pairs, tree by tree, so the lanes walking at one time share the upper nodes of a tree.
//
// Precondition of every call: the pixels are foreground pixels (inside the image, depth > 0),
// as the scalar reference requires. Callers pass only those (the tracker: the pixels of
// SegmentedFrame::handDepthMm()). A pixel outside the image or without depth does not crash:
// it is classified as if its depth were kBackgroundMm (the reference's result is undefined).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "forest/forest.h"
#include "hotrack/status.h"

namespace hotrack::internal {

/// A forest compiled for the traversal: every tree's nodes in one array of 32-byte records
/// (Node below, stored as 4 int64 so that the traversal fetches a node's fields as three 64-bit
/// pairs: (ux, uy), (vx, vy), (threshold, child)); children are global node indices, a leaf's
/// child is −1 − (its global leaf index); the leaves' distributions in one float array.
/// Immutable after create(): classify may run on several threads at once.
class ForestEvaluator {
 public:
  /// At most this many trees (a chunk of the pixel list holds every tree's leaf for its pixels).
  static constexpr int kMaxTrees = 256;

  ForestEvaluator() = default;  ///< no trees: classify writes nothing
  /// Compiles `forest`; an error when checkForest finds it invalid, it has more than kMaxTrees
  /// trees or more nodes than fit int32 indices.
  static Expected<ForestEvaluator> create(const Forest& forest);

  int classes() const { return classes_; }
  int treeCount() const { return static_cast<int>(roots_.size()); }
  int nodeCount() const { return static_cast<int>(nodes_.size() / kNodeWords); }

  /// probs[i · classes() … + classes()) = the forest's class distribution at pixel (xs[i],
  /// ys[i]), i < count: bitwise what classifyPixel gives. count 0 (or less) writes nothing.
  /// Pixels: see the precondition at the top. No heap allocation. Returns the node visits as
  /// classifyPixel counts them (each node on each tree's path, the leaf included).
  std::int64_t classify(const ForestDepth& depth, const std::int32_t* xs, const std::int32_t* ys,
                        int count, float* probs) const;

  /// leaves[i · treeCount() + t] = the leaf index within tree t that pixel i reaches (what
  /// findLeaf gives). For tests and for callers that want the leaves themselves. Returns the
  /// node visits.
  std::int64_t findLeaves(const ForestDepth& depth, const std::int32_t* xs, const std::int32_t* ys,
                          int count, std::int32_t* leaves) const;

  /// One node of the layout (a leaf's fields are 0, so that its probes read the pixel).
  struct Node {
    float ux, uy, vx, vy, threshold;
    std::int32_t child;
    std::int32_t unused[2];
  };
  /// int64 words per node in the layout.
  static constexpr int kNodeWords = 4;
  static_assert(sizeof(Node) == kNodeWords * sizeof(std::int64_t), "a node is 32 bytes");
  /// The layout (kNodeWords per node, each node's bytes those of a Node) and where tree t's
  /// nodes start in it: node i of forest.trees[t] is global node nodeBase(t) + i. For the
  /// benchmark's floor.
  const std::int64_t* nodeData() const { return nodes_.data(); }
  int nodeBase(int tree) const { return roots_[std::size_t(tree)]; }
  /// Global node i of the layout.
  Node node(int i) const;

 private:
  // Leaves of one chunk of pixels, tree-major: chunk_leaves[t · n + i] (global leaf indices).
  // Returns the node visits.
  std::int64_t chunkLeaves(const ForestDepth& depth, const std::int32_t* xs, const std::int32_t* ys,
                           int n, std::int32_t* chunk_leaves) const;
  // The same walk without SIMD, for images the SIMD index cannot address (see chunkLeaves).
  std::int32_t scalarLeaf(const ForestDepth& depth, int tree, int x, int y,
                          std::int64_t* visits) const;

  int classes_ = 0;
  std::vector<std::int64_t> nodes_;      // kNodeWords per node
  std::vector<std::int32_t> roots_;      // per tree: its root's global node index
  std::vector<std::int32_t> leaf_base_;  // per tree: its first global leaf index
  std::vector<float> leaf_probs_;        // global leaf × classes
  std::int32_t park_node_ = 0;           // a leaf: where idle lanes wait
};

/// How ForestRunner spreads a call.
struct ForestInferenceOptions {
  /// Threads per classify call: 1 (the calling thread only) or 2 (the caller and one persistent
  /// worker, started by the first call that uses it); default 2.
  int threads = 2;
  /// Calls with fewer pixels run on the calling thread alone: waking the worker costs about as
  /// much as classifying a few hundred pixels. Pixels, 0 to 10^9, default 512.
  int min_pixels_per_thread = 512;

  Status validate() const;
};

/// Runs ForestEvaluator::classify on one or two threads: the pixel list is split in two halves,
/// one for the calling thread, one for a persistent worker thread. After the first call no
/// thread is created and nothing is allocated. One call at a time (not for concurrent callers).
class ForestRunner {
 public:
  /// An error naming the option when options.validate() fails.
  static Expected<std::unique_ptr<ForestRunner>> create(const ForestInferenceOptions& options);
  ~ForestRunner();  ///< stops and joins the worker
  ForestRunner(const ForestRunner&) = delete;
  ForestRunner& operator=(const ForestRunner&) = delete;

  const ForestInferenceOptions& options() const { return options_; }

  /// ForestEvaluator::classify over the two threads (same results, same precondition, the
  /// visits of both halves).
  std::int64_t classify(const ForestEvaluator& evaluator, const ForestDepth& depth,
                        const std::int32_t* xs, const std::int32_t* ys, int count, float* probs);

 private:
  struct Job {
    const ForestEvaluator* evaluator = nullptr;
    ForestDepth depth;
    const std::int32_t* xs = nullptr;
    const std::int32_t* ys = nullptr;
    int count = 0;
    float* probs = nullptr;
  };

  explicit ForestRunner(const ForestInferenceOptions& options) : options_(options) {}
  void loop();

  ForestInferenceOptions options_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  Job job_;
  bool has_job_ = false;  // job_ is waiting for the worker
  bool busy_ = false;     // the worker has not finished job_
  bool stop_ = false;
  std::int64_t worker_visits_ = 0;  // of the last job
  std::thread thread_;              // started by the first call with two threads
};

/// The Highway target the traversal dispatches to right now ("AVX3", "AVX2", "SSE4", "SCALAR",
/// …). Dispatch is process-wide: forceKernelTarget (energy/pair_kernels.h) forces this one too,
/// and availableKernelTargets lists the same compiled targets.
const char* activeForestTarget();

/// The floor the benchmark compares the traversal with: the gathers of the traversal alone.
/// For recorded visits k < visits (global node visit_node[k], row-major pixel indices
/// visit_a[k], visit_b[k] of its two probes, clamped into the image), it gathers as the
/// traversal does per step of N lanes — the node's three 64-bit pairs from the evaluator's
/// layout and the 2 depths — with no arithmetic, no dependency from one step to the next and
/// no refills.
/// Visits past the last multiple of N are skipped. Returns a checksum.
std::int64_t gatherFloor(const ForestEvaluator& evaluator, const ForestDepth& depth,
                         const std::int32_t* visit_node, const std::int32_t* visit_a,
                         const std::int32_t* visit_b, std::int64_t visits);

/// The int32 lanes of the dispatched target (16, 8, 4 or 1).
int forestLanes();

}  // namespace hotrack::internal
