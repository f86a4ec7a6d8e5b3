// hotrack/eval.h — the error measure of docs/sequence-format.md ("The error measure"), as in
// the paper's §8: per-frame mean 3D distance between estimated and annotated points, for the
// fingertips, the object corners (scored up to the object's indistinguishable symmetries) and
// both combined; per-sequence means, standard deviations, frame counts and the
// fraction-of-frames-under-threshold curve (the paper's Fig. 4b).
//
// Rules this file fixes (read before comparing with an outside tool):
//  * An annotated (non-empty) truth point is scored; an empty truth cell is left out. A frame
//    whose truth has no annotated point at all is skipped (counted, never scored).
//  * A part (fingertips or corners) whose truth has an annotated point where the estimate has
//    none (or a non-finite one) is a "missing estimate" for that frame: that part and the
//    combined error of the frame are not scored, and the frame is counted as a tracking failure
//    for them. Points are never silently dropped from one side only.
//  * A truth frame with annotated points and no estimate row at all is a "missing estimate row":
//    excluded from the means, counted, and never under any threshold in the curve.
//  * Only the corners a shape defines are used (objectCornersLocal): a cylinder has no c1, a
//    sphere only c0 (its centre); other truth cells are ignored. With ObjectShape::kNone every
//    annotated corner is scored as given, without symmetries.
//  * The corner error of a frame is the smallest over the shape's symmetries (objectSymmetries);
//    one symmetry for all corners of the frame; the combined error uses the corners under it.
//  * Combined error = mean distance over all scored points of the frame (fingertips and
//    corners together), not the mean of the two part means.
//  * Sequence standard deviations are population ones (divide by the number of frames N, not
//    N − 1), so one frame has deviation 0.
//  * Curve: fraction of frames with combined error <= threshold (less than OR EQUAL), over all
//    frames that have annotated points (evaluated frames plus missing estimate rows).
//  * Millimetres everywhere.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hotrack/export.h"
#include "hotrack/groundtruth.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// The rotations g (object frame) that map the object onto itself in a way depth and a uniform
/// colour cannot tell apart, identity first. box: every proper rotation that is a signed axis
/// permutation and maps the size vector (a, b, c) onto itself (4 for three different edges:
/// identity and the half-turns about x, y, z; 8 when two edges are equal; 24 for a cube; edges
/// are equal when they differ by at most 1e-6 of the larger); cylinder: identity and the
/// half-turn about x, which swaps its ends (c0 <-> c2); sphere and none: identity only.
HOTRACK_EXPORT std::vector<Eigen::Matrix3d> objectSymmetries(const ObjectShapeSpec& spec);

/// How one part (fingertips, object corners, or both combined) of one frame came out.
enum class PartOutcome {
  kNotAnnotated,     ///< the truth has no annotated point of this part: no error, not counted
  kScored,           ///< every annotated point has an estimate; the error is their mean distance
  kMissingEstimate,  ///< an annotated point has no (finite) estimate: a tracking failure
};

/// "not_annotated", "scored" or "missing_estimate".
HOTRACK_EXPORT const char* partOutcomeName(PartOutcome outcome);

/// How one truth frame came out in a sequence evaluation.
enum class FrameOutcome {
  kEvaluated,           ///< annotated points and an estimate row (parts may still be missing)
  kNoAnnotation,        ///< the truth row has no annotated point: skipped
  kMissingEstimateRow,  ///< annotated points but no estimate row: a tracking failure
};

/// "evaluated", "no_annotation" or "missing_estimate_row".
HOTRACK_EXPORT const char* frameOutcomeName(FrameOutcome outcome);

/// The error of one frame, in mm. Each error is present exactly when its outcome is kScored.
struct HOTRACK_EXPORT FrameError {
  std::int64_t frame = 0;
  FrameOutcome outcome = FrameOutcome::kEvaluated;

  std::optional<double> fingertips_mm;  ///< mean distance over the annotated fingertips
  std::optional<double> corners_mm;     ///< mean over the annotated corners, best symmetry
  std::optional<double> combined_mm;    ///< mean over all annotated points of the frame
  PartOutcome fingertips = PartOutcome::kNotAnnotated;
  PartOutcome corners = PartOutcome::kNotAnnotated;
  PartOutcome combined = PartOutcome::kNotAnnotated;

  int annotated_fingertips = 0;  ///< annotated truth fingertips (0..5)
  int annotated_corners = 0;     ///< annotated truth corners the shape uses (0..3)
  /// Index into objectSymmetries(spec) of the symmetry chosen for the corners; 0 (identity)
  /// also when the corners were not scored or the estimate was degenerate.
  int corner_symmetry = 0;
};

