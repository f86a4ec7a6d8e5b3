// Grasp planning from the hand's forward kinematics (see the header).
#include "sim/scripted_grasp.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sim/render_hand.h"
#include "sim/scripted_geometry.h"

namespace hotrack::internal {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int firstAngle(HandFinger finger) { return 4 * static_cast<int>(finger); }

HandPose handPose(const Angles& angles) {
  HandPose pose;
  pose.angles = angles;
  return pose;
}

// α such that the tip sphere's centre is DIP + α·(TIP − DIP), and the sphere's radius.
void tipSphereParameters(const HandModel& model, HandFinger finger, double* alpha, double* radius) {
  const int distal = 3 + 3 * static_cast<int>(finger);
  const double length = model.boneLength(static_cast<HandBone>(distal));
  const double width = model.spec().bones[distal].width_mm * model.scale();
  *radius = HandSurfaceShape().fingertip_taper * 0.5 * width;
  *alpha = std::max(length - *radius, 0.0) / std::max(length, 1e-9);
}

}  // namespace

double solveFingertipIk(const HandModel& model, HandFinger finger, const Eigen::Vector3d& target,
                        Angles* angles) {
  double alpha = 0, radius = 0;
  tipSphereParameters(model, finger, &alpha, &radius);
  const int f = static_cast<int>(finger);
  const int first = firstAngle(finger);
  const Angles start = *angles;
  HandKinematics kin;
  double error = kInf;
  // The first iterations stay near the starting posture, the last ones reach the target.
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double preference = iteration < 100 ? 400.0 : 0.0;  // mm² per rad²
    if (!model.evaluate(handPose(*angles), &kin, true).ok()) return kInf;
    const Eigen::Vector3d& dip = kin.keypoints[3 + 4 * f];
    const Eigen::Vector3d& tip = kin.keypoints[4 + 4 * f];
    const Eigen::Vector3d e = target - (dip + alpha * (tip - dip));
    error = e.norm();
    if (iteration >= 100 && error < 1e-3) break;
    Eigen::Matrix<double, 3, 4> jac;
    Eigen::Vector4d offset;
    for (int j = 0; j < 4; ++j) {
      const int dof = kHandNumGlobalDofs + first + j;
      jac.col(j) = (1 - alpha) * kin.keypointJacobian(3 + 4 * f).col(dof) +
                   alpha * kin.keypointJacobian(4 + 4 * f).col(dof);
      offset[j] = (*angles)[first + j] - start[first + j];
    }
    const Eigen::Matrix4d a =
        jac.transpose() * jac + (25.0 + preference) * Eigen::Matrix4d::Identity();
    const Eigen::Vector4d step = a.ldlt().solve(jac.transpose() * e - preference * offset);
    for (int j = 0; j < 4; ++j) {
      const HandAngleLimit& limit = model.limit(first + j);
      (*angles)[first + j] = std::clamp((*angles)[first + j] + std::clamp(step[j], -0.2, 0.2),
                                        limit.lower, limit.upper);
    }
  }
  return error;
}

DigitPath makeDigitPath(const HandModel& model, const Angles& preshape, HandFinger digit,
                        const Eigen::Vector3d& toward, double travel_mm) {
  DigitPath path;
  path.open = preshape;
  path.closed = preshape;
  double alpha = 0, radius = 0;
  tipSphereParameters(model, digit, &alpha, &radius);
  HandPose pose;
  pose.angles = preshape;
  HandKinematics kin;
  if (!model.evaluate(pose, &kin, true).ok()) return path;
  const int f = static_cast<int>(digit);
  const int first = 4 * f;
  Eigen::Matrix<double, 3, 4> jac;
  for (int j = 0; j < 4; ++j) {
    const int dof = kHandNumGlobalDofs + first + j;
    jac.col(j) = (1 - alpha) * kin.keypointJacobian(3 + 4 * f).col(dof) +
                 alpha * kin.keypointJacobian(4 + 4 * f).col(dof);
  }
  // The smallest joint motion (damped least squares) moving the tip sphere by travel·toward.
  const Eigen::Vector3d move = travel_mm * toward.normalized();
  const Eigen::Matrix3d jjt = jac * jac.transpose() + 25.0 * Eigen::Matrix3d::Identity();
  const Eigen::Vector4d step = jac.transpose() * jjt.ldlt().solve(move);
  for (int j = 0; j < 4; ++j) {
    const HandAngleLimit& limit = model.limit(first + j);
    path.open[first + j] = std::clamp(preshape[first + j] - step[j], limit.lower, limit.upper);
    path.closed[first + j] = std::clamp(preshape[first + j] + step[j], limit.lower, limit.upper);
  }
  return path;
}

