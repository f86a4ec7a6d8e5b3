// The SIMD pair kernels (energy/pair_kernels.h) against a per-pair double-precision reference
// written here, on every SIMD target compiled in and supported by this processor.
//
// Tolerance: each row's value and gradient component must agree with the reference to within
// kRelTol = 2e-5 of that row's magnitude scale — Σ_j |term_j| for the value; for the gradient
// Σ_j |term_j| |μj − μi| / s (overlap) or Σ_j |g_j| |μi − μj| (semantic) — plus kAbsTol = 1e-29
// of the row's peak scale Σ_j w_j (2π q_ij)^{3/2} (the overlap if every pair coincided; 1 for the
// semantic term): the overlap kernel drops pairs whose exp(−d²/2s) is below e^−70 ≈ 4e-31. Lanes
// accumulate in float, so an error relative to the sum of magnitudes (not to a possibly cancelled
// sum) is what float can promise; the worst seen is about 0.4 of the tolerance (printed per
// target).
#include "energy/pair_kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace hotrack::internal {
namespace {

constexpr double kRelTol = 2e-5;
constexpr double kAbsTol = 1e-29;
constexpr float kRMax = 300.0f;
constexpr double kPi = 3.14159265358979323846;

// A mixture as owned arrays, padded to a multiple of 16 as DataMixture pads.
struct Mixture {
  std::vector<float> x, y, z, sigma2, weight, probability;
  std::vector<std::uint8_t> label;
  int count = 0;

  GaussianArrays arrays() const {
    GaussianArrays a;
    a.x = x.data(), a.y = y.data(), a.z = z.data();
    a.sigma2 = sigma2.data(), a.weight = weight.data();
    a.label = label.data(), a.probability = probability.data();
    a.count = count;
    a.padded = static_cast<int>(x.size());
    return a;
  }
};

int paddedSize(int n) { return (n + 15) / 16 * 16; }

void resize(Mixture& m, int count) {
  const std::size_t p = static_cast<std::size_t>(paddedSize(count));
  m.count = count;
  // Padding: weight 0, sigma2 1, probability 0, label 0, mean 0.
  m.x.assign(p, 0.0f), m.y.assign(p, 0.0f), m.z.assign(p, 0.0f);
  m.sigma2.assign(p, 1.0f), m.weight.assign(p, 0.0f), m.probability.assign(p, 0.0f);
  m.label.assign(p, 0);
}

// Rows: model Gaussians in a 200 mm box around z = 500 mm, σ 2–20 mm, hand parts or kObject.
// Columns: data Gaussians in the same box (so small-σ pairs far apart underflow exp), some at
// exactly a row's position, labels 0–9, random weights and probabilities.
struct Problem {
  Mixture rows, cols;
  std::vector<std::uint8_t> row_labels;
};

Problem makeProblem(int num_rows, int num_cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> box(-100.0f, 100.0f);
  std::uniform_real_distribution<float> sigma(2.0f, 20.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<int> row_label(2, 8);
  std::uniform_int_distribution<int> data_label(0, 9);
  Problem p;
  resize(p.rows, num_rows);
  p.row_labels.resize(static_cast<std::size_t>(num_rows));
  for (int i = 0; i < num_rows; ++i) {
    p.rows.x[i] = box(rng), p.rows.y[i] = box(rng), p.rows.z[i] = 500.0f + box(rng);
    const float s = sigma(rng);
    p.rows.sigma2[i] = s * s;
    p.rows.weight[i] = 1.0f;
    p.row_labels[i] = static_cast<std::uint8_t>(row_label(rng));
  }
  resize(p.cols, num_cols);
  for (int j = 0; j < num_cols; ++j) {
    if (num_rows > 0 && j % 7 == 3) {  // the same position as a row
      const int i = j % num_rows;
      p.cols.x[j] = p.rows.x[i], p.cols.y[j] = p.rows.y[i], p.cols.z[j] = p.rows.z[i];
    } else {
      p.cols.x[j] = box(rng), p.cols.y[j] = box(rng), p.cols.z[j] = 500.0f + box(rng);
    }
    const float s = sigma(rng);
    p.cols.sigma2[j] = s * s;
    p.cols.weight[j] = 0.5f + unit(rng);
    p.cols.probability[j] = unit(rng);
    p.cols.label[j] = static_cast<std::uint8_t>(data_label(rng));
    // The semantic term is discontinuous in its gradient at d = r_max; float and double may
    // disagree on which side a pair within rounding of it lies, so no pair is put there.
    for (int i = 0; i < num_rows; ++i) {
      const double dx = double(p.cols.x[j]) - p.rows.x[i], dy = double(p.cols.y[j]) - p.rows.y[i];
      const double dz = double(p.cols.z[j]) - p.rows.z[i];
      if (std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - kRMax) < 1e-2) {
        p.cols.x[j] += 0.1f;
        i = -1;  // check every row again
      }
    }
  }
  return p;
}

// The reference result of one kernel for all rows, with the magnitude scales of the tolerance.
struct Reference {
  std::vector<double> value, grad, value_scale, grad_scale;
  std::vector<double> peak_scale;  ///< the absolute part of the tolerance, before kAbsTol
};

Reference overlapReference(const Mixture& rows, const Mixture& cols) {
  Reference r;
  const std::size_t n = static_cast<std::size_t>(rows.count);
  r.value.assign(n, 0.0), r.grad.assign(3 * n, 0.0);
  r.value_scale.assign(n, 0.0), r.grad_scale.assign(n, 0.0), r.peak_scale.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < cols.x.size(); ++j) {
      const double d[3] = {double(cols.x[j]) - rows.x[i], double(cols.y[j]) - rows.y[i],
                           double(cols.z[j]) - rows.z[i]};
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double si = rows.sigma2[i], sj = cols.sigma2[j], s = si + sj;
      const double peak = cols.weight[j] * std::pow(2.0 * kPi * si * sj / s, 1.5);
      const double o = peak * std::exp(-d2 / (2.0 * s));
      r.peak_scale[i] += peak;
      r.value[i] += o;
      r.value_scale[i] += std::abs(o);
      for (int k = 0; k < 3; ++k) r.grad[3 * i + k] += o * d[k] / s;
      r.grad_scale[i] += std::abs(o) * std::sqrt(d2) / s;
    }
  }
  return r;
}

