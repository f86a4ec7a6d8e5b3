#include "tracker/initialise.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "gmm/unchecked.h"

namespace hotrack::internal {
namespace {

struct PointCloudShape {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: largest variance first
  bool valid = false;
};

// Centroid and principal axes of a data mixture, each leaf weighted by its area (σ²), so the
// many small leaves at the hand's edges do not outweigh the large ones on the palm.
PointCloudShape shapeOf(const DataMixture& data) {
  PointCloudShape s;
  double total = 0;
  for (int i = 0; i < data.size(); ++i) {
    const double w = data.sigma2()[i];
    s.centroid += w * Eigen::Vector3d(data.x()[i], data.y()[i], data.z()[i]);
    total += w;
  }
  if (total <= 0) return s;
  s.centroid /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < data.size(); ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(data.x()[i], data.y()[i], data.z()[i]) - s.centroid;
    cov += data.sigma2()[i] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / total);
  // Eigen sorts eigenvalues ascending: reverse to largest first.
  for (int k = 0; k < 3; ++k) s.axes.col(k) = eig.eigenvectors().col(2 - k);
  s.valid = true;
  return s;
}

// The object's extent along its local x, y, z (mm): a box's edges; a cylinder's diameter twice
// and its height (its axis is its z); a sphere's diameter three times.
std::array<double, 3> localExtents(const ObjectShapeSpec& shape) {
  const Eigen::Vector3d size = shape.size_mm;
  switch (shape.shape) {
    case ObjectShape::kCylinder: return {size.x(), size.x(), size.y()};
    case ObjectShape::kSphere: return {size.x(), size.x(), size.x()};
    default: return {size.x(), size.y(), size.z()};
  }
}

Eigen::Matrix3d frameFrom(const Eigen::Vector3d& y_dir, const Eigen::Vector3d& z_hint) {
  const Eigen::Vector3d y = y_dir.normalized();
  Eigen::Vector3d z = z_hint - z_hint.dot(y) * y;
  if (z.norm() < 1e-9) z = y.unitOrthogonal();
  z.normalize();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

}  // namespace

RigidPose initialObjectPose(const ObjectModel& object, const DataMixture& object_data) {
  RigidPose pose;
  const PointCloudShape s = shapeOf(object_data);
  if (!s.valid) return pose;
  // The local axes sorted by extent, longest first (a cylinder's axis is its z, its height).
  std::array<int, 3> order = {0, 1, 2};
  const std::array<double, 3> extent = localExtents(object.shape());
  std::sort(order.begin(), order.end(), [&](int a, int b) { return extent[a] > extent[b]; });
  Eigen::Matrix3d cam_axes = s.axes;
  // The smallest-variance data axis points along the view; make it face away from the camera.
  if (cam_axes.col(2).dot(s.centroid) < 0) cam_axes.col(2) *= -1;
  cam_axes.col(1) = cam_axes.col(2).cross(cam_axes.col(0));
  Eigen::Matrix3d local_axes = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) local_axes(order[std::size_t(k)], k) = 1.0;
  Eigen::Matrix3d r = cam_axes * local_axes.transpose();
  if (r.determinant() < 0) r.col(order[2]) *= -1;
  pose.rotation = r;
  // The data lie on the visible surface: the centre is about half the thinnest extent behind.
  const double depth = 0.5 * extent[order[2]];
  pose.translation = s.centroid + depth * s.centroid.normalized();
  return pose;
}

namespace {

constexpr double kArmDisagreeRad = 0.5236;  // 30°
constexpr double kMinArmOffsetMm = 30.0;    // an arm centroid nearer the hand's gives no axis
// The labelled frame's neighbours tried: turns of 20° about the view-facing axis (the fingers'
// spread in the image) and of 23° about the thumb axis (the fingers toward or away from the
// camera).
constexpr double kSpinRad = 0.35;
constexpr double kTiltRad = 0.4;

// The 24 rotations that permute the axes with signs (the proper signed permutation matrices).
std::vector<Eigen::Matrix3d> axisRotations() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) m(p[k], k) = (signs >> k) & 1 ? -1.0 : 1.0;
      if (m.determinant() > 0) out.push_back(m);
    }
  }
  return out;
}

