// ∫ M² of a data mixture over the grid (selfOverlapGrid, energy/self_overlap.h) against the sum
// over all pairs (selfOverlapAllPairs, the former dataSelfOverlap) and, for the smaller ones,
// against the double-precision loop (overlapRowsReference): random mixtures of 10 to 5000
// Gaussians, clustered, spread out, on a surface, with one wide Gaussian among small ones, one
// far outlier, on a line across cell borders; the real SR305 frames (whole frame and around the
// hand) and the rendered frames of the energy tests. Required: within kTol = 1e-6 relative of
// all pairs (the cutoff drops pairs below 1e-7 of their peak; the worst seen is printed). And no
// allocation once the largest mixture has been seen.
#include "energy/self_overlap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "energy/energy_test_scenes.h"
#include "energy/posed_scene.h"
#include "energy/reference_kernels.h"
#include "support/allocation_counter.h"
#include "support/sr305.h"

namespace hotrack::internal {
namespace {

constexpr double kTol = 1e-6;

void push(DataMixture* m, const Eigen::Vector3d& p, double sigma) {
  m->push(float(p.x()), float(p.y()), float(p.z()), float(sigma), kDataLabelHand, 1.0f, 0, 0, 1, 1);
}

enum class Layout { kClustered, kSpread, kSurface, kWideAmongSmall, kOutlier };

const char* layoutName(Layout l) {
  switch (l) {
    case Layout::kClustered: return "clustered";
    case Layout::kSpread: return "spread";
    case Layout::kSurface: return "surface";
    case Layout::kWideAmongSmall: return "wide among small";
    case Layout::kOutlier: return "outlier";
  }
  return "?";
}

// n Gaussians of σ 0.5–8 mm (a quadtree's leaves at 0.3–1 m) about z = 600 mm:
//  clustered: around 8 centres in a 300 mm box, a normal spread of 5–40 mm each;
//  spread: uniform in a 1 m box (most far from all others);
//  surface: on a wavy sheet 400 × 300 mm, like a frame's depth;
//  wide among small: clustered, one σ of 30 mm (cells sized for it hold many small ones);
//  outlier: clustered, one Gaussian 5 m away (a grid as wide as that).
void fillMixture(Layout layout, int n, std::mt19937_64& rng, DataMixture* m) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> spreads;
  for (int c = 0; c < 8; ++c) {
    centres.emplace_back(300 * unit(rng) - 150, 300 * unit(rng) - 150, 450 + 300 * unit(rng));
    spreads.push_back(5.0 + 35.0 * unit(rng));
  }
  m->clear();
  m->reserve(n);
  for (int i = 0; i < n; ++i) {
    const double sigma = 0.5 + 7.5 * unit(rng) * unit(rng);
    Eigen::Vector3d p;
    if (layout == Layout::kSpread) {
      p = Eigen::Vector3d(1000 * unit(rng) - 500, 1000 * unit(rng) - 500, 100 + 1000 * unit(rng));
    } else if (layout == Layout::kSurface) {
      const double u = 400 * unit(rng) - 200, v = 300 * unit(rng) - 150;
      p = Eigen::Vector3d(u, v, 600 + 40 * std::sin(u / 60) * std::cos(v / 45));
    } else {
      const std::size_t c = std::size_t(i) % centres.size();
      p = centres[c] + spreads[c] * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    }
    double s = sigma;
    if (layout == Layout::kWideAmongSmall && i == n / 2) s = 30.0;
    if (layout == Layout::kOutlier && i == n / 3) p = Eigen::Vector3d(0, 0, 5600);
    push(m, p, s);
  }
  m->finish();
}

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Σ_ij w_i w_j O_ij in double, one pair at a time.
double doubleAllPairs(const GaussianArrays& a) {
  std::vector<double> value(std::size_t(std::max(a.count, 1)));
  overlapRowsReference(a, a, value.data(), nullptr);
  double total = 0;
  for (int i = 0; i < a.count; ++i) total += double(a.weight[i]) * value[std::size_t(i)];
  return total;
}

struct Worst {
  double rel = 0;
  std::string where;
  void add(double r, const std::string& w) {
    if (r >= rel) rel = r, where = w;
  }
};

TEST(SelfOverlapGrid, EqualsAllPairsOnRandomMixtures) {
  std::mt19937_64 rng(31);
  Worst grid, all_vs_double;
  DataMixture m;
  for (const Layout layout : {Layout::kClustered, Layout::kSpread, Layout::kSurface,
                              Layout::kWideAmongSmall, Layout::kOutlier}) {
    for (const int n : {10, 17, 64, 100, 333, 1000, 2500, 5000}) {
      fillMixture(layout, n, rng, &m);
      const GaussianArrays a = dataArrays(&m);
      const double all = selfOverlapAllPairs(a);
      const double fast = selfOverlapGrid(a);
      const std::string where = std::string(layoutName(layout)) + " n " + std::to_string(n);
      EXPECT_LE(relative(fast, all), kTol) << where << ": " << fast << " vs " << all;
      grid.add(relative(fast, all), where);
      if (n <= 1000) {
        // Both float sums agree with double; the grid's (shorter rows) at least as well.
        const double exact = doubleAllPairs(a);
        EXPECT_LE(relative(fast, exact), kTol) << where;
        all_vs_double.add(relative(all, exact), where);
      }
    }
  }
  std::printf(
      "[self-overlap] random: grid vs all pairs worst rel %.1e (%s); all pairs vs double "
      "%.1e (%s)\n",
      grid.rel, grid.where.c_str(), all_vs_double.rel, all_vs_double.where.c_str());
}

TEST(SelfOverlapGrid, EdgeCases) {
  DataMixture m;
  // One Gaussian: its own overlap (π σ²)^{3/2}.
  m.clear();
  m.reserve(1);
  push(&m, Eigen::Vector3d(1, 2, 500), 3.0);
  m.finish();
  const double one = std::pow(3.14159265358979323846 * 9.0, 1.5);
  EXPECT_NEAR(selfOverlapGrid(dataArrays(&m)), one, 1e-6 * one);
  // All at one point: one cell.
  m.clear();
  m.reserve(50);
  for (int i = 0; i < 50; ++i) push(&m, Eigen::Vector3d(5, 5, 600), 1.0 + 0.1 * i);
  m.finish();
  EXPECT_LE(relative(selfOverlapGrid(dataArrays(&m)), selfOverlapAllPairs(dataArrays(&m))), kTol);
  // On lines along each axis, 1 mm apart across many cells (σ 2 mm: cells of 16 mm), so that
  // every kind of neighbour row (and its clipping at the grid's edges) is used.
  for (int axis = 0; axis < 3; ++axis) {
    m.clear();
    m.reserve(400);
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector3d p(0, 0, 600);
      p[axis] += i;
      p[(axis + 1) % 3] += 8.0 * std::sin(i / 10.0);
      push(&m, p, 2.0);
    }
    m.finish();
    EXPECT_LE(relative(selfOverlapGrid(dataArrays(&m)), selfOverlapAllPairs(dataArrays(&m))), kTol)
        << "axis " << axis;
  }
  // Nothing: 0.
  m.clear();
  m.finish();
  EXPECT_EQ(selfOverlapGrid(dataArrays(&m)), 0.0);
  EXPECT_EQ(dataSelfOverlap(nullptr, nullptr), 0.0);
}

