// hotrack/tracker.h — the library's front door: track a hand and the object it holds, one RGB-D
// frame at a time (Sridhar et al., ECCV 2016).
//
//   auto tracker = hotrack::Tracker::create(options);   // or an error naming the bad option
//   hotrack::TrackResult result;                          // reuse it: track() then allocates
//   for (each frame) {                                    // nothing in the steady state
//     hotrack::Status s = (*tracker)->track(frame, &result);
//     if (!s.ok()) { report s.message(); continue; }      // bad input; the tracker stays usable
//     if (result.status == hotrack::TrackStatus::kTracked) use result.keypoints, result.object;
//   }
//
// Per frame (architecture.md): segment the object by colour, classify hand parts (optional
// PartClassifier), build the data mixtures, compute visibility and contacts at the last pose,
// then optimise two proposals from the last pose — E_align on the calling thread and E_label on
// the tracker's worker thread — and keep the one E_val prefers (Eq. 2). On the first frame and
// whenever tracking was lost, the tracker initialises itself from the frame alone.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "hotrack/camera.h"
#include "hotrack/energy.h"
#include "hotrack/export.h"
#include "hotrack/forest_classifier.h"
#include "hotrack/frame.h"
#include "hotrack/hand_model.h"
#include "hotrack/input_pipeline.h"
#include "hotrack/object_model.h"
#include "hotrack/optimizer.h"
#include "hotrack/part_classifier.h"
#include "hotrack/sequence.h"
#include "hotrack/status.h"
#include "hotrack/visibility.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// Which proposals run (§6). kBoth is the paper's method; the others are for ablations.
enum class ProposalMode {
  kBoth,       ///< E_align and E_label, selected by E_val (default)
  kAlignOnly,  ///< proposal 0 only
  kLabelOnly,  ///< proposal 1 only
};

/// How the tracker starts (first frame, after a loss) from the frame alone.
struct HOTRACK_EXPORT InitOptions {
  /// Hypotheses tried: hand orientations (the frame the part labels give, turned a little
  /// about each axis and mirrored; the arm's direction; the data's principal axes, both palm
  /// orientations) each open and half curled; 1 to 64, default 8.
  int hypotheses = 8;
  /// Optimiser iterations each hypothesis gets first, before they are ranked by E_val; 0 to
  /// 1000, default 0. 0: no screening, every hypothesis gets `iterations`. Measured worse so
  /// far (tests/tracker/init_orientation_test.cc: 32 hypotheses screened at 10 iterations with
  /// 4 finalists against 8 unscreened, the forests on a hand seen from its back: 41 against
  /// 36 mm; the brief E_val ranks wrong minima first), hence off.
  int screen_iterations = 0;
  /// With screening, the best this many get `iterations` more; 1 to 64, default 4.
  int finalists = 4;
  /// Optimiser iterations per hypothesis (per finalist with screening) before the best is
  /// kept; 1 to 1000, default 30.
  int iterations = 30;
  /// Iterations of the best hypothesis afterwards; 0 to 1000, default 60.
  int refine_iterations = 60;
  /// Fewest hand data Gaussians for a frame to count as showing a hand; 1 to 10000, default 12.
  int min_hand_gaussians = 12;
  Status validate() const;
};

/// Since 0.2.0 the option structs' own defaults are the tracker's (one default per field):
/// these three return EnergyOptions{}, EnergyWeights{} and OptimizerOptions{}, and are kept
/// for code written against 0.1. TrackerOptions::paper() gives the paper's values.
inline EnergyOptions trackerEnergyDefaults() { return EnergyOptions(); }
inline EnergyWeights trackerWeightDefaults() { return EnergyWeights(); }
inline OptimizerOptions trackerOptimizerDefaults() { return OptimizerOptions(); }

/// Which part classifier Tracker::create makes.
enum class PartClassifierChoice { kForest, kNone };

