// The error measure of docs/sequence-format.md: per-frame errors with object symmetries and
// the per-sequence statistics. The rules are listed at the top of hotrack/eval.h.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "hotrack/eval.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {
namespace {

/// Below this length (mm) two estimated corners are taken as coincident (or three as collinear).
constexpr double kDegenerateMm = 1e-6;
/// A symmetry replaces a lower-index one only when it lowers the corner error by more than this.
constexpr double kTieMm = 1e-9;
/// Edges are equal when they differ by at most this fraction of the larger.
constexpr double kEqualEdgeRelative = 1e-6;

const char* const kFingertipNames[kNumFingertips] = {"thumb", "index", "middle", "ring", "little"};
const char* const kCornerNames[kNumCorners] = {"c0", "c1", "c2"};

bool edgesEqual(double a, double b) {
  return std::abs(a - b) <= kEqualEdgeRelative * std::max(std::abs(a), std::abs(b));
}

bool isFinite(const Eigen::Vector3d& p) { return p.allFinite(); }

/// What the scoring of one shape needs, computed once per sequence.
struct CornerModel {
  ObjectShapeSpec spec;
  std::array<std::optional<Eigen::Vector3d>, kNumCorners> local;
  std::array<bool, kNumCorners> used{};
  std::vector<Eigen::Matrix3d> symmetries;
};

CornerModel makeCornerModel(const ObjectShapeSpec& spec) {
  CornerModel model;
  model.spec = spec;
  model.local = objectCornersLocal(spec);
  for (int k = 0; k < kNumCorners; ++k)
    model.used[k] = spec.shape == ObjectShape::kNone || model.local[k].has_value();
  model.symmetries = objectSymmetries(spec);
  return model;
}

/// The estimated object frame (cam_from_object rotation and centre) rebuilt from the estimated
/// corners, or nullopt when they are missing or degenerate.
struct ObjectFrame {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d centre;
};

std::optional<ObjectFrame> rebuildObjectFrame(const AnnotatedPoints& estimate,
                                              const CornerModel& model) {
  for (int k = 0; k < kNumCorners; ++k) {
    if (!model.used[k]) continue;
    if (!estimate.corners[k] || !isFinite(*estimate.corners[k])) return std::nullopt;
  }
  ObjectFrame f;
  switch (model.spec.shape) {
    case ObjectShape::kBox: {
      const Eigen::Vector3d& c0 = *estimate.corners[0];
      const Eigen::Vector3d e1 = *estimate.corners[1] - c0;
      const double n1 = e1.norm();
      if (!(n1 > kDegenerateMm)) return std::nullopt;
      const Eigen::Vector3d x = e1 / n1;
      const Eigen::Vector3d e2 = *estimate.corners[2] - c0;
      const Eigen::Vector3d w = e2 - e2.dot(x) * x;
      const double n2 = w.norm();
      if (!(n2 > kDegenerateMm)) return std::nullopt;
      const Eigen::Vector3d y = w / n2;
      f.rotation.col(0) = x;
      f.rotation.col(1) = y;
      f.rotation.col(2) = x.cross(y);
      break;
    }
    case ObjectShape::kCylinder: {
      const Eigen::Vector3d e = *estimate.corners[2] - *estimate.corners[0];
      const double n = e.norm();
      if (!(n > kDegenerateMm)) return std::nullopt;
      const Eigen::Vector3d z = e / n;
      const Eigen::Vector3d x = z.unitOrthogonal();
      f.rotation.col(0) = x;
      f.rotation.col(1) = z.cross(x);
      f.rotation.col(2) = z;
      break;
    }
    case ObjectShape::kSphere:
    case ObjectShape::kNone:
      return std::nullopt;  // no symmetry besides the identity: nothing to rebuild
  }
  f.centre = *estimate.corners[0] - f.rotation * *model.local[0];
  return f;
}

Status checkTruthFinite(const AnnotatedPoints& truth) {
  for (int i = 0; i < kNumFingertips; ++i)
    if (truth.fingertips[i] && !isFinite(*truth.fingertips[i]))
      return invalidArgument("truth frame " + std::to_string(truth.frame) + ": " +
                             kFingertipNames[i] + " is not finite");
  for (int k = 0; k < kNumCorners; ++k)
    if (truth.corners[k] && !isFinite(*truth.corners[k]))
      return invalidArgument("truth frame " + std::to_string(truth.frame) + ": corner " +
                             kCornerNames[k] + " is not finite");
  return Status();
}

/// Sum and count of distances of one part, or the outcome that says why there is none.
struct PartSum {
  PartOutcome outcome = PartOutcome::kNotAnnotated;
  double sum = 0;
  int count = 0;
};

/// Scores a truth row (already checked finite) against its estimate row, or against none.
FrameError scoreFrame(const AnnotatedPoints* estimate, const AnnotatedPoints& truth,
                      const CornerModel& model) {
  FrameError out;
  out.frame = truth.frame;

  // Fingertips.
  PartSum tips;
  for (int i = 0; i < kNumFingertips; ++i) {
    if (!truth.fingertips[i]) continue;
    ++out.annotated_fingertips;
    if (!estimate || !estimate->fingertips[i] || !isFinite(*estimate->fingertips[i])) {
      tips.outcome = PartOutcome::kMissingEstimate;
      continue;
    }
    tips.sum += (*estimate->fingertips[i] - *truth.fingertips[i]).norm();
    ++tips.count;
  }
  if (out.annotated_fingertips > 0 && tips.outcome != PartOutcome::kMissingEstimate)
    tips.outcome = PartOutcome::kScored;

  // Corners: the annotated ones the shape uses; the best symmetry.
  PartSum corners;
  std::array<bool, kNumCorners> annotated{};
  for (int k = 0; k < kNumCorners; ++k) {
    annotated[k] = model.used[k] && truth.corners[k].has_value();
    if (!annotated[k]) continue;
    ++out.annotated_corners;
    if (!estimate || !estimate->corners[k] || !isFinite(*estimate->corners[k]))
      corners.outcome = PartOutcome::kMissingEstimate;
  }
  if (out.annotated_corners > 0 && corners.outcome != PartOutcome::kMissingEstimate) {
    corners.outcome = PartOutcome::kScored;
    // Identity: the estimated corners exactly as given.
    for (int k = 0; k < kNumCorners; ++k) {
      if (!annotated[k]) continue;
      corners.sum += (*estimate->corners[k] - *truth.corners[k]).norm();
      ++corners.count;
    }
    if (model.symmetries.size() > 1) {
      if (const std::optional<ObjectFrame> f = rebuildObjectFrame(*estimate, model)) {
        for (std::size_t s = 1; s < model.symmetries.size(); ++s) {
          const Eigen::Matrix3d rg = f->rotation * model.symmetries[s];
          double sum = 0;
          for (int k = 0; k < kNumCorners; ++k) {
            if (!annotated[k]) continue;
            const Eigen::Vector3d p = f->centre + rg * *model.local[k];
            sum += (p - *truth.corners[k]).norm();
          }
          if (sum / corners.count < corners.sum / corners.count - kTieMm) {
            corners.sum = sum;
            out.corner_symmetry = static_cast<int>(s);
          }
        }
      }
    }
  }

  if (tips.outcome == PartOutcome::kScored) out.fingertips_mm = tips.sum / tips.count;
  if (corners.outcome == PartOutcome::kScored) out.corners_mm = corners.sum / corners.count;
  out.fingertips = tips.outcome;
  out.corners = corners.outcome;

  if (tips.outcome == PartOutcome::kMissingEstimate ||
      corners.outcome == PartOutcome::kMissingEstimate) {
    out.combined = PartOutcome::kMissingEstimate;
  } else if (tips.count + corners.count > 0) {
    out.combined = PartOutcome::kScored;
    out.combined_mm = (tips.sum + corners.sum) / (tips.count + corners.count);
  }

  if (out.annotated_fingertips + out.annotated_corners == 0)
    out.outcome = FrameOutcome::kNoAnnotation;
  else if (!estimate)
    out.outcome = FrameOutcome::kMissingEstimateRow;
  else
    out.outcome = FrameOutcome::kEvaluated;
  return out;
}

/// Collects one kind of per-frame error and turns it into ErrorStats.
class StatsBuilder {
 public:
  void add(PartOutcome outcome, const std::optional<double>& value) {
    if (outcome == PartOutcome::kMissingEstimate) ++missing_;
    if (outcome == PartOutcome::kScored) values_.push_back(*value);
  }
  ErrorStats build() const {
    ErrorStats s;
    s.scored_frames = static_cast<int>(values_.size());
    s.missing_estimate_frames = missing_;
    if (values_.empty()) return s;
    double sum = 0;
    for (double v : values_) sum += v;
    const double mean = sum / values_.size();
    double sq = 0;
    for (double v : values_) sq += (v - mean) * (v - mean);
    s.mean_mm = mean;
    s.stddev_mm = std::sqrt(sq / values_.size());
    return s;
  }

