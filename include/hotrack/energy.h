// hotrack/energy.h — the tracking energies of Sridhar et al., ECCV 2016, §6–7, Eq. (2)–(11):
// one class per term behind one interface, each giving its value and, optionally, its analytic
// gradient with respect to the scene's 32 parameters (26 hand, 6 object).
//
//   E_a  AlignmentTerm   Eq. (5)  ∫ (M_dh − M_h)² + (M_do − M_o)², model weights w_i = f_i
//   E_s  SemanticTerm    Eq. (6)  label-matched attraction, cut-off r_max, best-class probability
//   E_p  JointLimitTerm  Eq. (8)  soft joint limits
//   E_t  TemporalTerm    Eq. (9)  constant velocity from the last two poses
//   E_c  ContactTerm     Eq. (10) touch constraints between fingertips and the object
//   E_o  OcclusionTerm   Eq. (11) occluded hand parts keep their joint angles
//   E_f  SilhouetteTerm      object Gaussians projecting outside the silhouette (not in §6)
//   E_fh HandSilhouetteTerm  hand Gaussians projecting outside it (not in §6; w_fh 0 default)
//   E_d  DataCoverageTerm    hand data that no hand model Gaussian explains (not in §6)
//   E_align = E_a + w_p E_p + w_t E_t + w_c E_c + w_o E_o  + w_d E_d + w_f E_f + w_fh E_fh  (Eq. 3)
//   E_label = E_a + w_s E_s + w_p E_p                      + w_d E_d + w_f E_f + w_fh E_fh  (Eq. 4)
//   E_val   = E_a + w_p E_p                                                      (§6)
// (CombinedEnergy::create; a term whose weight is 0 is left out.)
//
// Parameters and gradients. The 32 parameters are the hand's 26 DOFs (hand_model.h: translation
// mm, rotation increment rad, 20 joint angles rad) then the object's 6 (translation mm, rotation
// increment rad; object_model.h). A gradient is dE/dδ at δ = 0 for the increment of
// ScenePose::applyIncrement, so a step −h·g is applied with applyIncrement(−h·g).
//
// Units: millimetres and radians throughout, as the paper's weights assume; E_a and E_s are in
// mm³ and mm² (integrals of unnormalised Gaussians, squared distances), E_p, E_o in rad² (and mm²
// for the translations in E_t), E_c in mm⁴.
//
// Threads: a term object keeps its own scratch buffers, so one object must not be evaluated
// from two threads at once; give each thread (each proposal) its own objects. The inputs are
// only read.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hotrack/data_mixture.h"
#include "hotrack/export.h"
#include "hotrack/hand_model.h"
#include "hotrack/object_model.h"
#include "hotrack/pose.h"
#include "hotrack/status.h"