bool labelsMatch(std::uint8_t row, std::uint8_t col) {
  return col == row || (col == 9 && row >= 2 && row <= 7);
}

Reference semanticReference(const Mixture& rows, const std::vector<std::uint8_t>& row_labels,
                            const Mixture& cols, double r_max) {
  Reference r;
  const std::size_t n = static_cast<std::size_t>(rows.count);
  r.value.assign(n, 0.0), r.grad.assign(3 * n, 0.0);
  r.value_scale.assign(n, 0.0), r.grad_scale.assign(n, 0.0), r.peak_scale.assign(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < cols.x.size(); ++j) {
      const double d[3] = {double(rows.x[i]) - cols.x[j], double(rows.y[i]) - cols.y[j],
                           double(rows.z[i]) - cols.z[j]};
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double dist = std::sqrt(d2);
      if (!labelsMatch(row_labels[i], cols.label[j]) || dist > r_max) continue;
      const double p = cols.probability[j];
      const double alpha = (1.0 - dist / r_max) * p;
      r.value[i] += alpha * d2;
      r.value_scale[i] += std::abs(alpha * d2);
      const double g = p * (2.0 - 3.0 * dist / r_max);
      for (int k = 0; k < 3; ++k) r.grad[3 * i + k] += g * d[k];
      r.grad_scale[i] += std::abs(g) * dist;
    }
  }
  return r;
}