Angles DigitPath::at(double lambda) const {
  return lerpAngles(open, closed, std::clamp(lambda, 0.0, 1.0));
}

void fingertipSphere(const HandModel& model, const HandKinematics& kin, HandFinger finger,
                     Eigen::Vector3d* centre, double* radius) {
  double alpha = 0;
  tipSphereParameters(model, finger, &alpha, radius);
  const int f = static_cast<int>(finger);
  const Eigen::Vector3d& dip = kin.keypoints[3 + 4 * f];
  const Eigen::Vector3d& tip = kin.keypoints[4 + 4 * f];
  *centre = dip + alpha * (tip - dip);
}

std::array<double, kHandNumFingers> digitObjectDistances(const HandModel& model,
                                                         const Angles& angles,
                                                         const ObjectShapeSpec& object,
                                                         const RigidPose& hand_from_object,
                                                         double* palm_distance) {
  std::array<double, kHandNumFingers> out;
  out.fill(kInf);
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = handPose(angles);
  scene.draw_forearm = false;
  HandKinematics kin;
  std::vector<RenderPrimitive> primitives;
  if (!handSurface(model, scene.hand_pose, scene, &kin, &primitives).ok()) {
    if (palm_distance) *palm_distance = -kInf;
    out.fill(-kInf);
    return out;
  }
  for (int f = 0; f < kHandNumFingers; ++f)
    out[f] = handShapeDistance(primitives, object, hand_from_object,
                               handFingerPart(static_cast<HandFinger>(f)));
  if (palm_distance)
    *palm_distance = handShapeDistance(primitives, object, hand_from_object, PartLabel::kPalm);
  return out;
}

double handObjectDistance(const HandModel& model, const Angles& angles,
                          const ObjectShapeSpec& object, const RigidPose& hand_from_object) {
  double palm = kInf;
  const auto digits = digitObjectDistances(model, angles, object, hand_from_object, &palm);
  return std::min(palm, *std::min_element(digits.begin(), digits.end()));
}

double distalObjectDistance(const HandModel& model, const Angles& angles, HandFinger digit,
                            const ObjectShapeSpec& object, const RigidPose& hand_from_object) {
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = handPose(angles);
  scene.draw_forearm = false;
  HandKinematics kin;
  std::vector<RenderPrimitive> primitives;
  if (!handSurface(model, scene.hand_pose, scene, &kin, &primitives).ok()) return -kInf;
  const std::uint8_t label = static_cast<std::uint8_t>(handFingerPart(digit));
  const Eigen::Vector3d& tip = kin.fingertip(digit);
  const RenderPrimitive* distal = nullptr;
  double nearest = kInf;
  for (const RenderPrimitive& p : primitives) {
    if (p.label != label || p.kind != PrimitiveKind::kRoundCone) continue;
    const double d = std::min((p.a - tip).norm(), (p.b - tip).norm());
    if (d < nearest) {
      nearest = d;
      distal = &p;
    }
  }
  return distal ? primitiveShapeDistance(*distal, object, hand_from_object) : kInf;
}

Eigen::Vector3d digitContactPoint(const HandModel& model, const Angles& angles, HandFinger digit,
                                  const ObjectShapeSpec& object,
                                  const RigidPose& hand_from_object) {
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = handPose(angles);
  scene.draw_forearm = false;
  HandKinematics kin;
  std::vector<RenderPrimitive> primitives;
  if (!handSurface(model, scene.hand_pose, scene, &kin, &primitives).ok())
    return Eigen::Vector3d::Zero();
  const RigidPose object_from_hand = hand_from_object.inverse();
  const std::uint8_t label = static_cast<std::uint8_t>(handFingerPart(digit));
  double best = kInf;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  for (const RenderPrimitive& p : primitives) {
    if (p.label != label || p.kind != PrimitiveKind::kRoundCone) continue;
    // The axis point whose ball reaches deepest (or nearest), by a fine scan.
    for (int k = 0; k <= 200; ++k) {
      const double t = k / 200.0;
      const Eigen::Vector3d c = p.a + t * (p.b - p.a);
      const double r = (1 - t) * p.ra + t * p.rb;
      const Eigen::Vector3d local = object_from_hand * c;
      const double d = shapeSignedDistance(object, local) - r;
      if (d < best) {
        best = d;
        best_point = local;
      }
    }
  }
  // The box-surface point nearest the best axis point (boxes only; others: the axis point).
  if (object.shape == ObjectShape::kBox) {
    const Eigen::Vector3d half = object.size_mm / 2.0;
    Eigen::Vector3d q = best_point.cwiseMax(-half).cwiseMin(half);
    if ((q - best_point).squaredNorm() < 1e-12) {
      // Inside: push out through the nearest face.
      const Eigen::Vector3d gap = half - best_point.cwiseAbs();
      int axis = 0;
      gap.minCoeff(&axis);
      q[axis] = best_point[axis] >= 0 ? half[axis] : -half[axis];
    }
    best_point = q;
  }
  return hand_from_object * best_point;
}

