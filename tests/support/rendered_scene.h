// support/rendered_scene.h — a rendered hand-and-box frame with everything the energies read,
// and seeded perturbed start poses, for the optimiser's tests and benchmark. Header-only and
// not part of the library: only tests/optim and benchmarks/optimizer_bench.cc include it.
//
// The frame: the default right hand, palm to the camera with the fingers up and partly curled,
// 450 mm away, holding a blue 40×60×90 mm box in front of its fingers (some of them hidden
// behind it), no background (so every depth reading is hand or box). Rendered noise-free at
// 320×240 (defaultSynthCamera), segmented and clustered by InputPipeline with the default
// options, visibility at the true pose. The hand drawn is the tracker's own model, so the true
// pose is near (not at: the renderer draws surfaces, not the model's Gaussians) the minimum of
// E_a, and pose errors can be measured against it.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "hotrack/energy.h"
#include "hotrack/input_pipeline.h"
#include "hotrack/render.h"
#include "hotrack/synth.h"
#include "hotrack/visibility.h"

namespace hotrack::internal {

struct RenderedOptimScene {
  CameraIntrinsics camera;
  HandModel hand_model;
  ObjectModel object_model;
  ScenePose truth;
  RgbdFrame frame;
  InputPipeline pipeline;
  VisibilityMap visibility;
  double data_self_overlap = 0;

