// The hand's rendered surface, built along its skeleton: a round cone per phalanx, the palm as a
// convex polygon swept by a sphere (a rounded slab), and a flattened round cone for the
// forearm. Private to src/sim.
#pragma once

#include <vector>

#include "hotrack/hand_model.h"
#include "hotrack/render.h"
#include "sim/render_primitives.h"

namespace hotrack::internal {

/// Shape constants of the rendered hand, relative to the model's own sizes so that a scaled or
/// perturbed model renders a proportionally different hand.
struct HandSurfaceShape {
  /// The palm's half thickness over its breadth at the MCPs (82 mm → 13 mm: a palm ≈ 26 mm
  /// thick, about the palm Gaussians' sigma doubled).
  double palm_half_thickness_per_breadth = 0.16;
  /// The palm's breadth at the wrist over its breadth at the MCPs (82 mm → 57 mm, the
  /// default forearm width).
  double wrist_breadth_per_palm_breadth = 0.70;
  /// The fingertip sphere's radius over the distal phalanx's half width: fingers taper.
  double fingertip_taper = 0.85;
  /// The forearm's thickness (along the palm normal) over its width: a wrist is ≈ 60 × 40 mm.
  double forearm_flattening = 0.70;
  /// The forearm's width near the elbow over its width at the wrist.
  double forearm_widening = 1.15;
  /// How far the forearm's wrist sphere sits behind the wrist centre, in its own radii, so
  /// that it does not bulge out of the palm's heel.
  double forearm_setback = 0.6;
};

/// Appends the primitives of the hand in pose `kinematics` (from `model`) to `out`, labelled by
/// part (palm, thumb … little, arm) and coloured with the scene's skin colour; the forearm only
/// when scene.draw_forearm and its length is > 0.
void appendHandPrimitives(const HandModel& model, const HandKinematics& kinematics,
                          const RenderScene& scene, std::vector<RenderPrimitive>* out,
                          const HandSurfaceShape& shape = HandSurfaceShape());

/// Appends the forearm alone (as appendHandPrimitives does): for the mesh hand, which has none.
void appendForearmPrimitive(const HandKinematics& kinematics, const RenderScene& scene,
                            std::vector<RenderPrimitive>* out,
                            const HandSurfaceShape& shape = HandSurfaceShape());

}  // namespace hotrack::internal
