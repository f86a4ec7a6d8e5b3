// hotrack/energy.h — the tracking energies of Sridhar et al., ECCV 2016, §6–7, Eq. (2)–(11):
// one interface (EnergyTerm), the built-in terms made by kind (makeEnergyTerm), their weighted
// sums (CombinedEnergy) and terms of your own (PoseTerm); each gives its value and, optionally,
// its analytic gradient with respect to the scene's 32 parameters (26 hand, 6 object).
//
//   E_a  kAlignment      Eq. (5)  ∫ (M_dh − M_h)² + (M_do − M_o)², model weights w_i = f_i
//   E_s  kSemantic       Eq. (6)  label-matched attraction, cut-off r_max, best-class probability
//   E_p  kJointLimits    Eq. (8)  soft joint limits
//   E_t  kTemporal       Eq. (9)  constant velocity from the last two poses
//   E_c  kContact        Eq. (10) touch constraints between fingertips and the object
//   E_o  kOcclusion      Eq. (11) occluded hand parts keep their joint angles
//   E_f  kSilhouette     object Gaussians projecting outside the silhouette (not in §6)
//   E_fh kHandSilhouette hand Gaussians projecting outside it (not in §6; w_fh 0 by default)
//   E_d  kCoverage       hand data that no hand model Gaussian explains (not in §6)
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
#include "hotrack/scene_pose.h"
#include "hotrack/status.h"