namespace hotrack {
namespace internal {  // private: the posed model and gradient buffers (src/energy/)
class PosedScene;
class SceneGradient;
}  // namespace internal

inline namespace HOTRACK_ABI_NAMESPACE {

/// |X|: 26 hand then 6 object parameters.
inline constexpr int kSceneNumParams = kHandNumDofs + kObjectDof;
/// The index of object parameter k (0–5) in a 32-vector.
inline constexpr int kSceneObjectOffset = kHandNumDofs;

/// The scene's parameters X: the hand's pose and the object's.
struct HOTRACK_EXPORT ScenePose {
  HandPose hand;
  RigidPose object;  ///< cam_from_object

  /// Applies δ (32 values): hand.applyIncrement(δ[0..25]), then the object's increment
  /// δ[26..31] (object_model.h: translation, then rotation about the object's origin). Error
  /// (pose unchanged) when delta is null or a value is not finite.
  Status applyIncrement(const double* delta);
  /// The pose as 32 numbers: HandPose::toVector(), then the object's translation and
  /// axis-angle rotation. For logging and the tracked CSV; not an increment.
  std::array<double, kSceneNumParams> toVector() const;
  /// False when any value is NaN or infinite.
  bool finite() const;
};

/// A touch constraint of E_c (Eq. 10): the fingertip Gaussian `hand_gaussian` (0–29) should be
/// `target_mm` (t_d) from the object Gaussian `object_gaussian`.
struct TouchConstraint {
  int hand_gaussian = 0;
  int object_gaussian = 0;
  double target_mm = 0;
};

struct HOTRACK_EXPORT TouchOptions {
  /// δ_R / t_d: a contact is released when its Gaussians are farther apart than this times
  /// t_d; > 1 so contacts do not flicker (§7: "δ_R > t_d"). Default 1.25, range (1, 10].
  double release_factor = 1.25;
  /// ok, or an error naming the field ("touch.release_factor = 1: must be in (1, 10]").
  Status validate() const;
};

/// The set T of E_c, kept across frames (§7). Reuse one per tracker; it does not allocate once
/// it has held its largest set (at most 5 fingertips × the object's Gaussians).
class HOTRACK_EXPORT TouchSet {
 public:
  /// Updates the set from the last pose: keeps each contact until its distance exceeds
  /// release_factor · t_d, and adds (k, l, t_d = σ_k + σ_l) for every fingertip Gaussian k
  /// closer than σ_k + σ_l to object Gaussian l. `object_gaussians` are in the camera frame (the
  /// object model's order); nullptr with count 0 clears the set (no object).
  Status update(const HandModel& hand_model, const HandKinematics& hand,
                const IsotropicGaussian* object_gaussians, int object_count,
                const TouchOptions& options = {});
  void clear() { constraints_.clear(); }
  const std::vector<TouchConstraint>& constraints() const { return constraints_; }

 private:
  std::vector<TouchConstraint> constraints_;
};

/// Everything an energy reads that stays fixed while one frame is optimised. Non-owning: the
/// pointed-to objects must outlive the evaluations.
struct HOTRACK_EXPORT EnergyInputs {
  const HandModel* hand_model = nullptr;      ///< required
  const ObjectModel* object_model = nullptr;  ///< null or empty: no object in the scene
  const DataMixture* hand_data = nullptr;     ///< M_dh; null: empty
  const DataMixture* object_data = nullptr;   ///< M_do; null: empty
  /// f_i of the 30 hand Gaussians, [0, 1] (VisibilityMap::visibility()); null: all 1.
  const float* hand_visibility = nullptr;
  /// f_i of the object's Gaussians, [0, 1], model order; null: all 1.
  const float* object_visibility = nullptr;
  /// f̂_i of the 30 hand Gaussians, [0, 1] (VisibilityMap::occlusionWeights()); null: all 1,
  /// which switches E_o off.
  const float* occlusion_weights = nullptr;
  /// X_{t−1}: the last frame's result (E_t, E_o).
  ScenePose previous;
  /// X_{t−2}: the one before (E_t). Set it equal to `previous` when there is no history: E_t
  /// then damps the change from the last pose.
  ScenePose before_previous;
  /// The touch set T (E_c); null with count 0: none.
  const TouchConstraint* touches = nullptr;
  int touch_count = 0;
  /// The silhouette (SilhouetteTerm): the signed distance, in pixels, of each pixel to the
  /// boundary of the foreground (hand or object depth), > 0 inside, < 0 outside; width × height
  /// floats, row-major, in `camera`'s image. Null: the term is off.
  const float* silhouette_distance_px = nullptr;
  CameraIntrinsics silhouette_camera;
  /// The constant data–data part of E_a, ∫ M_dh² + ∫ M_do² (dataSelfOverlap). It does not move
  /// the optimum; it makes E_a the true integral (≥ 0) for reporting. Default 0.
  double data_self_overlap = 0;

  /// ok, or an error naming what is wrong: a missing hand model, a mixture whose arrays are not
  /// padded, a touch index out of range, a non-finite previous pose.
  Status validate() const;
};

/// ∫ M_dh² + ∫ M_do² of the two data mixtures (either may be null), for
/// EnergyInputs::data_self_overlap. Costs one data × data pass; compute it once per frame.
HOTRACK_EXPORT double dataSelfOverlap(const DataMixture* hand_data,
                                      const DataMixture* object_data);

/// How the pair loops of E_a and E_s, and E_d's loop over data and hand Gaussians, are computed.
enum class EnergyPrecision {
  kFast,       ///< single-precision SIMD kernels, dispatched at run time (default)
  kReference,  ///< plain double-precision loops: slow, for checking the fast ones
};

/// The options of the individual terms.
struct HOTRACK_EXPORT EnergyOptions {
  /// r_max of E_s (Eq. 7), mm; (0, 10^5] (100 m: beyond any depth camera's range), default 300
  /// (§7: 30 cm).
  double semantic_cutoff_mm = 300.0;
  EnergyPrecision precision = EnergyPrecision::kFast;
  /// β, the weight of E_a's model–model part Σ f_i f_j O_ij; [0, 1], default 1 (Eq. 5 as
  /// written). The model's Gaussians are volumetric (σ ≈ 10 mm) and the data's are small ones
  /// on the visible surface (σ ≈ 2–5 mm), so at β = 1 the model's self-repulsion is as strong
  /// as its attraction to the data and the minimum sits 10–30 mm from the true pose; the
  /// tracker uses a smaller β (TrackerOptions). β = 1/w_d is the same as giving every data
  /// Gaussian the weight w_d instead of 1 (up to a constant factor).
  double self_overlap_weight = 1.0;
  /// β for the object's model–model part alone; [0, 1], or −1 (default) for
  /// self_overlap_weight. The hand's articulation needs a stronger self-repulsion (its
  /// Gaussians crowd onto the data) than the rigid object, whose part is a constant per frame
  /// and only weighs it against the hand.
  double object_self_overlap_weight = -1.0;
  /// Divide E_a by the data's self-overlap ∫M_d² (EnergyInputs::data_self_overlap, when > 0),
  /// making it dimensionless: 0 at a perfect fit, about 1 when model and data do not overlap.
  /// The paper's weights (w_p 0.1, …) are relative to an E_a whose scale it does not state;
  /// in mm³ they make the priors vanish beside E_a (≈ 10⁵). Default false (Eq. 5 as written).
  bool normalise_alignment = false;
  /// τ of E_d's soft minimum over the hand Gaussians (DataCoverageTerm), mm; (0, 100],
  /// default 2. Smaller follows the nearest Gaussian more sharply (and its jumps from one
  /// Gaussian to the next).
  double coverage_softness_mm = 2.0;
  /// c of E_d's Geman–McClure loss, mm; (0, 1000], default 15: a data Gaussian farther than
  /// about c outside every hand Gaussian costs at most c² (a stray arm or object pixel in the
  /// hand's data must not drag the hand).
  double coverage_outlier_mm = 15.0;
  /// ok, or an error naming the field ("energy.semantic_cutoff_mm = 0: must be > 0, at most
  /// 1e5").
  Status validate() const;
};

/// One energy term, or a weighted sum of terms. Not copyable (it owns scratch buffers).
class HOTRACK_EXPORT EnergyTerm {
 public:
  virtual ~EnergyTerm();
  EnergyTerm(const EnergyTerm&) = delete;
  EnergyTerm& operator=(const EnergyTerm&) = delete;

  /// "alignment", "semantic", "joint_limits", "temporal", "contact", "occlusion", or the name
  /// of a combined energy ("align", "label", "val").
  virtual const char* name() const = 0;

  /// E(X) into *value; when gradient is not null, dE/dδ (32 values) into it. No heap
  /// allocation once the term has seen the largest mixture. Errors (nothing written): invalid
  /// inputs (EnergyInputs::validate), a pose that is not finite, a null value.
  Status evaluate(const EnergyInputs& inputs, const ScenePose& pose, double* value,
                  double* gradient);

  /// For CombinedEnergy and the library: adds weight · E to the return value's sum and
  /// weight · dE/d(means, parameters) into *gradient (null: value only). Returns E unweighted.
  virtual double accumulate(const internal::PosedScene& scene, double weight,
                            internal::SceneGradient* gradient) = 0;

 protected:
  EnergyTerm();

 private:
  std::unique_ptr<internal::PosedScene> scene_;
  std::unique_ptr<internal::SceneGradient> gradient_;
};

/// E_a, Eq. (5), in closed form: for the hand (and likewise the object)
///   Σ_ij f_i f_j O(h_i, h_j) − 2 Σ_ij f_i O(h_i, d_j) + data_self_overlap,
/// O the overlap integral of two unnormalised isotropic Gaussians (pair_kernels.h).
/// The object is rigid, so its model–model part depends only on the weights f_i: it is
/// computed once and reused while the object model and its weights stay the same.
class HOTRACK_EXPORT AlignmentTerm final : public EnergyTerm {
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
  const ObjectModel* cached_object_ = nullptr;  // the object self-overlap's key…
  std::vector<float> cached_weights_;           // …the weights it was computed with…
  std::vector<IsotropicGaussian> cached_local_;  // …and the model's Gaussians
  double cached_self_overlap_ = 0;
  Parts parts_;
};

/// E_s, Eq. (6)–(7): every model Gaussian (regardless of visibility) against the data Gaussians
/// of its kind (hand model–hand data, object model–object data) with a matching label. A hand
/// data Gaussian without a classified part (kDataLabelHand) matches every hand part.
class HOTRACK_EXPORT SemanticTerm final : public EnergyTerm {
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
class HOTRACK_EXPORT JointLimitTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "joint_limits"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
};

/// E_t, Eq. (9): |r|², r = (X − X_{t−1}) − (X_{t−1} − X_{t−2}) over all 32 parameters; the
/// rotations' differences are the axis-angle vectors log(R R_{t−1}ᵀ) and log(R_{t−1} R_{t−2}ᵀ).
class HOTRACK_EXPORT TemporalTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "temporal"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
};

/// E_c, Eq. (10): Σ_T (|μ_k − μ_l|² − t_d²)².
class HOTRACK_EXPORT ContactTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "contact"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
};