// Half the object's extent along unit direction v (its support function), for a pose R.
double halfExtentAlong(const ObjectShapeSpec& shape, const Eigen::Matrix3d& r,
                       const Eigen::Vector3d& v) {
  const Eigen::Vector3d local = r.transpose() * v;
  const Eigen::Vector3d size = shape.size_mm;
  switch (shape.shape) {
    case ObjectShape::kBox:
      return 0.5 * (std::abs(local.x()) * size.x() + std::abs(local.y()) * size.y() +
                    std::abs(local.z()) * size.z());
    case ObjectShape::kCylinder: {
      const double radial = std::sqrt(local.x() * local.x() + local.y() * local.y());
      return 0.5 * size.x() * radial + 0.5 * size.y() * std::abs(local.z());
    }
    case ObjectShape::kSphere: return 0.5 * size.x();
    case ObjectShape::kNone: break;
  }
  return 0.0;
}

}  // namespace

Status searchObjectPose(InitWorkspace& ws, RigidPose* pose) {
  if (ws.object_model == nullptr || ws.object_model->empty() || ws.object_data == nullptr ||
      ws.object_data->empty()) {
    return Status();
  }
  *pose = initialObjectPose(*ws.object_model, *ws.object_data);
  const PointCloudShape s = shapeOf(*ws.object_data);
  if (!s.valid) return Status();
  Eigen::Matrix3d axes = s.axes;
  if (axes.determinant() < 0) axes.col(2) *= -1;
  const Eigen::Vector3d view = s.centroid.normalized();
  ScenePose candidate;
  candidate.hand.translation = Eigen::Vector3d(0, 0, -1000);  // behind the camera: f_i = 0
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Matrix3d& m : axisRotations()) {
    candidate.object.rotation = axes * m;
    // The data lie on the visible surface; the centre is the extent along the view behind it.
    const double depth = halfExtentAlong(ws.object_model->shape(), candidate.object.rotation, view);
    candidate.object.translation = s.centroid + depth * view;
    HOTRACK_RETURN_IF_ERROR(computeVisibility(ws, candidate));
    // The object alone: the hand is out of view, and its data are left out.
    EnergyInputs in = workspaceInputs(ws, candidate, candidate);
    in.hand_data = nullptr;
    in.data_self_overlap = 0;
    double val = 0;
    HOTRACK_RETURN_IF_ERROR(ws.val_energy->evaluate(in, candidate, &val, nullptr));
    if (val < best) {
      best = val;
      *pose = candidate.object;
    }
  }
  return Status();
}

EnergyInputs workspaceInputs(const InitWorkspace& ws, const ScenePose& previous,
                             const ScenePose& before_previous) {
  EnergyInputs in;
  in.hand_model = ws.hand_model;
  in.object_model = ws.object_model;
  in.hand_data = ws.hand_data;
  in.object_data = ws.object_data;
  in.hand_visibility = ws.visibility->visibility().data();
  in.object_visibility = ws.visibility->visibility().data() + kHandNumGaussians;
  in.previous = previous;
  in.before_previous = before_previous;
  in.data_self_overlap = ws.data_self_overlap;
  return in;
}

Status computeVisibility(InitWorkspace& ws, const ScenePose& pose) {
  HOTRACK_RETURN_IF_ERROR(ws.hand_model->evaluate(pose.hand, ws.kinematics, false));
  ws.object_gaussians->clear();
  if (ws.object_model != nullptr && !ws.object_model->empty())
    ws.object_model->gaussiansInCamera(pose.object, ws.object_gaussians);
  // The options and the camera were validated once, in Tracker::create.
  return GmmAccess::computeVisibility(*ws.visibility, ws.camera, ws.kinematics->gaussians.data(),
                                      kHandNumGaussians, ws.object_gaussians->data(),
                                      static_cast<int>(ws.object_gaussians->size()),
                                      ws.visibility_options);
}

