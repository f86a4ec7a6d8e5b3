// hotrack/render.h — a CPU renderer of synthetic RGB-D frames of a hand holding an object,
// with per-pixel class labels, and a sensor noise model. It feeds the forests' training sets
// (§3) and the generated benchmark sequences (§8).
//
// The hand is drawn as a SURFACE along the skeleton (capsules per phalanx, a rounded slab for
// the palm, a capsule for the forearm), never as the tracker's Gaussians, so that no test
// rewards the tracker's model for explaining itself. With RenderScene::hand_mesh it is drawn as
// a skinned triangle mesh instead (mesh_hand.h), a second geometry for training and testing.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/hand_model.h"
#include "hotrack/pose.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// A background plane behind the hand: points p with normal·p = offset_mm (camera frame).
struct RenderPlane {
  /// Unit length (within 1e-6); either side may face the camera (both are drawn).
  Eigen::Vector3d normal = Eigen::Vector3d(0, 0, -1);
  double offset_mm = -900.0;                         ///< e.g. a wall at z = 900 mm
  std::array<std::uint8_t, 3> bgr{{120, 130, 140}};  ///< albedo
};

/// A solid that is not the tracked hand or object: a torso, a head, the other arm, a jar on the
/// table. Drawn with its own label, so that training images can teach the forests to reject it.
struct RenderClutter {
  ObjectShapeSpec shape;  ///< box, cylinder or sphere (not kNone), mm
  RigidPose cam_from_shape;
  std::array<std::uint8_t, 3> bgr{{120, 120, 120}};  ///< albedo
  /// kBackground (default) or kArm (the other arm); any other label is an error.
  PartLabel label = PartLabel::kBackground;
};
class MeshHand;  // hotrack/mesh_hand.h

/// What to draw in one frame.
struct HOTRACK_EXPORT RenderScene {
  /// The hand's geometry (bone lengths and widths, side) and its pose. The renderer reads the
  /// bone frames and widths from the model, so a model built from a perturbed HandModelSpec
  /// renders a hand that differs from the tracker's default model.
  const HandModel* hand_model = nullptr;  ///< nullptr: no hand (and no forearm)
  HandPose hand_pose;
  /// Non-null: the hand (not its forearm) is drawn as this skinned mesh, posed by hand_model
  /// and hand_pose (see mesh_hand.h), instead of the capsule surface. It must show the same
  /// hand side as hand_model. Not owned; must outlive the render call.
  const MeshHand* hand_mesh = nullptr;
  bool draw_forearm = true;
  double forearm_length_mm = 220.0;  ///< from the wrist towards the elbow; 0 to 600
  /// Width at the wrist, mm; 10 to 150. Not scaled with the model: set it with the hand's size.
  double forearm_width_mm = 58.0;
  std::array<std::uint8_t, 3> skin_bgr{{120, 150, 200}};

  ObjectShapeSpec object;  ///< shape kNone: no object
  RigidPose cam_from_object;
  std::array<std::uint8_t, 3> object_bgr{{200, 60, 30}};  ///< blue: H ≈ 115 in OpenCV HSV

  std::vector<RenderPlane> planes;  ///< background planes (a table, a wall); may be empty
  std::vector<RenderClutter> clutter;  ///< other solids (a person, things on a table); may be empty

  /// ok, or an error naming the field out of range ("scene.forearm_length_mm = 700: …",
  /// "scene.hand_mesh is a left hand, scene.hand_model a right one",
  /// "scene.planes[1].normal …", "scene.object.size_mm[2] …", "scene.hand_pose.rotation …").
  /// The hand pose is checked only with a hand model, the object only with a shape.
  Status validate() const;
};

/// Renders depth (mm, depth_scale_mm = 1, 0 where nothing is hit), colour (BGR, Lambertian
/// shading from a light at the camera, black where nothing is hit) and labels (PartLabel
/// values) by casting one ray per pixel centre against the scene's primitives; the nearest hit
/// wins. Depth is the exact z of the hit rounded to the nearest millimetre (no noise: see
/// applySensorNoise), so a point can be tested for visibility by comparing its z with the
/// depth at its pixel. A hit beyond 65535 mm is no hit in all three images.
/// Owns reusable buffers: one Renderer per thread.
///
/// The hand's surface, sized by the model's bone widths and lengths (all scaled):
///   phalanges  a round cone (two spheres and the cone tangent to both) from joint to joint,
///              each end as wide as its bone there; the fingertip sphere ends at the tip
///              keypoint, which therefore lies on the surface;
///   palm       the polygon through the knuckles (outside the index and little MCPs), the
///              thumb's CMC and the wrist (0.7 × the palm's breadth wide), swept by a sphere:
///              a rounded slab 0.32 × the palm's breadth thick (26 mm by default);
///   mesh hand  (RenderScene::hand_mesh) its triangles rasterised at the pixel centres into the
///              same z-buffer, so the nearer of mesh and primitives wins; labels from the mesh's
///              skin, the skin colour, shading from the interpolated vertex normals;
///   forearm    a round cone from the wrist along the hand's −y, forearm_width_mm wide at the
///              wrist, 1.15 × that at its far end, flattened to 0.7 of its width along the
///              palm normal.
class HOTRACK_EXPORT Renderer {
 public:
  static Expected<Renderer> create(const CameraIntrinsics& camera);
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  const CameraIntrinsics& camera() const;