/// E_o, Eq. (11): Σ_i (1 − f̂_i) Σ_{j ∈ H_i} (x_j − x_j^{t−1})² over the hand Gaussians, H_i the
/// joint angles that move Gaussian i (HandGaussianInfo::dof_mask; global DOFs excluded).
class HOTRACK_EXPORT OcclusionTerm final : public EnergyTerm {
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
class HOTRACK_EXPORT SilhouetteTerm final : public EnergyTerm {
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
class HOTRACK_EXPORT HandSilhouetteTerm final : public EnergyTerm {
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
class HOTRACK_EXPORT DataCoverageTerm final : public EnergyTerm {
 public:
  explicit DataCoverageTerm(const EnergyOptions& options = {});
  const char* name() const override { return "coverage"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;

 private:
  double tau_, c2_;
  EnergyPrecision precision_;
};

/// The largest weight EnergyWeights::validate accepts: far above any useful weight (the largest
/// default is 1), it keeps the weighted sum of terms finite (a weight of 1e300 overflows it into
/// inf, and the optimiser's steps into NaN).
inline constexpr double kMaxEnergyWeight = 1e6;

/// The weights of Eq. (3)–(4) and §6, the paper's values as defaults. Each must be finite and
/// in [0, kMaxEnergyWeight] = [0, 10^6]; 0 leaves a term out.
struct HOTRACK_EXPORT EnergyWeights {
  double limits = 0.1;       ///< w_p (rad⁻²-scaled); [0, 10^6], default 0.1
  double temporal = 0.1;     ///< w_t; [0, 10^6], default 0.1
  double semantic = 3e-7;    ///< w_s; [0, 10^6], default 3·10⁻⁷
  double contact = 5e-7;     ///< w_c; [0, 10^6], default 5·10⁻⁷
  double occlusion = 1.0;    ///< w_o; [0, 10^6], default 1.0
  /// w_f of the object's silhouette term (SilhouetteTerm, not in the paper), mm⁻²; [0, 10^6],
  /// default 0.002 (docs/accuracy.md).
  double silhouette = 0.002;
  /// w_fh of the hand's silhouette term (HandSilhouetteTerm, not in the paper), mm⁻²;
  /// [0, 10^6], default 0 (off) until measured (docs/accuracy.md).
  double hand_silhouette = 0.0;
  /// w_d of the data-coverage term (DataCoverageTerm, not in the paper), mm⁻²; [0, 10^6],
  /// default 0 (off; the tracker's default is 0.015, trackerWeightDefaults).
  double coverage = 0.0;
  /// ok, or an error naming the field ("weights.semantic = -1: must be finite and >= 0, at
  /// most 1e6").
  Status validate() const;
};


/// Which combination of terms.
enum class EnergyKind {
  kAlign,  ///< E_align, Eq. (3): proposal 0
  kLabel,  ///< E_label, Eq. (4): proposal 1
  kVal,    ///< E_val, §6: the selection between proposals
};

/// A weighted sum of terms; the kinematics are evaluated once per call for all of them.
class HOTRACK_EXPORT CombinedEnergy final : public EnergyTerm {
 public:
  /// E_align, E_label or E_val with the given weights; terms with weight 0 are left out.
  /// Error when the weights or options are invalid.
  static Expected<std::unique_ptr<CombinedEnergy>> create(EnergyKind kind,
                                                          const EnergyWeights& weights = {},
                                                          const EnergyOptions& options = {});
  const char* name() const override;
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;