namespace hotrack {
namespace internal {  // private: the posed model and gradient buffers (src/energy/)
class PosedScene;
class SceneGradient;
struct EnergyTermAccess;
}  // namespace internal

inline namespace HOTRACK_ABI_NAMESPACE {

/// A touch constraint of E_c (Eq. 10): the fingertip Gaussian `hand_gaussian` (0–29) should be
/// `target_mm` (t_d) from the object Gaussian `object_gaussian`.
struct TouchConstraint {
  int hand_gaussian = 0;
  int object_gaussian = 0;
  double target_mm = 0;
};

/// How the tracker keeps the set T of E_c across frames (§7; TrackerOptions::touch).
struct HOTRACK_EXPORT TouchOptions {
  /// δ_R / t_d: a contact is released when its Gaussians are farther apart than this times
  /// t_d; > 1 so contacts do not flicker (§7: "δ_R > t_d"). Default 1.25, range (1, 10].
  double release_factor = 1.25;
  /// ok, or an error naming the field ("touch.release_factor = 1: must be in (1, 10]").
  Status validate() const;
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
  /// The silhouette (EnergyTermKind::kSilhouette): the signed distance, in pixels, of each pixel to
  /// the boundary of the foreground (hand or object depth), > 0 inside, < 0 outside; width × height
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
HOTRACK_EXPORT double dataSelfOverlap(const DataMixture* hand_data, const DataMixture* object_data);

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
  /// β, the weight of E_a's model–model part Σ f_i f_j O_ij for the hand; [0, 1], default 0.7
  /// (the paper's Eq. 5: 1; TrackerOptions::paper()). The model's Gaussians are volumetric
  /// (σ ≈ 10 mm) and the data's are small ones on the visible surface (σ ≈ 2–5 mm), so at β = 1
  /// the model's self-repulsion is as strong as its attraction to the data and the minimum sits
  /// 10–30 mm from the true pose. β = 1/w_d is the same as giving every data Gaussian the
  /// weight w_d instead of 1 (up to a constant factor). docs/defaults.md has the measurements.
  double self_overlap_weight = 0.7;
  /// β for the object's model–model part alone; [0, 1], or −1 for self_overlap_weight; default
  /// 0.3 (the paper's: −1). The hand's articulation needs a stronger self-repulsion (its
  /// Gaussians crowd onto the data) than the rigid object, whose part is a constant per frame
  /// and only weighs it against the hand.
  double object_self_overlap_weight = 0.3;
  /// Divide E_a by the data's self-overlap ∫M_d² (EnergyInputs::data_self_overlap, when > 0),
  /// making it dimensionless: 0 at a perfect fit, about 1 when model and data do not overlap.
  /// The paper's weights (w_p 0.1, …) are relative to an E_a whose scale it does not state;
  /// in mm³ they make the priors vanish beside E_a (≈ 10⁵). Default true (the paper's Eq. 5 as
  /// written: false).
  bool normalize_alignment = true;
  /// τ of E_d's soft minimum over the hand Gaussians (EnergyTermKind::kCoverage), mm; (0, 100],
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
  /// Eq. 5 as written: β = 1 for hand and object, E_a not normalised; the rest as the defaults.
  static EnergyOptions paper();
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
  /// inputs (EnergyInputs::validate), a pose that is not finite, a null value, and a problem
  /// of the term itself (lastStatus(): a PoseTerm's non-finite value or bad add).
  Status evaluate(const EnergyInputs& inputs, const ScenePose& pose, double* value,
                  double* gradient);

  /// ok, or what went wrong inside the term in its last evaluation. The built-in terms are
  /// always ok; a PoseTerm records its own problems ("pose term 'x': the value is not
  /// finite"), and a CombinedEnergy gives the first of its terms'.
  virtual const Status& lastStatus() const;

 protected:
  EnergyTerm();

 private:
  friend class CombinedEnergy;
  friend class PoseTerm;
  friend struct internal::EnergyTermAccess;
  // Adds weight · E to the return value's sum and weight · dE/d(means, parameters) into
  // *gradient (null: value only); returns E unweighted. Implemented by the library's terms
  // (src/energy) and by PoseTerm: the scene and gradient types are the library's own.
  virtual double accumulate(const internal::PosedScene& scene, double weight,
                            internal::SceneGradient* gradient) = 0;

  std::unique_ptr<internal::PosedScene> scene_;
  std::unique_ptr<internal::SceneGradient> gradient_;
};

/// The built-in terms (their classes are private, src/energy/terms.h), made by makeEnergyTerm.
/// Each term's formula is in its class's comment there; the list at the top of this file says
/// which equation each is.
enum class EnergyTermKind {
  kAlignment,       ///< E_a, Eq. (5), in closed form (reads EnergyOptions)
  kSemantic,        ///< E_s, Eq. (6)–(7) (reads EnergyOptions)
  kJointLimits,     ///< E_p, Eq. (8)
  kTemporal,        ///< E_t, Eq. (9)
  kContact,         ///< E_c, Eq. (10)
  kOcclusion,       ///< E_o, Eq. (11)
  kSilhouette,      ///< E_f: object Gaussians inside the silhouette (κ = 0.5)
  kHandSilhouette,  ///< E_fh: hand Gaussians inside the silhouette (κ = 0.5)
  kCoverage,        ///< E_d: hand data within σ of a hand Gaussian (reads EnergyOptions)
};

/// A new term of `kind`, named as EnergyTerm::name says ("alignment", "semantic",
/// "joint_limits", "temporal", "contact", "occlusion", "silhouette", "hand_silhouette",
/// "coverage"). Errors: an unknown kind, invalid options (EnergyOptions::validate).
HOTRACK_EXPORT Expected<std::unique_ptr<EnergyTerm>> makeEnergyTerm(
    EnergyTermKind kind, const EnergyOptions& options = {});

/// The largest weight EnergyWeights::validate accepts: far above any useful weight (the largest
/// default is 1), it keeps the weighted sum of terms finite (a weight of 1e300 overflows it into
/// inf, and the optimiser's steps into NaN).
inline constexpr double kMaxEnergyWeight = 1e6;

/// The weights of Eq. (3)–(4) and §6: the paper's values except w_s and the terms the paper has
/// not (TrackerOptions::paper() has the paper's). Each must be finite and in
/// [0, kMaxEnergyWeight] = [0, 10^6]; 0 leaves a term out.
struct HOTRACK_EXPORT EnergyWeights {
  double limits = 0.1;    ///< w_p (rad⁻²-scaled); [0, 10^6], default 0.1
  double temporal = 0.1;  ///< w_t; [0, 10^6], default 0.1
  /// w_s; [0, 10^6], default 10⁻⁷ (the paper's 3·10⁻⁷ is relative to an E_a in mm³; E_a
  /// normalised by ∫M_d², EnergyOptions::normalize_alignment, leaves it three times too strong).
  double semantic = 1e-7;
  double contact = 5e-7;   ///< w_c; [0, 10^6], default 5·10⁻⁷
  double occlusion = 1.0;  ///< w_o; [0, 10^6], default 1.0
  /// w_f of the object's silhouette term (kSilhouette, not in the paper), mm⁻²; [0, 10^6],
  /// default 0.002 (docs/accuracy.md).
  double silhouette = 0.002;
  /// w_fh of the hand's silhouette term (kHandSilhouette, not in the paper), mm⁻²;
  /// [0, 10^6], default 0 (off) until measured (docs/accuracy.md).
  double hand_silhouette = 0.0;
  /// w_d of the data-coverage term (kCoverage, not in the paper), mm⁻²; [0, 10^6],
  /// default 0.015.
  double coverage = 0.015;
  /// ok, or an error naming the field ("weights.semantic = -1: must be finite and >= 0, at
  /// most 1e6").
  Status validate() const;
  /// The paper's weights (§7): w_s = 3·10⁻⁷, and 0 for the terms the paper has not (E_f, E_fh,
  /// E_d).
  static EnergyWeights paper();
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
  /// The first of its terms' lastStatus() that is not ok (ok when none).
  const Status& lastStatus() const override;

  /// Adds `term` with `weight` to the sum (a term of your own: see PoseTerm below). The energy
  /// owns it from then on and evaluates it on the energy's thread. Errors (nothing added): a null
  /// term, a weight that is not finite, < 0 or > kMaxEnergyWeight; weight 0 is accepted and
  /// leaves the term out.
  Status add(std::unique_ptr<EnergyTerm> term, double weight);

  int termCount() const { return static_cast<int>(terms_.size()); }
  const EnergyTerm& term(int i) const { return *terms_[std::size_t(i)]; }
  double termWeight(int i) const { return weights_[std::size_t(i)]; }
  /// Each term's unweighted value at the last evaluate (termCount() values).
  const std::vector<double>& lastTermValues() const { return last_values_; }

 private:
  explicit CombinedEnergy(EnergyKind kind);
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override;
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

  /// ok, or what went wrong in the last evaluation ("pose term 'x': the value is not finite");
  /// evaluate() returns it as its error.
  const Status& lastStatus() const final { return last_status_; }

 protected:
  PoseTerm();

 private:
  // The bridge for CombinedEnergy and the library: calls energy() and adds weight · its
  // gradient. On a problem of the term it records lastStatus() and returns NaN (and writes NaN
  // into the gradient) so that every caller (optimiser, checkGradient, tracker) fails.
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) final;

  Status last_status_;
};

/// Makes one new term per call: how the tracker gets a term object per objective and thread.
using EnergyTermFactory = std::function<std::unique_ptr<EnergyTerm>()>;

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