  /// Renders `scene` into `frame` (resized to the camera, colour included, depth_scale_mm set
  /// to 1; timestamp_s and index left to the caller) and `labels` (width × height values,
  /// row-major; may be null when not wanted). Either output may be reused frame after frame.
  /// Errors: a null frame, or what scene.validate() or the hand pose's evaluation reject.
  Status render(const RenderScene& scene, RgbdFrame* frame, std::vector<std::uint8_t>* labels);

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// A depth sensor's imperfections, with values typical of the paper's sensors (Creative Senz3D,
/// RealSense F200, PrimeSense Carmine at 320×240, 0.2–1.2 m).
///
/// Every test below is made on the noise-free input (the rendered depth), per pixel, in this
/// order: a random dropout; the grazing-angle dropout; on a silhouette, the silhouette dropout
/// or else possibly a flying pixel; then the depth noise and the quantisation. Pixels without
/// a reading stay without one.
struct HOTRACK_EXPORT SensorNoiseOptions {
  bool enabled = true;
  /// Depth noise σ(z) = depth_sigma_at_1m_mm · (z / 1000 mm)², i.e. growing with distance
  /// squared as for structured light / time of flight; mm at 1 m, 0 to 50. Independent per
  /// pixel, Gaussian.
  double depth_sigma_at_1m_mm = 3.0;
  /// true: the noisy depth is rounded to the nearest whole millimetre (as a sensor reporting
  /// integer mm does). false: it is rounded up or down at random in proportion (dithered) to
  /// the frame's depth unit, so that its mean stays exact; the 16-bit image cannot hold finer
  /// values at depth_scale_mm = 1 either way.
  bool quantise_to_mm = true;
  /// A pixel whose depth differs from one of its 4 neighbours by more than this, or that has a
  /// neighbour without a reading, is a silhouette pixel; mm, > 0.
  double silhouette_jump_mm = 30.0;
  /// Probability of dropping a silhouette pixel; 0 to 1.
  double silhouette_dropout = 0.5;
  /// Pixels whose surface is seen at more than this angle from the ray are dropped; degrees,
  /// 0 to 90 (90 disables). The surface normal is estimated from the depth image itself, so
  /// any frame can be noised: from the back-projected 4-neighbours, by central differences on
  /// a smooth surface, one-sided toward the smaller depth step at a jump (so a silhouette
  /// pixel gets its own surface's normal, and a surface seen edge-on still reads as grazing).
  /// It needs focal_length_px.
  double grazing_angle_deg = 80.0;
  /// The camera's focal length in pixels, for the normals of the grazing-angle test (the
  /// principal point is taken at the image centre); > 0, or 0 for 0.7 × the image width
  /// (a 71° horizontal field of view, like the paper's sensors: fx ≈ 224 at 320 px).
  double focal_length_px = 0.0;
  /// Probability of dropping any pixel at random; 0 to 1.
  double random_dropout = 0.005;
  /// Probability that a silhouette pixel that was not dropped takes a depth between its own
  /// and its neighbour's across the jump, uniformly ("flying pixel"); 0 to 1, 0 disables. A
  /// pixel whose only jump is to a neighbour without a reading never flies.
  double flying_pixel_probability = 0.0;
  /// Colour noise σ per channel, 8-bit units; 0 to 50. Independent per pixel and channel,
  /// nearly Gaussian (a sum of four uniforms, for speed: tails end at 3.5 σ), then rounded and
  /// clipped to 0–255.
  double color_sigma = 3.0;

  /// ok, or an error naming the field out of range ("noise.silhouette_dropout = 2: …").
  Status validate() const;
};

/// Applies the noise model in place, deterministically for a given seed: the same seed, frame
/// and options give the same bytes with any standard library (the random numbers are made from
/// std::mt19937_64's raw output by this library's own conversions). Does nothing when
/// !options.enabled. Labels are not touched: they stay the ground truth, and a dropped depth
/// pixel keeps its label. Errors: a null frame, invalid options (checked even when disabled),
/// depth_scale_mm <= 0.
HOTRACK_EXPORT Status applySensorNoise(const SensorNoiseOptions& options, std::uint64_t seed,
                                       RgbdFrame* frame);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