// Compares a kernel's output with the reference; grad may be null (values only).
::testing::AssertionResult agrees(const Reference& ref, const std::vector<double>& value,
                                  const std::vector<double>* grad) {
  for (std::size_t i = 0; i < ref.value.size(); ++i) {
    const double tol_v = kRelTol * ref.value_scale[i] + kAbsTol * ref.peak_scale[i];
    if (!(std::abs(value[i] - ref.value[i]) <= tol_v)) {
      return ::testing::AssertionFailure()
             << "row " << i << ": value " << value[i] << ", reference " << ref.value[i]
             << " (scale " << ref.value_scale[i] << ")";
    }
    if (grad == nullptr) continue;
    const double tol_g = kRelTol * ref.grad_scale[i] + kAbsTol * ref.peak_scale[i];
    for (int k = 0; k < 3; ++k) {
      const double got = (*grad)[3 * i + k], want = ref.grad[3 * i + k];
      if (!(std::abs(got - want) <= tol_g)) {
        return ::testing::AssertionFailure()
               << "row " << i << ": grad[" << k << "] " << got << ", reference " << want
               << " (scale " << ref.grad_scale[i] << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// The largest error of a kernel's output as a fraction of the tolerance, for the log.
double worstErrorOverTolerance(const Reference& ref, const std::vector<double>& value,
                               const std::vector<double>& grad) {
  double worst = 0.0;
  for (std::size_t i = 0; i < ref.value.size(); ++i) {
    const double tol_v = kRelTol * ref.value_scale[i] + kAbsTol * ref.peak_scale[i];
    const double tol_g = kRelTol * ref.grad_scale[i] + kAbsTol * ref.peak_scale[i];
    worst = std::max(worst, std::abs(value[i] - ref.value[i]) / tol_v);
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(grad[3 * i + k] - ref.grad[3 * i + k]) / tol_g);
    }
  }
  return worst;
}

// Values computed without the gradient: the same sums, though the compiler may fuse a multiply
// and add differently in that loop, so they agree to float rounding rather than bit for bit.
::testing::AssertionResult sameValues(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(std::abs(a[i] - b[i]) <= 1e-6 * std::abs(b[i]) + kAbsTol)) {
      return ::testing::AssertionFailure()
             << "row " << i << ": " << a[i] << " without the gradient, " << b[i] << " with it";
    }
  }
  return ::testing::AssertionSuccess();
}

std::string targetNames() {
  std::ostringstream names;
  for (const std::int64_t t : availableKernelTargets()) names << kernelTargetName(t) << " ";
  return names.str();
}

// Every test runs once per target; TearDown restores normal dispatch even after a failure.
class PairKernels : public ::testing::Test {
 protected:
  void TearDown() override { forceKernelTarget(0); }
};

const int kRowCounts[] = {30, 64};
const int kColCounts[] = {0, 1, 17, 256, 600, 1000};

TEST_F(PairKernels, ListsAndForcesTargets) {
  const std::vector<std::int64_t> targets = availableKernelTargets();
  ASSERT_FALSE(targets.empty());
  std::cout << "[ targets  ] " << targetNames() << "(best " << activeKernelTarget() << ")\n";
  RecordProperty("kernel_targets", targetNames());
  EXPECT_STREQ(activeKernelTarget(), kernelTargetName(targets.front()));
  for (const std::int64_t t : targets) {
    forceKernelTarget(t);
    EXPECT_STREQ(activeKernelTarget(), kernelTargetName(t));
    // The full list stays visible while a target is forced.
    EXPECT_EQ(availableKernelTargets(), targets);
  }
  forceKernelTarget(0);
  EXPECT_STREQ(activeKernelTarget(), kernelTargetName(targets.front()));
}