Expected<Grasp> planBoxGrasp(const HandModel& model, const GraspDesign& design,
                             const Eigen::Vector3d& size, double tolerance_mm, Grasp* unchecked) {
  if (design.opposing.empty()) return invalidArgument("grasp design: no opposing finger");
  const int grip = design.grip_axis, line = design.finger_line_axis;
  if (grip < 0 || grip > 2 || line < 0 || line > 2 || grip == line)
    return invalidArgument("grasp design: grip_axis and finger_line_axis must differ, 0 to 2");
  const int third = 3 - grip - line;

  HandKinematics kin;
  HOTRACK_RETURN_IF_ERROR(model.evaluate(handPose(design.preshape), &kin, false));
  Eigen::Vector3d thumb;
  double thumb_r = 0;
  fingertipSphere(model, kin, HandFinger::kThumb, &thumb, &thumb_r);
  std::vector<Eigen::Vector3d> tips;
  std::vector<double> radii;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (HandFinger f : design.opposing) {
    Eigen::Vector3d c;
    double r = 0;
    fingertipSphere(model, kin, f, &c, &r);
    tips.push_back(c);
    radii.push_back(r);
    mean += c;
  }
  mean /= double(tips.size());
  double mean_radius = 0;
  for (double r : radii) mean_radius += r;
  mean_radius /= double(radii.size());

  // The thumb placed by inverse kinematics to oppose the fingers across the box.
  Angles preshape = design.preshape;
  if (design.grip_direction.squaredNorm() > 0) {
    const Eigen::Vector3d u = design.grip_direction.normalized();
    const Eigen::Vector3d target = mean - (size[grip] + thumb_r + mean_radius) * u;
    const double miss = solveFingertipIk(model, HandFinger::kThumb, target, &preshape);
    if (miss > 2.0)
      return invalidArgument("grasp: the thumb cannot oppose the fingers (misses by " +
                             std::to_string(miss) + " mm)");
    HOTRACK_RETURN_IF_ERROR(model.evaluate(handPose(preshape), &kin, false));
    fingertipSphere(model, kin, HandFinger::kThumb, &thumb, &thumb_r);
  }

  // The box frame: grip axis from the thumb to the fingers, the finger line across, the third
  // axis pointing away from the palm (+z of the hand).
  const Eigen::Vector3d n = (mean - thumb).normalized();
  Eigen::Vector3d l = tips.size() >= 2 ? Eigen::Vector3d(tips.front() - tips.back())
                                       : Eigen::Vector3d(Eigen::Vector3d::UnitX());
  l = (l - l.dot(n) * n).normalized();
  Eigen::Vector3d d = n.cross(l);
  if (d.z() < 0) {
    d = -d;
    l = -l;
  }
  Eigen::Matrix3d rotation;
  rotation.col(grip) = n;
  rotation.col(line) = l;
  rotation.col(third) = d;
  if (rotation.determinant() < 0) rotation.col(third) = -d;  // the box is symmetric

  // Faces along n: the thumb's at the thumb sphere's surface, the fingers' a box width on.
  const double thumb_face = thumb.dot(n) + thumb_r;
  double finger_face = 0;
  for (std::size_t i = 0; i < tips.size(); ++i) finger_face += tips[i].dot(n) - radii[i];
  finger_face /= double(tips.size());
  const double centre_n = 0.5 * (thumb_face + finger_face);

  // The contacts' centroid across the faces.
  Eigen::Vector3d centroid = thumb;
  for (const Eigen::Vector3d& c : tips) centroid += c;
  centroid /= double(tips.size() + 1);
  const double centre_l = centroid.dot(l) + design.finger_line_offset_mm;
  const double centre_d = centroid.dot(d) - design.contact_depth_mm + 0.5 * size[third];
  Eigen::Vector3d centre = centre_n * n + centre_l * l + centre_d * d;

  Grasp grasp;
  grasp.angles = preshape;
  // On failure, the grasp as far as it got (for diagnostics).
  auto fail = [&](const std::string& message) {
    if (unchecked) *unchecked = grasp;
    return invalidArgument(message);
  };
  ObjectShapeSpec box;
  box.shape = ObjectShape::kBox;
  box.size_mm = size;
  RigidPose box_pose;
  box_pose.rotation = rotation;
  box_pose.translation = centre;
  grasp.hand_from_object = box_pose;

  // Each contacting digit closes along its path from open to closed (through the preshape)
  // until its surface first touches the box, wherever it touches (usually the pad).
  std::vector<HandFinger> contact_digits{HandFinger::kThumb};
  for (HandFinger f : design.opposing) contact_digits.push_back(f);
  for (HandFinger digit : contact_digits) {
    const int first = firstAngle(digit);
    const Eigen::Vector3d toward = digit == HandFinger::kThumb ? n : Eigen::Vector3d(-n);
    const DigitPath path = makeDigitPath(model, preshape, digit, toward, 20.0);
    const Angles& open = path.open;
    const Angles& closed = path.closed;
    auto angles_at = [&](double lambda) {
      Angles a = grasp.angles;
      for (int j = 0; j < 4; ++j)
        a[first + j] = (1 - lambda) * open[first + j] + lambda * closed[first + j];
      return a;
    };
    auto distance_at = [&](double lambda) {
      return digitObjectDistances(model, angles_at(lambda), box, box_pose,
                                  nullptr)[static_cast<int>(digit)];
    };
    const double open_distance = distance_at(0.0);
    if (open_distance <= 0)
      return fail(std::string("grasp: the ") + handFingerName(digit) +
                  " meets the box already when open (" + std::to_string(open_distance) + " mm)");
    if (distance_at(1.0) > 0)
      return fail(std::string("grasp: the ") + handFingerName(digit) +
                  " never reaches the box when closing");
    double lo = 0, hi = 1;  // distance(lo) > 0 >= distance(hi)
    for (int k = 0; k < 40 && hi - lo > 1e-7; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (distance_at(mid) > 0) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    grasp.angles = angles_at(lo);
  }
  // The contact points.
  std::vector<Eigen::Vector3d> contacts;
  for (HandFinger digit : contact_digits)
    contacts.push_back(digitContactPoint(model, grasp.angles, digit, box, box_pose));
  grasp.contacts = contacts;

  Eigen::Vector3d grip_centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : contacts) grip_centre += c;
  grip_centre /= double(contacts.size());

  // Contacts inside their faces (3 mm from the edges).
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d local = rotation.transpose() * (contacts[i] - centre);
    const double u = local[line], v = local[third];
    if (std::abs(u) > 0.5 * size[line] - 3 || std::abs(v) > 0.5 * size[third] - 3)
      return fail(std::string("grasp: the ") + handFingerName(contact_digits[i]) +
                  "'s contact falls off its face (" + std::to_string(u) + ", " + std::to_string(v) +
                  " mm from the face centre)");
  }

  grasp.grip_axis_hand = n;
  grasp.grip_centre_hand = grip_centre;

  double palm = kInf;
  const auto digits = digitObjectDistances(model, grasp.angles, box, grasp.hand_from_object, &palm);
  double contact_error = std::abs(digits[0]);
  double clearance = palm;
  for (int f = 1; f < kHandNumFingers; ++f) {
    const bool contact = std::find(design.opposing.begin(), design.opposing.end(),
                                   static_cast<HandFinger>(f)) != design.opposing.end();
    if (contact) {
      contact_error = std::max(contact_error, std::abs(digits[f]));
    } else {
      clearance = std::min(clearance, digits[f]);
    }
  }
  grasp.max_contact_error_mm = contact_error;
  grasp.min_clearance_mm = clearance;
  for (int f = 0; f < kHandNumFingers; ++f) {
    if (digits[f] < -tolerance_mm)
      return fail(std::string("grasp: the ") + handFingerName(static_cast<HandFinger>(f)) +
                  " penetrates the box by " + std::to_string(-digits[f]) + " mm");
  }
  if (palm < -tolerance_mm)
    return fail("grasp: the palm penetrates the box by " + std::to_string(-palm) + " mm");
  if (contact_error > 1.0)
    return fail("grasp: a contact is off by " + std::to_string(contact_error) + " mm");
  // Fingertips touch: the first contact of each contacting digit is its distal phalanx.
  for (HandFinger digit : contact_digits) {
    const double tip =
        distalObjectDistance(model, grasp.angles, digit, box, grasp.hand_from_object);
    if (tip > 1.0)
      return fail(std::string("grasp: the ") + handFingerName(digit) +
                  " touches with a proximal phalanx, its tip is " + std::to_string(tip) +
                  " mm away");
  }
  if (unchecked) *unchecked = grasp;
  return grasp;
}

}  // namespace hotrack::internal
