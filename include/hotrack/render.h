// hotrack/render.h — a CPU renderer of synthetic RGB-D frames of a hand holding an object,
// with per-pixel class labels, and a sensor noise model. It feeds the forests' training sets
// (§3) and the generated benchmark sequences (§8).
//
// The hand is drawn as a SURFACE along the skeleton (capsules per phalanx, a rounded slab for
// the palm, a capsule for the forearm), never as the tracker's Gaussians, so that no test
// rewards the tracker's model for explaining itself.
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
  Eigen::Vector3d normal = Eigen::Vector3d(0, 0, -1);  ///< unit, facing the camera
  double offset_mm = -900.0;                           ///< e.g. a wall at z = 900 mm
  std::array<std::uint8_t, 3> bgr{{120, 130, 140}};    ///< albedo
};

/// What to draw in one frame.
struct HOTRACK_EXPORT RenderScene {
  /// The hand's geometry (bone lengths and widths, side) and its pose. The renderer reads the
  /// bone frames and widths from the model, so a model built from a perturbed HandModelSpec
  /// renders a hand that differs from the tracker's default model.
  const HandModel* hand_model = nullptr;  ///< nullptr: no hand (and no forearm)
  HandPose hand_pose;
  bool draw_forearm = true;
  double forearm_length_mm = 220.0;  ///< from the wrist towards the elbow; 0 to 600
  double forearm_width_mm = 58.0;    ///< diameter at the wrist; 10 to 150
  std::array<std::uint8_t, 3> skin_bgr{{120, 150, 200}};

  ObjectShapeSpec object;            ///< shape kNone: no object
  RigidPose cam_from_object;
  std::array<std::uint8_t, 3> object_bgr{{200, 60, 30}};  ///< blue: H ≈ 115 in OpenCV HSV

  std::vector<RenderPlane> planes;   ///< background planes (a table, a wall); may be empty

  /// ok, or an error naming the field out of range.
  Status validate() const;
};

/// Renders depth (mm, depth_scale_mm = 1, 0 where nothing is hit), colour (BGR, Lambertian
/// shading from a light at the camera) and labels (PartLabel values) by casting one ray per
/// pixel against the scene's primitives. Owns reusable buffers: one Renderer per thread.
class HOTRACK_EXPORT Renderer {
 public:
  static Expected<Renderer> create(const CameraIntrinsics& camera);
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  const CameraIntrinsics& camera() const;

  /// Renders `scene` into `frame` (resized to the camera, colour included) and `labels`
  /// (width × height values, row-major). Either output may be reused frame after frame.
  Status render(const RenderScene& scene, RgbdFrame* frame, std::vector<std::uint8_t>* labels);

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// A depth sensor's imperfections, with values typical of the paper's sensors (Creative Senz3D,
/// RealSense F200, PrimeSense Carmine at 320×240, 0.2–1.2 m).
struct HOTRACK_EXPORT SensorNoiseOptions {
  bool enabled = true;
  /// Depth noise σ(z) = depth_sigma_at_1m_mm · (z / 1000 mm)², i.e. growing with distance
  /// squared as for structured light / time of flight; mm at 1 m, 0 to 50.
  double depth_sigma_at_1m_mm = 3.0;
  /// Depth is rounded to whole millimetres (the 16-bit format's unit).
  bool quantise_to_mm = true;
  /// Pixels on a depth discontinuity larger than this are dropped (silhouette holes); mm, > 0.
  double silhouette_jump_mm = 30.0;
  /// Probability of dropping a silhouette pixel; 0 to 1.
  double silhouette_dropout = 0.5;
  /// Pixels whose surface is seen at more than this angle from the ray are dropped; degrees,
  /// 0 to 90 (90 disables).
  double grazing_angle_deg = 80.0;
  /// Probability of dropping any pixel at random; 0 to 1.
  double random_dropout = 0.005;
  /// Probability that a silhouette pixel takes a depth between foreground and background
  /// ("flying pixel"); 0 to 1, 0 disables.
  double flying_pixel_probability = 0.0;
  /// Colour noise σ per channel, 8-bit units; 0 to 50.
  double color_sigma = 3.0;

  Status validate() const;
};

/// Applies the noise model in place, deterministically for a given seed (the same seed, scene
/// and options give the same bytes on every machine). Labels are left as rendered (they are the
/// ground truth), except that dropped depth pixels keep their label.
HOTRACK_EXPORT Status applySensorNoise(const SensorNoiseOptions& options, std::uint64_t seed,
                                       RgbdFrame* frame);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