// The mixture of a depth image (mm) inside roi, as the input stage builds it.
void frameMixture(const hotrack_test::Sr305Frame& f, const PixelRect& roi, DataMixture* m) {
  std::vector<float> depth(f.depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i)
    depth[i] = float(f.depth[i] * f.info.depth_scale_mm);
  const DepthMmView view{depth.data(), f.info.camera.width, f.info.camera.height};
  QuadtreeOptions quadtree;
  quadtree.max_leaves = 1000000;  // every leaf: a whole frame has up to 5100
  ASSERT_TRUE(
      buildDataMixture(view, roi, f.info.camera, quadtree, nullptr, kDataLabelHand, m).ok());
}

TEST(SelfOverlapGrid, EqualsAllPairsOnRealFrames) {
  const std::vector<hotrack_test::Sr305Frame> frames =
      hotrack_test::loadSr305(std::string(HOTRACK_TEST_SOURCE_DIR) + "/tests/data/sr305");
  ASSERT_EQ(frames.size(), 19u);
  Worst worst;
  DataMixture m;
  int largest = 0;
  for (const hotrack_test::Sr305Frame& f : frames) {
    // The whole frame (hand, arm, torso, face) and the hand's box of the annotations.
    int x0 = f.wrist_a.x, x1 = x0, y0 = f.wrist_a.y, y1 = y0;
    for (const auto& t : f.tips) {
      if (!t) continue;
      x0 = std::min(x0, int(t->x)), x1 = std::max(x1, int(t->x));
      y0 = std::min(y0, int(t->y)), y1 = std::max(y1, int(t->y));
    }
    const PixelRect hand{x0 - 20, y0 - 20, x1 - x0 + 40, y1 - y0 + 40};
    const PixelRect whole{0, 0, f.info.camera.width, f.info.camera.height};
    for (const PixelRect& roi : {whole, hand}) {
      frameMixture(f, roi, &m);
      ASSERT_GT(m.size(), 100);
      largest = std::max(largest, m.size());
      const double all = selfOverlapAllPairs(dataArrays(&m));
      const double fast = selfOverlapGrid(dataArrays(&m));
      const std::string where = f.sequence + " " + std::to_string(f.frame) +
                                (roi.x == 0 ? " whole" : " hand") + " n " +
                                std::to_string(m.size());
      EXPECT_LE(relative(fast, all), kTol) << where;
      worst.add(relative(fast, all), where);
    }
  }
  std::printf("[self-overlap] sr305 (largest %d Gaussians): worst rel %.1e (%s)\n", largest,
              worst.rel, worst.where.c_str());
}

