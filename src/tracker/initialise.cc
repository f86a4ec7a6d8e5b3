#include "tracker/initialise.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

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
  const Eigen::Vector3d size = object.shape().size_mm;
  // The local axes sorted by extent, longest first (a cylinder's axis is its z, its height).
  std::array<int, 3> order = {0, 1, 2};
  double extent[3] = {size.x(), size.y(), size.z()};
  if (object.shape().shape == ObjectShape::kCylinder) {
    extent[0] = extent[1] = size.x();
    extent[2] = size.y();
  } else if (object.shape().shape == ObjectShape::kSphere) {
    extent[0] = extent[1] = extent[2] = size.x();
  }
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

Status computeVisibility(InitWorkspace& ws, const ScenePose& pose) {
  HOTRACK_RETURN_IF_ERROR(ws.hand_model->evaluate(pose.hand, ws.kinematics, false));
  ws.object_gaussians->clear();
  if (ws.object_model != nullptr && !ws.object_model->empty())
    ws.object_model->gaussiansInCamera(pose.object, ws.object_gaussians);
  return ws.visibility->compute(ws.camera, ws.kinematics->gaussians.data(), kHandNumGaussians,
                                ws.object_gaussians->data(),
                                static_cast<int>(ws.object_gaussians->size()),
                                ws.visibility_options);
}

namespace {

Status evaluateHypothesis(InitWorkspace& ws, ScenePose* pose, Optimizer* optimizer,
                          double* val) {
  HOTRACK_RETURN_IF_ERROR(computeVisibility(ws, *pose));
  EnergyInputs in;
  in.hand_model = ws.hand_model;
  in.object_model = ws.object_model;
  in.hand_data = ws.hand_data;
  in.object_data = ws.object_data;
  in.hand_visibility = ws.visibility->visibility().data();
  in.object_visibility = ws.visibility->visibility().data() + kHandNumGaussians;
  in.occlusion_weights = nullptr;
  in.previous = *pose;
  in.before_previous = *pose;
  in.data_self_overlap = ws.data_self_overlap;
  if (optimizer != nullptr) {
    OptimizerReport report;
    HOTRACK_RETURN_IF_ERROR(optimizer->minimize(*ws.search_energy, in, pose, &report));
  }
  return ws.val_energy->evaluate(in, *pose, val, nullptr);
}

}  // namespace

Status initialiseScene(const InitOptions& options, InitWorkspace& ws,
                       const RigidPose& object_pose, ScenePose* best, double* best_val) {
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
  int tried = 0;
  for (int h = 0; h < 64 && tried < options.hypotheses; ++h) {
    const int orientation = h % 4;
    const int shape = (h / 4) % 2;
    const double spin = (h / 8) * 0.5 * ((h / 8) % 2 ? 1.0 : -1.0);  // more hypotheses: turn
    const Eigen::Vector3d y_dir = (orientation & 1 ? -1.0 : 1.0) * hand.axes.col(0);
    // The palm faces the camera (z toward it) or away from it.
    const Eigen::Vector3d z_hint = (orientation & 2 ? 1.0 : -1.0) * view;
    Eigen::Matrix3d r = frameFrom(y_dir, z_hint);
    r = Eigen::AngleAxisd(spin, r.col(2)).toRotationMatrix() * r;

    ScenePose pose;
    pose.hand = shapes[std::size_t(shape)];
    pose.hand.rotation = r;
    pose.hand.translation.setZero();
    HOTRACK_RETURN_IF_ERROR(ws.hand_model->evaluate(pose.hand, ws.kinematics, false));
    Eigen::Vector3d model_centroid = Eigen::Vector3d::Zero();
    for (const IsotropicGaussian& g : ws.kinematics->gaussians) model_centroid += g.mean;
    model_centroid /= double(kHandNumGaussians);
    // Data sit on the surface, model centres about a finger's radius inside it.
    pose.hand.translation = hand.centroid - model_centroid + 8.0 * view;
    pose.object = object_pose;
    double val = 0;
    HOTRACK_RETURN_IF_ERROR(evaluateHypothesis(ws, &pose, ws.search, &val));
    if (std::isfinite(val) && val < *best_val) {
      *best_val = val;
      *best = pose;
    }
    ++tried;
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

}  // namespace hotrack::internal
