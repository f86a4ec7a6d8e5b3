#include "support/inference_random_forest.h"

#include <algorithm>
#include <random>

namespace hotrack::internal {

namespace {

struct Grower {
  const std::vector<ForestDepth>& images;
  const RandomForestOptions& options;
  int classes;
  std::mt19937_64 rng;
  std::vector<ForestSample> samples;  // reordered: each node holds a contiguous range
  std::vector<float> features;        // scratch, per sample of the node being split

  float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

  float feature(const ForestSample& s, float ux, float uy, float vx, float vy) const {
    const ForestDepth& d = images[std::size_t(s.image)];
    const float z = d.mm[std::size_t(s.y) * d.width + s.x];
    const float sx = d.fx / z, sy = d.fy / z;
    return d.read(probeIndex(s.x, sx, ux), probeIndex(s.y, sy, uy)) -
           d.read(probeIndex(s.x, sx, vx), probeIndex(s.y, sy, vy));
  }

  void makeLeaf(DecisionTree& tree, std::size_t node, std::size_t begin, std::size_t end) {
    std::vector<float> p(std::size_t(classes), 1.0f);
    for (std::size_t i = begin; i < end; ++i) p[std::size_t(samples[i].label)] += 1.0f;
    const float total = static_cast<float>(end - begin) + static_cast<float>(classes);
    tree.child[node] = -1 - tree.leafCount();
    for (const float v : p) tree.leaf_probs.push_back(v / total);
  }

  // Draws a split that sends samples both ways; false after ten tries.
  bool drawSplit(std::size_t begin, std::size_t end, float* f) {
    const float m = options.max_offset_mm;
    std::uniform_int_distribution<std::size_t> pick(begin, end - 1);
    for (int attempt = 0; attempt < 10; ++attempt) {
      f[0] = uniform(-m, m), f[1] = uniform(-m, m);
      const bool unary = uniform(0.0f, 1.0f) < options.unary_fraction;
      f[2] = unary ? 0.0f : uniform(-m, m), f[3] = unary ? 0.0f : uniform(-m, m);
      features.resize(end - begin);
      for (std::size_t i = begin; i < end; ++i)
        features[i - begin] = feature(samples[i], f[0], f[1], f[2], f[3]);
      float three[3] = {features[pick(rng) - begin], features[pick(rng) - begin],
                        features[pick(rng) - begin]};
      std::sort(three, three + 3);
      f[4] = three[1];
      std::size_t right = 0;
      for (const float v : features) right += v >= f[4] ? 1 : 0;
      if (right > 0 && right < end - begin) return true;
    }
    return false;
  }

  DecisionTree grow() {
    DecisionTree tree;
    struct Pending {
      std::size_t node, begin, end;
      int depth;
    };
    std::vector<Pending> queue{{0, 0, samples.size(), 0}};
    auto addNode = [&tree] {
      for (auto* a : {&tree.ux, &tree.uy, &tree.vx, &tree.vy, &tree.threshold}) a->push_back(0);
      tree.child.push_back(0);
    };
    addNode();
    // Breadth first: children are appended in pairs after their parent.
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const Pending p = queue[q];
      float f[5];
      if (p.depth >= options.max_depth || int(p.end - p.begin) < options.min_samples ||
          !drawSplit(p.begin, p.end, f)) {
        makeLeaf(tree, p.node, p.begin, p.end);
        continue;
      }
      tree.ux[p.node] = f[0], tree.uy[p.node] = f[1], tree.vx[p.node] = f[2];
      tree.vy[p.node] = f[3], tree.threshold[p.node] = f[4];
      const auto mid = std::partition(
          samples.begin() + std::ptrdiff_t(p.begin), samples.begin() + std::ptrdiff_t(p.end),
          [&](const ForestSample& s) { return feature(s, f[0], f[1], f[2], f[3]) < f[4]; });
      const std::size_t split = std::size_t(mid - samples.begin());
      const std::size_t c = tree.child.size();
      tree.child[p.node] = static_cast<std::int32_t>(c);
      addNode();
      addNode();
      queue.push_back({c, p.begin, split, p.depth + 1});
      queue.push_back({c + 1, split, p.end, p.depth + 1});
    }
    return tree;
  }
};

}  // namespace

Forest growRandomForest(const std::vector<ForestDepth>& images,
                        const std::vector<ForestSample>& samples,
                        const RandomForestOptions& options) {
  Forest forest;
  forest.layer = options.layer;
  forest.provenance.seed = options.seed;
  forest.provenance.training_set = "random splits (support/inference_random_forest.h)";
  // Samples of no image or outside theirs, or of a class outside the layer's, are left out.
  std::vector<ForestSample> usable;
  for (const ForestSample& s : samples) {
    if (s.image < 0 || std::size_t(s.image) >= images.size()) continue;
    const ForestDepth& d = images[std::size_t(s.image)];
    if (s.x < 0 || s.y < 0 || s.x >= d.width || s.y >= d.height) continue;
    if (s.label < 0 || s.label >= forest.classes()) continue;
    usable.push_back(s);
  }
  Grower grower{images, options, forest.classes(), std::mt19937_64(options.seed), usable, {}};
  for (int t = 0; t < options.trees; ++t) {
    // Leaves need at least one sample class in range; an empty sample list gives root leaves.
    forest.trees.push_back(grower.grow());
  }
  return forest;
}

ForestDepth foregroundDepth(const TrainingImage& image, const CameraIntrinsics& camera,
                            std::vector<float>* mm) {
  const RgbdFrame& frame = image.frame;
  const std::size_t n = std::size_t(frame.width()) * std::size_t(frame.height());
  mm->assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = frame.depthData()[i] * frame.depth_scale_mm;
    const bool object = image.labels[i] == static_cast<std::uint8_t>(PartLabel::kObject);
    if (d >= 150.0 && d <= 1000.0 && !object) (*mm)[i] = static_cast<float>(d);
  }
  ForestDepth view;
  view.mm = mm->data();
  view.width = frame.width();
  view.height = frame.height();
  view.fx = static_cast<float>(camera.fx);
  view.fy = static_cast<float>(camera.fy);
  return view;
}

int layerClass(ForestLayer layer, std::uint8_t part_label) {
  const bool hand = part_label >= 2 && part_label <= 7;
  if (layer == ForestLayer::kHandArm) return hand ? 2 : (part_label == 1 ? 1 : 0);
  return hand ? part_label - 1 : 0;
}

}  // namespace hotrack::internal
