// energy/terms.h — the built-in energy terms (private; the public way to make one is
// makeEnergyTerm, hotrack/energy.h). The tracker, the tests and the benchmarks use the classes
// directly: their scratch buffers and AlignmentTerm::lastParts() are nobody else's business.
#pragma once

#include <vector>

#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// E_a, Eq. (5), in closed form: for the hand (and likewise the object)
///   Σ_ij f_i f_j O(h_i, h_j) − 2 Σ_ij f_i O(h_i, d_j) + data_self_overlap,
/// O the overlap integral of two unnormalised isotropic Gaussians (pair_kernels.h).
/// The object is rigid, so its model–model part depends only on the weights f_i: it is
/// computed once and reused while the object model and its weights stay the same.
class AlignmentTerm final : public EnergyTerm {
 public:
  explicit AlignmentTerm(const EnergyOptions& options = {});
  const char* name() const override { return "alignment"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;

  /// The integrals of the last evaluation: ∫M_d² (the inputs' data_self_overlap), ∫M_m²
  /// (Σ f_i f_j O_ij, before β) and ∫M_d M_m (Σ f_i O_ij); E_a = data + β model − 2 cross.
  /// cross / √(data · model) is the cosine similarity of data and model (the tracker's
  /// confidence).
  struct Parts {
    double data = 0;
    double model = 0;
    double cross = 0;
  };
  const Parts& lastParts() const { return parts_; }

 private:
  double objectSelfOverlap(const internal::PosedScene& scene);

  EnergyOptions options_;
  std::vector<double> row_value_, row_grad_;
  const ObjectModel* cached_object_ = nullptr;   // the object self-overlap's key…
  std::vector<float> cached_weights_;            // …the weights it was computed with…
  std::vector<IsotropicGaussian> cached_local_;  // …and the model's Gaussians
  double cached_self_overlap_ = 0;
  Parts parts_;
};

/// E_s, Eq. (6)–(7): every model Gaussian (regardless of visibility) against the data Gaussians
/// of its kind (hand model–hand data, object model–object data) with a matching label. A hand
/// data Gaussian without a classified part (kDataLabelHand) matches every hand part.
class SemanticTerm final : public EnergyTerm {
 public:
  explicit SemanticTerm(const EnergyOptions& options = {});
  const char* name() const override { return "semantic"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;

 private:
  EnergyOptions options_;
  std::vector<double> row_value_, row_grad_;
};

/// E_p, Eq. (8): Σ over the 20 joint angles of the squared distance outside [lower, upper].
class JointLimitTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "joint_limits"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
};

/// E_t, Eq. (9): |r|², r = (X − X_{t−1}) − (X_{t−1} − X_{t−2}) over all 32 parameters; the
/// rotations' differences are the axis-angle vectors log(R R_{t−1}ᵀ) and log(R_{t−1} R_{t−2}ᵀ).
class TemporalTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "temporal"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
};

/// E_c, Eq. (10): Σ_T (|μ_k − μ_l|² − t_d²)².
class ContactTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "contact"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
};

/// E_o, Eq. (11): Σ_i (1 − f̂_i) Σ_{j ∈ H_i} (x_j − x_j^{t−1})² over the hand Gaussians, H_i the
/// joint angles that move Gaussian i (HandGaussianInfo::dof_mask; global DOFs excluded).
class OcclusionTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "occlusion"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
};

/// E_f (not in the paper): each visible object Gaussian's disc of radius κσ must project inside
/// the foreground silhouette (hand or object pixels; the hand may hide the object):
/// Σ_i f_i max(0, κσ_i − s(π(μ_i))·z_i/f)², s the signed distance of EnergyInputs, in mm².
/// With a fixed f_i, E_a's model–model part is constant for the rigid object, so nothing in E_a
/// stops visible object Gaussians from hanging over empty space; with one face visible a box
/// then turns about its long axis to show a wider face (docs/accuracy.md).
class SilhouetteTerm final : public EnergyTerm {
 public:
  /// κ, the fraction of σ that must be inside; default 0.5.
  explicit SilhouetteTerm(double kappa = 0.5) : kappa_(kappa) {}
  const char* name() const override { return "silhouette"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;

 private:
  double kappa_;
};

/// E_fh (not in the paper): every hand Gaussian's disc of radius κσ must project inside the
/// foreground silhouette, Σ_i max(0, κσ_i − s(π(μ_i))·z_i/f)², mm². Hidden Gaussians count too:
/// whatever hides a hand part (the object, another finger) is foreground itself. Without it, a
/// finger that has drifted off its data into empty space costs E_a nothing more than its lost
/// overlap, and the temporal and contact terms keep it there.
class HandSilhouetteTerm final : public EnergyTerm {
 public:
  /// κ, the fraction of σ that must be inside; default 0.5.
  explicit HandSilhouetteTerm(double kappa = 0.5) : kappa_(kappa) {}
  const char* name() const override { return "hand_silhouette"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;

 private:
  double kappa_;
};

/// E_d (not in the paper): every hand data Gaussian should lie within σ of some hand model
/// Gaussian. Per data Gaussian j, g_ij = |d_j − μ_i| − σ_i and its soft minimum over the 30
/// hand Gaussians s_j = −τ log Σ_i exp(−g_ij/τ); then
///   E_d = (1/N) Σ_j ρ(max(0, s_j)),  ρ(s) = c² s² / (s² + c²),  mm²,
/// N the number of hand data Gaussians, τ and c from EnergyOptions (coverage_softness_mm,
/// coverage_outlier_mm). E_a rewards the model for the data it overlaps but charges nothing for
/// the data it leaves unexplained: seen from its side, the hand that rolls its palm toward the
/// camera brings more Gaussians into view and lowers E_a while fingers' data go uncovered
/// (docs/accuracy.md). E_d is that missing data-to-model direction. Every hand Gaussian counts,
/// visible or not; the object's data are not read.
class DataCoverageTerm final : public EnergyTerm {
 public:
  explicit DataCoverageTerm(const EnergyOptions& options = {});
  const char* name() const override { return "coverage"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;

 private:
  double tau_, c2_;
  EnergyPrecision precision_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

namespace hotrack::internal {

// The library's way in to EnergyTerm's private accumulate (for wrappers in tests).
struct EnergyTermAccess {
  static double accumulate(EnergyTerm& term, const PosedScene& scene, double weight,
                           SceneGradient* gradient) {
    return term.accumulate(scene, weight, gradient);
  }
};

}  // namespace hotrack::internal
