// The default hand: an average adult right hand and the anatomical joint limits, with the
// sources of the numbers. Every value is approximate (rounded population values, not a
// measured hand); a user's hand is better served by a scaled or personalised model file.
#include <Eigen/Geometry>
#include <cmath>

#include "hotrack/hand_model.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double deg(double degrees) { return degrees * kPi / 180.0; }

// Bone sizes (mm, scale 1, right hand). Target: an average adult hand, wrist centre to the
// middle fingertip 185 mm (hand length; between the usual adult male ≈ 190 mm and female
// ≈ 175 mm) and breadth ≈ 82 mm at the MCPs. Segment proportions roughly follow Buchholz,
// Armstrong & Goldstein 1992, "Anthropometric data for describing the kinematics of the human
// hand" (Ergonomics 35(3)), rounded to whole millimetres; widths include soft tissue.
// Middle finger: 84 (wrist to MCP) + 50 + 30 + 21 = 185.
struct BoneDefault {
  double length;
  double width;
};
constexpr BoneDefault kBones[kHandNumBones] = {
    {84, 82},                      // palm: wrist to middle MCP; breadth at the MCPs
    {44, 24}, {33, 21}, {27, 19},  // thumb metacarpal, proximal, distal
    {46, 19}, {27, 17}, {20, 15},  // index proximal, middle, distal
    {50, 20}, {30, 18}, {21, 16},  // middle
    {47, 18}, {29, 16}, {21, 15},  // ring
    {37, 16}, {22, 14}, {19, 13},  // little
};

// Joints on the palm (palm frame, mm): the finger MCPs in a slight arc (index and ring 4 mm,
// little 12 mm short of the middle MCP), spread over the palm breadth; the thumb CMC radial and
// a little volar of the wrist centre.
const Eigen::Vector3d kThumbCmc(20, 24, 6);
const Eigen::Vector3d kMcp[4] = {{23, 80, 0}, {0, 84, 0}, {-20, 80, 0}, {-38, 72, 0}};