struct HOTRACK_EXPORT TrackerOptions {
  /// The depth camera; required (validated: size and intrinsics > 0).
  CameraIntrinsics camera;
  /// The widest image the input stage works on, px: a wider frame is reduced first by the
  /// smallest whole factor that brings it to this width or less (640×480 → 320×240, 1280×720 →
  /// 320×180), each reduced pixel one of the frame's (workingCamera()). Results stay in the
  /// full camera's mm. The paper works at 320×240 and the forests are trained there; at
  /// 640×480 a frame then costs about what a 320×240 one does (docs/defaults.md). 0 works at
  /// the full resolution. 0 or [64, 8192], default 320.
  int working_width = 320;
  /// When frames are reduced (working_width), the frame an initialisation starts from (the
  /// first, and each after a loss, a frame without a hand or a switch) also goes through the
  /// input stage at the full resolution, and the initialisation reads that: a start from one
  /// real frame is much better at the full resolution, tracking from the last pose is not
  /// (docs/defaults.md). Costs one full-size input stage per initialisation (5–6 ms at
  /// 640×480) and its buffers. Default true.
  bool full_resolution_init = true;
  /// The hand tracked, when no model is set with setHandModel: the default model of this side
  /// and scale (scale in [0.3, 3], default 1). The side is also the forests' (part_classifier
  /// kForest): the one place it is set.
  HandSide hand_side = HandSide::kRight;
  double hand_scale = 1.0;
  InputOptions input;            ///< depth cut, table plane, object colours, quadtree
  VisibilityOptions visibility;  ///< the occlusion map of f_i and f̂_i (§5, §7)
  /// w_p, w_t, w_s, w_c, w_o (§7), w_f, w_fh, w_d: EnergyWeights' defaults (w_s 10⁻⁷, the rest
  /// EnergyWeights' defaults).
  EnergyWeights weights;
  /// r_max, precision, β, normalisation: EnergyOptions' defaults.
  EnergyOptions energy;
  TouchOptions touch;  ///< δ_R of the contact set (§7)
  /// Per proposal (and, with init's iteration counts, the initialisation's): default
  /// trackerOptimizerDefaults(), 10 L-BFGS evaluations.
  OptimizerOptions optimizer;
  InitOptions init;
  ProposalMode proposals = ProposalMode::kBoth;
  /// λ of Eq. (2): the label proposal wins when E_val(X1) < λ E_val(X0); >= 1 favours it;
  /// [0.5, 2], default 1.003 (§6).
  double label_preference = 1.003;
  /// After the selection, try the object turned a quarter turn about each of its axes (both
  /// ways) and keep the turn when E_val falls by more than object_turn_margin of itself: a box
  /// tracked onto its wrong face is a local minimum that 10 gradient steps do not leave. Not
  /// in the paper; default true (docs/defaults.md).
  bool object_turns = true;
  /// The relative E_val gain a turn needs; [0, 1], default 0.05.
  double object_turn_margin = 0.05;
  /// A quarter turn about an axis exchanges the other two; it is tried only when their edges
  /// differ by at least this share of the longer, |a − b| / max(a, b). Below it the data
  /// (sensor noise, leaves several mm wide) cannot tell the two faces apart and the check
  /// turned a 63 × 75 × 48 mm box about its short axis in half of the frames. A cylinder's
  /// turn about its own axis is a symmetry and never tried. [0, 1], default 0.2 (the
  /// generated sequences' boxes differ by 25 % or more); 0 tries every turn but symmetries.
  double object_turn_min_difference = 0.2;
  /// Run the two proposals on two threads (the calling one and a worker the tracker owns);
  /// default true. False runs them one after the other on the calling thread.
  bool two_threads = true;
  /// Confidence below which a frame counts as poorly explained; [0, 1], default 0.35.
  /// confidence = ∫M_d M_m / √(∫M_d² ∫M_m²), the cosine similarity of the data and model
  /// mixtures (E_a's parts): 0 when they do not overlap, 1 when proportional.
  double lost_confidence = 0.35;
  /// Consecutive poorly explained frames after which tracking is lost and the next frame
  /// re-initialises; 1 to 1000, default 5.
  int lost_frames = 5;
  /// Every this many tracked frames the hand finder also scores the frame-alone candidates
  /// (HandRegionHint::score_alone): when the best of them lies away from the followed hand
  /// and outscores it by recheck_margin on three checks in a row, the tracker takes it and
  /// re-initialises there (a start on a ball or a box that the real hand, coming into view with
  /// its arm or taking the object, now outscores). Frames, 0 (off) to 1000, about 0.2 ms a
  /// check. Default 0: the frame-alone scores still favour a torso or a table thing over a
  /// well-tracked hand too often for it to help (docs/defaults.md).
  int recheck_every = 0;
  /// The score points (HandRegion::score: one is what a candidate e times too large loses by
  /// its area, or what an arm or a held object adds) by which the other candidate must win;
  /// 0 to 10, default 1.
  double recheck_margin = 1.0;
  /// The part classifier create() makes: kForest (default) loads the shipped forests (§3) with
  /// `forest`, for the hand of hand_side above (ForestClassifier::load's side); kNone makes none
  /// (E_s then has no labels unless setPartClassifier gives a classifier, e.g. the oracle).
  PartClassifierChoice part_classifier = PartClassifierChoice::kForest;
  ForestClassifierOptions forest;
  /// The object create() fits (ObjectModel::fromShape with the default fit): shape kNone
  /// (default) tracks the hand alone; setObjectModel() replaces it later. Sizes in mm, each
  /// positive and at most 10^6 mm (create() names "tracker.object.size_mm[i]" otherwise).
  ObjectShapeSpec object;
  /// Estimate the hand's size from the data (issue 19 §5), starting at hand_scale: each tracked
  /// frame with confidence >= hand_scale_min_confidence measures the scale from the hand data's
  /// extent along the hand's axis against the posed model's visible extent (at most
  /// hand_scale_step from the current scale); the model takes the upper quartile of the
  /// measures so far, and is frozen after 30 measures. TrackResult::hand_scale reports it.
  /// Costs about 0.1 ms on a measured frame. Default false; forSequence turns it on when
  /// sequence.yaml gives no hand.scale.
  bool estimate_hand_scale = false;
  /// The most a frame moves the estimate, relative; (0, 0.2], default 0.05.
  double hand_scale_step = 0.05;
  /// The least confidence of a frame the estimate measures; [0, 1], default 0.5.
  double hand_scale_min_confidence = 0.5;
  /// The defaults for a recorded sequence: its camera, hand side and scale, its object (shape and
  /// size from sequence.yaml), and the object's colour range when sequence.yaml gives one.
  static TrackerOptions forSequence(const SequenceInfo& info);
  /// The paper's method as written where the defaults depart from it (docs/defaults.md): E_a
  /// of Eq. 5 as written (β = 1, not normalised), w_s = 3·10⁻⁷, no E_d and no E_f, gradient
  /// descent, no quarter turns of the object. Everything else as the defaults; set camera.
  static TrackerOptions paper();
  /// ok, or the first error, naming the option ("tracker.label_preference = 0: must be in
  /// [0.5, 2]", "optimizer.iterations = 0: …").
  Status validate() const;
};

