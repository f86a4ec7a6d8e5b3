// tracker/initialise.h — automatic initialisation from one frame (no history, no ground truth):
// place the hand on its data by the centroid and principal axes of the hand Gaussians, try
// several orientations, optimise each briefly and keep the one E_val likes best; place the
// object on its data the same way.
#pragma once

#include <array>
#include <vector>

#include "hotrack/energy.h"
#include "hotrack/optimizer.h"
#include "hotrack/tracker.h"
#include "hotrack/visibility.h"

namespace hotrack::internal {

/// What the initialiser works with; all owned by the tracker.
struct InitWorkspace {
  const HandModel* hand_model = nullptr;
  const ObjectModel* object_model = nullptr;  // empty: none
  const DataMixture* hand_data = nullptr;
  const DataMixture* object_data = nullptr;
  CameraIntrinsics camera;
  VisibilityOptions visibility_options;
  double data_self_overlap = 0;
  EnergyTerm* search_energy = nullptr;  // minimised per hypothesis (E_label)
  EnergyTerm* val_energy = nullptr;     // ranks the hypotheses (E_val)
  Optimizer* screen = nullptr;          // InitOptions::screen_iterations (null: none)
  Optimizer* search = nullptr;          // InitOptions::iterations
  Optimizer* refine = nullptr;          // InitOptions::refine_iterations (may be null)
  VisibilityMap* visibility = nullptr;
  HandKinematics* kinematics = nullptr;
  std::vector<IsotropicGaussian>* object_gaussians = nullptr;
  // The centroid of the pixels the classifier calls arm, when enough were seen: the hand's
  // wrist-to-fingers axis points from it through the hand data.
  bool has_arm = false;
  Eigen::Vector3d arm_centroid = Eigen::Vector3d::Zero();
};

/// The energies' inputs from the workspace: its models and data, the visibility of its last
/// computeVisibility pass and the data's self-overlap, with the history `previous` and
/// `before_previous`. What only the tracker has (occlusion weights, touches, the silhouette)
/// the tracker adds; the one builder of EnergyInputs for the tracker and the initialiser.
EnergyInputs workspaceInputs(const InitWorkspace& ws, const ScenePose& previous,
                             const ScenePose& before_previous);

/// A first object pose from the object data alone: centroid pushed back by the object's
/// half-thickness along the viewing ray, longest axis along the data's principal axis.
RigidPose initialObjectPose(const ObjectModel& object, const DataMixture& object_data);

/// The object pose that explains the object data best, among the 24 axis orders and signs of
/// the data's principal axes, each placed behind the visible surface by the object's extent
/// along the view (value-only E_val with visibility at each candidate; the hand kept out of
/// view). Falls back to initialObjectPose without object data.
Status searchObjectPose(InitWorkspace& ws, RigidPose* pose);

/// Runs the hypotheses and returns the best pose (the object's from initialObjectPose, or
/// `object_pose` when there is no object data). Error only when the energies fail.
Status initialiseScene(const InitOptions& options, InitWorkspace& ws, const RigidPose& object_pose,
                       ScenePose* best, double* best_val);

/// Which of the object's local axes a quarter turn may be tried about: those whose other two
/// extents differ by at least min_difference of the longer (a cylinder's x and y extents are its
/// diameter, so its own axis never turns; a sphere has none).
std::array<bool, 3> turnAxes(const ObjectShapeSpec& shape, double min_difference);

/// Tries the object turned a quarter turn about each of its axes (both ways), its centre kept
/// behind the visible surface; keeps the turn whose E_val (visibility at each candidate) is
/// lowest, when it beats the pose's own by more than margin·|E_val|. A box tracked onto its
/// wrong face is a local minimum that gradient steps do not leave. Spheres are skipped.
/// The turns are tried from `pose` and, when the optimiser turned the box by more than 15° from
/// it, from `start` (the pose the optimiser began at): an optimiser that takes long steps
/// (L-BFGS) can walk the box from one wrong face to a pose between faces, from which no quarter
/// turn reaches the right one.
/// Only the axes turnAxes() allows are tried.
Status turnObjectIfBetter(InitWorkspace& ws, double margin, double min_difference,
                          const RigidPose& start, ScenePose* pose, bool* turned);

/// Fills EnergyInputs' visibility from `ws.visibility` computed at `pose`. `ws.camera` and
/// `ws.visibility_options` must be valid (the tracker validates them once, in create()).
Status computeVisibility(InitWorkspace& ws, const ScenePose& pose);

}  // namespace hotrack::internal