// The thumb metacarpal at rest: 45° from +y toward the thumb side in the palm plane (Rz(−45°)),
// turned −60° about its own axis (pronation) so that its flexion axis is tilted toward the palm
// normal and its flexion curls the thumb across the palm (toward −x and +z).
Eigen::Vector3d thumbRestRotation() {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(deg(-45), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(deg(-60), Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

// The nine palm Gaussians (palm frame, mm): a row under the finger bases, one across the middle
// of the palm, one near the wrist; sigma about half the palm's thickness (≈ 22–26 mm).
struct PalmGaussian {
  double x, y, z, sigma;
};
constexpr PalmGaussian kPalmGaussians[9] = {
    {22, 64, 0, 11}, {1, 66, 0, 11},   {-19, 64, 0, 11}, {-35, 58, 0, 10},  // under the MCPs
    {14, 38, 0, 13}, {-8, 40, 0, 13},  {-28, 38, 0, 12},                    // mid palm
    {6, 14, 0, 13},  {-15, 14, 0, 12},                                      // near the wrist
};

}  // namespace

// Joint-angle limits. Sources, all approximate population values:
//  * Fingers (index to little): MCP flexion 0–90°, PIP 0–110°, DIP 0–90°, MCP abduction
//    −15°–15°: the static constraints of Lin, Wu & Huang 2000, "Modeling the constraints of
//    human hand motion" (IEEE HUMO), who take them from Lee & Kunii 1995, "Model-based analysis
//    of hand posture" (IEEE CG&A). We allow 30° of MCP hyperextension (lower −30°), within the
//    0–45° of the normal range-of-motion values of the American Society for Surgery of the Hand
//    (ASSH; as quoted by e-hand.com, "Normal range of motion reference values"), because real
//    hands do it and a hard 0 would fight the data. One limit set for all four fingers; the
//    little finger really abducts more than 15°.
//  * Thumb, from the same ASSH values: MCP 10° hyperextension to 55° flexion, IP 15°
//    hyperextension to 80° flexion, basal (CMC) palmar abduction 0–45° and radial abduction
//    to 60°. This model's thumb rests 45° radially abducted, so CMC flexion (toward the palm's
//    ulnar side) runs from −15° (radial abduction 60°) to +45° (back along the index). Our CMC
//    axes only roughly match the anatomical ones: these two limits are the loosest of all.
std::array<HandAngleLimit, kHandNumAngles> defaultHandAngleLimits() {
  std::array<HandAngleLimit, kHandNumAngles> limits{};
  limits[angleIndex(HandDof::kThumbCmcFlexion)] = {deg(-15), deg(45)};
  limits[angleIndex(HandDof::kThumbCmcAbduction)] = {deg(0), deg(45)};
  limits[angleIndex(HandDof::kThumbMcpFlexion)] = {deg(-10), deg(55)};
  limits[angleIndex(HandDof::kThumbIpFlexion)] = {deg(-15), deg(80)};
  for (int finger = 1; finger < kHandNumFingers; ++finger) {
    const int first = 4 * finger;             // MCP flexion of this finger in angles[]
    limits[first + 0] = {deg(-30), deg(90)};  // MCP flexion
    limits[first + 1] = {deg(-15), deg(15)};  // MCP abduction
    limits[first + 2] = {deg(0), deg(110)};   // PIP flexion
    limits[first + 3] = {deg(0), deg(90)};    // DIP flexion
  }
  return limits;
}

HandModelSpec HandModelSpec::defaults(HandSide side, double scale) {
  HandModelSpec spec;
  spec.side = side;
  spec.scale = scale;
  spec.limits = defaultHandAngleLimits();

  spec.bones.resize(kHandNumBones);
  for (int b = 0; b < kHandNumBones; ++b) {
    HandBoneSpec& bone = spec.bones[b];
    bone.name = handBoneName(static_cast<HandBone>(b));
    bone.length_mm = kBones[b].length;
    bone.width_mm = kBones[b].width;
    if (b == 0) {
      bone.parent = "none";
    } else if ((b - 1) % 3 == 0) {  // first bone of a finger: on the palm
      bone.parent = "palm";
      const int finger = (b - 1) / 3;
      bone.origin_mm = finger == 0 ? kThumbCmc : kMcp[finger - 1];
      if (finger == 0) bone.rest_rotation = thumbRestRotation();
    } else {
      bone.parent = handBoneName(static_cast<HandBone>(b - 1));
    }
  }

  // 30 Gaussians (§5: N_h = 30): 9 on the palm, 5 on the thumb (2 metacarpal, 2 proximal, 1
  // distal), 4 on each other finger (2 proximal, 1 middle, 1 distal). Phalanx Gaussians lie on
  // the bone axis with sigma = width / 2, the distance to the surface (§5); the distal one sits
  // one sigma short of the fingertip, so its one-sigma sphere ends at the tip.
  for (const PalmGaussian& g : kPalmGaussians) {
    spec.gaussians.push_back(
        {"palm", Eigen::Vector3d(g.x, g.y, g.z), g.sigma, PartLabel::kPalm, false});
  }
  for (int finger = 0; finger < kHandNumFingers; ++finger) {
    const PartLabel part = handFingerPart(static_cast<HandFinger>(finger));
    for (int k = 0; k < 3; ++k) {
      const int b = 1 + 3 * finger + k;
      const std::string name = handBoneName(static_cast<HandBone>(b));
      const double length = kBones[b].length;
      const double sigma = kBones[b].width / 2;
      auto add = [&](double y, bool tip) {
        spec.gaussians.push_back({name, Eigen::Vector3d(0, y, 0), sigma, part, tip});
      };
      const bool two_here = k == 0 || (finger == 0 && k == 1);
      if (k == 2) {
        add(length - sigma, true);
      } else if (two_here) {
        add(length / 4, false);
        add(3 * length / 4, false);
      } else {
        add(length / 2, false);
      }
    }
  }
  return spec;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
