// hotrack/synth.h — generated data: the six scripted benchmark sequences that stand in for the
// paper's Dexter+Object dataset (Sridhar et al., ECCV 2016, §8: Rigid, Rotate, Occlusion,
// Grasp1, Grasp2, Pinch) and the training images of the hand-part forests (§3).
//
// Both are rendered with hotrack/render.h and written in the sequence format
// (docs/sequence-format.md) through SequenceWriter. Everything is deterministic: the same
// options (seed included) give the same bytes, run after run; the random numbers themselves are
// the same with every standard library (std::mt19937_64 with this library's own conversions).
//
// Benchmark sequences. Each is a fixed script (its motion, its object, and its hand — the
// default hand scaled and with every bone perturbed a few per cent, so that a tracker using the
// default model meets a hand that differs from it). The seed drives the sensor noise only, so
// every seed shows the same motion. Written per sequence:
//   sequence.yaml     hand.side, hand.scale (the script's overall hand size), object shape and
//                     size, object.hsv_low/high containing the object's rendered colour;
//   depth/, color/, labels/   320×240 by default (fx 224.502, fy 230.494, cx 160, cy 120);
//   groundtruth.csv   per frame: the five fingertip keypoints (HandKinematics) and the three
//                     corners (objectCornersLocal placed by the object pose), each left empty
//                     where the noise-free rendered depth does not show it (see below); then the
//                     extra columns, always filled:
//                       hand_tx, hand_ty, hand_tz          wrist centre, camera frame, mm
//                       hand_rx, hand_ry, hand_rz          cam_from_hand axis-angle, rad
//                       hand_<handDofName(6…25)>           the 20 joint angles, rad
//                       object_qw, object_qx, object_qy, object_qz   cam_from_object rotation
//                       object_tx, object_ty, object_tz    cam_from_object translation, mm
//   hand_model.yaml   the true (perturbed) hand model, for analysis only: a tracker under test
//                     must not read it.
// A point counts as visible when its pixel's rendered surface is not more than 12 mm in front
// of it and some pixel of its 3×3 neighbourhood back-projects to within 12 mm of it (a
// fingertip keypoint is on the tip's surface, so a finger pointing away from the camera hides
// its own tip; a corner is on the box's outline).
//
// Training set (§3): random hand poses within the joint limits mixed with the articulations of
// the scripted sequences, seen from the front (palm), back, thumb side and little-finger side in
// equal shares, with an object (box, cylinder or sphere, random size and colour) placed at
// random between the thumb and one other finger; configurations where the hand and the object
// intersect are rejected and drawn again. Written as one sequence (depth, colour, labels) plus
//   groundtruth.csv   fingertips and corners as above, extra columns: viewpoint (0 front,
//                     1 back, 2 thumb, 3 little), source (0 random, 1 scripted), hand_scale,
//                     the 26 hand values, object_shape (0 none, 1 box, 2 cylinder, 3 sphere),
//                     object_size_0…2 (the used ones), and the object pose as above (empty
//                     without an object);
//   training.yaml     the options, the viewpoint names and the count per viewpoint.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/groundtruth.h"
#include "hotrack/hand_model.h"
#include "hotrack/mesh_hand.h"
#include "hotrack/pose.h"
#include "hotrack/render.h"
#include "hotrack/scene.h"
#include "hotrack/sequence.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

// ---- Progress ----

/// Where a long write is: `done` of `total` frames of the item `stage` (a sequence's name, or
/// "training").
struct SynthProgress {
  std::string stage;
  std::int64_t done = 0;
  std::int64_t total = 0;
};

/// Called after every frame written. Return false to stop the write early (it then returns an
/// error with code kFailedPrecondition and leaves what was written).
using SynthProgressCallback = std::function<bool(const SynthProgress&)>;

/// The camera of the generated data: 320×240, fx 224.502, fy 230.494, cx 160, cy 120 (the
/// sequence format's example, the paper's depth resolution).
HOTRACK_EXPORT CameraIntrinsics defaultSynthCamera();

// ---- The six benchmark sequences ----

