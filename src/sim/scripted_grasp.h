// Grasps for the scripted sequences, computed from the hand's own forward kinematics so that
// the rendered fingertips touch the object's faces: a hand-designed preshape (joint angles)
// places the box between the thumb and the opposing fingers (its faces through their tip
// spheres), then each contacting digit closes along a flexion path until its rendered surface
// first touches the box (as a grasp planner's "close until contact").
// Everything in the hand's local frame (the palm bone's frame) of a RIGHT hand; a left-hand
// sequence mirrors the result. Private to src/sim.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "hotrack/hand_model.h"
#include "hotrack/pose.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"
#include "sim/scripted_motion.h"

namespace hotrack::internal {

/// The rendered fingertip sphere of a digit (centre, radius) in the frame of `kinematics`:
/// the renderer's distal round cone ends in a sphere that touches the tip keypoint.
void fingertipSphere(const HandModel& model, const HandKinematics& kinematics, HandFinger finger,
                     Eigen::Vector3d* centre, double* radius);

/// Moves the angles of one digit (the other 16 untouched) so that its rendered fingertip
/// sphere's centre reaches `target` (hand frame), staying near the starting posture and within
/// the joint limits (damped least squares projected onto the limits). Returns the remaining
/// distance in mm.
double solveFingertipIk(const HandModel& model, HandFinger finger, const Eigen::Vector3d& target,
                        Angles* angles);

/// A digit's closing path: joint angles from `open` (lambda 0) to `closed` (lambda 1), the
/// other digits as in the preshape.
struct DigitPath {
  Angles open{};
  Angles closed{};
  Angles at(double lambda) const;
};

/// The path through `preshape` along which the digit's fingertip moves `toward` (hand frame):
/// the least joint motion (damped least squares on the tip's Jacobian) that moves the tip by
/// travel_mm, taken back (open) and forth (closed), clamped to the joint limits.
DigitPath makeDigitPath(const HandModel& model, const Angles& preshape, HandFinger digit,
                        const Eigen::Vector3d& toward, double travel_mm);

/// A grasp of a box between the thumb and some fingers, designed by hand.
struct GraspDesign {
  Angles preshape{};  ///< joint angles of the grasp before the contacts are refined (rad)
  /// The fingers on the face opposite the thumb (the others keep their preshape).
  std::vector<HandFinger> opposing;
  /// Which box axis (0 x, 1 y, 2 z) joins the thumb's face to the fingers' face, and which one
  /// runs along the line of the fingertips; the third completes a right-handed frame.
  int grip_axis = 0;
  int finger_line_axis = 1;
  /// How far (mm) the contacts lie from the box's face nearest the palm, along the third axis;
  /// the rest of the box extends away from the palm.
  double contact_depth_mm = 18.0;
  /// Shift of the box along the finger line, mm (0: centred on the contacts).
  double finger_line_offset_mm = 0.0;
  /// Nonzero: the thumb's preshape is replaced by inverse kinematics putting its tip across
  /// the box from the opposing fingers along this direction (hand frame, thumb → fingers).
  Eigen::Vector3d grip_direction = Eigen::Vector3d::Zero();
};

/// A planned grasp: the joint angles and where the box sits in the hand.
struct Grasp {
  Angles angles{};
  RigidPose hand_from_object;
  Eigen::Vector3d grip_axis_hand = Eigen::Vector3d::UnitX();   ///< unit, thumb face → fingers
  Eigen::Vector3d grip_centre_hand = Eigen::Vector3d::Zero();  ///< midpoint of the contacts
  double max_contact_error_mm = 0;  ///< worst |fingertip distance to its face|
  double min_clearance_mm = 0;      ///< hand (without the contacts) to box, >= 0 when clear
  /// Where each contacting digit touches (thumb first, then `opposing`), hand frame.
  std::vector<Eigen::Vector3d> contacts;
};

/// Plans the grasp of a box of `size_mm` for `model` (a RIGHT hand). Error when a digit does
/// not touch the box with its distal phalanx along its closing path (or touches it already
/// open), when a contact falls off its face, or when the hand would intersect the box by more
/// than `tolerance_mm`. `unchecked` (optional) receives the grasp
/// before the intersection and contact checks (for diagnostics).
Expected<Grasp> planBoxGrasp(const HandModel& model, const GraspDesign& design,
                             const Eigen::Vector3d& size_mm, double tolerance_mm = 0.5,
                             Grasp* unchecked = nullptr);

/// The hand–object signed distance (mm, negative: penetration) of a hand with `angles` holding
/// the object at `hand_from_object` (hand frame, no forearm).
double handObjectDistance(const HandModel& model, const Angles& angles,
                          const ObjectShapeSpec& object, const RigidPose& hand_from_object);

/// Each digit's signed distance to the object (thumb … little), as above.
std::array<double, kHandNumFingers> digitObjectDistances(const HandModel& model,
                                                         const Angles& angles,
                                                         const ObjectShapeSpec& object,
                                                         const RigidPose& hand_from_object,
                                                         double* palm_distance);

/// The signed distance of a digit's distal phalanx (its round cone ending at the tip) to the
/// object.
double distalObjectDistance(const HandModel& model, const Angles& angles, HandFinger digit,
                            const ObjectShapeSpec& object, const RigidPose& hand_from_object);

/// Where a digit touches (or comes closest to) the object: the object-surface point nearest
/// to the digit's closest primitive, hand frame. Used as the pivot of in-hand rotations.
Eigen::Vector3d digitContactPoint(const HandModel& model, const Angles& angles, HandFinger digit,
                                  const ObjectShapeSpec& object, const RigidPose& hand_from_object);

}  // namespace hotrack::internal