  /// Adds `term` with `weight` to the sum (a term of your own: see PoseTerm below). The energy
  /// owns it from then on and evaluates it on the energy's thread. Errors (nothing added): a null
  /// term, a weight that is not finite or is < 0; weight 0 is accepted and leaves the term out.
  Status add(std::unique_ptr<EnergyTerm> term, double weight);

  int termCount() const { return static_cast<int>(terms_.size()); }
  const EnergyTerm& term(int i) const { return *terms_[std::size_t(i)]; }
  double termWeight(int i) const { return weights_[std::size_t(i)]; }
  /// Each term's unweighted value at the last evaluate (termCount() values).
  const std::vector<double>& lastTermValues() const { return last_values_; }

 private:
  explicit CombinedEnergy(EnergyKind kind);
  EnergyKind kind_;
  std::vector<std::unique_ptr<EnergyTerm>> terms_;
  std::vector<double> weights_;
  std::vector<double> last_values_;
};

// ---- Terms of your own ----
//
// A PoseTerm is an energy term written against the public API. It reads the scene at the pose
// being evaluated through a PoseTermView (the pose X, the posed hand keypoints and Gaussian
// centres, the object's Gaussian centres: camera frame, mm) and returns its value and, when
// asked, its gradient with respect to what it read, through PoseTermGradient: ∂E/∂p of a
// keypoint or Gaussian centre, ∂E/∂p of a point on the object, or ∂E/∂δ of a parameter
// directly. The library chains those into ∂E/∂δ of the 32 parameters with the kinematic
// Jacobians, so a term never handles a Jacobian. Check a term's gradient with checkGradient
// (gradient_check.h); add it to the tracker with Tracker::addEnergyTerm or to an energy with
// CombinedEnergy::add. docs/api.md has a worked example.
//
//   // E = (max(0, h − n·p + d))²: keeps the wrist (p) at least h mm above the plane n·x = d.
//   class WristAbovePlane final : public hotrack::PoseTerm {
//    public:
//     const char* name() const override { return "wrist_above_plane"; }
//     double energy(const hotrack::PoseTermView& scene,
//                   hotrack::PoseTermGradient* gradient) override {
//       const Eigen::Vector3d& p = scene.keypoint(hotrack::HandKeypoint::kWrist);
//       const double below = std::max(0.0, h_ - (n_.dot(p) - d_));
//       if (gradient)  // (void): a failed add fails the evaluation by itself
//         (void)gradient->addKeypoint(hotrack::HandKeypoint::kWrist, -2.0 * below * n_);
//       return below * below;
//     }
//     ...
//   };
//
// The value's unit is the user's; it is weighted like the built-in priors (the tracker's E_a is
// normalised, about 0–1, so a term of order 1 at the deviation that matters needs weight ~1).
// Like every EnergyTerm, a PoseTerm object is used from one thread at a time: the tracker makes
// one per objective and proposal from a factory (Tracker::addEnergyTerm).

/// What a PoseTerm reads: the scene at the pose being evaluated, read-only. Valid only during
/// the PoseTerm::energy call it is passed to.
class HOTRACK_EXPORT PoseTermView {
 public:
  /// The frame's fixed inputs: the models, the data mixtures, X_{t−1} (previous) and X_{t−2}
  /// (before_previous), visibility, the touch set.
  const EnergyInputs& inputs() const;
  /// X, the pose being evaluated.
  const ScenePose& pose() const;
  const HandModel& handModel() const;
  /// The posed hand at X: 21 keypoints, 30 Gaussians (centre, sigma) and 16 bone frames, camera
  /// frame, mm.
  const HandKinematics& hand() const;
  /// hand().keypoints[k]. Precondition: k is a HandKeypoint (0–20).
  const Eigen::Vector3d& keypoint(HandKeypoint k) const;
  /// The object's Gaussian centres at X, camera frame, mm, in the object model's order; empty
  /// when the scene has no object.
  const std::vector<Eigen::Vector3d>& objectMeans() const;
  bool hasObject() const;