TEST_F(PairKernels, OverlapMatchesReferenceOnEveryTarget) {
  for (const std::int64_t t : availableKernelTargets()) {
    forceKernelTarget(t);
    double worst = 0.0;
    for (const int num_rows : kRowCounts) {
      for (const int num_cols : kColCounts) {
        SCOPED_TRACE(std::string(kernelTargetName(t)) + " rows " + std::to_string(num_rows) +
                     " cols " + std::to_string(num_cols));
        const Problem p = makeProblem(num_rows, num_cols, 1000u * num_rows + num_cols);
        const Reference ref = overlapReference(p.rows, p.cols);
        std::vector<double> value(num_rows, -1.0), grad(3 * num_rows, -1.0);
        overlapRows(p.rows.arrays(), p.cols.arrays(), value.data(), grad.data());
        EXPECT_TRUE(agrees(ref, value, &grad));
        worst = std::max(worst, worstErrorOverTolerance(ref, value, grad));
        std::vector<double> value_only(num_rows, -1.0);
        overlapRows(p.rows.arrays(), p.cols.arrays(), value_only.data(), nullptr);
        EXPECT_TRUE(sameValues(value_only, value));
        // Unpadded columns (outside the contract) take the partial-vector path that targets
        // with more than 16 lanes would take; padding adds nothing, so the reference holds.
        GaussianArrays unpadded = p.cols.arrays();
        unpadded.padded = unpadded.count;
        overlapRows(p.rows.arrays(), unpadded, value.data(), grad.data());
        EXPECT_TRUE(agrees(ref, value, &grad)) << "unpadded";
      }
    }
    std::cout << "[ overlap  ] " << kernelTargetName(t) << ": worst error / tolerance " << worst
              << "\n";
  }
}

TEST_F(PairKernels, SemanticMatchesReferenceOnEveryTarget) {
  for (const std::int64_t t : availableKernelTargets()) {
    forceKernelTarget(t);
    double worst = 0.0;
    for (const int num_rows : kRowCounts) {
      for (const int num_cols : kColCounts) {
        SCOPED_TRACE(std::string(kernelTargetName(t)) + " rows " + std::to_string(num_rows) +
                     " cols " + std::to_string(num_cols));
        const Problem p = makeProblem(num_rows, num_cols, 7000u * num_rows + num_cols);
        const Reference ref = semanticReference(p.rows, p.row_labels, p.cols, kRMax);
        std::vector<double> value(num_rows, -1.0), grad(3 * num_rows, -1.0);
        semanticRows(p.rows.arrays(), p.row_labels.data(), p.cols.arrays(), kRMax, value.data(),
                     grad.data());
        EXPECT_TRUE(agrees(ref, value, &grad));
        worst = std::max(worst, worstErrorOverTolerance(ref, value, grad));
        std::vector<double> value_only(num_rows, -1.0);
        semanticRows(p.rows.arrays(), p.row_labels.data(), p.cols.arrays(), kRMax,
                     value_only.data(), nullptr);
        EXPECT_TRUE(sameValues(value_only, value));
        GaussianArrays unpadded = p.cols.arrays();
        unpadded.padded = unpadded.count;
        semanticRows(p.rows.arrays(), p.row_labels.data(), unpadded, kRMax, value.data(),
                     grad.data());
        EXPECT_TRUE(agrees(ref, value, &grad)) << "unpadded";
      }
    }
    std::cout << "[ semantic ] " << kernelTargetName(t) << ": worst error / tolerance " << worst
              << "\n";
  }
}

// The comparison is able to fail: a flipped gradient sign, a value off by 1e-3, a wildcard
// handled wrongly (hand data against the object row) are all caught.
TEST_F(PairKernels, ComparisonCatchesWrongResults) {
  const Problem p = makeProblem(30, 256, 5);
  const Reference ref = overlapReference(p.rows, p.cols);
  std::vector<double> value(30), grad(90);
  overlapRows(p.rows.arrays(), p.cols.arrays(), value.data(), grad.data());
  ASSERT_TRUE(agrees(ref, value, &grad));
  std::vector<double> flipped = grad;
  for (double& g : flipped) g = -g;
  EXPECT_FALSE(agrees(ref, value, &flipped));
  std::vector<double> off = value;
  off[7] *= 1.001;
  EXPECT_FALSE(agrees(ref, off, &grad));

  Problem q = p;
  for (std::uint8_t& l : q.row_labels) l = 8;  // kObject: the hand wildcard must not match
  const Reference object_ref = semanticReference(q.rows, q.row_labels, q.cols, kRMax);
  const Reference hand_ref = semanticReference(p.rows, p.row_labels, p.cols, kRMax);
  semanticRows(q.rows.arrays(), q.row_labels.data(), q.cols.arrays(), kRMax, value.data(),
               grad.data());
  EXPECT_TRUE(agrees(object_ref, value, &grad));
  EXPECT_FALSE(agrees(hand_ref, value, &grad));
}

