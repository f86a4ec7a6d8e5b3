// energy/energy_test_scenes.h — the scenes and random states the energy tests evaluate on.
//
// Two kinds of scene, both with a hand and a box:
//  * rendered: a frame of a scripted benchmark sequence (synth.h) rendered with sensor noise and
//    run through the InputPipeline, so the data mixtures are what the tracker sees; the default
//    hand model at the script's scale (the rendered hand's bones differ from it by a few per
//    cent, as for a tracker); f_i and f̂_i from a VisibilityMap at the true pose; optionally the
//    hand data labelled from part histograms made from the rendered labels (so E_s sees part
//    labels and probabilities < 1);
//  * random: data Gaussians pushed at random positions around the posed model, with random
//    sigmas, labels (the matching part, kDataLabelHand, another part, the object) and
//    probabilities, and random f_i.
// A random state perturbs the true pose (translations ± 20 mm, rotations ± 0.3 rad, joint
// angles ± 0.4 rad, three angles pushed outside their limits so E_p is active), gives the
// previous two poses their own perturbations (E_t, E_o active) and random occlusion weights.
#pragma once

#include <hotrack/energy.h>
#include <hotrack/hand_model.h>
#include <hotrack/input_pipeline.h>
#include <hotrack/object_model.h>
#include <hotrack/render.h>
#include <hotrack/synth.h>
#include <hotrack/visibility.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "energy/touch_set.h"

namespace hotrack::energy_test {

/// Everything EnergyInputs points to for one scene. Held by unique_ptr: inputs() points into it.
struct EnergyScene {
  std::string name;
  HandModel hand_model;
  ObjectModel object_model;
  DataMixture hand_data;
  DataMixture object_data;
  std::array<float, kHandNumGaussians> hand_visibility{};
  std::vector<float> object_visibility;
  std::array<float, kHandNumGaussians> occlusion_weights{};
  ScenePose truth;
  std::vector<TouchConstraint> touches;
  double data_self_overlap = 0;

