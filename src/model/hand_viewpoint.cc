// The viewpoint classes of the forests (§3): which side of the hand faces the camera.
#include <cmath>

#include "hotrack/hand_model.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

const char* handViewpointName(HandViewpoint viewpoint) {
  switch (viewpoint) {
    case HandViewpoint::kFront: return "front";
    case HandViewpoint::kBack: return "back";
    case HandViewpoint::kThumbSide: return "thumb";
    case HandViewpoint::kLittleSide: return "little";
  }
  return "unknown";
}

HandViewpoint viewpointOf(const Eigen::Matrix3d& cam_from_hand,
                          const Eigen::Vector3d& palm_centre_mm, HandSide side) {
  // The direction to the camera in the hand's frame, seen from the palm's centre.
  const Eigen::Vector3d to_camera = cam_from_hand.transpose() * (-palm_centre_mm);
  const double thumb_sign = side == HandSide::kRight ? 1.0 : -1.0;
  const double z = to_camera.z(), x = thumb_sign * to_camera.x();
  if (std::abs(z) >= std::abs(x)) return z >= 0 ? HandViewpoint::kFront : HandViewpoint::kBack;
  return x >= 0 ? HandViewpoint::kThumbSide : HandViewpoint::kLittleSide;
}

HandViewpoint classifyHandViewpoint(const HandModel& model, const HandPose& pose) {
  const Eigen::Vector3d palm_local(0, 0.5 * model.boneLength(HandBone::kPalm), 0);
  return viewpointOf(pose.rotation, pose.rotation * palm_local + pose.translation,
                     model.side());
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
