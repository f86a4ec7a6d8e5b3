#include "hotrack/scene.h"

#include <cmath>
#include <sstream>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

const char* handSideName(HandSide side) { return side == HandSide::kLeft ? "left" : "right"; }

Expected<HandSide> parseHandSide(const std::string& text) {
  if (text == "left") return HandSide::kLeft;
  if (text == "right") return HandSide::kRight;
  return invalidArgument("hand side '" + text + "' is neither 'left' nor 'right'");
}

const char* partLabelName(PartLabel label) {
  switch (label) {
    case PartLabel::kBackground: return "background";
    case PartLabel::kArm: return "arm";
    case PartLabel::kPalm: return "palm";
    case PartLabel::kThumb: return "thumb";
    case PartLabel::kIndex: return "index";
    case PartLabel::kMiddle: return "middle";
    case PartLabel::kRing: return "ring";
    case PartLabel::kLittle: return "little";
    case PartLabel::kObject: return "object";
  }
  return "unknown";
}

const char* objectShapeName(ObjectShape shape) {
  switch (shape) {
    case ObjectShape::kNone: return "none";
    case ObjectShape::kBox: return "box";
    case ObjectShape::kCylinder: return "cylinder";
    case ObjectShape::kSphere: return "sphere";
  }
  return "none";
}

Expected<ObjectShape> parseObjectShape(const std::string& text) {
  if (text == "box") return ObjectShape::kBox;
  if (text == "cylinder") return ObjectShape::kCylinder;
  if (text == "sphere") return ObjectShape::kSphere;
  if (text == "none") return ObjectShape::kNone;
  return invalidArgument("object shape '" + text + "' is not one of box, cylinder, sphere, none");
}

int ObjectShapeSpec::sizeCount() const {
  switch (shape) {
    case ObjectShape::kBox: return 3;
    case ObjectShape::kCylinder: return 2;
    case ObjectShape::kSphere: return 1;
    case ObjectShape::kNone: return 0;
  }
  return 0;
}

Status ObjectShapeSpec::validate() const {
  for (int i = 0; i < sizeCount(); ++i) {
    if (!std::isfinite(size_mm[i]) || size_mm[i] <= 0 || size_mm[i] > kMaxObjectSizeMm) {
      std::ostringstream value;  // not std::to_string: 1e300 would print 301 digits
      value << size_mm[i];
      return invalidArgument("object.size_mm[" + std::to_string(i) + "] = " + value.str() +
                             " for a " + objectShapeName(shape) +
                             ": must be a positive length in mm, at most 1e6");
    }
  }
  return Status();
}

std::array<std::optional<Eigen::Vector3d>, 3> objectCornersLocal(const ObjectShapeSpec& spec) {
  std::array<std::optional<Eigen::Vector3d>, 3> corners;
  const Eigen::Vector3d h = spec.size_mm / 2.0;
  switch (spec.shape) {
    case ObjectShape::kBox:
      corners[0] = Eigen::Vector3d(-h.x(), -h.y(), -h.z());
      corners[1] = Eigen::Vector3d(+h.x(), -h.y(), -h.z());
      corners[2] = Eigen::Vector3d(-h.x(), +h.y(), -h.z());
      break;
    case ObjectShape::kCylinder:  // size_mm = (diameter, height)
      corners[0] = Eigen::Vector3d(0, 0, -h.y());
      corners[2] = Eigen::Vector3d(0, 0, +h.y());
      break;
    case ObjectShape::kSphere:
      corners[0] = Eigen::Vector3d::Zero();
      break;
    case ObjectShape::kNone:
      break;
  }
  return corners;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