/// What happened to a frame.
enum class TrackStatus {
  kTracked,      ///< optimised from the last pose
  kInitialized,  ///< the tracker (re)started on this frame from the frame alone
  kNoHand,       ///< no hand in view (too few hand data Gaussians); the pose is the last one
  kLost,         ///< tracked, but poorly explained for lost_frames frames: re-initialises next
};

/// "tracked", "initialised", "no_hand", "lost".
HOTRACK_EXPORT const char* trackStatusName(TrackStatus status);
/// Whether a result with this status carries a pose: tracked, initialised or lost (the pose
/// was optimised on this frame); no_hand keeps the last one.
HOTRACK_EXPORT bool hasPose(TrackStatus status);

/// Every term's unweighted energy for one proposal at its optimum (0 for a term not in use).
struct ProposalEnergies {
  double align = 0;  ///< E_align (Eq. 3), proposal 0's objective
  double label = 0;  ///< E_label (Eq. 4), proposal 1's objective
  double val = 0;    ///< E_val (§6), the selection
  double alignment = 0, semantic = 0, joint_limits = 0, temporal = 0, contact = 0, occlusion = 0;
  double silhouette = 0;       ///< E_f (EnergyTermKind::kSilhouette), unweighted like the others
  double hand_silhouette = 0;  ///< E_fh (EnergyTermKind::kHandSilhouette)
  double coverage = 0;         ///< E_d (EnergyTermKind::kCoverage)
  int evaluations = 0;         ///< energy evaluations the optimiser made
};