 private:
  friend class PoseTerm;
  explicit PoseTermView(const internal::PosedScene* scene) : scene_(scene) {}
  const internal::PosedScene* scene_;
};

/// Where a PoseTerm puts ∂E/∂(what it read). Every add is summed with the others; the library
/// maps them onto the 32 parameters. Each add checks its arguments: an index out of range or a
/// value that is not finite is an invalid-argument error naming it, nothing is added, and the
/// evaluation fails with that error (PoseTerm::evaluate, lastStatus()). So a term may drop an
/// add's Status, with `(void)` since Status is [[nodiscard]]; it is returned for a term that
/// wants to stop at the first mistake.
class HOTRACK_EXPORT PoseTermGradient {
 public:
  /// ∂E/∂δ_param directly, param 0–31 in the order of ScenePose::applyIncrement (hand DOFs
  /// 0–25, then the object's translation and rotation increment 26–31): for a term of the
  /// parameters themselves (a joint angle, the hand's or object's translation).
  Status addParam(int param, double d_energy);
  /// ∂E/∂p of keypoint k's position (camera frame; E's unit per mm).
  Status addKeypoint(HandKeypoint k, const Eigen::Vector3d& d_energy);
  /// ∂E/∂μ of hand Gaussian g's centre (0–29, hand().gaussians).
  Status addHandGaussian(int g, const Eigen::Vector3d& d_energy);
  /// ∂E/∂μ of object Gaussian g's centre (0 to objectMeans().size() − 1).
  Status addObjectGaussian(int g, const Eigen::Vector3d& d_energy);
  /// ∂E/∂p of a point p rigidly attached to the object, given in the camera frame at X (e.g. a
  /// corner from ObjectModel::cornersInCamera, or the origin pose().object.translation).
  Status addObjectPoint(const Eigen::Vector3d& point, const Eigen::Vector3d& d_energy);
  /// The first error of an add in this evaluation (ok when none).
  const Status& status() const { return status_; }