// A pair is kept down to d²/2s = 70 and dropped (exactly 0, no NaN) beyond; identical positions
// give the peak (2π q)^{3/2} w.
TEST_F(PairKernels, OverlapOfSinglePairs) {
  for (const std::int64_t t : availableKernelTargets()) {
    forceKernelTarget(t);
    for (const double a : {0.0, 1.0, 30.0, 60.0, 69.0, 71.0, 200.0, 1e6}) {
      Problem p = makeProblem(1, 1, 4);
      p.rows.x[0] = 10, p.rows.y[0] = -20, p.rows.z[0] = 480, p.rows.sigma2[0] = 25;
      p.cols.sigma2[0] = 75, p.cols.weight[0] = 2;
      const double s = 100.0, dist = std::sqrt(2.0 * s * a);  // d²/2s = a
      p.cols.x[0] = static_cast<float>(10 + dist), p.cols.y[0] = -20, p.cols.z[0] = 480;
      const double d = double(p.cols.x[0]) - 10.0;
      const double want = 2.0 * std::pow(2.0 * kPi * 25.0 * 75.0 / s, 1.5) *
                          (a < 70.0 ? std::exp(-d * d / (2.0 * s)) : 0.0);
      double value = -1.0, grad[3] = {-1.0, -1.0, -1.0};
      overlapRows(p.rows.arrays(), p.cols.arrays(), &value, grad);
      SCOPED_TRACE(std::string(kernelTargetName(t)) + " d²/2s " + std::to_string(a));
      EXPECT_NEAR(value, want, 1e-5 * want + 1e-300);
      EXPECT_NEAR(grad[0], want * d / s, 1e-5 * std::abs(want * d / s) + 1e-300);
      EXPECT_EQ(grad[1], 0.0);
      EXPECT_EQ(grad[2], 0.0);
    }
  }
}

// The wildcard label 9 matches hand parts 2..7 only; equal labels always match.
TEST_F(PairKernels, SemanticLabelMatching) {
  for (const std::int64_t t : availableKernelTargets()) {
    forceKernelTarget(t);
    for (int row_label = 0; row_label <= 9; ++row_label) {
      for (int col_label = 0; col_label <= 9; ++col_label) {
        Problem p = makeProblem(1, 1, 3);
        p.rows.x[0] = 0, p.rows.y[0] = 0, p.rows.z[0] = 500;
        p.cols.x[0] = 10, p.cols.y[0] = 0, p.cols.z[0] = 500;
        p.cols.probability[0] = 1.0f;
        p.cols.label[0] = static_cast<std::uint8_t>(col_label);
        p.row_labels[0] = static_cast<std::uint8_t>(row_label);
        double value = -1.0, grad[3] = {};
        semanticRows(p.rows.arrays(), p.row_labels.data(), p.cols.arrays(), kRMax, &value, grad);
        const bool match =
            col_label == row_label || (col_label == 9 && row_label >= 2 && row_label <= 7);
        // α d² = (1 − 10/300) · 100; ∂/∂x_i = (2 − 3·10/300)(0 − 10).
        EXPECT_NEAR(value, match ? (1.0 - 10.0 / 300.0) * 100.0 : 0.0, 1e-4)
            << kernelTargetName(t) << " row " << row_label << " col " << col_label;
        EXPECT_NEAR(grad[0], match ? (2.0 - 0.1) * -10.0 : 0.0, 1e-4);
      }
    }
  }
}

