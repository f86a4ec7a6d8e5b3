// A RenderScene turned into the renderer's primitives. Private to src/sim; the scripted
// sequences and the training generator may use it to measure the rendered geometry (e.g. how
// deep a fingertip sinks into the object) with signedDistance.
#pragma once

#include <vector>

#include "hotrack/hand_model.h"
#include "hotrack/render.h"
#include "hotrack/status.h"
#include "sim/render_primitives.h"

namespace hotrack::internal {

/// Replaces `out` with the scene's primitives: the hand (if any; with a hand_mesh only its
/// forearm, the mesh is not a primitive) and its forearm, the object
/// (label kObject), then the planes (label kBackground). `kinematics` receives the hand's
/// forward kinematics (untouched without a hand). Errors: the scene's validate(), or a null
/// output. Reuses out's capacity.
Status buildScenePrimitives(const RenderScene& scene, HandKinematics* kinematics,
                            std::vector<RenderPrimitive>* out);

/// The primitive of the object alone (Precondition: shape is not kNone, sizes valid).
RenderPrimitive objectPrimitive(const ObjectShapeSpec& object, const RigidPose& cam_from_object);

}  // namespace hotrack::internal
