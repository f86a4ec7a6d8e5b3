// A forest's size, and its per-pixel accuracy on training samples (forest_training.h).
#include <algorithm>

#include "forest/forest_training.h"
#include "forest/training_parallel.h"

namespace hotrack::internal {

ForestStats forestStats(const Forest& forest) {
  ForestStats stats;
  stats.trees = static_cast<int>(forest.trees.size());
  for (const DecisionTree& tree : forest.trees) {
    stats.nodes += tree.nodeCount();
    stats.leaves += tree.leafCount();
    stats.depth = std::max(stats.depth, tree.depth());
  }
  return stats;
}

SampleAccuracy evaluateOnSamples(const Forest& forest, const TrainingSamples& samples, int threads,
                                 const std::vector<std::uint32_t>* images) {
  const int classes = forest.classes();
  const auto cc = std::size_t(classes);
  SampleAccuracy result;
  result.confusion.assign(cc * cc, 0);
  if (forest.trees.empty()) return result;
  const int workers = std::max(1, std::min(threads, 64));
  std::vector<std::vector<std::int64_t>> confusion(std::size_t(workers),
                                                   std::vector<std::int64_t>(cc * cc, 0));
  const std::size_t n = images != nullptr ? images->size() : samples.images.size();
  parallelFor(n, workers, [&](std::size_t k, int worker) {
    const std::size_t i = images != nullptr ? std::size_t((*images)[k]) : k;
    if (i >= samples.images.size()) return;
    const SampleImage& image = samples.images[i];
    if (images == nullptr && forest.viewpoint != kAnyViewpoint &&
        image.viewpoint != forest.viewpoint)
      return;
    // A forearm-frame forest reads its image's true frame; images without one are not scored
    // (they trained nothing either).
    if (forest.forearm_frame && !image.has_forearm) return;
    const ProbeFrame frame = forest.forearm_frame ? image.forearm : ProbeFrame();
    std::vector<std::int64_t>& mine = confusion[std::size_t(worker)];
    float probs[kPartClasses];
    for (const SamplePixel& p : image.pixels(forest.layer)) {
      // classifyPixel's traversal, reading the crop (which reads like the full image).
      const float d = samples.read(image, p.x, p.y);
      const ProbeScales ks = probeScales(samples.fx, samples.fy, d, frame);
      std::fill(probs, probs + classes, 0.0f);
      for (const DecisionTree& tree : forest.trees) {
        int node = 0;
        while (tree.child[std::size_t(node)] >= 0) {
          const auto k = std::size_t(node);
          const float a = samples.read(image, probeX(p.x, ks, tree.ux[k], tree.uy[k]),
                                       probeY(p.y, ks, tree.ux[k], tree.uy[k]));
          const float b = samples.read(image, probeX(p.x, ks, tree.vx[k], tree.vy[k]),
                                       probeY(p.y, ks, tree.vx[k], tree.vy[k]));
          node = tree.child[k] + (a - b >= tree.threshold[k] ? 1 : 0);
        }
        const float* leaf =
            tree.leaf_probs.data() + std::size_t(-1 - tree.child[std::size_t(node)]) * cc;
        for (int c = 0; c < classes; ++c) probs[c] += leaf[c];
      }
      // The mean, as classifyPixel gives it (so that ties break alike).
      const float inv = 1.0f / static_cast<float>(forest.trees.size());
      for (int c = 0; c < classes; ++c) probs[c] *= inv;
      const auto best = std::size_t(std::max_element(probs, probs + classes) - probs);
      if (p.cls < classes) ++mine[std::size_t(p.cls) * cc + best];
    }
  });
  for (const std::vector<std::int64_t>& m : confusion)
    for (std::size_t k = 0; k < m.size(); ++k) result.confusion[k] += m[k];
  for (std::size_t t = 0; t < cc; ++t) {
    for (std::size_t o = 0; o < cc; ++o) {
      result.pixels += result.confusion[t * cc + o];
      if (t == o) result.correct += result.confusion[t * cc + o];
    }
  }
  return result;
}

}  // namespace hotrack::internal