namespace {

Status evaluateHypothesis(InitWorkspace& ws, ScenePose* pose, Optimizer* optimizer, double* val) {
  HOTRACK_RETURN_IF_ERROR(computeVisibility(ws, *pose));
  const EnergyInputs in = workspaceInputs(ws, *pose, *pose);
  if (optimizer != nullptr) {
    OptimizerReport report;
    HOTRACK_RETURN_IF_ERROR(optimizer->minimize(*ws.search_energy, in, pose, &report));
  }
  return ws.val_energy->evaluate(in, *pose, val, nullptr);
}

// The hand frame from the part labels of the data: y from the palm's centroid toward the
// fingers' (index … little), x toward the thumb (right hand) or away from it (left hand).
bool labelledHandFrame(const DataMixture& data, HandSide side, Eigen::Matrix3d* frame) {
  Eigen::Vector3d sum[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::Zero()};  // palm, thumb, fingers
  double weight[3] = {0, 0, 0};
  for (int i = 0; i < data.size(); ++i) {
    const int label = data.label()[i];
    int k = -1;
    if (label == int(PartLabel::kPalm)) k = 0;
    if (label == int(PartLabel::kThumb)) k = 1;
    if (label >= int(PartLabel::kIndex) && label <= int(PartLabel::kLittle)) k = 2;
    if (k < 0) continue;
    const double w = data.sigma2()[i] * data.probability()[i];
    sum[k] += w * Eigen::Vector3d(data.x()[i], data.y()[i], data.z()[i]);
    weight[k] += w;
  }
  if (weight[0] <= 0 || weight[2] <= 0 || weight[1] <= 0) return false;
  const Eigen::Vector3d palm = sum[0] / weight[0];
  const Eigen::Vector3d y = (sum[2] / weight[2] - palm).normalized();
  Eigen::Vector3d x = sum[1] / weight[1] - palm;
  x -= x.dot(y) * y;
  if (x.norm() < 1e-6 || !y.allFinite()) return false;
  x.normalize();
  if (side == HandSide::kLeft) x = -x;
  frame->col(0) = x;
  frame->col(1) = y;
  frame->col(2) = x.cross(y);
  return true;
}

}  // namespace

