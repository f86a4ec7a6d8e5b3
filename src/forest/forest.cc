#include "forest/forest.h"

#include <algorithm>
#include <sstream>

namespace hotrack::internal {

int DecisionTree::leafCount() const {
  int n = 0;
  for (std::int32_t c : child) n += c < 0 ? 1 : 0;
  return n;
}

int DecisionTree::depth() const {
  // Children come after their parent, so one forward pass sees every parent first.
  std::vector<int> level(child.size(), 0);
  int deepest = 0;
  for (std::size_t i = 0; i < child.size(); ++i) {
    deepest = std::max(deepest, level[i]);
    if (child[i] >= 0) {
      level[std::size_t(child[i])] = level[i] + 1;
      level[std::size_t(child[i]) + 1] = level[i] + 1;
    }
  }
  return deepest;
}

int findLeaf(const DecisionTree& tree, const ForestDepth& depth, int x, int y, float d) {
  int node = 0;
  while (tree.child[std::size_t(node)] >= 0) {
    const float f = splitFeature(tree, node, depth, x, y, d);
    node = tree.child[std::size_t(node)] + (f >= tree.threshold[std::size_t(node)] ? 1 : 0);
  }
  return -1 - tree.child[std::size_t(node)];
}

int classifyPixel(const Forest& forest, const ForestDepth& depth, int x, int y, float* probs) {
  const int classes = forest.classes();
  std::fill(probs, probs + classes, 0.0f);
  if (forest.trees.empty()) return 0;
  const float d = depth.mm[static_cast<std::size_t>(y) * depth.width + x];
  int visits = 0;
  for (const DecisionTree& tree : forest.trees) {
    int node = 0;
    ++visits;
    while (tree.child[std::size_t(node)] >= 0) {
      const float f = splitFeature(tree, node, depth, x, y, d);
      node = tree.child[std::size_t(node)] + (f >= tree.threshold[std::size_t(node)] ? 1 : 0);
      ++visits;
    }
    const float* leaf =
        tree.leaf_probs.data() + std::size_t(-1 - tree.child[std::size_t(node)]) * classes;
    for (int c = 0; c < classes; ++c) probs[c] += leaf[c];
  }
  const float inv = 1.0f / static_cast<float>(forest.trees.size());
  for (int c = 0; c < classes; ++c) probs[c] *= inv;
  return visits;
}

namespace {

std::string checkTree(const DecisionTree& t, int classes) {
  std::ostringstream err;
  const std::size_t n = t.child.size();
  if (n == 0) return "has no nodes";
  if (t.ux.size() != n || t.uy.size() != n || t.vx.size() != n || t.vy.size() != n ||
      t.threshold.size() != n) {
    return "has arrays of different lengths";
  }
  std::size_t leaves = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t c = t.child[i];
    if (c >= 0) {
      if (std::size_t(c) <= i || std::size_t(c) + 1 >= n) {
        err << "node " << i << " has children " << c << ", " << std::int64_t(c) + 1 << " outside ("
            << i << ", " << n << ")";
        return err.str();
      }
      if (!std::isfinite(t.ux[i]) || !std::isfinite(t.uy[i]) || !std::isfinite(t.vx[i]) ||
          !std::isfinite(t.vy[i]) || !std::isfinite(t.threshold[i])) {
        err << "node " << i << " has a non-finite offset or threshold";
        return err.str();
      }
    } else {
      ++leaves;
    }
  }
  if (t.leaf_probs.size() != leaves * std::size_t(classes)) {
    err << "has " << leaves << " leaves but " << t.leaf_probs.size() << " leaf values (expected "
        << leaves * std::size_t(classes) << ")";
    return err.str();
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (t.child[i] >= 0) continue;
    const std::int64_t leaf = -1 - std::int64_t(t.child[i]);
    if (leaf >= std::int64_t(leaves)) {
      err << "node " << i << " names leaf " << leaf << " of " << leaves;
      return err.str();
    }
  }
  for (std::size_t l = 0; l < leaves; ++l) {
    double sum = 0;
    for (int c = 0; c < classes; ++c) {
      const float p = t.leaf_probs[l * std::size_t(classes) + std::size_t(c)];
      if (!std::isfinite(p) || p < 0) {
        err << "leaf " << l << " has an invalid probability";
        return err.str();
      }
      sum += p;
    }
    if (std::abs(sum - 1.0) > 1e-3) {
      err << "leaf " << l << " sums to " << sum << ", not 1";
      return err.str();
    }
  }
  return "";
}

}  // namespace

std::string checkForest(const Forest& forest) {
  if (forest.layer != ForestLayer::kHandArm && forest.layer != ForestLayer::kParts) {
    return "unknown layer";
  }
  if (forest.viewpoint < kAnyViewpoint || forest.viewpoint > 3) return "unknown viewpoint";
  if (forest.trees.empty()) return "has no trees";
  for (std::size_t i = 0; i < forest.trees.size(); ++i) {
    const std::string e = checkTree(forest.trees[i], forest.classes());
    if (!e.empty()) return "tree " + std::to_string(i) + " " + e;
  }
  return "";
}

}  // namespace hotrack::internal