 private:
  std::vector<double> values_;
  int missing_ = 0;
};

Status checkThresholds(const std::vector<double>& t) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::string name = "EvaluationOptions.thresholds_mm[" + std::to_string(i) + "]";
    if (!std::isfinite(t[i])) return invalidArgument(name + " is not finite");
    if (i > 0 && t[i] < t[i - 1])
      return invalidArgument(name + " = " + std::to_string(t[i]) + " is smaller than the one " +
                             "before it (" + std::to_string(t[i - 1]) +
                             "): thresholds must be in increasing order");
  }
  return Status();
}

}  // namespace

std::vector<Eigen::Matrix3d> objectSymmetries(const ObjectShapeSpec& spec) {
  std::vector<Eigen::Matrix3d> out{Eigen::Matrix3d::Identity()};
  switch (spec.shape) {
    case ObjectShape::kBox: {
      std::array<int, 3> perm{0, 1, 2};  // row i of g has its ±1 in column perm[i]
      do {
        bool keeps_size = true;
        for (int i = 0; i < 3; ++i)
          keeps_size = keeps_size && edgesEqual(spec.size_mm[i], spec.size_mm[perm[i]]);
        if (!keeps_size) continue;
        for (int signs = 0; signs < 8; ++signs) {
          Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
          for (int i = 0; i < 3; ++i) g(i, perm[i]) = (signs >> (2 - i)) & 1 ? -1.0 : 1.0;
          if (g.determinant() < 0 || g.isIdentity(0)) continue;
          out.push_back(g);
        }
      } while (std::next_permutation(perm.begin(), perm.end()));
      break;
    }
    case ObjectShape::kCylinder:
      out.push_back(Eigen::Vector3d(1, -1, -1).asDiagonal());  // half-turn about x: ends swap
      break;
    case ObjectShape::kSphere:
    case ObjectShape::kNone: break;
  }
  return out;
}