TEST(SelfOverlapGrid, EqualsAllPairsOnRenderedFrames) {
  Worst worst;
  for (const BenchmarkSequence kind :
       {BenchmarkSequence::kRigid, BenchmarkSequence::kRotate, BenchmarkSequence::kPinch}) {
    auto scene = energy_test::renderedScene(kind, 3.0, false);
    ASSERT_TRUE(scene.ok()) << scene.status().toString();
    for (const DataMixture* m : {&(*scene)->hand_data, &(*scene)->object_data}) {
      const double all = selfOverlapAllPairs(dataArrays(m));
      const double fast = selfOverlapGrid(dataArrays(m));
      EXPECT_LE(relative(fast, all), kTol) << (*scene)->name;
      worst.add(relative(fast, all), (*scene)->name + " n " + std::to_string(m->size()));
    }
  }
  std::printf("[self-overlap] rendered: worst rel %.1e (%s)\n", worst.rel, worst.where.c_str());
}

TEST(SelfOverlapGrid, DoesNotAllocateOnceTheLargestMixtureWasSeen) {
  std::mt19937_64 rng(32);
  std::vector<DataMixture> mixtures(4);
  const int sizes[] = {5000, 40, 1200, 4999};
  for (std::size_t k = 0; k < mixtures.size(); ++k)
    fillMixture(Layout::kSurface, sizes[k], rng, &mixtures[k]);
  (void)dataSelfOverlap(&mixtures[0], &mixtures[0]);
  const long before = hotrack_test::allocationCount();
  double total = 0;
  for (const DataMixture& m : mixtures) total += dataSelfOverlap(&m, &mixtures[1]);
  EXPECT_EQ(hotrack_test::allocationCount() - before, 0);
  EXPECT_GT(total, 0);
}

}  // namespace
}  // namespace hotrack::internal
