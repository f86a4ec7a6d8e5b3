// E_d's SIMD kernel (energy/coverage_kernel.h) against its double-precision reference loop
// (coverageSumsReference), on every SIMD target compiled in and supported by this processor: at
// random hand poses, with 1 to 2000 data Gaussians (counts on both sides of every vector length),
// data near the hand, data all inside the model (exactly zero), all outside, far outliers, and
// data in runs around one Gaussian (which lets whole vectors skip far model Gaussians).
//
// Tolerance: the value to kValueTol relative; the gradient's largest component error to
// kGradTol of the reference gradient's norm (as EnergyPrecisions.FastAgreesWithReference
// measures it), or exact zeros where the reference is zero. The worst seen are printed.
#include "energy/coverage_kernel.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "energy/pair_kernels.h"
#include "energy/posed_scene.h"
#include "energy/reference_kernels.h"
#include "hotrack/data_mixture.h"
#include "hotrack/hand_model.h"

namespace hotrack::internal {
namespace {

constexpr double kValueTol = 1e-4;
constexpr double kGradTol = 1e-4;
constexpr double kTau = 2.0;  // EnergyOptions' defaults
constexpr double kC2 = 15.0 * 15.0;

// The hand at a random pose: 350–550 mm from the camera, any rotation, angles within limits.
HandKinematics randomHand(const HandModel& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), side(-80.0, 80.0);
  HandPose pose;
  pose.translation = Eigen::Vector3d(side(rng), side(rng), 350.0 + 200.0 * unit(rng));
  const Eigen::Vector3d axis =
      Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized();
  pose.rotation = Eigen::AngleAxisd(3.0 * unit(rng), axis).toRotationMatrix();
  for (int i = 0; i < kHandNumAngles; ++i) {
    const HandAngleLimit& l = model.limit(i);
    pose.angles[std::size_t(i)] = l.lower + unit(rng) * (l.upper - l.lower);
  }
  HandKinematics kin;
  EXPECT_TRUE(model.evaluate(pose, &kin, false).ok());
  return kin;
}

bool insideAny(const HandKinematics& kin, const Eigen::Vector3d& p, double factor) {
  for (const IsotropicGaussian& g : kin.gaussians)
    if ((p - g.mean).norm() <= factor * g.sigma) return true;
  return false;
}

enum class Placement {
  kNear,     // around a random hand Gaussian, up to 3σ from its centre: inside and outside
  kInside,   // within 0.9σ of a hand Gaussian
  kOutside,  // near the hand but outside every Gaussian by more than 5 % of its σ
  kMixed,    // near, with a tenth far outliers (0.3–2 m away)
  kRuns,     // near, in runs of 20 around one Gaussian, as a frame's data in image order: whole
             // vectors skip the exps of far model Gaussians
};

const char* placementName(Placement p) {
  switch (p) {
    case Placement::kNear: return "near";
    case Placement::kInside: return "inside";
    case Placement::kOutside: return "outside";
    case Placement::kMixed: return "mixed";
    case Placement::kRuns: return "runs";
  }
  return "?";
}

void fillData(const HandKinematics& kin, int count, Placement placement, std::mt19937_64& rng,
              DataMixture* out) {
  std::uniform_int_distribution<int> pick(0, kHandNumGaussians - 1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  out->clear();
  out->reserve(count);
  int run_gaussian = 0;
  for (int k = 0; k < count; ++k) {
    Eigen::Vector3d p;
    if (k % 20 == 0) run_gaussian = pick(rng);
    for (;;) {
      const int gi = placement == Placement::kRuns ? run_gaussian : pick(rng);
      const IsotropicGaussian& g = kin.gaussians[std::size_t(gi)];
      const Eigen::Vector3d dir =
          Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      double radius = 3.0 * g.sigma * unit(rng);
      if (placement == Placement::kInside) radius = 0.9 * g.sigma * unit(rng);
      if (placement == Placement::kMixed && unit(rng) < 0.1) radius = 300.0 + 1700.0 * unit(rng);
      p = g.mean + radius * dir;
      if (placement != Placement::kOutside || !insideAny(kin, p, 1.05)) break;
    }
    out->push(float(p.x()), float(p.y()), float(p.z()), 3.0f, kDataLabelHand, 1.0f, 0, 0, 1, 1);
  }
  out->finish();
}

struct Worst {
  double value = 0, grad = 0;
  std::string value_where, grad_where;
};

// Fast against reference for one problem; records the errors in *worst.
void compare(const GaussianArrays& data, const HandKinematics& kin, const std::string& where,
             bool expect_zero, Worst* worst) {
  for (const bool with_gradient : {false, true}) {
    CoverageSums fast, ref;
    coverageSums(data, kin.gaussians.data(), kTau, kC2, with_gradient, &fast);
    coverageSumsReference(data, kin.gaussians.data(), kTau, kC2, with_gradient, &ref);
    if (expect_zero) {
      EXPECT_EQ(ref.value, 0.0) << where;
      EXPECT_EQ(fast.value, 0.0) << where;
      for (double g : fast.grad) EXPECT_EQ(g, 0.0) << where;
      continue;
    }
    const double value_rel =
        ref.value == 0 ? std::abs(fast.value) : std::abs(fast.value - ref.value) / ref.value;
    EXPECT_LE(value_rel, kValueTol) << where << ": " << fast.value << " vs " << ref.value;
    if (value_rel > worst->value) worst->value = value_rel, worst->value_where = where;
    if (!with_gradient) {
      for (double g : fast.grad) EXPECT_EQ(g, 0.0) << where;
      continue;
    }
    double norm = 0, diff = 0;
    for (std::size_t c = 0; c < ref.grad.size(); ++c) {
      norm += ref.grad[c] * ref.grad[c];
      diff = std::max(diff, std::abs(fast.grad[c] - ref.grad[c]));
    }
    const double grad_rel = norm > 0 ? diff / std::sqrt(norm) : diff;
    EXPECT_LE(grad_rel, kGradTol) << where;
    if (grad_rel > worst->grad) worst->grad = grad_rel, worst->grad_where = where;
  }
}

class CoverageKernel : public ::testing::TestWithParam<std::int64_t> {
 protected:
  void SetUp() override { forceKernelTarget(GetParam()); }
  void TearDown() override { forceKernelTarget(0); }
};

TEST_P(CoverageKernel, AgreesWithReferenceAtRandomStates) {
  ASSERT_STREQ(activeKernelTarget(), kernelTargetName(GetParam()));
  const HandModel model;
  std::mt19937_64 rng(20);
  // Counts around every vector length (4, 8, 16 lanes) and the screen's block, and large ones.
  const int counts[] = {1,  2,  3,  5,  7,   8,   9,    15,   16,  17,
                        31, 33, 63, 65, 100, 257, 1023, 1999, 2000};
  Worst worst;
  DataMixture data;
  int problems = 0;
  for (int pose = 0; pose < 6; ++pose) {
    const HandKinematics kin = randomHand(model, rng);
    for (const Placement placement : {Placement::kNear, Placement::kInside, Placement::kOutside,
                                      Placement::kMixed, Placement::kRuns}) {
      for (const int count : counts) {
        fillData(kin, count, placement, rng, &data);
        const std::string where = std::string(kernelTargetName(GetParam())) + " pose " +
                                  std::to_string(pose) + " " + placementName(placement) + " n " +
                                  std::to_string(count);
        compare(dataArrays(&data), kin, where, placement == Placement::kInside, &worst);
        ++problems;
      }
    }
  }
  std::printf(
      "[coverage] %-6s %d problems: worst value rel %.1e (%s), gradient max|Δ|/|g| %.1e (%s)\n",
      kernelTargetName(GetParam()), problems, worst.value, worst.value_where.c_str(), worst.grad,
      worst.grad_where.c_str());
}

// Every data Gaussian far outside (0.3–2 m): ρ ≈ c², tiny gradient, no exp underflow trouble.
TEST_P(CoverageKernel, FarOutliersCostCSquared) {
  const HandModel model;
  std::mt19937_64 rng(21);
  const HandKinematics kin = randomHand(model, rng);
  DataMixture data;
  data.reserve(37);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 37; ++k) {
    const Eigen::Vector3d p =
        kin.gaussians[0].mean + Eigen::Vector3d(0, 0, 300.0 + 1700.0 * unit(rng));
    data.push(float(p.x()), float(p.y()), float(p.z()), 3.0f, kDataLabelHand, 1.0f, 0, 0, 1, 1);
  }
  data.finish();
  Worst worst;
  compare(dataArrays(&data), kin, "outliers", false, &worst);
  CoverageSums fast;
  coverageSums(dataArrays(&data), kin.gaussians.data(), kTau, kC2, true, &fast);
  EXPECT_LE(fast.value, 37 * kC2);
  EXPECT_GT(fast.value, 0.99 * 37 * kC2);
}

TEST(CoverageKernelEmpty, NoDataGivesZeros) {
  const HandModel model;
  std::mt19937_64 rng(22);
  const HandKinematics kin = randomHand(model, rng);
  DataMixture data;
  data.finish();
  CoverageSums fast;
  fast.value = 1;
  coverageSums(dataArrays(&data), kin.gaussians.data(), kTau, kC2, true, &fast);
  EXPECT_EQ(fast.value, 0.0);
  for (double g : fast.grad) EXPECT_EQ(g, 0.0);
}

std::string targetName(const ::testing::TestParamInfo<std::int64_t>& info) {
  return kernelTargetName(info.param);
}

INSTANTIATE_TEST_SUITE_P(Targets, CoverageKernel, ::testing::ValuesIn(availableKernelTargets()),
                         targetName);

}  // namespace
}  // namespace hotrack::internal
