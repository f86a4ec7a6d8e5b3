// The six scripted benchmark sequences (§8): their hands, objects, grasps and motions.
//
// Every script is designed for a RIGHT hand in the camera frame (x right, y down, z forward,
// mm) and mirrored across the camera's x = 0 plane for the left-hand sequences (Grasp2, Pinch):
// the mirror of a right hand's scene is exactly the left hand's scene with the same joint
// angles (hand_model.h), so every contact survives it.
//
// Motion: key poses eased with a cosine (zero velocity at each key) and slerped; when the hand
// holds the object, the object's pose is the hand's composed with the grasp, so the fingertips
// stay exactly on the faces. Grasps are planned at creation against the script's own
// (perturbed) hand, so that the rendered fingertips touch the box (scripted_grasp.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <string>

#include "hotrack/synth.h"
#include "sim/scripted_geometry.h"
#include "sim/scripted_grasp.h"
#include "sim/scripted_motion.h"
#include "sim/synth_random.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using internal::Angles;
using internal::PoseKey;

constexpr double kPi = 3.14159265358979323846;
constexpr double kScriptFps = 30.0;
constexpr double deg(double d) { return d * kPi / 180.0; }

// The state of a right-handed design at time t (seconds, within the script's duration).
using StateFunction = std::function<void(double t, HandPose* hand, RigidPose* cam_from_object)>;