// ∂value/∂μ_i from the kernels against central differences of their own values (float, so a
// step of 0.05 mm and a loose tolerance) and of the double reference (tight): checks the sign
// and the factor of the gradient formulas, not only the agreement with a reference.
TEST_F(PairKernels, GradientsMatchFiniteDifferences) {
  Problem p = makeProblem(4, 300, 11);
  // Put the data near row 0 so its gradient is large and no pair is near the r_max edge.
  std::mt19937 rng(2);
  std::normal_distribution<float> spread(0.0f, 15.0f);
  for (int j = 0; j < p.cols.count; ++j) {
    p.cols.x[j] = p.rows.x[0] + spread(rng) + 5.0f;
    p.cols.y[j] = p.rows.y[0] + spread(rng) - 3.0f;
    p.cols.z[j] = p.rows.z[0] + spread(rng) + 2.0f;
    p.cols.label[j] = 9;
  }
  p.row_labels[0] = 4;
  const double h = 0.05;
  for (const std::int64_t t : availableKernelTargets()) {
    forceKernelTarget(t);
    SCOPED_TRACE(kernelTargetName(t));
    std::vector<double> value(4), grad(12), sem_value(4), sem_grad(12);
    overlapRows(p.rows.arrays(), p.cols.arrays(), value.data(), grad.data());
    semanticRows(p.rows.arrays(), p.row_labels.data(), p.cols.arrays(), kRMax, sem_value.data(),
                 sem_grad.data());
    std::vector<float>* coordinate[3] = {&p.rows.x, &p.rows.y, &p.rows.z};
    for (int k = 0; k < 3; ++k) {
      const float saved = (*coordinate[k])[0];
      double fd[2], sem_fd[2], ref_fd[2], ref_sem_fd[2];
      for (int side = 0; side < 2; ++side) {
        (*coordinate[k])[0] = static_cast<float>(saved + (side == 0 ? h : -h));
        std::vector<double> v(4), sv(4);
        overlapRows(p.rows.arrays(), p.cols.arrays(), v.data(), nullptr);
        semanticRows(p.rows.arrays(), p.row_labels.data(), p.cols.arrays(), kRMax, sv.data(),
                     nullptr);
        fd[side] = v[0], sem_fd[side] = sv[0];
        ref_fd[side] = overlapReference(p.rows, p.cols).value[0];
        ref_sem_fd[side] = semanticReference(p.rows, p.row_labels, p.cols, kRMax).value[0];
      }
      // The float step actually taken.
      (*coordinate[k])[0] = static_cast<float>(saved + h);
      const double step = double((*coordinate[k])[0]);
      (*coordinate[k])[0] = static_cast<float>(saved - h);
      const double two_h = step - double((*coordinate[k])[0]);
      (*coordinate[k])[0] = saved;

      const double g = grad[k], sg = sem_grad[k];
      const double scale = std::abs(grad[0]) + std::abs(grad[1]) + std::abs(grad[2]);
      const double sem_scale =
          std::abs(sem_grad[0]) + std::abs(sem_grad[1]) + std::abs(sem_grad[2]);
      ASSERT_GT(scale, 0.0);
      ASSERT_GT(sem_scale, 0.0);
      EXPECT_NEAR((ref_fd[0] - ref_fd[1]) / two_h, g, 1e-4 * scale) << "overlap axis " << k;
      EXPECT_NEAR((fd[0] - fd[1]) / two_h, g, 1e-2 * scale) << "overlap axis " << k;
      EXPECT_NEAR((ref_sem_fd[0] - ref_sem_fd[1]) / two_h, sg, 1e-4 * sem_scale)
          << "semantic axis " << k;
      EXPECT_NEAR((sem_fd[0] - sem_fd[1]) / two_h, sg, 1e-2 * sem_scale) << "semantic axis " << k;
    }
  }
}

TEST_F(PairKernels, ExpSumMatchesReference) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> arg(-30.0f, 5.0f);
  // One spare float in front, so the kernel also reads from a pointer not aligned to a vector.
  std::vector<float> x(1001);
  for (float& v : x) v = arg(rng);
  x[5] = -200.0f;  // underflows to 0
  x[6] = 0.0f;
  for (const std::int64_t t : availableKernelTargets()) {
    forceKernelTarget(t);
    for (const int n : {0, 1, 15, 16, 17, 1000}) {
      double want = 0.0;
      for (int k = 0; k < n; ++k) want += std::exp(double(x[1 + k]));
      const double got = expSum(x.data() + 1, n);
      EXPECT_NEAR(got, want, 2e-6 * want + 1e-30) << kernelTargetName(t) << " n " << n;
    }
  }
}

}  // namespace
}  // namespace hotrack::internal