/// The six scripts (30 fps, wrist 300–700 mm from the camera, a wall at 1150 mm behind):
///   Rigid      right hand, 400 frames: holds a 40×60×90 mm box with thumb, index, middle and
///              ring fingertips and moves it rigidly (±80 mm, turns up to 55°).
///   Rotate     right hand, 450 frames: a 32×45×64 mm box pinched between thumb and index is
///              turned in the hand about the line through the two contacts (about 100° in all)
///              while the hand drifts.
///   Occlusion  right hand, 400 frames: holds the 40×60×90 box and turns the forearm from the
///              back view to the palm view, so that the box passes in front of the fingers.
///   Grasp1     right hand, 450 frames: reaches for the 40×60×90 box standing on a table, closes
///              the fingers on it, lifts, turns and moves it, puts it back and lets go.
///   Grasp2     left hand, 450 frames: the same with a 55×75×115 mm box and all four fingers.
///   Pinch      left hand, 360 frames: thumb and index pinch a 24×32×45 mm box and move it about,
///              the other fingers curled.
enum class BenchmarkSequence { kRigid, kRotate, kOcclusion, kGrasp1, kGrasp2, kPinch };
inline constexpr int kNumBenchmarkSequences = 6;

/// The six in the paper's order.
HOTRACK_EXPORT std::array<BenchmarkSequence, kNumBenchmarkSequences> allBenchmarkSequences();
/// "Rigid", "Rotate", "Occlusion", "Grasp1", "Grasp2", "Pinch" (the directory names).
HOTRACK_EXPORT const char* benchmarkSequenceName(BenchmarkSequence kind);
/// Parses a name above (case-insensitive); anything else is an error naming the text.
HOTRACK_EXPORT Expected<BenchmarkSequence> parseBenchmarkSequence(const std::string& text);

/// How a benchmark sequence is written. validate() names the field out of range.
struct HOTRACK_EXPORT BenchmarkOptions {
  /// Frames to write; 0 (default): the script's own length (300 to 500 frames). 1 to 100000
  /// otherwise: fewer frames are the script's beginning, more repeat it (every script ends
  /// where it starts).
  int frames = 0;
  /// Frame rate of the script's sampling and of sequence.yaml; Hz, 1 to 240, default 30.
  double fps = 30.0;
  /// Seed of the sensor noise (the motion does not depend on it); any value, default 1.
  std::uint64_t seed = 1;
  /// Sensor noise on depth and colour (applySensorNoise with `noise_options`); default on.
  bool noise = true;
  SensorNoiseOptions noise_options;
  /// Camera; default defaultSynthCamera(). The scripts are framed for its field of view.
  CameraIntrinsics camera = defaultSynthCamera();
  bool write_color = true;
  bool write_labels = true;
  /// Distractors drawn in every frame (issue 18): a person whose front is 150–400 mm behind
  /// the hand (torso, head, the other arm), and 2–4 things standing on a table 100–300 mm from
  /// the hand (the script's table, else one added below the hand). Placed once per sequence
  /// from `seed`, clear of the hand and object in every frame. Default off: the six sequences
  /// as the paper describes them.
  bool distractor_person = false;
  bool distractor_table = false;
  /// With distractor_table: one of the things has the object's colour (a look-alike that only
  /// its distance from the hand tells apart). Default off.
  bool distractor_lookalike = false;
  /// The hand's scale in every sequence; 0 (default): each script's own (0.94–1.08), else 0.5
  /// to 2 (BenchmarkScript::create(kind, hand_scale)).
  double hand_scale = 0.0;
  /// Set: the hand is drawn as this skinned mesh (hotrack/mesh_hand.h) instead of the capsule
  /// hand, posed by the same script, so the ground truth is the same; mirrored
  /// (MeshHand::mirrored) for a script whose hand is of the other side. Contacts were scripted
  /// on the capsule hand: the mesh's fingertips may sink into the object or stop short of it.
  std::optional<MeshHand> hand_mesh;
  /// Optional, see SynthProgressCallback.
  SynthProgressCallback progress;

  Status validate() const;
};