Eigen::Matrix3d rotationXyz(double rx_deg, double ry_deg, double rz_deg) {
  return (Eigen::AngleAxisd(deg(rz_deg), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(deg(ry_deg), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(deg(rx_deg), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

PoseKey makeKey(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  PoseKey k;
  k.rotation = Eigen::Quaterniond(rotation).normalized();
  k.translation = translation;
  return k;
}

// Keeps consecutive quaternions on the same hemisphere (slerp takes the short way anyway; this
// makes the keys' signs tidy for anyone printing them).
void alignQuaternions(std::vector<PoseKey>* keys) {
  for (std::size_t i = 1; i < keys->size(); ++i)
    if ((*keys)[i].rotation.dot((*keys)[i - 1].rotation) < 0) (*keys)[i].rotation.coeffs() *= -1.0;
}

struct PoseTrack {
  std::vector<double> times;  // seconds
  std::vector<PoseKey> keys;
  void add(double frame, const PoseKey& key) {
    times.push_back(frame / kScriptFps);
    keys.push_back(key);
  }
  RigidPose at(double t) const {
    return internal::toRigid(internal::evaluateTrack(times, keys, t, internal::lerpPose));
  }
};

struct ScalarTrack {
  std::vector<double> times;
  std::vector<double> values;
  void add(double frame, double value) {
    times.push_back(frame / kScriptFps);
    values.push_back(value);
  }
  double at(double t) const {
    return internal::evaluateTrack(times, values, t, internal::lerpScalar);
  }
};

HandPose handPoseFrom(const RigidPose& cam_from_hand, const Angles& angles) {
  HandPose pose;
  pose.rotation = cam_from_hand.rotation;
  pose.translation = cam_from_hand.translation;
  pose.angles = angles;
  return pose;
}

// ---- Objects, colours, grasps ----

ObjectShapeSpec boxShape(double a, double b, double c) {
  ObjectShapeSpec s;
  s.shape = ObjectShape::kBox;
  s.size_mm = Eigen::Vector3d(a, b, c);
  return s;
}

// The two benchmark boxes and the small one of Pinch and Rotate (mm).
const ObjectShapeSpec kBoxA = boxShape(40, 60, 90);
const ObjectShapeSpec kBoxB = boxShape(55, 75, 115);
const ObjectShapeSpec kBoxSmall = boxShape(24, 32, 45);
const ObjectShapeSpec kBoxRotate = boxShape(32, 45, 64);

const std::array<std::uint8_t, 3> kBlue{{200, 60, 30}};     // H ≈ 115
const std::array<std::uint8_t, 3> kGreen{{50, 170, 40}};    // H ≈ 62
const std::array<std::uint8_t, 3> kPurple{{170, 45, 140}};  // H ≈ 146
const std::array<std::uint8_t, 3> kCyan{{200, 170, 30}};    // H ≈ 95

Angles anglesDeg(std::initializer_list<double> values) {
  Angles a{};
  int i = 0;
  for (double v : values) a[i++] = deg(v);
  return a;
}

// Precision grasp of a box across its grip axis: the hooked index, middle and ring against the
// thumb (whose posture inverse kinematics finds), the little finger curled beside the box.
internal::GraspDesign threeFingerDesign() {
  internal::GraspDesign d;
  d.preshape =
      anglesDeg({45, 45, 20, 20, 10, 0, 70, 45, 10, 0, 70, 45, 10, 0, 70, 45, 20, 0, 80, 50});
  d.opposing = {HandFinger::kIndex, HandFinger::kMiddle, HandFinger::kRing};
  d.grip_axis = 0;
  d.finger_line_axis = 1;
  d.contact_depth_mm = 20;
  d.grip_direction = Eigen::Vector3d(-0.2, 1, -0.4);
  return d;
}

// The wider grasp of the bigger box: all four fingers, flatter, against the thumb.
internal::GraspDesign fourFingerDesign() {
  internal::GraspDesign d;
  d.preshape =
      anglesDeg({45, 45, 20, 20, -10, 0, 60, 40, -10, 0, 60, 40, -10, 0, 60, 40, -10, 0, 60, 40});
  d.opposing = {HandFinger::kIndex, HandFinger::kMiddle, HandFinger::kRing, HandFinger::kLittle};
  d.grip_axis = 0;
  d.finger_line_axis = 1;
  d.contact_depth_mm = 22;
  d.grip_direction = Eigen::Vector3d(-0.3, 1, -0.8);
  return d;
}

// Thumb against index only, the other fingers curled out of the way.
internal::GraspDesign pinchDesign() {
  internal::GraspDesign d;
  d.preshape =
      anglesDeg({45, 45, 20, 20, 20, 0, 50, 35, 60, 0, 90, 60, 65, 0, 95, 60, 70, 0, 95, 60});
  d.opposing = {HandFinger::kIndex};
  d.grip_axis = 0;
  d.finger_line_axis = 1;
  d.contact_depth_mm = 10;
  d.grip_direction = Eigen::Vector3d(-0.2, 1, -0.4);
  return d;
}

// Plans the design for this (perturbed) hand; when the hand's proportions defeat it, tries
// nearby variants (grip direction tilted, contacts shallower or deeper) in a fixed order.
Expected<internal::Grasp> planGrasp(const HandModel& right, const internal::GraspDesign& design,
                                    const ObjectShapeSpec& box, const char* sequence) {
  Status first;
  for (double depth_change : {0.0, -4.0, 4.0, -8.0}) {
    for (double tilt : {0.0, 0.1, -0.1, 0.2, -0.2, 0.3}) {
      internal::GraspDesign variant = design;
      variant.contact_depth_mm = std::max(4.0, design.contact_depth_mm + depth_change);
      if (variant.grip_direction.squaredNorm() > 0) variant.grip_direction.z() += tilt;
      auto grasp = internal::planBoxGrasp(right, variant, box.size_mm);
      if (grasp) return grasp;
      if (first.ok()) first = grasp.status();
    }
  }
  return Status(StatusCode::kInternal, std::string(sequence) + ": " + first.message());
}

// Everything a script is; BenchmarkScript::Impl is this.
struct ScriptContent {
  BenchmarkSequence kind = BenchmarkSequence::kRigid;
  HandModel model;  // the true hand, its own side
  ObjectShapeSpec object;
  std::array<std::uint8_t, 3> object_bgr{{200, 60, 30}};
  std::array<std::uint8_t, 3> skin_bgr{{120, 150, 200}};
  std::vector<RenderPlane> planes;  // final (mirrored for a left hand)
  int frames = 300;
  bool mirror = false;
  double forearm_length_mm = 450;
  double forearm_width_mm = 58;
  StateFunction right_state;  // the right-handed design
};

using Impl = ScriptContent;

RenderPlane wall() {
  RenderPlane p;
  p.normal = Eigen::Vector3d(0, 0, -1);
  p.offset_mm = -1150.0;
  p.bgr = {{150, 150, 145}};
  return p;
}

// The hand's size and bones for each sequence: the default hand scaled and perturbed (fixed
// per sequence, independent of the user's seed).
struct HandVariation {
  double scale;
  std::uint64_t seed;
};

HandVariation handVariation(BenchmarkSequence kind) {
  switch (kind) {
    case BenchmarkSequence::kRigid: return {1.03, 11};
    case BenchmarkSequence::kRotate: return {0.96, 12};
    case BenchmarkSequence::kOcclusion: return {1.06, 13};
    case BenchmarkSequence::kGrasp1: return {0.98, 14};
    case BenchmarkSequence::kGrasp2: return {0.94, 15};
    case BenchmarkSequence::kPinch: return {1.08, 16};
  }
  return {1.0, 0};
}

bool isLeft(BenchmarkSequence kind) {
  return kind == BenchmarkSequence::kGrasp2 || kind == BenchmarkSequence::kPinch;
}

struct Key {
  double frame, x, y, z, rx, ry, rz;
};

// A track of poses from keys: rotation (about the camera axes, degrees) applied to `base`.
PoseTrack poseTrack(const Eigen::Matrix3d& base, std::initializer_list<Key> keys) {
  PoseTrack track;
  for (const Key& k : keys)
    track.add(k.frame,
              makeKey(rotationXyz(k.rx, k.ry, k.rz) * base, Eigen::Vector3d(k.x, k.y, k.z)));
  alignQuaternions(&track.keys);
  return track;
}

// ---- Rigid: the hand holds the box and moves it rigidly ----

Status buildRigid(const HandModel& right, Impl* s) {
  s->object = kBoxA;
  s->object_bgr = kBlue;
  s->frames = 400;
  auto grasp = planGrasp(right, threeFingerDesign(), s->object, "Rigid");
  if (!grasp) return grasp.status();
  const internal::Grasp g = *grasp;
  // The box's motion; its base orientation: the hand's fingers up and toward the camera a
  // little, its thumb side facing the camera.
  const Eigen::Matrix3d base =
      internal::handAxes(Eigen::Vector3d(0.15, -1, -0.25), Eigen::Vector3d(-1, 0, -0.35)) *
      g.hand_from_object.rotation;
  const PoseTrack track = poseTrack(base, {{0, 0, 0, 470, 0, 0, 0},
                                           {40, 60, -30, 440, 0, 35, 0},
                                           {80, 80, 30, 520, 25, 35, -20},
                                           {120, 0, 45, 560, -30, 0, 20},
                                           {160, -70, 10, 500, 0, -40, 30},
                                           {200, -50, -40, 430, 30, -20, 0},
                                           {240, 30, -45, 470, -20, 55, 0},
                                           {280, 0, 0, 540, 0, 0, 45},
                                           {320, 40, 20, 480, 20, 20, -30},
                                           {360, -20, 10, 450, -15, -15, 10},
                                           {400, 0, 0, 470, 0, 0, 0}});
  const RigidPose object_from_hand = g.hand_from_object.inverse();
  s->right_state = [track, g, object_from_hand](double t, HandPose* hand, RigidPose* object) {
    *object = track.at(t);
    *hand = handPoseFrom(*object * object_from_hand, g.angles);
  };
  return Status();
}

// ---- Rotate: the box turned in the hand, between the thumb and the index ----

Status buildRotate(const HandModel& right, Impl* s) {
  s->object = kBoxRotate;
  s->object_bgr = kGreen;
  s->frames = 450;
  auto grasp = planGrasp(right, pinchDesign(), s->object, "Rotate");
  if (!grasp) return grasp.status();
  const internal::Grasp g = *grasp;
  // The pivot: the line through the thumb's and the index's contacts.
  const Eigen::Vector3d pivot = g.contacts[0];
  const Eigen::Vector3d axis = (g.contacts[1] - g.contacts[0]).normalized();
  auto turned = [g, pivot, axis](double angle) {
    RigidPose turn;
    turn.rotation = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    turn.translation = pivot - turn.rotation * pivot;
    return turn * g.hand_from_object;
  };
  // How far the box can turn each way before it meets the hand (0.5 mm), scanned by degrees.
  const ObjectShapeSpec object = s->object;
  auto reach = [&](double sign) {
    double last = 0;
    for (int d = 1; d <= 180; ++d) {
      const double a = sign * deg(d);
      if (internal::handObjectDistance(right, g.angles, object, turned(a)) < -0.5) break;
      last = a;
    }
    return last;
  };
  const double lo = 0.85 * reach(-1.0), hi = 0.85 * reach(+1.0);
  ScalarTrack angle;
  const double frames[] = {0, 30, 80, 120, 170, 210, 250, 300, 340, 390, 450};
  const double fractions[] = {0, 0, 1, 1, -1, -1, 0.5, 0.5, -0.6, 0, 0};
  for (int i = 0; i < 11; ++i)
    angle.add(frames[i], fractions[i] >= 0 ? fractions[i] * hi : -fractions[i] * lo);
  // The hand itself moves slowly meanwhile: fingers up, the index side toward the camera.
  const Eigen::Matrix3d base =
      internal::handAxes(Eigen::Vector3d(0.2, -1, -0.2), Eigen::Vector3d(-1, 0.1, -0.5));
  const PoseTrack hand_track = poseTrack(base, {{0, 20, 60, 430, 0, 0, 0},
                                                {90, 40, 50, 460, 10, 20, 0},
                                                {180, 0, 70, 480, -10, -15, 10},
                                                {270, -30, 55, 440, 0, 10, -10},
                                                {360, 10, 65, 420, 10, -10, 5},
                                                {450, 20, 60, 430, 0, 0, 0}});
  s->right_state = [hand_track, angle, turned, g](double t, HandPose* hand, RigidPose* object) {
    const RigidPose cam_from_hand = hand_track.at(t);
    *hand = handPoseFrom(cam_from_hand, g.angles);
    *object = cam_from_hand * turned(angle.at(t));
  };
  return Status();
}

// ---- Occlusion: the hand turns so that the held box passes in front of its fingers ----

Status buildOcclusion(const HandModel& right, Impl* s) {
  s->object = kBoxA;
  s->object_bgr = kBlue;
  s->frames = 400;
  auto grasp = planGrasp(right, threeFingerDesign(), s->object, "Occlusion");
  if (!grasp) return grasp.status();
  const internal::Grasp g = *grasp;
  // The back of the hand faces the camera (the box behind the fingers); turning the forearm
  // 180° brings the palm, and the box in front of the fingers, toward it.
  const Eigen::Matrix3d back =
      internal::handAxes(Eigen::Vector3d(0.1, -1, -0.15), Eigen::Vector3d(0.1, 0, 1));
  auto turned = [&back](double supination_deg, double rx, double rz) -> Eigen::Matrix3d {
    return rotationXyz(rx, 0, rz) * back *
           Eigen::AngleAxisd(deg(supination_deg), Eigen::Vector3d::UnitY()).toRotationMatrix();
  };
  struct SupinationKey {
    double frame, x, y, z, supination, rx, rz;
  };
  const SupinationKey keys[] = {
      {0, 0, 90, 430, 0, 0, 0},         {30, 0, 90, 430, 0, 0, 0},
      {70, 20, 85, 440, 90, 5, -5},     {110, 30, 80, 450, 180, 10, -10},
      {150, -40, 80, 450, 180, 10, 10}, {190, -60, 95, 470, 200, -5, 15},
      {230, 40, 90, 440, 170, 15, -15}, {270, 0, 85, 430, 180, 0, 0},
      {310, -10, 90, 440, 90, 0, 5},    {350, 0, 90, 430, 0, 0, 0},
      {400, 0, 90, 430, 0, 0, 0},
  };
  PoseTrack track;
  for (const SupinationKey& k : keys)
    track.add(k.frame, makeKey(turned(k.supination, k.rx, k.rz), Eigen::Vector3d(k.x, k.y, k.z)));
  alignQuaternions(&track.keys);
  s->right_state = [track, g](double t, HandPose* hand, RigidPose* object) {
    const RigidPose cam_from_hand = track.at(t);
    *hand = handPoseFrom(cam_from_hand, g.angles);
    *object = cam_from_hand * g.hand_from_object;
  };
  return Status();
}

// ---- Grasp1, Grasp2: reach for a box standing on a table, lift it, turn it, put it back ----

struct TableGraspParameters {
  ObjectShapeSpec box;
  internal::GraspDesign design;
  double yaw_deg;               // the box's turn about the vertical
  Eigen::Vector3d table_point;  // the box's footprint centre, camera frame
};

Status buildTableGrasp(const HandModel& right, const TableGraspParameters& p, const char* name,
                       Impl* s) {
  s->object = p.box;
  s->frames = 450;
  auto grasp = planGrasp(right, p.design, s->object, name);
  if (!grasp) return grasp.status();
  const internal::Grasp g = *grasp;
  // Opening: every contacting digit backs off 20 mm from its contact along the grip axis.
  internal::DigitPath path;
  path.closed = g.angles;
  path.open = g.angles;
  {
    const Eigen::Vector3d n = g.grip_axis_hand;
    std::vector<HandFinger> digits{HandFinger::kThumb};
    for (HandFinger f : p.design.opposing) digits.push_back(f);
    for (HandFinger f : digits) {
      const internal::DigitPath d = internal::makeDigitPath(
          right, g.angles, f, f == HandFinger::kThumb ? n : Eigen::Vector3d(-n), 20.0);
      for (int j = 0; j < 4; ++j) path.open[4 * int(f) + j] = d.open[4 * int(f) + j];
    }
  }

  // The table: seen from 30° above; its normal (world up) faces the camera.
  const double tilt = deg(30);
  const Eigen::Vector3d up(0, -std::cos(tilt), -std::sin(tilt));
  RenderPlane table;
  table.normal = up;
  table.offset_mm = up.dot(p.table_point);
  table.bgr = {{110, 120, 125}};
  s->planes.push_back(table);

  // The box upright on the table: its third axis (away from the palm in the grasp) down.
  const int grip = p.design.grip_axis, line = p.design.finger_line_axis, third = 3 - grip - line;
  const Eigen::Vector3d forward =
      (Eigen::Vector3d(0, 0, 1) - up.dot(Eigen::Vector3d(0, 0, 1)) * up).normalized();
  const Eigen::Vector3d side = up.cross(forward);
  const double yaw = deg(p.yaw_deg);
  Eigen::Matrix3d box_rotation;
  box_rotation.col(third) = -up;
  box_rotation.col(grip) = std::cos(yaw) * forward + std::sin(yaw) * side;
  box_rotation.col(line) = box_rotation.col(third).cross(box_rotation.col(grip));
  if (box_rotation.determinant() < 0) box_rotation.col(line) *= -1.0;
  RigidPose cam_from_box;
  cam_from_box.rotation = box_rotation;
  cam_from_box.translation = p.table_point + 0.5 * p.box.size_mm[third] * up;

  const RigidPose grasp_hand = cam_from_box * g.hand_from_object.inverse();
  // A hand pose turned about the box's centre (as held) and moved.
  auto shifted = [&](const Eigen::Vector3d& offset, const Eigen::Matrix3d& turn) {
    const Eigen::Vector3d centre = cam_from_box.translation;
    RigidPose out;
    out.rotation = turn * grasp_hand.rotation;
    out.translation = centre + turn * (grasp_hand.translation - centre) + offset;
    return internal::toKey(out);
  };
  const Eigen::Matrix3d none = Eigen::Matrix3d::Identity();
  auto about_up = [&](double d) -> Eigen::Matrix3d {
    return Eigen::AngleAxisd(deg(d), up).toRotationMatrix();
  };
  auto about_side = [&](double d) -> Eigen::Matrix3d {
    return Eigen::AngleAxisd(deg(d), side).toRotationMatrix();
  };
  const PoseKey away =
      shifted(150 * up - 130 * side - 20 * forward, about_up(-20) * about_side(-10));
  const PoseKey above = shifted(75 * up, none);
  const PoseKey at_box = shifted(Eigen::Vector3d::Zero(), none);
  PoseTrack hand;
  hand.add(0, away);
  hand.add(20, away);
  hand.add(70, above);
  hand.add(100, at_box);
  hand.add(125, at_box);
  hand.add(170, shifted(130 * up, about_up(35) * about_side(20)));
  hand.add(215, shifted(120 * up + 70 * side - 30 * forward, about_up(-30) * about_side(-25)));
  hand.add(265, shifted(150 * up - 60 * side, about_up(10) * about_side(40)));
  hand.add(310, shifted(70 * up, about_up(-10)));
  hand.add(345, at_box);
  hand.add(370, at_box);
  hand.add(400, above);
  hand.add(450, away);
  alignQuaternions(&hand.keys);
  ScalarTrack closing;
  closing.add(0, 0);
  closing.add(100, 0);
  closing.add(125, 1);
  closing.add(345, 1);
  closing.add(370, 0);
  closing.add(450, 0);
  const double attach_from = 125 / kScriptFps, attach_to = 345 / kScriptFps;
  const RigidPose hand_from_object = g.hand_from_object;
  s->right_state = [hand, closing, path, cam_from_box, hand_from_object, attach_from, attach_to](
                       double t, HandPose* out_hand, RigidPose* object) {
    const RigidPose cam_from_hand = hand.at(t);
    *out_hand = handPoseFrom(cam_from_hand, path.at(closing.at(t)));
    *object = t > attach_from && t < attach_to ? cam_from_hand * hand_from_object : cam_from_box;
  };
  return Status();
}

Status buildGrasp1(const HandModel& right, Impl* s) {
  s->object_bgr = kBlue;
  const TableGraspParameters p{kBoxA, threeFingerDesign(), 75.0, Eigen::Vector3d(-30, 45, 560)};
  return buildTableGrasp(right, p, "Grasp1", s);
}

Status buildGrasp2(const HandModel& right, Impl* s) {
  s->object_bgr = kPurple;
  const TableGraspParameters p{kBoxB, fourFingerDesign(), 100.0, Eigen::Vector3d(-20, 55, 590)};
  return buildTableGrasp(right, p, "Grasp2", s);
}

// ---- Pinch: thumb and index pinch a small box and move it about ----

Status buildPinch(const HandModel& right, Impl* s) {
  s->object = kBoxSmall;
  s->object_bgr = kCyan;
  s->frames = 360;
  auto grasp = planGrasp(right, pinchDesign(), s->object, "Pinch");
  if (!grasp) return grasp.status();
  const internal::Grasp g = *grasp;
  const Eigen::Matrix3d base =
      internal::handAxes(Eigen::Vector3d(0.3, -1, -0.3), Eigen::Vector3d(-1, -0.1, -0.3));
  const PoseTrack track = poseTrack(base, {{0, 30, 70, 400, 0, 0, 0},
                                           {40, 60, 40, 380, 10, 30, 0},
                                           {80, 20, 20, 430, -20, 45, 15},
                                           {120, -30, 50, 460, 0, -20, 25},
                                           {160, -50, 80, 420, 25, -35, 0},
                                           {200, 0, 60, 380, -15, 15, -20},
                                           {240, 50, 30, 410, 0, 50, 10},
                                           {280, 10, 50, 450, 20, 0, -15},
                                           {320, -20, 80, 420, -10, -25, 5},
                                           {360, 30, 70, 400, 0, 0, 0}});
  s->right_state = [track, g](double t, HandPose* hand, RigidPose* object) {
    const RigidPose cam_from_hand = track.at(t);
    *hand = handPoseFrom(cam_from_hand, g.angles);
    *object = cam_from_hand * g.hand_from_object;
  };
  return Status();
}

}  // namespace

// ---- Public API ----

struct BenchmarkScript::Impl : ScriptContent {};

std::array<BenchmarkSequence, kNumBenchmarkSequences> allBenchmarkSequences() {
  return {{BenchmarkSequence::kRigid, BenchmarkSequence::kRotate, BenchmarkSequence::kOcclusion,
           BenchmarkSequence::kGrasp1, BenchmarkSequence::kGrasp2, BenchmarkSequence::kPinch}};
}

const char* benchmarkSequenceName(BenchmarkSequence kind) {
  switch (kind) {
    case BenchmarkSequence::kRigid: return "Rigid";
    case BenchmarkSequence::kRotate: return "Rotate";
    case BenchmarkSequence::kOcclusion: return "Occlusion";
    case BenchmarkSequence::kGrasp1: return "Grasp1";
    case BenchmarkSequence::kGrasp2: return "Grasp2";
    case BenchmarkSequence::kPinch: return "Pinch";
  }
  return "unknown";
}

Expected<BenchmarkSequence> parseBenchmarkSequence(const std::string& text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (BenchmarkSequence kind : allBenchmarkSequences()) {
    std::string name = benchmarkSequenceName(kind);
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name == lower) return kind;
  }
  return invalidArgument("unknown benchmark sequence '" + text +
                         "' (expected Rigid, Rotate, Occlusion, Grasp1, Grasp2 or Pinch)");
}

CameraIntrinsics defaultSynthCamera() {
  CameraIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = 224.502;
  c.fy = 230.494;
  c.cx = 160.0;
  c.cy = 120.0;
  return c;
}

Expected<BenchmarkScript> BenchmarkScript::create(BenchmarkSequence kind) {
  return create(kind, handVariation(kind).scale);
}

Expected<BenchmarkScript> BenchmarkScript::create(BenchmarkSequence kind, double hand_scale) {
  if (!(hand_scale >= 0.5 && hand_scale <= 2.0))
    return invalidArgument("hand_scale = " + std::to_string(hand_scale) + ": must be in [0.5, 2]");
  auto impl = std::make_shared<BenchmarkScript::Impl>();
  impl->kind = kind;
  impl->mirror = isLeft(kind);
  HandVariation variation = handVariation(kind);
  variation.scale = hand_scale;
  internal::SynthRng rng(internal::deriveSeed(0x48414E44u, 1, variation.seed));
  HandModelSpec spec =
      internal::perturbedHandSpec(HandSide::kRight, variation.scale, 0.03, 0.05, &rng);
  auto right = HandModel::create(spec);
  if (!right) return right.status();
  spec.side = impl->mirror ? HandSide::kLeft : HandSide::kRight;
  auto own = HandModel::create(spec);
  if (!own) return own.status();
  impl->model = *own;
  impl->forearm_width_mm = 58.0 * variation.scale;
  impl->planes.push_back(wall());
  Status built;
  switch (kind) {
    case BenchmarkSequence::kRigid: built = buildRigid(*right, impl.get()); break;
    case BenchmarkSequence::kRotate: built = buildRotate(*right, impl.get()); break;
    case BenchmarkSequence::kOcclusion: built = buildOcclusion(*right, impl.get()); break;
    case BenchmarkSequence::kGrasp1: built = buildGrasp1(*right, impl.get()); break;
    case BenchmarkSequence::kGrasp2: built = buildGrasp2(*right, impl.get()); break;
    case BenchmarkSequence::kPinch: built = buildPinch(*right, impl.get()); break;
    default: return invalidArgument("unknown benchmark sequence " + std::to_string(int(kind)));
  }
  if (!built.ok() && hand_scale != handVariation(kind).scale) {
    // The script's own hand always grasps (anything else is a bug, kInternal); another size
    // may not, and that is the caller's choice of size.
    return invalidArgument("hand_scale = " + std::to_string(hand_scale) + ": " +
                           built.message() + " (0.88 to 1.08 works for every script)");
  }
  if (!built.ok()) return built;
  if (impl->mirror) {
    for (RenderPlane& plane : impl->planes) plane.normal.x() = -plane.normal.x();
  }
  return BenchmarkScript(std::move(impl));
}

BenchmarkScript::BenchmarkScript(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
BenchmarkScript::BenchmarkScript(const BenchmarkScript&) = default;
BenchmarkScript& BenchmarkScript::operator=(const BenchmarkScript&) = default;
BenchmarkScript::BenchmarkScript(BenchmarkScript&&) noexcept = default;
BenchmarkScript& BenchmarkScript::operator=(BenchmarkScript&&) noexcept = default;
BenchmarkScript::~BenchmarkScript() = default;

BenchmarkSequence BenchmarkScript::kind() const { return impl_->kind; }
int BenchmarkScript::naturalFrameCount() const { return impl_->frames; }
double BenchmarkScript::duration() const { return impl_->frames / kScriptFps; }
const HandModel& BenchmarkScript::handModel() const { return impl_->model; }
const ObjectShapeSpec& BenchmarkScript::object() const { return impl_->object; }
std::array<std::uint8_t, 3> BenchmarkScript::objectBgr() const { return impl_->object_bgr; }
const std::vector<RenderPlane>& BenchmarkScript::planes() const { return impl_->planes; }

Expected<BenchmarkFrameState> BenchmarkScript::stateAt(double t) const {
  if (!std::isfinite(t) || t < 0)
    return invalidArgument("time t = " + std::to_string(t) + " s: must be finite and >= 0");
  const double length = duration();
  const double local = std::fmod(t, length);
  BenchmarkFrameState state;
  impl_->right_state(local, &state.hand_pose, &state.cam_from_object);
  if (impl_->mirror) {
    state.hand_pose = internal::mirrorPose(state.hand_pose);
    state.cam_from_object = internal::mirrorPose(state.cam_from_object);
  }
  return state;
}

Expected<RenderScene> BenchmarkScript::sceneAt(double t) const {
  auto state = stateAt(t);
  if (!state) return state.status();
  RenderScene scene;
  scene.hand_model = &impl_->model;
  scene.hand_pose = state->hand_pose;
  scene.draw_forearm = true;
  scene.forearm_length_mm = impl_->forearm_length_mm;
  scene.forearm_width_mm = impl_->forearm_width_mm;
  scene.skin_bgr = impl_->skin_bgr;
  scene.object = impl_->object;
  scene.cam_from_object = state->cam_from_object;
  scene.object_bgr = impl_->object_bgr;
  scene.planes = impl_->planes;
  return scene;
}

SequenceInfo BenchmarkScript::sequenceInfo(const BenchmarkOptions& options) const {
  SequenceInfo info;
  info.fps = options.fps;
  info.depth_scale_mm = 1.0;
  info.camera = options.camera;
  info.hand_side = impl_->model.side();
  info.hand_scale = impl_->model.scale();
  info.has_hand_scale = true;
  info.object = impl_->object;
  // The object's colour range only with the colour images it is found in.
  info.has_hsv = options.write_color;
  if (info.has_hsv) internal::hsvRangeOfColor(impl_->object_bgr, &info.hsv_low, &info.hsv_high);
  info.frames =
      options.frames > 0 ? options.frames : static_cast<int>(std::lround(duration() * options.fps));
  return info;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
