// One tree of the forest trainer (training_tree.h): breadth-first, level by level, each node's
// samples a range of the tree's sample array partitioned in place (stably, so that they stay
// ordered by image and neighbouring samples probe the same crop); deterministic under a seed
// whatever the thread count.
#include "forest/training_tree.h"

#include <algorithm>
#include <array>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include "forest/training_node.h"
#include "forest/training_parallel.h"
#include "forest/training_split.h"

namespace hotrack::internal {

CropArena::CropArena(std::size_t values) : size_(std::max<std::size_t>(values, 1)) {
#ifdef __linux__
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  bytes_ = (size_ * sizeof(std::uint16_t) + kHuge - 1) / kHuge * kHuge;
  void* p = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p != MAP_FAILED) {
    ::madvise(p, bytes_, MADV_HUGEPAGE);  // a hint: fine if refused
    data_ = static_cast<std::uint16_t*>(p);
    return;
  }
#endif
  fallback_.resize(size_);
  data_ = fallback_.data();
}

CropArena::~CropArena() {
#ifdef __linux__
  if (fallback_.empty() && data_ != nullptr) ::munmap(data_, bytes_);
#endif
}

namespace {

std::size_t cropValues(const TrainingSamples& set, const std::vector<std::uint32_t>& images) {
  std::size_t n = 0;
  for (std::uint32_t i : images) n += set.images[i].raw.size();
  return n;
}

// A node with at least this many samples shares its candidates between tasks (of
// kCandidatesPerTask each), so that the top levels keep every thread busy.
constexpr std::size_t kBigNode = 16384;
constexpr int kCandidatesPerTask = 4;

}  // namespace

TreeSamples::TreeSamples(const TrainingSamples& set, ForestLayer layer,
                         const std::vector<std::uint32_t>& images, bool forearm_frame)
    : scale_(set.depth_scale_mm), arena_(cropValues(set, images)) {
  std::size_t offset = 0, count = 0;
  for (std::uint32_t i : images) count += set.images[i].pixels(layer).size();
  samples_.reserve(count);
  for (std::uint32_t i : images) {
    const SampleImage& image = set.images[i];
    Crop crop;
    crop.offset = offset;
    crop.x0 = image.x0;
    crop.y0 = image.y0;
    crop.width = image.width;
    crop.height = image.height;
    std::copy(image.raw.begin(), image.raw.end(), arena_.data() + offset);
    offset += image.raw.size();
    const auto local = static_cast<std::uint32_t>(crops_.size());
    crops_.push_back(crop);
    for (const SamplePixel& p : image.pixels(layer)) {
      const float d = set.read(image, p.x, p.y);
      Sample s;
      s.image_cls = local | (std::uint32_t(p.cls) << kImageBits);
      s.x = p.x;
      s.y = p.y;
      s.k = probeScales(set.fx, set.fy, d, forearm_frame ? image.forearm : ProbeFrame());
      samples_.push_back(s);
    }
  }
}

namespace {

class TreeTrainer {
 public:
  TreeTrainer(const TrainingSamples& set, const ForestTrainingOptions& options, ForestLayer layer,
              int max_depth, const ClassWeights& weights, int tree,
              const std::vector<std::uint32_t>& images)
      : options_(options),
        classes_(classCount(layer)),
        max_depth_(max_depth),
        weights_(weights),
        data_(set, layer, images, options.forearmFrameFor(layer)),
        samples_(data_.samples()) {
    search_.options = &options;
    search_.classes = classes_;
    search_.weights = weights;
    search_.tree = tree;
  }

  // Grows the tree; `progress(level fraction)` after every level.
  DecisionTree train(const std::function<void(double)>& progress) {
    scratch_.resize(samples_.size());
    DecisionTree tree;
    appendNode(&tree);
    std::vector<OpenNode> frontier(1);
    frontier[0].end = samples_.size();
    for (const Sample& s : samples_) ++frontier[0].counts[std::size_t(s.cls())];
    for (int level = 0; !frontier.empty(); ++level) {
      std::vector<Split> splits = findSplits(frontier);
      std::vector<std::array<Counts, 2>> child_counts(frontier.size());
      std::vector<std::size_t> middles(frontier.size(), 0);
      parallelFor(frontier.size(), options_.threads, [&](std::size_t i, int) {
        if (splits[i].candidate >= 0)
          middles[i] = partition(frontier[i], splits[i], &child_counts[i]);
      });
      std::vector<OpenNode> next;
      for (std::size_t i = 0; i < frontier.size(); ++i) {
        const OpenNode& open = frontier[i];
        const auto node = std::size_t(open.node);
        if (splits[i].candidate < 0) {
          tree.child[node] = -1 - static_cast<std::int32_t>(tree.leaf_probs.size() / classes_);
          appendLeaf(open.counts, &tree);
          continue;
        }
        const Split& split = splits[i];
        tree.ux[node] = split.offsets.ux;
        tree.uy[node] = split.offsets.uy;
        tree.vx[node] = split.offsets.vx;
        tree.vy[node] = split.offsets.vy;
        tree.threshold[node] = split.threshold;
        tree.child[node] = static_cast<std::int32_t>(tree.child.size());
        for (int side = 0; side < 2; ++side) {
          OpenNode child;
          child.node = static_cast<int>(tree.child.size());
          child.depth = open.depth + 1;
          child.begin = side == 0 ? open.begin : middles[i];
          child.end = side == 0 ? middles[i] : open.end;
          child.counts = child_counts[i][std::size_t(side)];
          appendNode(&tree);
          next.push_back(child);
        }
      }
      frontier = std::move(next);
      if (progress) progress(std::min(1.0, double(level + 1) / double(max_depth_ + 1)));
    }
    return tree;
  }