/// The camera-frame state of one frame of a script, without rendering.
struct HOTRACK_EXPORT BenchmarkFrameState {
  HandPose hand_pose;         ///< of script.handModel()
  RigidPose cam_from_object;  ///< of script.object()
};

/// One scripted sequence: its hand, its object and its motion, evaluated at any frame. Cheap
/// to copy (the hand model is shared).
class HOTRACK_EXPORT BenchmarkScript {
 public:
  /// Builds the script (plans its grasps against its hand; a few milliseconds).
  static Expected<BenchmarkScript> create(BenchmarkSequence kind);
  /// The same with the hand drawn at `hand_scale` (0.5 to 2) instead of the script's own
  /// (0.94–1.08); its bones are perturbed alike and its grasps planned for its size.
  static Expected<BenchmarkScript> create(BenchmarkSequence kind, double hand_scale);
  BenchmarkScript(const BenchmarkScript&);
  BenchmarkScript& operator=(const BenchmarkScript&);
  BenchmarkScript(BenchmarkScript&&) noexcept;
  BenchmarkScript& operator=(BenchmarkScript&&) noexcept;
  ~BenchmarkScript();

  BenchmarkSequence kind() const;
  /// The script's length in frames at 30 fps (300 to 500); the motion repeats after it.
  int naturalFrameCount() const;
  /// The script's duration in seconds (naturalFrameCount() / 30).
  double duration() const;
  /// The true hand (side, perturbed bones).
  const HandModel& handModel() const;
  const ObjectShapeSpec& object() const;
  std::array<std::uint8_t, 3> objectBgr() const;
  /// The background planes (a wall; a table under the Grasp sequences' box).
  const std::vector<RenderPlane>& planes() const;

  /// The state at time t seconds (t taken modulo duration(); negative t is an error).
  Expected<BenchmarkFrameState> stateAt(double t) const;
  /// The scene to render at time t: hand model, pose, object, colours, planes. The scene points
  /// at this script's hand model: keep the script alive while it is used.
  Expected<RenderScene> sceneAt(double t) const;
  /// sequence.yaml's content for these options (frames = the number they write).
  SequenceInfo sequenceInfo(const BenchmarkOptions& options) const;