  /// The inputs at the true pose: previous = before_previous = truth.
  EnergyInputs inputs() const {
    EnergyInputs in;
    in.hand_model = &hand_model;
    in.object_model = &object_model;
    in.hand_data = &hand_data;
    in.object_data = &object_data;
    in.hand_visibility = hand_visibility.data();
    in.object_visibility = object_visibility.empty() ? nullptr : object_visibility.data();
    in.occlusion_weights = occlusion_weights.data();
    in.previous = truth;
    in.before_previous = truth;
    in.touches = touches.empty() ? nullptr : touches.data();
    in.touch_count = static_cast<int>(touches.size());
    in.data_self_overlap = data_self_overlap;
    return in;
  }
};

/// A random evaluation state of a scene.
struct EnergyState {
  ScenePose pose;
  ScenePose previous;
  ScenePose before_previous;
  std::array<float, kHandNumGaussians> occlusion_weights{};
};

/// The scene's inputs with the state's history and occlusion weights (points into both).
inline EnergyInputs stateInputs(const EnergyScene& scene, const EnergyState& state) {
  EnergyInputs in = scene.inputs();
  in.previous = state.previous;
  in.before_previous = state.before_previous;
  in.occlusion_weights = state.occlusion_weights.data();
  return in;
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// `base` moved by a random increment: translations uniform in ± translation_mm, rotations by
/// an angle uniform in ± rotation_rad about a random axis, joint angles uniform in ± angle_rad.
inline ScenePose perturbed(const ScenePose& base, std::mt19937_64& rng, double translation_mm,
                           double rotation_rad, double angle_rad) {
  std::array<double, kSceneNumParams> delta{};
  auto rotation = [&](double* out) {
    Eigen::Vector3d axis(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    if (axis.norm() < 1e-3) axis = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d w = axis.normalized() * uniform(rng, -rotation_rad, rotation_rad);
    for (int k = 0; k < 3; ++k) out[k] = w[k];
  };
  for (int k = 0; k < 3; ++k) delta[std::size_t(k)] = uniform(rng, -translation_mm, translation_mm);
  rotation(&delta[3]);
  for (int i = 0; i < kHandNumAngles; ++i)
    delta[std::size_t(kHandNumGlobalDofs + i)] = uniform(rng, -angle_rad, angle_rad);
  for (int k = 0; k < 3; ++k)
    delta[std::size_t(kSceneObjectOffset + k)] = uniform(rng, -translation_mm, translation_mm);
  rotation(&delta[kSceneObjectOffset + 3]);
  ScenePose p = base;
  (void)p.applyIncrement(delta.data());  // finite by construction
  return p;
}

/// A random state around the scene's true pose (see the file comment).
inline EnergyState randomState(const EnergyScene& scene, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  EnergyState s;
  s.pose = perturbed(scene.truth, rng, 20.0, 0.3, 0.4);
  // Three angles 0.02–0.3 rad beyond a limit: E_p active, never at its kink.
  for (int n = 0; n < 3; ++n) {
    const int i = static_cast<int>(rng() % kHandNumAngles);
    const HandAngleLimit& l = scene.hand_model.limit(i);
    const double beyond = uniform(rng, 0.02, 0.3);
    s.pose.hand.angles[std::size_t(i)] = (rng() % 2) ? l.upper + beyond : l.lower - beyond;
  }
  s.previous = perturbed(scene.truth, rng, 5.0, 0.1, 0.15);
  s.before_previous = perturbed(s.previous, rng, 5.0, 0.1, 0.15);
  for (float& w : s.occlusion_weights) {
    const double u = uniform(rng, 0, 1);
    w = u < 0.2 ? 0.0f : (u > 0.8 ? 1.0f : float(uniform(rng, 0, 1)));
  }
  return s;
}

/// The object's Gaussians placed at its pose.
inline std::vector<IsotropicGaussian> objectGaussians(const EnergyScene& scene,
                                                      const RigidPose& pose) {
  return scene.object_model.gaussiansInCamera(pose);
}

/// Touch constraints at the true pose: internal::TouchSet::update's, or (when the fingertips touch
/// nothing) the thumb's and index finger's nearest object Gaussians with t_d = σ_k + σ_l.
inline Status addTouches(EnergyScene* scene) {
  HandKinematics kin;
  HOTRACK_RETURN_IF_ERROR(scene->hand_model.evaluate(scene->truth.hand, &kin, false));
  const std::vector<IsotropicGaussian> object = objectGaussians(*scene, scene->truth.object);
  internal::TouchSet set;
  HOTRACK_RETURN_IF_ERROR(
      set.update(scene->hand_model, kin, object.data(), static_cast<int>(object.size())));
  scene->touches = set.constraints();
  if (!scene->touches.empty() || object.empty()) return Status();
  for (HandFinger f : {HandFinger::kThumb, HandFinger::kIndex}) {
    const int k = scene->hand_model.fingertipGaussian(f);
    int best = 0;
    for (int l = 1; l < static_cast<int>(object.size()); ++l) {
      if ((kin.gaussians[std::size_t(k)].mean - object[std::size_t(l)].mean).norm() <
          (kin.gaussians[std::size_t(k)].mean - object[std::size_t(best)].mean).norm())
        best = l;
    }
    scene->touches.push_back(
        {k, best, kin.gaussians[std::size_t(k)].sigma + object[std::size_t(best)].sigma});
  }
  return Status();
}

/// A rendered frame of a benchmark script at time t (seconds). `classified`: the hand data
/// carry part labels from histograms made of the rendered labels (70 % on the true part, 30 %
/// on the next part), else they are kDataLabelHand.
inline Expected<std::unique_ptr<EnergyScene>> renderedScene(BenchmarkSequence kind, double t,
                                                            bool classified,
                                                            int object_gaussians = 32) {
  Expected<BenchmarkScript> script = BenchmarkScript::create(kind);
  if (!script.ok()) return script.status();
  Expected<RenderScene> render_scene = script->sceneAt(t);
  if (!render_scene.ok()) return render_scene.status();
  Expected<BenchmarkFrameState> state = script->stateAt(t);
  if (!state.ok()) return state.status();
  const CameraIntrinsics camera = defaultSynthCamera();
  Expected<Renderer> renderer = Renderer::create(camera);
  if (!renderer.ok()) return renderer.status();
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  HOTRACK_RETURN_IF_ERROR(renderer->render(*render_scene, &frame, &labels));
  HOTRACK_RETURN_IF_ERROR(applySensorNoise(SensorNoiseOptions{}, 7, &frame));

  const SequenceInfo info = script->sequenceInfo(BenchmarkOptions{});
  InputOptions options;
  HsvRange range;
  range.h_low = info.hsv_low[0], range.s_low = info.hsv_low[1], range.v_low = info.hsv_low[2];
  range.h_high = info.hsv_high[0], range.s_high = info.hsv_high[1];
  range.v_high = info.hsv_high[2];
  options.object.colors = {range};
  InputPipeline pipeline;
  HOTRACK_RETURN_IF_ERROR(pipeline.segment(frame.view(), camera, options));
  std::vector<float> histograms;
  PartHistogramView view{nullptr, camera.width, camera.height};
  if (classified) {
    histograms.assign(labels.size() * kNumPartLabels, 0.0f);
    for (std::size_t p = 0; p < labels.size(); ++p) {
      const int l = labels[p];
      float* h = &histograms[p * kNumPartLabels];
      if (l >= int(PartLabel::kPalm) && l <= int(PartLabel::kLittle)) {
        h[l] = 0.7f;
        h[int(PartLabel::kPalm) + (l - int(PartLabel::kPalm) + 1) % 6] = 0.3f;
      } else {
        h[l] = 1.0f;
      }
    }
    view.data = histograms.data();
  }
  HOTRACK_RETURN_IF_ERROR(pipeline.buildMixtures(classified ? &view : nullptr));

  auto scene = std::make_unique<EnergyScene>();
  char name[64];
  std::snprintf(name, sizeof name, "%s@%.1fs%s", benchmarkSequenceName(kind), t,
                classified ? "+labels" : "");
  scene->name = name;
  Expected<HandModel> hand = HandModel::defaultModel(info.hand_side, info.hand_scale);
  if (!hand.ok()) return hand.status();
  scene->hand_model = *hand;
  ObjectFitOptions fit;
  fit.n_gaussians = object_gaussians;
  Expected<ObjectModel> object = ObjectModel::fromShape(script->object(), fit);
  if (!object.ok()) return object.status();
  scene->object_model = std::move(*object);
  scene->hand_data = pipeline.handMixture();
  scene->object_data = pipeline.objectMixture();
  scene->truth.hand = state->hand_pose;
  scene->truth.object = state->cam_from_object;

  HandKinematics kin;
  HOTRACK_RETURN_IF_ERROR(scene->hand_model.evaluate(scene->truth.hand, &kin, false));
  const std::vector<IsotropicGaussian> placed = objectGaussians(*scene, scene->truth.object);
  VisibilityMap map;
  HOTRACK_RETURN_IF_ERROR(map.compute(camera, kin.gaussians.data(), kHandNumGaussians,
                                      placed.data(), static_cast<int>(placed.size())));
  for (int g = 0; g < kHandNumGaussians; ++g) {
    scene->hand_visibility[std::size_t(g)] = map.handVisibility(g);
    scene->occlusion_weights[std::size_t(g)] = map.occlusionWeights()[std::size_t(g)];
  }
  scene->object_visibility.resize(placed.size());
  for (std::size_t l = 0; l < placed.size(); ++l)
    scene->object_visibility[l] = map.objectVisibility(static_cast<int>(l));
  HOTRACK_RETURN_IF_ERROR(addTouches(scene.get()));
  scene->data_self_overlap = dataSelfOverlap(&scene->hand_data, &scene->object_data);
  return scene;
}

/// A scene with random data mixtures around the posed model (see the file comment): the
/// default right hand at a random pose within its limits 350–550 mm from the camera, a
/// 40×60×90 mm box of `object_gaussians` Gaussians between its thumb and index fingertips,
/// `per_hand_gaussian` data Gaussians around each hand Gaussian and `per_object_gaussian`
/// around each object Gaussian.
inline Expected<std::unique_ptr<EnergyScene>> randomScene(std::uint64_t seed,
                                                          int per_hand_gaussian = 12,
                                                          int per_object_gaussian = 6,
                                                          int object_gaussians = 16) {
  std::mt19937_64 rng(seed);
  auto scene = std::make_unique<EnergyScene>();
  scene->name = "random#" + std::to_string(seed);
  ObjectShapeSpec box;
  box.shape = ObjectShape::kBox;
  box.size_mm = Eigen::Vector3d(40.0, 60.0, 90.0);
  ObjectFitOptions fit;
  fit.n_gaussians = object_gaussians;
  Expected<ObjectModel> object = ObjectModel::fromShape(box, fit);
  if (!object.ok()) return object.status();
  scene->object_model = std::move(*object);

  HandPose& hand = scene->truth.hand;
  hand.translation =
      Eigen::Vector3d(uniform(rng, -60, 60), uniform(rng, -60, 60), uniform(rng, 350, 550));
  const Eigen::Vector3d axis(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  hand.rotation = Eigen::AngleAxisd(uniform(rng, 0, 3.0), axis.normalized()).toRotationMatrix();
  for (int i = 0; i < kHandNumAngles; ++i) {
    const HandAngleLimit& l = scene->hand_model.limit(i);
    hand.angles[std::size_t(i)] = uniform(rng, 0.8 * l.lower, 0.6 * l.upper);
  }
  HandKinematics kin;
  HOTRACK_RETURN_IF_ERROR(scene->hand_model.evaluate(hand, &kin, false));
  const Eigen::Vector3d between =
      0.5 * (kin.fingertip(HandFinger::kThumb) + kin.fingertip(HandFinger::kIndex));
  const Eigen::Vector3d object_axis(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  scene->truth.object = RigidPose::fromAxisAngle(object_axis, between);

  std::normal_distribution<double> normal(0.0, 1.0);
  auto near = [&](const Eigen::Vector3d& m, double spread) {
    return Eigen::Vector3d(m.x() + spread * normal(rng), m.y() + spread * normal(rng),
                           m.z() + spread * normal(rng));
  };
  scene->hand_data.reserve(kHandNumGaussians * per_hand_gaussian);
  for (int g = 0; g < kHandNumGaussians; ++g) {
    const IsotropicGaussian& h = kin.gaussians[std::size_t(g)];
    const auto part = static_cast<std::uint8_t>(scene->hand_model.gaussian(g).part);
    for (int n = 0; n < per_hand_gaussian; ++n) {
      const Eigen::Vector3d p = near(h.mean, h.sigma);
      const double u = uniform(rng, 0, 1);
      std::uint8_t label = part;
      if (u > 0.6) label = kDataLabelHand;
      if (u > 0.8) label = static_cast<std::uint8_t>(2 + rng() % 6);  // any hand part
      if (u > 0.9) label = static_cast<std::uint8_t>(PartLabel::kObject);
      scene->hand_data.push(float(p.x()), float(p.y()), float(p.z()), float(uniform(rng, 2, 8)),
                            label, float(uniform(rng, 0.3, 1.0)), 0, 0, 1, 1);
    }
  }
  scene->hand_data.finish();
  const std::vector<IsotropicGaussian> placed = objectGaussians(*scene, scene->truth.object);
  scene->object_data.reserve(static_cast<int>(placed.size()) * per_object_gaussian);
  for (const IsotropicGaussian& o : placed) {
    for (int n = 0; n < per_object_gaussian; ++n) {
      const Eigen::Vector3d p = near(o.mean, o.sigma);
      scene->object_data.push(float(p.x()), float(p.y()), float(p.z()), float(uniform(rng, 3, 10)),
                              static_cast<std::uint8_t>(PartLabel::kObject),
                              float(uniform(rng, 0.5, 1.0)), 0, 0, 1, 1);
    }
  }
  scene->object_data.finish();
  for (float& f : scene->hand_visibility) f = float(uniform(rng, 0, 1));
  scene->object_visibility.resize(placed.size());
  for (float& f : scene->object_visibility) f = float(uniform(rng, 0, 1));
  for (float& f : scene->occlusion_weights) f = float(uniform(rng, 0, 1));
  HOTRACK_RETURN_IF_ERROR(addTouches(scene.get()));
  scene->data_self_overlap = dataSelfOverlap(&scene->hand_data, &scene->object_data);
  return scene;
}

}  // namespace hotrack::energy_test