/// Milliseconds spent in each stage of track(), wall clock.
struct StageTimes {
  double segment = 0;     ///< depth cut and colour segmentation
  double classify = 0;    ///< the part classifier (0 without one)
  double mixture = 0;     ///< the quadtree data mixtures
  double visibility = 0;  ///< occlusion map, contacts, the data's self-overlap
  double optimize = 0;    ///< both proposals (in parallel) and the selection
  double initialize = 0;  ///< automatic initialisation (0 on tracked frames)
  double total = 0;       ///< the whole track() call
};

/// The names of ProposalEnergies' terms, in the order of tracked.csv's energy columns
/// (docs/sequence-format.md) and of proposalEnergy()'s index.
inline constexpr std::array<const char*, 12> kProposalEnergyNames = {
    "align",    "label",   "val",       "alignment",  "semantic",        "joint_limits",
    "temporal", "contact", "occlusion", "silhouette", "hand_silhouette", "coverage"};
/// The term kProposalEnergyNames[i] of `e`; NaN for i outside [0, 12).
HOTRACK_EXPORT double proposalEnergy(const ProposalEnergies& e, int i);

/// The names of StageTimes' stages, in the order of tracked.csv's ms_ columns and of
/// stageTime()'s index.
inline constexpr std::array<const char*, 7> kStageNames = {
    "segment", "classify", "mixture", "visibility", "optimise", "initialise", "total"};
/// The stage kStageNames[i] of `t`, ms; NaN for i outside [0, 7).
HOTRACK_EXPORT double stageTime(const StageTimes& t, int i);

/// N points at the origin.
template <std::size_t N>
std::array<Eigen::Vector3d, N> zeroPoints() {
  std::array<Eigen::Vector3d, N> a;
  a.fill(Eigen::Vector3d::Zero());
  return a;
}

/// The outcome of one track() call. Reuse one object: its storage is fixed size.
struct HOTRACK_EXPORT TrackResult {
  TrackStatus status = TrackStatus::kNoHand;
  std::int64_t frame_index = -1;                   ///< RgbdFrameView::index of the frame
  HandPose hand;                                   ///< the 26 hand parameters
  std::array<double, kHandNumDofs> hand_params{};  ///< hand.toVector()
  /// Camera frame, mm; zero before the first tracked frame (Eigen's vectors do not zero
  /// themselves: `{}` alone left them undefined).
  std::array<Eigen::Vector3d, kHandNumKeypoints> keypoints = zeroPoints<kHandNumKeypoints>();
  /// Thumb … little, camera frame, mm; zero likewise.
  std::array<Eigen::Vector3d, kHandNumFingers> fingertips = zeroPoints<kHandNumFingers>();
  bool has_object = false;
  RigidPose object;                                         ///< cam_from_object
  std::array<std::optional<Eigen::Vector3d>, 3> corners{};  ///< c0–c2 (sequence-format.md)
  int chosen_proposal = 0;                                  ///< 0 = E_align, 1 = E_label
  std::array<ProposalEnergies, 2> proposals{};
  /// The cosine similarity of data and model at the chosen pose, [0, 1] (lost_confidence).
  double confidence = 0;
  int hand_data_gaussians = 0;
  int object_data_gaussians = 0;
  int touches = 0;  ///< size of the contact set T used
  /// The object's quarter-turn check (TrackerOptions::object_turns) turned it this frame.
  bool object_turned = false;
  /// The hand model's scale after this frame (TrackerOptions::estimate_hand_scale moves it),
  /// and whether the estimate has settled (always true when the scale is not estimated).
  double hand_scale = 1.0;
  bool hand_scale_frozen = true;
  StageTimes ms;
};

/// Which of the tracker's energies a term added with Tracker::addEnergyTerm joins.
struct EnergyTermPlacement {
  bool align = true;  ///< E_align (Eq. 3), proposal 0's objective; default true
  bool label = true;  ///< E_label (Eq. 4), proposal 1's objective; default true
  /// E_val (§6), the selection between the proposals (Eq. 2); default true.
  bool val = true;
  /// The automatic initialisation's energies too (its E_label search and E_val ranking); default
  /// false: there the previous poses are the candidate itself, and a term that needs history
  /// (X_{t−1}) would mislead the search.
  bool initialize = false;
};