 private:
  struct Impl;
  explicit BenchmarkScript(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

/// The extra ground-truth column names after the 25 of the format: hand_tx … hand_rz,
/// hand_<joint> × 20, object_qw … object_tz (33 names).
HOTRACK_EXPORT std::vector<std::string> benchmarkExtraColumns();

/// The ground-truth row of one frame: fingertips and corners (absent where `rendered_depth_mm`,
/// the noise-free depth of that frame, width × height values, does not show them; all present
/// when it is null) and the 33 extra values.
HOTRACK_EXPORT Expected<AnnotatedPoints> benchmarkGroundTruthRow(
    const HandModel& hand_model, const BenchmarkFrameState& state, const ObjectShapeSpec& object,
    const CameraIntrinsics& camera, const std::uint16_t* rendered_depth_mm, std::int64_t frame);

/// Renders and writes one sequence into `dir` (created; existing frame files are overwritten).
HOTRACK_EXPORT Status writeBenchmarkSequence(BenchmarkSequence kind, const std::string& dir,
                                             const BenchmarkOptions& options = {});
/// Writes all six as `dir`/Rigid, `dir`/Rotate, … `dir`/Pinch.
HOTRACK_EXPORT Status writeBenchmark(const std::string& dir, const BenchmarkOptions& options = {});

// ---- Training images (§3) ----

// HandViewpoint and classifyHandViewpoint are in hotrack/hand_model.h.

struct HOTRACK_EXPORT TrainingSetOptions {
  /// Number of images; 1 to 10000000, default 1000.
  int count = 1000;
  /// Seed of everything (poses, objects, noise); any value, default 1.
  std::uint64_t seed = 1;
  HandSide hand_side = HandSide::kRight;
  /// Per-image hand size: the scale is drawn uniformly in [min, max]; each in [0.5, 2],
  /// min <= max. Default 0.9 to 1.1.
  double hand_scale_min = 0.9;
  double hand_scale_max = 1.1;
  /// Share of images whose articulation is a frame of a scripted sequence; 0 to 1, default 0.3.
  double scripted_fraction = 0.3;
  /// Share of images with an object; 0 to 1, default 0.9.
  double object_probability = 0.9;
  /// Share of images with a table (a supporting plane) under the hand, inside the depth cut
  /// and labelled background, as under the Grasp sequences' box; 0 to 1, default 0.5. Its
  /// normal leans 10° to 70° towards the camera from the image's up, turned up to ±30° about
  /// the optical axis; it passes 0 to 60 mm below the hand's lowest joint.
  double table_probability = 0.5;
  /// Share of images with a person behind the hand (torso, head, the other arm, 150–400 mm
  /// behind it; the other arm labelled arm, the rest background); 0 to 1, default 0 (the
  /// training sets of docs/forest.md), 0.4 for the distractor sets.
  double person_probability = 0.0;
  /// Share of the images with a table that also get 2–4 things standing on it 100–300 mm from
  /// the hand (labelled background); 0 to 1, default 0.
  double table_objects_probability = 0.0;
  /// Distance of the palm's centre from the camera; mm, 200 to 1500, min <= max. Default 300 to
  /// 700 (the benchmark's range).
  double min_distance_mm = 300.0;
  double max_distance_mm = 700.0;
  /// Sensor noise (default on, as in captured data) and its parameters.
  bool noise = true;
  SensorNoiseOptions noise_options;
  CameraIntrinsics camera = defaultSynthCamera();
  /// Set: every hand is drawn as this skinned mesh (hotrack/mesh_hand.h) instead of the
  /// capsule hand, stretched to each image's perturbed hand model; mirrored
  /// (MeshHand::mirrored) when it shows the other side than hand_side. Objects are still kept
  /// clear of the capsule hand: one may touch or graze the mesh by a few mm.
  std::optional<MeshHand> hand_mesh;
  /// Share of the images drawn with hand_mesh (when set); the others get the capsule hand.
  /// 0 to 1, default 1. Drawn from a stream of its own, so the images' poses, scenes and noise
  /// are those of the same index without a mesh.
  double hand_mesh_probability = 1.0;
  SynthProgressCallback progress;

  Status validate() const;
};

/// One generated training image.
struct HOTRACK_EXPORT TrainingImage {
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;  ///< PartLabel values, width × height
  HandViewpoint viewpoint = HandViewpoint::kFront;
  bool from_script = false;  ///< articulation from a scripted sequence (else random)
  double hand_scale = 1.0;
  HandModel hand_model;       ///< the hand drawn (scaled, bones perturbed a few per cent)
  HandPose hand_pose;         ///< of hand_model
  ObjectShapeSpec object;     ///< shape kNone: no object
  RigidPose cam_from_object;  ///< meaningful when object.shape != kNone
  AnnotatedPoints points;     ///< fingertips and corners, hidden ones absent; no extra values
  bool mesh_hand = false;     ///< drawn with TrainingSetOptions::hand_mesh (else capsules)
};

/// Generates training images one at a time. Image i depends only on (options, i), so images
/// can be made in any order or split between threads (one generator per thread).
class HOTRACK_EXPORT TrainingImageGenerator {
 public:
  static Expected<TrainingImageGenerator> create(const TrainingSetOptions& options);
  TrainingImageGenerator(TrainingImageGenerator&&) noexcept;
  TrainingImageGenerator& operator=(TrainingImageGenerator&&) noexcept;
  ~TrainingImageGenerator();

  const TrainingSetOptions& options() const;
  /// Makes image `index` (0 … count−1, or beyond: any index >= 0 is a valid image) into `out`.
  Status generate(std::int64_t index, TrainingImage* out);

 private:
  struct Impl;
  explicit TrainingImageGenerator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The extra ground-truth column names of a training set (see the top of this header).
HOTRACK_EXPORT std::vector<std::string> trainingExtraColumns();

/// Writes options.count images into `dir` as one sequence, with groundtruth.csv and
/// training.yaml.
HOTRACK_EXPORT Status writeTrainingSet(const std::string& dir, const TrainingSetOptions& options);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