const char* partOutcomeName(PartOutcome outcome) {
  switch (outcome) {
    case PartOutcome::kNotAnnotated: return "not_annotated";
    case PartOutcome::kScored: return "scored";
    case PartOutcome::kMissingEstimate: return "missing_estimate";
  }
  return "unknown";
}

const char* frameOutcomeName(FrameOutcome outcome) {
  switch (outcome) {
    case FrameOutcome::kEvaluated: return "evaluated";
    case FrameOutcome::kNoAnnotation: return "no_annotation";
    case FrameOutcome::kMissingEstimateRow: return "missing_estimate_row";
  }
  return "unknown";
}

Expected<FrameError> evaluateFrame(const AnnotatedPoints& estimate, const AnnotatedPoints& truth,
                                   const ObjectShapeSpec& spec) {
  HOTRACK_RETURN_IF_ERROR(spec.validate());
  if (estimate.frame != truth.frame)
    return invalidArgument("estimate row is frame " + std::to_string(estimate.frame) +
                           " but truth row is frame " + std::to_string(truth.frame));
  HOTRACK_RETURN_IF_ERROR(checkTruthFinite(truth));
  return scoreFrame(&estimate, truth, makeCornerModel(spec));
}

std::vector<double> defaultErrorThresholds() {
  std::vector<double> t;
  for (int mm = 0; mm <= 100; ++mm) t.push_back(mm);
  return t;
}

