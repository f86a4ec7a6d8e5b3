// training_tree.h — one tree of the forest trainer (forest_training.h), for trainForest.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "forest/forest.h"
#include "forest/forest_training.h"

namespace hotrack::internal {

inline constexpr int kMaxClasses = kPartClasses;
/// A training sample packs its image (the low 24 bits) and its class (the high 8).
inline constexpr std::uint32_t kImageBits = 24;
inline constexpr std::uint32_t kImageMask = (1u << kImageBits) - 1;

/// Per class: the weight of one sample in the gain and the leaf histograms.
using ClassWeights = std::array<double, kMaxClasses>;

/// Grows tree number `tree` of a forest on the `layer` samples of `images` (indices into
/// set.images, ascending), to at most `max_depth`. The tree is a function of (options.seed,
/// tree, the images and their samples) only. `progress` gets the fraction done (0 to 1) after
/// every level; `samples_used` (optional) the tree's sample count.
DecisionTree trainTree(const TrainingSamples& set, const ForestTrainingOptions& options,
                       ForestLayer layer, int max_depth, const ClassWeights& weights, int tree,
                       const std::vector<std::uint32_t>& images,
                       const std::function<void(double)>& progress,
                       std::int64_t* samples_used = nullptr);

}  // namespace hotrack::internal