  /// The energies' inputs with X_{t−1} = X_{t−2} = `previous` (the tracker's start pose).
  EnergyInputs inputs(const ScenePose& previous) const {
    EnergyInputs in;
    in.hand_model = &hand_model;
    in.object_model = &object_model;
    in.hand_data = &pipeline.handMixture();
    in.object_data = &pipeline.objectMixture();
    in.hand_visibility = visibility.visibility().data();
    in.object_visibility = visibility.visibility().data() + kHandNumGaussians;
    in.occlusion_weights = visibility.occlusionWeights().data();
    in.previous = previous;
    in.before_previous = previous;
    in.data_self_overlap = data_self_overlap;
    return in;
  }
};

/// The true pose of the frame. `variant` (0, 1, 2, …) moves the hand, curls the fingers and
/// turns the box a little, for scenes that differ from one another.
inline ScenePose renderedSceneTruth(int variant = 0) {
  ScenePose p;
  const double v = variant;
  p.hand.rotation = (Eigen::AngleAxisd(0.15 * std::sin(v), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(0.1 * std::cos(1.7 * v), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix() *
                    Eigen::Vector3d(1, -1, -1).asDiagonal();  // palm to the camera, fingers up
  p.hand.translation = Eigen::Vector3d(-20 + 8 * std::sin(2.3 * v), 70, 450 + 10 * std::cos(v));
  auto set = [&](HandDof dof, double value) {
    p.hand.angles[std::size_t(angleIndex(dof))] = value;
  };
  const double curl = 0.1 * std::sin(1.3 * v);
  set(HandDof::kThumbCmcFlexion, 0.3);
  set(HandDof::kThumbCmcAbduction, 0.3);
  set(HandDof::kThumbMcpFlexion, 0.2);
  set(HandDof::kThumbIpFlexion, 0.2);
  set(HandDof::kIndexMcpFlexion, 0.3 + curl);
  set(HandDof::kIndexPipFlexion, 0.4);
  set(HandDof::kIndexDipFlexion, 0.2);
  set(HandDof::kMiddleMcpFlexion, 0.2);
  set(HandDof::kMiddlePipFlexion, 0.5 - curl);
  set(HandDof::kMiddleDipFlexion, 0.3);
  set(HandDof::kRingMcpFlexion, 0.4 + curl);
  set(HandDof::kRingPipFlexion, 0.6);
  set(HandDof::kRingDipFlexion, 0.3);
  set(HandDof::kRingMcpAbduction, -0.05);
  set(HandDof::kLittleMcpFlexion, 0.5);
  set(HandDof::kLittlePipFlexion, 0.7 + curl);
  set(HandDof::kLittleDipFlexion, 0.3);
  set(HandDof::kLittleMcpAbduction, -0.15);
  set(HandDof::kIndexMcpAbduction, 0.05);
  p.object = RigidPose::fromAxisAngle(Eigen::Vector3d(0.2, 0.4 + 0.1 * std::sin(v), 0.1),
                                      Eigen::Vector3d(55, -20, 395));
  return p;
}

/// Renders and prepares the scene. Errors: what the renderer, the object fit, the input
/// pipeline or the visibility map return.
inline Expected<std::unique_ptr<RenderedOptimScene>> makeRenderedOptimScene(int variant = 0) {
  auto s = std::make_unique<RenderedOptimScene>();
  s->camera = defaultSynthCamera();
  s->truth = renderedSceneTruth(variant);
  ObjectShapeSpec box;
  box.shape = ObjectShape::kBox;
  box.size_mm = Eigen::Vector3d(40, 60, 90);
  Expected<ObjectModel> object = ObjectModel::fromShape(box);
  if (!object.ok()) return object.status();
  s->object_model = std::move(object).value();

  Expected<Renderer> renderer = Renderer::create(s->camera);
  if (!renderer.ok()) return renderer.status();
  RenderScene scene;
  scene.hand_model = &s->hand_model;
  scene.hand_pose = s->truth.hand;
  // No forearm: the hand model ends at the wrist, and a forearm's data would pull the palm
  // toward it (the tracker's input stage does not cut the arm off either; that is its concern,
  // not the optimiser's).
  scene.draw_forearm = false;
  scene.object = box;
  scene.cam_from_object = s->truth.object;
  HOTRACK_RETURN_IF_ERROR(renderer->render(scene, &s->frame, nullptr));

  InputOptions input;
  HsvRange blue;  // the renderer's default object colour, H ≈ 115
  blue.h_low = 100, blue.h_high = 130, blue.s_low = 120, blue.v_low = 40;
  input.object.colors = {blue};
  HOTRACK_RETURN_IF_ERROR(s->pipeline.process(s->frame.view(), s->camera, input));

  HandKinematics k;
  HOTRACK_RETURN_IF_ERROR(s->hand_model.evaluate(s->truth.hand, &k, false));
  const std::vector<IsotropicGaussian> object_gaussians =
      s->object_model.gaussiansInCamera(s->truth.object);
  HOTRACK_RETURN_IF_ERROR(s->visibility.compute(s->camera, k.gaussians.data(), kHandNumGaussians,
                                                object_gaussians.data(),
                                                int(object_gaussians.size())));
  s->data_self_overlap = dataSelfOverlap(&s->pipeline.handMixture(), &s->pipeline.objectMixture());
  return s;
}

/// How far a start pose is from the truth.
struct StartPerturbation {
  double translation_mm = 10;  ///< hand and object, in a random direction
  double rotation_rad = 0.1;   ///< hand and object, about a random axis
  double angle_rad = 0.2;      ///< each joint angle, random sign
};

/// The truth perturbed by `p`, the random directions and signs drawn from `seed`.
inline ScenePose perturbedStart(const ScenePose& truth, std::uint64_t seed,
                                const StartPerturbation& p = {}) {
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };  // [0, 1)
  auto direction = [&] {
    // A uniformly distributed unit vector (Archimedes: z uniform, azimuth uniform).
    const double z = 2 * uniform() - 1, a = 6.283185307179586 * uniform(), r = std::sqrt(1 - z * z);
    return Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
  };
  ScenePose s = truth;
  s.hand.translation += p.translation_mm * direction();
  s.hand.rotation =
      Eigen::AngleAxisd(p.rotation_rad, direction()).toRotationMatrix() * s.hand.rotation;
  for (double& a : s.hand.angles) a += (uniform() < 0.5 ? -1 : 1) * p.angle_rad;
  s.object.translation += p.translation_mm * direction();
  s.object.rotation =
      Eigen::AngleAxisd(p.rotation_rad, direction()).toRotationMatrix() * s.object.rotation;
  return s;
}

/// The mean distance of the five fingertip keypoints of `pose` from those of `truth`, mm.
inline double meanFingertipError(const HandModel& model, const HandPose& pose,
                                 const HandPose& truth) {
  HandKinematics a, b;
  if (!model.evaluate(pose, &a, false).ok() || !model.evaluate(truth, &b, false).ok()) {
    return NAN;
  }
  double sum = 0;
  for (int f = 0; f < kHandNumFingers; ++f) {
    sum += (a.fingertip(HandFinger(f)) - b.fingertip(HandFinger(f))).norm();
  }
  return sum / kHandNumFingers;
}

/// The object translation error, mm.
inline double objectTranslationError(const ScenePose& pose, const ScenePose& truth) {
  return (pose.object.translation - truth.object.translation).norm();
}

}  // namespace hotrack::internal