Status initialiseScene(const InitOptions& options, InitWorkspace& ws, const RigidPose& object_pose,
                       ScenePose* best, double* best_val) {
  const PointCloudShape hand = shapeOf(*ws.hand_data);
  *best_val = std::numeric_limits<double>::infinity();
  if (!hand.valid) return invalidArgument("initialise: no hand data");

  // The model's Gaussian centroid in the hand frame, to put it onto the data's centroid.
  HandPose rest;
  std::array<HandPose, 2> shapes;  // open, and fingers half curled
  for (int i = 0; i < kHandNumAngles; ++i) {
    const HandAngleLimit& l = ws.hand_model->limit(i);
    shapes[1].angles[std::size_t(i)] = std::clamp(0.35, l.lower, l.upper);
    shapes[0].angles[std::size_t(i)] = std::clamp(0.05, l.lower, l.upper);
  }
  // Abduction stays at rest in both.
  for (int f = 1; f < kHandNumFingers; ++f) {
    const int abd = 6 + 4 * f + 1 - kHandNumGlobalDofs;
    shapes[0].angles[std::size_t(abd)] = shapes[1].angles[std::size_t(abd)] = 0.0;
  }
  const Eigen::Vector3d view = hand.centroid.normalized();
  // With part labels the orientation is nearly known: the fingers lie away from the palm, the
  // thumb to one side (+x of a right hand, −x of a left one). Tried first, with small turns
  // about the palm's normal; later (more hypotheses) tilted about the thumb axis and mirrored
  // (half a turn about the fingers' axis: the palm the other way, as when the labels put the
  // thumb on the wrong side of a hand seen from its back).
  std::vector<Eigen::Matrix3d> rotations;
  Eigen::Matrix3d labelled = Eigen::Matrix3d::Identity();
  const bool has_labelled = labelledHandFrame(*ws.hand_data, ws.hand_model->side(), &labelled);
  auto turned = [](const Eigen::Matrix3d& r, int axis, double angle) {
    return Eigen::Matrix3d(Eigen::AngleAxisd(angle, r.col(axis)).toRotationMatrix() * r);
  };
  if (has_labelled) {
    for (double spin : {0.0, kSpinRad, -kSpinRad}) rotations.push_back(turned(labelled, 2, spin));
  }
  // The arm's direction (issue 19 §1): the wrist-to-fingers axis runs from the arm through the
  // hand, whatever the finger labels say. When it disagrees with the labelled frame by more than
  // kArmDisagreeRad (the labels' axis was 28–50° off on another hand geometry), its two palm
  // orientations come right after the labelled frame's own.
  if (ws.has_arm) {
    const Eigen::Vector3d from_arm = hand.centroid - ws.arm_centroid;
    if (from_arm.norm() > kMinArmOffsetMm) {
      const Eigen::Vector3d y_dir = from_arm.normalized();
      if (!has_labelled || labelled.col(1).dot(y_dir) < std::cos(kArmDisagreeRad)) {
        const auto at = rotations.begin() + (has_labelled ? 1 : 0);
        rotations.insert(at, {frameFrom(y_dir, -view), frameFrom(y_dir, view)});
      }
    }
  }
  // The data's principal axis, both ways along it and both palm orientations, then the
  // labelled frame's tilted and mirrored neighbours, then the principal axes turned further.
  for (int h = 0; h < 64; ++h) {
    const int orientation = h % 4;
    const double spin = (h / 4) * 0.5 * ((h / 4) % 2 ? 1.0 : -1.0);
    const Eigen::Vector3d y_dir = (orientation & 1 ? -1.0 : 1.0) * hand.axes.col(0);
    // The palm faces the camera (z toward it) or away from it.
    const Eigen::Vector3d z_hint = (orientation & 2 ? 1.0 : -1.0) * view;
    rotations.push_back(turned(frameFrom(y_dir, z_hint), 2, spin));
    if (h == 3 && has_labelled) {
      for (double tilt : {kTiltRad, -kTiltRad}) rotations.push_back(turned(labelled, 0, tilt));
      const Eigen::Matrix3d mirrored = turned(labelled, 1, M_PI);
      for (double spin_m : {0.0, kSpinRad, -kSpinRad})
        rotations.push_back(turned(mirrored, 2, spin_m));
    }
  }

  // Each hypothesis (a rotation, open or half curled) is optimised briefly (screen, when
  // screen_iterations > 0) and ranked by E_val; the best `finalists` get `iterations` more.
  // Screening first lets many orientations be tried at the cost of a few.
  struct Candidate {
    ScenePose pose;
    double val = std::numeric_limits<double>::infinity();
  };
  std::vector<Candidate> candidates;
  candidates.reserve(std::size_t(options.hypotheses));
  Optimizer* first = ws.screen != nullptr ? ws.screen : ws.search;
  for (int h = 0; int(candidates.size()) < options.hypotheses && h < int(rotations.size()) * 2;
       ++h) {
    Candidate c;
    c.pose.hand = shapes[std::size_t(h % 2)];
    c.pose.hand.rotation = rotations[std::size_t(h / 2)];
    c.pose.hand.translation.setZero();
    HOTRACK_RETURN_IF_ERROR(ws.hand_model->evaluate(c.pose.hand, ws.kinematics, false));
    Eigen::Vector3d model_centroid = Eigen::Vector3d::Zero();
    for (const IsotropicGaussian& g : ws.kinematics->gaussians) model_centroid += g.mean;
    model_centroid /= double(kHandNumGaussians);
    // Data sit on the surface, model centres about a finger's radius inside it.
    c.pose.hand.translation = hand.centroid - model_centroid + 8.0 * view;
    c.pose.object = object_pose;
    HOTRACK_RETURN_IF_ERROR(evaluateHypothesis(ws, &c.pose, first, &c.val));
    if (!std::isfinite(c.val)) c.val = std::numeric_limits<double>::infinity();
    candidates.push_back(c);
  }
  if (ws.screen != nullptr) {
    const std::size_t keep = std::min(candidates.size(), std::size_t(options.finalists));
    std::partial_sort(candidates.begin(), candidates.begin() + std::ptrdiff_t(keep),
                      candidates.end(),
                      [](const Candidate& a, const Candidate& b) { return a.val < b.val; });
    candidates.resize(keep);
    for (Candidate& c : candidates) {
      if (!std::isfinite(c.val)) continue;
      HOTRACK_RETURN_IF_ERROR(evaluateHypothesis(ws, &c.pose, ws.search, &c.val));
      if (!std::isfinite(c.val)) c.val = std::numeric_limits<double>::infinity();
    }
  }
  for (const Candidate& c : candidates) {
    if (c.val < *best_val) {
      *best_val = c.val;
      *best = c.pose;
    }
  }
  if (!std::isfinite(*best_val)) return invalidArgument("initialise: no hypothesis converged");
  if (ws.refine != nullptr) {
    ScenePose refined = *best;
    double val = 0;
    HOTRACK_RETURN_IF_ERROR(evaluateHypothesis(ws, &refined, ws.refine, &val));
    if (std::isfinite(val) && val <= *best_val) {
      *best_val = val;
      *best = refined;
    }
  }
  return Status();
}