 private:
  friend class PoseTerm;
  PoseTermGradient(const internal::PosedScene* scene, internal::SceneGradient* out, double weight)
      : scene_(scene), out_(out), weight_(weight) {}
  Status fail(Status error);

  const internal::PosedScene* scene_;
  internal::SceneGradient* out_;
  double weight_;
  Status status_;
};

/// The base of a term of your own: implement name() and energy(). The library calls energy()
/// once per evaluation, with a gradient sink when the gradient is wanted (null otherwise).
class HOTRACK_EXPORT PoseTerm : public EnergyTerm {
 public:
  /// E at scene.pose(); when `gradient` is not null, add ∂E/∂(what was read) into it. The
  /// gradient must be that of the returned value (the optimiser follows it; checkGradient
  /// checks it). A value that is not finite fails the evaluation. The tracker calls it dozens of
  /// times per frame and proposal: keep it cheap and free of heap allocation.
  virtual double energy(const PoseTermView& scene, PoseTermGradient* gradient) = 0;

  /// Like EnergyTerm::evaluate, but a problem of the term itself (a non-finite value, a bad add)
  /// is returned as an error (lastStatus()) instead of a NaN value.
  Status evaluate(const EnergyInputs& inputs, const ScenePose& pose, double* value,
                  double* gradient);

  /// The bridge for CombinedEnergy and the library: calls energy() and adds weight · its
  /// gradient. On a problem of the term it records lastStatus() and returns NaN (and writes NaN
  /// into the gradient) so that every caller (optimiser, checkGradient, tracker) fails.
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) final;

  /// ok, or what went wrong in the last evaluation ("pose term 'x': the value is not finite").
  const Status& lastStatus() const { return last_status_; }

 protected:
  PoseTerm();

 private:
  Status last_status_;
};

/// Makes one new term per call: how the tracker gets a term object per objective and thread.
using EnergyTermFactory = std::function<std::unique_ptr<EnergyTerm>()>;

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