  std::size_t sampleCount() const { return samples_.size(); }

 private:
  static void appendNode(DecisionTree* tree) {
    tree->ux.push_back(0);
    tree->uy.push_back(0);
    tree->vx.push_back(0);
    tree->vy.push_back(0);
    tree->threshold.push_back(0);
    tree->child.push_back(0);
  }

  void appendLeaf(const Counts& counts, DecisionTree* tree) const {
    double w[kMaxClasses], total = 0;
    for (int c = 0; c < classes_; ++c) {
      w[c] = double(counts[std::size_t(c)]) * weights_[std::size_t(c)];
      total += w[c];
    }
    for (int c = 0; c < classes_; ++c)
      tree->leaf_probs.push_back(total > 0 ? float(w[c] / total) : 1.0f / float(classes_));
  }

  bool mayTrySplit(const OpenNode& open) const {
    if (open.depth >= max_depth_) return false;
    if (open.end - open.begin < std::size_t(options_.min_samples)) return false;
    int present = 0;
    for (int c = 0; c < classes_; ++c) present += open.counts[std::size_t(c)] > 0 ? 1 : 0;
    return present > 1;
  }

  // One split per open node (candidate −1: it becomes a leaf).
  std::vector<Split> findSplits(const std::vector<OpenNode>& frontier) const {
    struct Task {
      std::size_t open;
      int first, last;
    };
    std::vector<Task> tasks;
    for (std::size_t i = 0; i < frontier.size(); ++i) {
      if (!mayTrySplit(frontier[i])) continue;
      const bool big = frontier[i].end - frontier[i].begin >= kBigNode;
      const int step = big ? kCandidatesPerTask : options_.candidates;
      for (int c = 0; c < options_.candidates; c += step)
        tasks.push_back({i, c, std::min(options_.candidates, c + step)});
    }
    std::vector<Split> found(tasks.size());
    std::vector<SplitScratch> scratch(std::size_t(options_.threads));
    parallelFor(tasks.size(), options_.threads, [&](std::size_t k, int worker) {
      found[k] = bestSplit(data_, frontier[tasks[k].open], tasks[k].first, tasks[k].last, search_,
                           &scratch[std::size_t(worker)]);
    });
    // Tasks are in candidate order per node, and only a strictly larger gain replaces the best:
    // the first best candidate wins, however the tasks were run.
    std::vector<Split> splits(frontier.size());
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      Split& s = splits[tasks[k].open];
      if (found[k].candidate >= 0 && found[k].gain > s.gain) s = found[k];
    }
    for (Split& s : splits)
      if (s.candidate >= 0 && !(s.gain >= options_.min_gain)) s = Split();
    return splits;
  }

  // Stable in-place partition of the node's samples: f < threshold first. Returns the middle.
  std::size_t partition(const OpenNode& open, const Split& split, std::array<Counts, 2>* counts) {
    (*counts)[0].fill(0);
    (*counts)[1].fill(0);
    std::size_t left = open.begin, right = open.begin;
    for (std::size_t i = open.begin; i < open.end; ++i) {
      const Sample s = samples_[i];
      const bool goes_right = data_.feature(s, split.offsets) >= split.threshold;
      ++(*counts)[goes_right ? 1 : 0][std::size_t(s.cls())];
      if (goes_right)
        scratch_[right++] = s;
      else
        samples_[left++] = s;
    }
    std::copy(scratch_.begin() + std::ptrdiff_t(open.begin),
              scratch_.begin() + std::ptrdiff_t(right), samples_.begin() + std::ptrdiff_t(left));
    return left;
  }

  const ForestTrainingOptions& options_;
  int classes_;
  int max_depth_;
  ClassWeights weights_;
  SplitSearch search_;
  TreeSamples data_;
  std::vector<Sample>& samples_;
  std::vector<Sample> scratch_;
};

}  // namespace

DecisionTree trainTree(const TrainingSamples& set, const ForestTrainingOptions& options,
                       ForestLayer layer, int max_depth, const ClassWeights& weights, int tree,
                       const std::vector<std::uint32_t>& images,
                       const std::function<void(double)>& progress, std::int64_t* samples_used) {
  TreeTrainer trainer(set, options, layer, max_depth, weights, tree, images);
  if (samples_used != nullptr) *samples_used = static_cast<std::int64_t>(trainer.sampleCount());
  return trainer.train(progress);
}

}  // namespace hotrack::internal
