// The forest trainer (forest_training.h): the images dealt out to the trees, the class
// weights, and the trees grown one after the other (training_tree.h).
#include "forest/forest_training.h"

#include <algorithm>
#include <array>

#include "forest/training_rng.h"
#include "forest/training_tree.h"
#include "core/option_check.h"

namespace hotrack::internal {

Status ForestTrainingOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(checkIntRange("trees", trees, 1, 64));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("candidates", candidates, 1, 10000));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("thresholds", thresholds, 1, 1000));
  if (!(max_offset_mm > 0 && max_offset_mm <= 1000))
    return fieldError("max_offset_mm", max_offset_mm, "must be > 0 and <= 1000");
  if (!(unary_fraction >= 0 && unary_fraction <= 1))
    return fieldError("unary_fraction", unary_fraction, "must be 0 to 1");
  if (max_depth != 0) HOTRACK_RETURN_IF_ERROR(checkIntRange("max_depth", max_depth, 1, 40));
  if (!(min_gain >= 0 && min_gain <= 10))
    return fieldError("min_gain", min_gain, "must be 0 to 10");
  HOTRACK_RETURN_IF_ERROR(checkIntRange("min_samples", min_samples, 2, 1000000000));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("threads", threads, 1, 64));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("max_images", max_images, 0, 16777215));
  if (max_images != 0 && max_images < trees)
    return fieldError("max_images", max_images, "must be 0 or >= trees = " + std::to_string(trees));
  return Status();
}

int ForestTrainingOptions::depthFor(ForestLayer layer) const {
  if (max_depth != 0) return max_depth;
  return layer == ForestLayer::kHandArm ? 21 : 19;
}

Expected<Forest> trainForest(const TrainingSamples& samples, ForestLayer layer, int viewpoint,
                             const ForestTrainingOptions& options, const TrainingProgress& progress,
                             std::vector<std::uint32_t>* images_used) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (layer != ForestLayer::kHandArm && layer != ForestLayer::kParts)
    return invalidArgument("layer: unknown layer " + std::to_string(int(layer)));
  if (viewpoint < kAnyViewpoint || viewpoint > 3)
    return invalidArgument("viewpoint = " + std::to_string(viewpoint) + ": must be -1 to 3");
  if (layer == ForestLayer::kHandArm) viewpoint = kAnyViewpoint;
  if (samples.images.size() > kImageMask)
    return invalidArgument(std::to_string(samples.images.size()) +
                           " images: at most 16777215 can be trained on at once");
  if (!(samples.fx > 0 && samples.fy > 0 && samples.depth_scale_mm > 0))
    return invalidArgument("samples: the focal lengths and depth scale must be > 0");
  const int classes = classCount(layer);

  // The images this forest learns from: of its viewpoint, with samples of its layer (and, for
  // a forearm-frame forest, a forearm frame).
  std::vector<std::uint32_t> eligible;
  for (std::size_t i = 0; i < samples.images.size(); ++i) {
    const SampleImage& image = samples.images[i];
    if (viewpoint != kAnyViewpoint && image.viewpoint != viewpoint) continue;
    if (options.forearmFrameFor(layer) && !image.has_forearm) continue;
    const std::vector<SamplePixel>& pixels = image.pixels(layer);
    if (pixels.empty()) continue;
    for (const SamplePixel& p : pixels) {
      if (p.cls >= classes)
        return invalidArgument("image " + std::to_string(i) + ": a sample has class " +
                               std::to_string(int(p.cls)) + " of " + std::to_string(classes));
    }
    eligible.push_back(static_cast<std::uint32_t>(i));
  }
  if (eligible.size() < std::size_t(options.trees))
    return invalidArgument(std::to_string(eligible.size()) + " image(s) with samples for this " +
                           "forest, fewer than trees = " + std::to_string(options.trees));

  // Disjoint random shares: a seeded shuffle (cut to max_images) dealt out round-robin.
  TrainingRng rng(streamSeed(options.seed, 0xFFFFFFFFull, std::uint64_t(viewpoint + 1)));
  for (std::size_t i = eligible.size(); i > 1; --i)
    std::swap(eligible[i - 1], eligible[std::size_t(rng.below(i))]);
  if (options.max_images > 0 && eligible.size() > std::size_t(options.max_images))
    eligible.resize(std::size_t(options.max_images));

  // Class weights: total / (present classes · count), i.e. every present class weighs the same.
  ClassWeights weights;
  weights.fill(1.0);
  if (options.balance_classes) {
    std::array<std::int64_t, kMaxClasses> class_counts{};
    for (std::uint32_t i : eligible)
      for (const SamplePixel& p : samples.images[i].pixels(layer)) ++class_counts[p.cls];
    std::int64_t total = 0;
    int present = 0;
    for (int c = 0; c < classes; ++c) {
      total += class_counts[std::size_t(c)];
      present += class_counts[std::size_t(c)] > 0 ? 1 : 0;
    }
    for (int c = 0; c < classes; ++c)
      if (class_counts[std::size_t(c)] > 0)
        weights[std::size_t(c)] = double(total) / (present * double(class_counts[std::size_t(c)]));
  }

  Forest forest;
  forest.layer = layer;
  forest.viewpoint = viewpoint;
  forest.forearm_frame = options.forearmFrameFor(layer);
  forest.provenance.seed = options.seed;
  forest.provenance.images = static_cast<std::int64_t>(eligible.size());
  const int max_depth = options.depthFor(layer);
  for (int t = 0; t < options.trees; ++t) {
    std::vector<std::uint32_t> mine;
    for (std::size_t k = std::size_t(t); k < eligible.size(); k += std::size_t(options.trees))
      mine.push_back(eligible[k]);
    std::sort(mine.begin(), mine.end());
    std::int64_t used = 0;
    forest.trees.push_back(trainTree(
        samples, options, layer, max_depth, weights, t, mine,
        [&](double f) {
          if (progress) progress((double(t) + f) / double(options.trees));
        },
        &used));
    forest.provenance.samples += used;
  }
  if (progress) progress(1.0);
  if (images_used != nullptr) {
    *images_used = eligible;
    std::sort(images_used->begin(), images_used->end());
  }
  const std::string problem = checkForest(forest);
  if (!problem.empty()) return Status(StatusCode::kInternal, "trained forest: " + problem);
  return forest;
}

}  // namespace hotrack::internal
