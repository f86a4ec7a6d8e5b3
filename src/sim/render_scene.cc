// RenderScene::validate and the scene's primitives.
#include "sim/render_scene.h"

#include <cmath>
#include <sstream>
#include <string>

#include "hotrack/mesh_hand.h"
#include "sim/render_hand.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

std::string fieldMessage(const std::string& field, double value, const char* rule) {
  std::ostringstream out;
  out << "scene." << field << " = " << value << ": " << rule;
  return out.str();
}

// Non-finite values and non-rotations would silently draw garbage (or nothing).
Status checkRotation(const std::string& field, const Eigen::Matrix3d& r) {
  if (!r.allFinite()) return invalidArgument("scene." + field + " is not finite");
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-6 || r.determinant() <= 0)
    return invalidArgument("scene." + field + " is not a rotation matrix (max |RᵀR − I| = " +
                           std::to_string(off) + ")");
  return Status();
}

Status checkFinite(const std::string& field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) return invalidArgument("scene." + field + " is not finite");
  return Status();
}

}  // namespace

Status RenderScene::validate() const {
  if (hand_model != nullptr) {
    HOTRACK_RETURN_IF_ERROR(checkFinite("hand_pose.translation", hand_pose.translation));
    HOTRACK_RETURN_IF_ERROR(checkRotation("hand_pose.rotation", hand_pose.rotation));
    for (int i = 0; i < kHandNumAngles; ++i) {
      if (!std::isfinite(hand_pose.angles[i]))
        return invalidArgument("scene.hand_pose.angles[" + std::to_string(i) + "] (" +
                               handDofName(kHandNumGlobalDofs + i) + ") is not finite");
    }
  }
  if (hand_mesh != nullptr) {
    if (hand_model == nullptr)
      return invalidArgument("scene.hand_mesh is set without a scene.hand_model to pose it");
    if (hand_mesh->side() != hand_model->side())
      return invalidArgument(std::string("scene.hand_mesh is a ") +
                             handSideName(hand_mesh->side()) + " hand, scene.hand_model a " +
                             handSideName(hand_model->side()) + " one");
  }
  if (!std::isfinite(forearm_length_mm) || forearm_length_mm < 0 || forearm_length_mm > 600)
    return invalidArgument(
        fieldMessage("forearm_length_mm", forearm_length_mm, "must be in [0, 600]"));
  if (!std::isfinite(forearm_width_mm) || forearm_width_mm < 10 || forearm_width_mm > 150)
    return invalidArgument(
        fieldMessage("forearm_width_mm", forearm_width_mm, "must be in [10, 150]"));
  if (object.shape != ObjectShape::kNone) {
    // Its message names "object.size_mm[i]": prefixed, it names the scene's field.
    const Status shape_status = object.validate();
    if (!shape_status.ok()) return Status(shape_status.code(), "scene." + shape_status.message());
    HOTRACK_RETURN_IF_ERROR(
        checkFinite("cam_from_object.translation", cam_from_object.translation));
    HOTRACK_RETURN_IF_ERROR(checkRotation("cam_from_object.rotation", cam_from_object.rotation));
  }
  for (std::size_t i = 0; i < clutter.size(); ++i) {
    const std::string name = "clutter[" + std::to_string(i) + "]";
    const RenderClutter& c = clutter[i];
    if (c.shape.shape == ObjectShape::kNone)
      return invalidArgument("scene." + name + ".shape: must be a box, cylinder or sphere");
    const Status shape_status = c.shape.validate();
    if (!shape_status.ok())
      return Status(shape_status.code(), "scene." + name + "." + shape_status.message());
    HOTRACK_RETURN_IF_ERROR(checkFinite(name + ".cam_from_shape.translation",
                                        c.cam_from_shape.translation));
    HOTRACK_RETURN_IF_ERROR(checkRotation(name + ".cam_from_shape.rotation",
                                          c.cam_from_shape.rotation));
    if (c.label != PartLabel::kBackground && c.label != PartLabel::kArm)
      return invalidArgument("scene." + name + ".label = " + partLabelName(c.label) +
                             ": must be background or arm");
  }
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const std::string name = "planes[" + std::to_string(i) + "]";
    const RenderPlane& plane = planes[i];
    HOTRACK_RETURN_IF_ERROR(checkFinite(name + ".normal", plane.normal));
    if (std::abs(plane.normal.norm() - 1) > 1e-6)
      return invalidArgument(
          fieldMessage(name + ".normal", plane.normal.norm(), "(its length) must be 1"));
    if (!std::isfinite(plane.offset_mm))
      return invalidArgument("scene." + name + ".offset_mm is not finite");
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

namespace hotrack::internal {

namespace {

void setLook(RenderPrimitive* p, PartLabel label, const std::array<std::uint8_t, 3>& bgr) {
  p->label = static_cast<std::uint8_t>(label);
  p->albedo = {{float(bgr[0]), float(bgr[1]), float(bgr[2])}};
}

}  // namespace

RenderPrimitive objectPrimitive(const ObjectShapeSpec& object, const RigidPose& cam_from_object) {
  switch (object.shape) {
    case ObjectShape::kBox: return makeBox(cam_from_object, object.size_mm);
    case ObjectShape::kCylinder:
      return makeCylinder(cam_from_object, object.size_mm.x(), object.size_mm.y());
    case ObjectShape::kSphere:
    case ObjectShape::kNone: break;
  }
  return makeSphere(cam_from_object.translation, 0.5 * object.size_mm.x());
}

Status buildScenePrimitives(const RenderScene& scene, HandKinematics* kinematics,
                            std::vector<RenderPrimitive>* out) {
  if (kinematics == nullptr || out == nullptr)
    return invalidArgument("buildScenePrimitives: kinematics or out is null");
  HOTRACK_RETURN_IF_ERROR(scene.validate());
  out->clear();
  if (scene.hand_model != nullptr) {
    HOTRACK_RETURN_IF_ERROR(scene.hand_model->evaluate(scene.hand_pose, kinematics, false));
    // A mesh hand is rasterised by the renderer; only its forearm is a primitive.
    if (scene.hand_mesh != nullptr) {
      appendForearmPrimitive(*kinematics, scene, out);
    } else {
      appendHandPrimitives(*scene.hand_model, *kinematics, scene, out);
    }
  }
  if (scene.object.shape != ObjectShape::kNone) {
    RenderPrimitive p = objectPrimitive(scene.object, scene.cam_from_object);
    setLook(&p, PartLabel::kObject, scene.object_bgr);
    out->push_back(p);
  }
  for (const RenderClutter& c : scene.clutter) {
    RenderPrimitive p = objectPrimitive(c.shape, c.cam_from_shape);
    setLook(&p, c.label, c.bgr);
    out->push_back(p);
  }
  for (const RenderPlane& plane : scene.planes) {
    RenderPrimitive p = makePlane(plane.normal, plane.offset_mm);
    setLook(&p, PartLabel::kBackground, plane.bgr);
    out->push_back(p);
  }
  return Status();
}

}  // namespace hotrack::internal
