// Distractors: a person behind the hand, things on a table near it (distractors.h).
#include "sim/distractors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hotrack::internal {

namespace {

constexpr double kPi = 3.14159265358979323846;

RenderClutter solid(ObjectShape shape, const Eigen::Vector3d& size, const RigidPose& pose,
                    const std::array<std::uint8_t, 3>& bgr, PartLabel label) {
  RenderClutter c;
  c.shape.shape = shape;
  c.shape.size_mm = size;
  c.cam_from_shape = pose;
  c.bgr = bgr;
  c.label = label;
  return c;
}

// A rotation whose local z is `axis` (unit), spun by `spin` about it.
Eigen::Matrix3d zAlong(const Eigen::Vector3d& axis, double spin) {
  const Eigen::Matrix3d onto =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return onto * Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Clothes and skin: muted colours, never saturated blue (the default object's hue), so that
// only the deliberate same-coloured jar competes with the object.
std::array<std::uint8_t, 3> muted(SynthRng* rng) {
  const int base = 60 + rng->index(120);
  return {{static_cast<std::uint8_t>(base + rng->index(20)),
           static_cast<std::uint8_t>(base + rng->index(30)),
           static_cast<std::uint8_t>(base + rng->index(50))}};
}

bool clearOf(const std::vector<KeepOut>& keep_out, const Eigen::Vector3d& centre, double radius) {
  for (const KeepOut& k : keep_out)
    if ((k.centre - centre).norm() < k.radius_mm + radius) return false;
  return true;
}

}  // namespace

void appendKeepOut(const RenderScene& scene, const HandKinematics& kinematics,
                   std::vector<KeepOut>* out) {
  for (const IsotropicGaussian& g : kinematics.gaussians)
    out->push_back({g.mean, 2 * g.sigma + 30});
  // The forearm runs from the wrist back along the palm's −y (render_hand.cc).
  const RigidPose& palm = kinematics.cam_from_bone[static_cast<int>(HandBone::kPalm)];
  for (double s = 40; s <= scene.forearm_length_mm; s += 40)
    out->push_back({palm.translation - s * palm.rotation.col(1),
                    0.6 * scene.forearm_width_mm + 30, true});
  if (scene.object.shape != ObjectShape::kNone)
    out->push_back({scene.cam_from_object.translation, 0.5 * scene.object.size_mm.norm() + 30});
}

RenderPlane tablePlane(const Eigen::Vector3d& up, double offset_mm, SynthRng* rng) {
  RenderPlane p;
  p.normal = up;
  p.offset_mm = offset_mm;
  const std::uint8_t grey = static_cast<std::uint8_t>(90 + rng->index(90));
  p.bgr = {{grey, static_cast<std::uint8_t>(grey + 5), static_cast<std::uint8_t>(grey + 10)}};
  return p;
}

void addPerson(const std::vector<KeepOut>& keep_out, bool hand_right_of_person,
               PartLabel other_arm, SynthRng* rng, std::vector<RenderClutter>* out) {
  if (keep_out.empty()) return;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double farthest = -std::numeric_limits<double>::infinity();
  int n = 0;
  for (const KeepOut& k : keep_out) {
    if (k.forearm) continue;
    centre += k.centre;
    farthest = std::max(farthest, k.centre.z() + k.radius_mm);
    ++n;
  }
  if (n == 0) return;
  centre /= double(n);

  const double width = rng->uniform(340, 420), height = rng->uniform(480, 560);
  const double depth = rng->uniform(190, 240);
  const double front = farthest + rng->uniform(150, 400);
  // The hand is held beside the body's middle line, at about shoulder height or lower.
  const double side = hand_right_of_person ? 1.0 : -1.0;
  const double shoulder_y = centre.y() + rng->uniform(-250, 50);
  RigidPose torso;
  torso.rotation = Eigen::AngleAxisd(rng->uniform(-25, 25) * kPi / 180, Eigen::Vector3d::UnitY())
                       .toRotationMatrix();
  torso.translation = Eigen::Vector3d(centre.x() - side * rng->uniform(50, 200),
                                      shoulder_y + 0.5 * height, front + 0.5 * depth);
  const std::array<std::uint8_t, 3> shirt = muted(rng);
  out->push_back(solid(ObjectShape::kBox, {width, height, depth}, torso, shirt,
                       PartLabel::kBackground));

  const std::array<std::uint8_t, 3> skin{{static_cast<std::uint8_t>(100 + rng->index(40)),
                                          static_cast<std::uint8_t>(130 + rng->index(40)),
                                          static_cast<std::uint8_t>(170 + rng->index(50))}};
  const Eigen::Vector3d up = -(torso.rotation * Eigen::Vector3d::UnitY());
  const Eigen::Vector3d top = torso.translation + 0.5 * height * up;
  RigidPose neck;
  neck.rotation = zAlong(up, 0);
  neck.translation = top + 40 * up;
  out->push_back(solid(ObjectShape::kCylinder, {110, 90, 0}, neck, skin, PartLabel::kBackground));
  const double head_r = rng->uniform(85, 105);
  RigidPose head;
  head.translation = top + (70 + head_r) * up + Eigen::Vector3d(rng->uniform(-20, 20), 0, -20);
  out->push_back(solid(ObjectShape::kSphere, {2 * head_r, 0, 0}, head, skin,
                       PartLabel::kBackground));

  // The other arm hangs from the far shoulder, swung forward or back by up to 25°.
  const Eigen::Vector3d across = torso.rotation * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d shoulder = top - side * (0.5 * width + 45) * across - 40 * up;
  const Eigen::Vector3d forward = -(torso.rotation * Eigen::Vector3d::UnitZ());
  const double swing = rng->uniform(-25, 25) * kPi / 180;
  const Eigen::Vector3d down = (-std::cos(swing) * up + std::sin(swing) * forward).normalized();
  const double length = rng->uniform(480, 580);
  RigidPose arm;
  arm.rotation = zAlong(down, 0);
  arm.translation = shoulder + 0.5 * length * down;
  out->push_back(
      solid(ObjectShape::kCylinder, {rng->uniform(75, 95), length, 0}, arm, shirt, other_arm));
}

void addTableObjects(const std::vector<KeepOut>& keep_out, const CameraIntrinsics& camera,
                     const std::array<std::uint8_t, 3>& object_bgr, bool lookalike, SynthRng* rng,
                     std::vector<RenderPlane>* planes, std::vector<RenderClutter>* out) {
  if (keep_out.empty()) return;
  const RenderPlane* table = nullptr;
  for (const RenderPlane& p : *planes)
    if (p.normal.y() < -0.5) table = &p;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int n = 0;
  for (const KeepOut& k : keep_out) {
    if (k.forearm) continue;
    centre += k.centre;
    ++n;
  }
  if (n == 0) return;
  centre /= double(n);
  if (table == nullptr) {
    const double lean = rng->uniform(20, 50) * kPi / 180;
    const Eigen::Vector3d up(0, -std::cos(lean), -std::sin(lean));
    double lowest = std::numeric_limits<double>::infinity();
    for (const KeepOut& k : keep_out)  // the forearm may rest on the table or pass through it
      if (!k.forearm) lowest = std::min(lowest, up.dot(k.centre) - k.radius_mm);
    const double offset = lowest - rng->uniform(0, 80);
    planes->push_back(tablePlane(up, offset, rng));
    table = &planes->back();
  }
  const Eigen::Vector3d up = table->normal;
  // Two directions in the table's plane, and the hand's centre dropped onto it.
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  const Eigen::Vector3d foot = centre - (up.dot(centre) - table->offset_mm) * up;

  const int count = 2 + rng->index(3);
  for (int i = 0; i < count; ++i) {
    for (int attempt = 0; attempt < 30; ++attempt) {
      const int kind = rng->index(3);
      const double a = rng->uniform(40, 160), b = rng->uniform(40, 160), c = rng->uniform(40, 120);
      const double angle = rng->uniform(-kPi, kPi), reach = rng->uniform(100, 300);
      const Eigen::Vector3d base = foot + reach * (std::cos(angle) * e1 + std::sin(angle) * e2);
      RenderClutter thing;
      RigidPose pose;
      if (kind == 0) {  // a box standing on the table: its local y along up
        pose.rotation = zAlong(up, rng->uniform(-kPi, kPi)) *
                        Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
        pose.translation = base + 0.5 * b * up;
        thing = solid(ObjectShape::kBox, {a, b, c}, pose, muted(rng), PartLabel::kBackground);
      } else if (kind == 1) {  // a jar: a cylinder along up
        pose.rotation = zAlong(up, 0);
        pose.translation = base + 0.5 * b * up;
        thing = solid(ObjectShape::kCylinder, {std::min(a, 110.0), b, 0}, pose, muted(rng),
                      PartLabel::kBackground);
      } else {  // a fruit
        const double d = std::min(a, 110.0);
        pose.translation = base + 0.5 * d * up;
        thing = solid(ObjectShape::kSphere, {d, 0, 0}, pose, muted(rng), PartLabel::kBackground);
      }
      const double radius = 0.5 * thing.shape.size_mm.norm();
      if (pose.translation.z() < 150 + radius) continue;
      if (!clearOf(keep_out, pose.translation, radius)) continue;
      const Eigen::Vector2d px = camera.project(pose.translation);
      if (!(px.x() >= 0 && px.y() >= 0 && px.x() < camera.width && px.y() < camera.height))
        continue;
      if (lookalike && i == 0) thing.bgr = object_bgr;
      out->push_back(thing);
      break;
    }
  }
}

}  // namespace hotrack::internal
