// Things in the depth range that are not the tracked hand or object (issue 18): a person behind
// the hand (torso, head, the other arm) and things standing on a table near the hand. The
// training generator adds them so that layer one learns to reject them; the benchmark writer
// adds them (BenchmarkOptions::distractors) so that hand finding and tracking are tested with
// them. Private to src/sim.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/render.h"
#include "sim/synth_random.h"

namespace hotrack::internal {

/// A ball that no distractor may enter: a hand keypoint or the object, with a margin.
struct KeepOut {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius_mm = 0;
  bool forearm = false;  // the person stands behind the hand, not behind its forearm
};

/// The keep-out balls of the scene's hand, posed in `kinematics` (its Gaussians, 2σ plus
/// 30 mm), of its forearm (balls of the forearm's width plus 30 mm every 40 mm of its length)
/// and, if there is one, of the object (its bounding sphere plus 30 mm).
void appendKeepOut(const RenderScene& scene, const HandKinematics& kinematics,
                   std::vector<KeepOut>* out);

/// A table plane with normal `up` at `offset_mm`, in a grey drawn from `rng`.
RenderPlane tablePlane(const Eigen::Vector3d& up, double offset_mm, SynthRng* rng);

/// Adds a person whose front is 150–400 mm behind the farthest hand keep-out ball (the hand is held
/// up in front of the body): a torso (box about 380 × 520 × 220 mm, turned up to 25° about the
/// vertical), a head (a sphere of radius 85–105 mm) above it, a neck, and the other arm hanging
/// at the torso's side (label `other_arm`: kArm in training images, where layer one should
/// call it arm; kBackground in test sequences, where keeping it is an error). `hand_right_of_
/// person` is the image side the tracked hand is held on (the other arm goes to the other side).
void addPerson(const std::vector<KeepOut>& keep_out, bool hand_right_of_person,
               PartLabel other_arm, SynthRng* rng, std::vector<RenderClutter>* out);

/// Finds the table among `planes` (a plane whose normal points up, −y, by more than 0.5), or
/// adds one 0–80 mm below the lowest keep-out ball, leant 20–50° towards the camera. Then stands
/// 2–4 boxes, cylinders and spheres (40–160 mm) on it, 100–300 mm from the hand, none inside a
/// keep-out ball, each seen by `camera`. With `lookalike` the first has `object_bgr` (a jar of
/// the object's colour, which only its distance from the hand tells from the object).
void addTableObjects(const std::vector<KeepOut>& keep_out, const CameraIntrinsics& camera,
                     const std::array<std::uint8_t, 3>& object_bgr, bool lookalike, SynthRng* rng,
                     std::vector<RenderPlane>* planes, std::vector<RenderClutter>* out);

}  // namespace hotrack::internal