/// The tracker. Not copyable; one per camera stream; track() from one thread at a time.
class HOTRACK_EXPORT Tracker {
 public:
  /// Validates the options and builds the tracker (starting its worker thread when two_threads).
  static Expected<std::unique_ptr<Tracker>> create(const TrackerOptions& options);
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  /// Tracks one frame. Errors (invalid argument; result.status kNoHand, the tracker's state
  /// unchanged and usable): a null result, an invalid frame or one of another size than the
  /// camera, a classifier error. A frame without a hand is not an error: result.status is
  /// kNoHand. An internal error (kInternal: an energy not finite from the history) also
  /// forgets the history, so the next frame initialises rather than failing alike.
  Status track(const RgbdFrameView& frame, TrackResult* result);

  /// Forgets the history: the next frame initialises.
  void reset();
  /// Starts from a known pose instead of the automatic initialisation: the next frame is
  /// tracked from `pose` (for a user who knows where the hand is, and for ablations that
  /// separate tracking from initialisation). Errors (the tracker unchanged): a pose that is not
  /// finite, a hand or object rotation that is not a rotation matrix (orthonormal within 1e-4,
  /// determinant +1), a hand translation (and, with an object model, an object translation)
  /// that is not in front of the camera (z > 0) within 2 × input.depth.far_mm.
  Status setPose(const ScenePose& pose);
  /// Replaces the hand model (side, scale, bones); resets the tracker. When the part
  /// classifier is a ForestClassifier and the side changes, its forests are re-read for that
  /// side: an error then (the forest files gone) leaves the model and the tracker unchanged.
  Status setHandModel(const HandModel& model);
  /// Sets the object (an empty ObjectModel: hand only); resets the tracker.
  void setObjectModel(const ObjectModel& model);
  /// The part classifier for E_s (§3); null: none (hand data keep kDataLabelHand and E_s only
  /// separates hand from object). The tracker keeps it alive.
  void setPartClassifier(std::shared_ptr<PartClassifier> classifier);
  /// Adds a term of your own (a PoseTerm, energy.h) with `weight` to the energies `where` says;
  /// it stays for the tracker's life (reset and new models keep it). `factory` is called here,
  /// once per energy that gets the term (up to six times), never later: the two proposals run on
  /// two threads, so each gets its own objects; state the objects share must be thread-safe.
  /// The term's value is included in the reported align, label and val energies it joins.
  /// Errors (nothing added, the tracker unchanged and usable): a null factory or one that
  /// returns null, a weight that is not finite, < 0 or > 10^6 (kMaxEnergyWeight, as every
  /// weight), a placement that selects nothing.
  /// Weight 0 is accepted and adds nothing. Not while track() runs.
  Status addEnergyTerm(const EnergyTermFactory& factory, double weight,
                       const EnergyTermPlacement& where = {});

  const TrackerOptions& options() const;
  const HandModel& handModel() const;
  const ObjectModel& objectModel() const;
  /// The camera the input stage works at: options().camera, or that camera reduced by a whole
  /// factor when it is wider than options().working_width. lastInput(), lastPartHistograms()
  /// and lastVisibility() are at this camera's size.
  const CameraIntrinsics& workingCamera() const;
  /// The last frame reduced to workingCamera(), valid until the next track(); an empty view (no
  /// depth data) when the last frame was not reduced: the frame given to track() was then the
  /// input stage's own. Its colour is undefined when the frame had none.
  RgbdFrameView lastReducedFrame() const;
  /// The last frame's inputs, for debugging and drawing: segmentation and data mixtures.
  const InputPipeline& lastInput() const;
  /// The last frame's part histograms (size 0 without a classifier).
  const PartHistograms& lastPartHistograms() const;
  /// The last frame's occlusion map (at the previous pose).
  const VisibilityMap& lastVisibility() const;

 private:
  struct Impl;
  explicit Tracker(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
