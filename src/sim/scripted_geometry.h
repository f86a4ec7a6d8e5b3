// Geometry shared by the scripted benchmark sequences and the training-image generator: exact
// signed distances to the object primitives, the hand's surface as the renderer's own primitives
// (round cones, the palm slab), hand–object intersection, ground-truth visibility from a
// rendered depth image, the per-sequence perturbation of the hand, and the HSV range of an
// object colour.
// Private to src/sim.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/hand_model.h"
#include "hotrack/pose.h"
#include "hotrack/render.h"
#include "hotrack/scene.h"
#include "sim/render_primitives.h"
#include "sim/synth_random.h"

namespace hotrack::internal {

/// Signed distance (mm, negative inside) from a point in the object's own frame to a primitive
/// (box, cylinder with its axis along z, sphere; axes of scene.h). +infinity for shape none.
double shapeSignedDistance(const ObjectShapeSpec& shape, const Eigen::Vector3d& p_object);

/// Minimum signed distance between the solid of one rendered primitive (sphere, round cone,
/// palm slab; a flattened round cone is taken unflattened, i.e. conservatively) and the object
/// (negative: they overlap by that much). Exact up to 0.01 mm for the convex primitives: the
/// signed distance to a convex shape is convex along a segment and over a polygon, so nested
/// golden-section searches find its minimum. +infinity for shape none and for primitives that
/// are not part of a hand (boxes, cylinders, planes).
double primitiveShapeDistance(const RenderPrimitive& primitive, const ObjectShapeSpec& shape,
                              const RigidPose& cam_from_object);

/// The rendered primitives of a hand pose (the renderer's own appendHandPrimitives), with its
/// forward kinematics into *kinematics.
Status handSurface(const HandModel& model, const HandPose& pose, const RenderScene& scene,
                   HandKinematics* kinematics, std::vector<RenderPrimitive>* primitives);

/// Minimum of primitiveShapeDistance over the primitives whose label is `label` (or over all
/// when label is kBackground).
double handShapeDistance(const std::vector<RenderPrimitive>& primitives,
                         const ObjectShapeSpec& shape, const RigidPose& cam_from_object,
                         PartLabel label = PartLabel::kBackground);

/// How far (mm, along the optical axis) a ground-truth point may lie behind the rendered
/// surface at its pixel and still count as visible. A fingertip keypoint sits on the tip's
/// surface, so a finger seen end-on shows its own tip cap up to one phalanx diameter
/// (13–17 mm) in front of the keypoint; 12 mm keeps tips seen from the side or from the front
/// and drops tips that point away from the camera, which their own finger hides.
inline constexpr double kVisibilityToleranceMm = 12.0;

/// Whether the camera-frame point `p` is visible in the (noise-free) rendered depth image
/// `depth_mm` (width × height, row-major, 0 = nothing): its projection is inside the image, no
/// rendered surface is more than `tolerance_mm` in front of it at its pixel, and the surface
/// is seen there: some pixel of the 3×3 neighbourhood back-projects to within `tolerance_mm`
/// of `p` (a keypoint on the outline of its part may fall on a background pixel).
bool pointVisible(const CameraIntrinsics& camera, const std::uint16_t* depth_mm,
                  const Eigen::Vector3d& p, double tolerance_mm = kVisibilityToleranceMm);

/// The smallest 3D distance between `p` and the back-projected depth of the pixels of its 3×3
/// neighbourhood (infinity when none has depth or p is behind the camera).
double distanceToRenderedSurface(const CameraIntrinsics& camera, const std::uint16_t* depth_mm,
                                 const Eigen::Vector3d& p);

/// A hand that differs from the default: HandModelSpec::defaults(side, scale) with every bone
/// length multiplied by (1 + length_sigma·n) and every width by (1 + width_sigma·n), n standard
/// normal clipped to ±2 (each Gaussian offset and sigma moved with its bone, the joints on the
/// palm moved with the palm's length and breadth).
HandModelSpec perturbedHandSpec(HandSide side, double scale, double length_sigma,
                                double width_sigma, SynthRng* rng);

/// The OpenCV HSV (H 0–179, S, V 0–255) of an 8-bit BGR colour.
std::array<int, 3> bgrToHsv(const std::array<std::uint8_t, 3>& bgr);

/// An HSV range that contains a Lambertian-shaded, noisy rendering of a colour: hue ± 10,
/// saturation from 60 % of the colour's, value from 40 (shading darkens, never changes hue).
void hsvRangeOfColor(const std::array<std::uint8_t, 3>& bgr, std::array<int, 3>* low,
                     std::array<int, 3>* high);

/// The rotation whose columns are the hand axes in the camera frame, from the fingers' direction
/// (+y) and the palm normal (+z; made orthogonal to y). x = y × z.
Eigen::Matrix3d handAxes(const Eigen::Vector3d& fingers, const Eigen::Vector3d& palm_normal);

/// The mirror of a camera-frame pose across the camera's x = 0 plane: R' = M·R·M, t' = M·t,
/// M = diag(−1, 1, 1). Maps a right hand's scene to the left hand's (hand_model.h).
RigidPose mirrorPose(const RigidPose& pose);
HandPose mirrorPose(const HandPose& pose);

}  // namespace hotrack::internal