Expected<SequenceEvaluation> evaluateSequence(const std::vector<AnnotatedPoints>& estimate,
                                              const std::vector<AnnotatedPoints>& truth,
                                              const ObjectShapeSpec& spec,
                                              const EvaluationOptions& options) {
  HOTRACK_RETURN_IF_ERROR(spec.validate());
  HOTRACK_RETURN_IF_ERROR(checkThresholds(options.thresholds_mm));

  std::unordered_map<std::int64_t, const AnnotatedPoints*> by_frame;
  by_frame.reserve(estimate.size());
  for (const AnnotatedPoints& row : estimate)
    if (!by_frame.emplace(row.frame, &row).second)
      return invalidArgument("estimate has two rows for frame " + std::to_string(row.frame));

  const CornerModel model = makeCornerModel(spec);
  SequenceEvaluation ev;
  ev.truth_rows = static_cast<int>(truth.size());
  ev.frames.reserve(truth.size());
  std::unordered_map<std::int64_t, bool> truth_frames;
  StatsBuilder tips, corners, combined;
  for (const AnnotatedPoints& row : truth) {
    if (!truth_frames.emplace(row.frame, true).second)
      return invalidArgument("truth has two rows for frame " + std::to_string(row.frame));
    HOTRACK_RETURN_IF_ERROR(checkTruthFinite(row));
    const auto it = by_frame.find(row.frame);
    FrameError fe = scoreFrame(it == by_frame.end() ? nullptr : it->second, row, model);
    switch (fe.outcome) {
      case FrameOutcome::kEvaluated: ++ev.evaluated_frames; break;
      case FrameOutcome::kNoAnnotation: ++ev.skipped_frames; break;
      case FrameOutcome::kMissingEstimateRow: ++ev.missing_estimate_rows; break;
    }
    tips.add(fe.fingertips, fe.fingertips_mm);
    corners.add(fe.corners, fe.corners_mm);
    combined.add(fe.combined, fe.combined_mm);
    ev.frames.push_back(std::move(fe));
  }
  for (const AnnotatedPoints& row : estimate)
    if (truth_frames.count(row.frame) == 0) ++ev.unmatched_estimate_rows;
  ev.fingertips = tips.build();
  ev.corners = corners.build();
  ev.combined = combined.build();

  // The curve: sorted combined errors against sorted thresholds.
  std::vector<double> errors;
  for (const FrameError& fe : ev.frames)
    if (fe.combined_mm) errors.push_back(*fe.combined_mm);
  std::sort(errors.begin(), errors.end());
  const int total = ev.evaluated_frames + ev.missing_estimate_rows;
  for (double t : options.thresholds_mm) {
    ThresholdPoint p;
    p.threshold_mm = t;
    p.frames_under =
        static_cast<int>(std::upper_bound(errors.begin(), errors.end(), t) - errors.begin());
    p.frames_total = total;
    p.fraction = total > 0 ? static_cast<double>(p.frames_under) / total : 0.0;
    ev.curve.push_back(p);
  }
  return ev;
}

Expected<SequenceEvaluation> evaluateSequence(const PointTable& estimate, const PointTable& truth,
                                              const ObjectShapeSpec& spec,
                                              const EvaluationOptions& options) {
  return evaluateSequence(estimate.rows, truth.rows, spec, options);
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