/// Scores one frame: `estimate` and `truth` must be rows of the same frame. A non-finite
/// estimate point counts as missing. The identity symmetry uses the estimated corners as given;
/// the others need the estimated object frame, rebuilt from the estimated c0, c1, c2 and the
/// shape size (box: x along c1 − c0, y along the part of c2 − c0 orthogonal to x, z = x × y;
/// cylinder: z along c2 − c0; centre = c0 − R·c0_local), and give corner k as
/// centre + R·g·ck_local. When that frame cannot be rebuilt (a corner the shape uses is missing
/// from the estimate, or the corners coincide or are collinear within 1e-6 mm) only the
/// identity is tried. Among symmetries whose error is within 1e-9 mm, the lower index wins.
/// Errors (invalid argument): the shape size is invalid, the frame numbers differ, or a truth
/// point is not finite (the message names the frame and the point).
HOTRACK_EXPORT Expected<FrameError> evaluateFrame(const AnnotatedPoints& estimate,
                                                  const AnnotatedPoints& truth,
                                                  const ObjectShapeSpec& spec);

/// 0, 1, 2, …, 100 mm.
HOTRACK_EXPORT std::vector<double> defaultErrorThresholds();

struct HOTRACK_EXPORT EvaluationOptions {
  /// Thresholds of the curve in mm: finite and in non-decreasing order; empty = no curve.
  std::vector<double> thresholds_mm = defaultErrorThresholds();
};

/// Mean and spread of one kind of per-frame error over a sequence.
struct HOTRACK_EXPORT ErrorStats {
  int scored_frames = 0;  ///< frames whose error of this kind was scored (the N of the mean)
  /// Frames where this part was annotated but had no estimate (missing points or a missing
  /// estimate row); excluded from the mean.
  int missing_estimate_frames = 0;
  std::optional<double> mean_mm;    ///< absent when scored_frames == 0
  std::optional<double> stddev_mm;  ///< population standard deviation; absent likewise
};

/// One point of the curve: the fraction of frames whose combined error is <= threshold_mm.
struct HOTRACK_EXPORT ThresholdPoint {
  double threshold_mm = 0;
  int frames_under = 0;  ///< frames with a scored combined error <= threshold_mm
  int frames_total = 0;  ///< evaluated frames + missing estimate rows
  double fraction = 0;   ///< frames_under / frames_total; 0 when frames_total == 0
};

struct HOTRACK_EXPORT SequenceEvaluation {
  std::vector<FrameError> frames;  ///< one per truth row, in truth order
  ErrorStats fingertips;
  ErrorStats corners;
  ErrorStats combined;
  int truth_rows = 0;
  int evaluated_frames = 0;         ///< FrameOutcome::kEvaluated
  int skipped_frames = 0;           ///< FrameOutcome::kNoAnnotation
  int missing_estimate_rows = 0;    ///< FrameOutcome::kMissingEstimateRow
  int unmatched_estimate_rows = 0;  ///< estimate rows of frames the truth has no row for (ignored)
  std::vector<ThresholdPoint> curve;  ///< one per option threshold, in their order
};

/// Scores every truth row against the estimate row of the same frame number (rows may come in
/// any order). Errors (invalid argument): an invalid shape size, a threshold that is not finite
/// or out of order, two rows of one frame in either input, or a non-finite truth point.
HOTRACK_EXPORT Expected<SequenceEvaluation> evaluateSequence(
    const std::vector<AnnotatedPoints>& estimate, const std::vector<AnnotatedPoints>& truth,
    const ObjectShapeSpec& spec, const EvaluationOptions& options = EvaluationOptions());

/// The same on whole tables (their extra columns are not used).
HOTRACK_EXPORT Expected<SequenceEvaluation> evaluateSequence(
    const PointTable& estimate, const PointTable& truth, const ObjectShapeSpec& spec,
    const EvaluationOptions& options = EvaluationOptions());

/// One line, e.g. "combined 4.25 mm (sd 2.56, 3 frames, 1 missing estimate); fingertips
/// 5.00 mm (sd 2.94, 3 frames, 1 missing estimate); corners 4.00 mm (sd 2.45, 3 frames);
/// 5 truth rows: 3 evaluated, 1 missing estimate, 1 without annotation" ("n/a (0 frames)" for
/// a mean with no frames; means and sd with 2 decimals).
HOTRACK_EXPORT std::string evaluationSummary(const SequenceEvaluation& evaluation);

/// Writes the per-frame errors as CSV, header
/// frame,outcome,fingertips_mm,corners_mm,combined_mm,fingertips,corners,combined,
/// annotated_fingertips,annotated_corners,corner_symmetry
/// (the three bare names are PartOutcome names; an error that was not scored is an empty cell;
/// mm with 0.001 precision). Errors (I/O) name the file.
HOTRACK_EXPORT Status writeFrameErrorsCsv(const std::string& path,
                                          const SequenceEvaluation& evaluation);

/// Writes the curve as CSV, header threshold_mm,fraction,frames_under,frames_total
/// (fraction with 6 decimals). Errors (I/O) name the file.
HOTRACK_EXPORT Status writeThresholdCurveCsv(const std::string& path,
                                             const SequenceEvaluation& evaluation);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