namespace {
// 15°: a frame's own turn at 30 fps is a few degrees; an optimiser that walked the box off a
// wrong face moved it by tens.
constexpr double kStartTurnsAboveRad = 0.2618;
}  // namespace

std::array<bool, 3> turnAxes(const ObjectShapeSpec& shape, double min_difference) {
  std::array<bool, 3> allowed = {false, false, false};
  if (shape.shape != ObjectShape::kBox && shape.shape != ObjectShape::kCylinder) return allowed;
  const std::array<double, 3> extent = localExtents(shape);
  for (int axis = 0; axis < 3; ++axis) {
    const double a = extent[std::size_t((axis + 1) % 3)], b = extent[std::size_t((axis + 2) % 3)];
    allowed[std::size_t(axis)] = std::abs(a - b) >= min_difference * std::max(a, b) && a != b;
  }
  return allowed;
}

Status turnObjectIfBetter(InitWorkspace& ws, double margin, double min_difference,
                          const RigidPose& start, ScenePose* pose, bool* turned) {
  *turned = false;
  if (ws.object_model == nullptr || ws.object_model->empty() || ws.object_data == nullptr ||
      ws.object_data->empty() || ws.object_model->shape().shape == ObjectShape::kSphere) {
    return Status();
  }
  double best = 0;
  HOTRACK_RETURN_IF_ERROR(evaluateHypothesis(ws, pose, nullptr, &best));
  if (!std::isfinite(best)) return Status();
  const double own = best;
  const ObjectShapeSpec& shape = ws.object_model->shape();
  const std::array<bool, 3> allowed = turnAxes(shape, min_difference);
  if (!allowed[0] && !allowed[1] && !allowed[2]) return Status();
  ScenePose candidate = *pose;
  RigidPose best_object = pose->object;
  const RigidPose optimised = pose->object;
  // The start's turns only when the optimiser turned the box far from it: otherwise they are
  // near copies of the optimised pose's, and each candidate costs a visibility pass.
  const double turned_rad =
      Eigen::AngleAxisd(optimised.rotation * start.rotation.transpose()).angle();
  const int froms = turned_rad > kStartTurnsAboveRad ? 2 : 1;
  const RigidPose* from_poses[2] = {&optimised, &start};
  for (int k = 0; k < froms; ++k) {
    const RigidPose* from = from_poses[k];
    const Eigen::Matrix3d r0 = from->rotation;
    const Eigen::Vector3d view = from->translation.normalized();
    const double extent0 = halfExtentAlong(shape, r0, view);
    for (int axis = 0; axis < 3; ++axis) {
      if (!allowed[std::size_t(axis)]) continue;
      for (double sign : {1.0, -1.0}) {
        const Eigen::Matrix3d r =
            r0 * Eigen::AngleAxisd(sign * 1.5707963267948966, Eigen::Vector3d::Unit(axis))
                     .toRotationMatrix();
        // The centre stays behind the visible surface: moved along the view by the change of
        // the object's extent toward the camera.
        candidate.object.rotation = r;
        candidate.object.translation =
            from->translation + (halfExtentAlong(shape, r, view) - extent0) * view;
        double val = 0;
        HOTRACK_RETURN_IF_ERROR(evaluateHypothesis(ws, &candidate, nullptr, &val));
        if (std::isfinite(val) && val < best) {
          best = val;
          best_object = candidate.object;
        }
      }
    }
  }
  if (best < own - margin * std::abs(own)) {
    pose->object = best_object;
    *turned = true;
  }
  return Status();
}

}  // namespace hotrack::internal
