// training_split.h — the split search of one node (training_tree.cc): candidate offsets and
// thresholds drawn from the node's own random stream, scored by information gain.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "forest/training_node.h"

namespace hotrack::internal {

/// What every node's search shares.
struct SplitSearch {
  const ForestTrainingOptions* options = nullptr;
  int classes = 0;
  ClassWeights weights{};
  int tree = 0;
};

/// A worker's buffers, reused from node to node.
struct SplitScratch {
  std::vector<Offsets> offsets;      // per candidate
  std::vector<std::uint32_t> picks;  // candidates × thresholds: samples giving thresholds
  std::vector<float> thresholds;     // per candidate of the task: sorted, distinct, padded
  std::vector<std::size_t> threshold_count;
  std::vector<float> values;                 // a small node's feature values
  std::vector<std::int64_t> counts;          // per candidate × bin × present class
  std::array<double, kMaxClasses> weight{};  // per present class
};

/// bins[i] = how many of the sorted thresholds t[0 … nt) are <= f[i] (std::upper_bound), for
/// i < len. Above 64 thresholds, t must be padded with +inf to the next 2^k − 1 entries.
void binValues(const float* f, std::size_t len, const float* t, std::size_t nt, std::int32_t* bins);

/// The best split among candidates [first, last) of the node (candidate −1 when no threshold
/// separates its samples). The candidates are a function of (seed, tree, node index) and the
/// node's size, so that any division of a node's candidates between tasks finds the same best.
Split bestSplit(const TreeSamples& data, const OpenNode& open, int first, int last,
                const SplitSearch& search, SplitScratch* scratch);

}  // namespace hotrack::internal
