// Builds the hand's surface from the bone frames of the forward kinematics. Every size comes
// from the model (bone widths and lengths, scaled, mirrored for a left hand), so a perturbed
// HandModelSpec renders a hand that differs from the tracker's default model.
#include "sim/render_hand.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hotrack::internal {

namespace {

double boneWidth(const HandModel& model, int bone) {
  return model.spec().bones[bone].width_mm * model.scale();
}

void push(RenderPrimitive p, PartLabel label, const std::array<std::uint8_t, 3>& bgr,
          std::vector<RenderPrimitive>* out) {
  p.label = static_cast<std::uint8_t>(label);
  p.albedo = {{float(bgr[0]), float(bgr[1]), float(bgr[2])}};
  out->push_back(p);
}

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain, counter-clockwise. The palm's corners are convex for the default
// hand; the hull keeps the slab valid for any perturbed one.
int convexHull(std::array<Eigen::Vector2d, kMaxSlabCorners> points, int n,
               std::array<Eigen::Vector2d, kMaxSlabCorners>* hull) {
  std::sort(points.begin(), points.begin() + n,
            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
              return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
            });
  std::array<Eigen::Vector2d, 2 * kMaxSlabCorners> h;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], points[i]) <= 0) --k;
    h[k++] = points[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross2(h[k - 2], h[k - 1], points[i]) <= 0) --k;
    h[k++] = points[i];
  }
  const int count = std::max(0, k - 1);  // the last point repeats the first
  for (int i = 0; i < count; ++i) (*hull)[i] = h[i];
  return count;
}

// The palm: the polygon through the knuckle line and the wrist, in the palm plane, swept by a
// sphere of the palm's half thickness: a slab for its two faces, a capsule along each edge.
void appendPalm(const HandModel& model, const HandKinematics& kin, const RenderScene& scene,
                const HandSurfaceShape& shape, std::vector<RenderPrimitive>* out) {
  const RigidPose& palm = kin.cam_from_bone[static_cast<int>(HandBone::kPalm)];
  const Eigen::Vector3d x_axis = palm.rotation.col(0);
  const Eigen::Vector3d y_axis = palm.rotation.col(1);
  auto local = [&](HandKeypoint k) -> Eigen::Vector2d {
    const Eigen::Vector3d q =
        palm.rotation.transpose() * (kin.keypoints[static_cast<int>(k)] - palm.translation);
    return {q.x(), q.y()};
  };
  const double breadth = boneWidth(model, static_cast<int>(HandBone::kPalm));
  const double r = shape.palm_half_thickness_per_breadth * breadth;
  const Eigen::Vector2d index = local(HandKeypoint::kIndexMcp);
  const Eigen::Vector2d little = local(HandKeypoint::kLittleMcp);
  // +1 when the thumb side is +x (a right hand), −1 for a left hand (mirrored).
  const double radial = index.x() >= little.x() ? 1.0 : -1.0;
  const double index_half = 0.5 * boneWidth(model, static_cast<int>(HandBone::kIndexProximal));
  const double little_half = 0.5 * boneWidth(model, static_cast<int>(HandBone::kLittleProximal));
  const double wrist_half =
      std::max(0.5 * shape.wrist_breadth_per_palm_breadth * breadth - r, 0.05 * breadth);
  // The outline (corners + r) runs along the outer sides of the index and little fingers.
  std::array<Eigen::Vector2d, kMaxSlabCorners> corners;
  int n = 0;
  corners[n++] = index + Eigen::Vector2d(radial * (index_half - r), 0);
  corners[n++] = local(HandKeypoint::kMiddleMcp);
  corners[n++] = local(HandKeypoint::kRingMcp);
  corners[n++] = little - Eigen::Vector2d(radial * (little_half - r), 0);
  corners[n++] = Eigen::Vector2d(-radial * wrist_half, 0);
  corners[n++] = Eigen::Vector2d(radial * wrist_half, 0);
  corners[n++] = local(HandKeypoint::kThumbCmc);  // the thenar eminence
  std::array<Eigen::Vector2d, kMaxSlabCorners> hull;
  const int m = convexHull(corners, n, &hull);
  if (m < 3) return;  // a degenerate palm (cannot happen for a valid model)
  push(makeSlab(palm.translation, x_axis, y_axis, r, hull.data(), m), PartLabel::kPalm,
       scene.skin_bgr, out);
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector2d& c0 = hull[k];
    const Eigen::Vector2d& c1 = hull[(k + 1) % m];
    const Eigen::Vector3d a = palm.translation + c0.x() * x_axis + c0.y() * y_axis;
    const Eigen::Vector3d b = palm.translation + c1.x() * x_axis + c1.y() * y_axis;
    push(makeRoundCone(a, r, b, r), PartLabel::kPalm, scene.skin_bgr, out);
  }
}

// Three round cones per finger, joint to joint, each end as wide as the bone there; the
// fingertip sphere ends exactly at the tip keypoint, so the keypoint lies on the surface.
void appendFingers(const HandModel& model, const HandKinematics& kin, const RenderScene& scene,
                   const HandSurfaceShape& shape, std::vector<RenderPrimitive>* out) {
  for (int f = 0; f < kHandNumFingers; ++f) {
    const PartLabel label = handFingerPart(static_cast<HandFinger>(f));
    for (int k = 0; k < 3; ++k) {
      const int bone = 1 + 3 * f + k;
      const Eigen::Vector3d& base = kin.keypoints[1 + 4 * f + k];
      Eigen::Vector3d end = kin.keypoints[2 + 4 * f + k];
      const double r_base = 0.5 * boneWidth(model, bone);
      double r_end;
      if (k < 2) {
        r_end = 0.5 * boneWidth(model, bone + 1);
      } else {
        r_end = shape.fingertip_taper * r_base;
        const Eigen::Vector3d along = end - base;
        const double length = along.norm();
        // Pull the tip sphere's centre in by its radius (but not past the joint).
        end = base + along * (std::max(length - r_end, 0.0) / std::max(length, 1e-9));
      }
      push(makeRoundCone(base, r_base, end, r_end), label, scene.skin_bgr, out);
    }
  }
}

}  // namespace

// The forearm: from the wrist back along the hand's −y, flattened along the palm normal.
void appendForearmPrimitive(const HandKinematics& kin, const RenderScene& scene,
                            std::vector<RenderPrimitive>* out, const HandSurfaceShape& shape) {
  if (!scene.draw_forearm || scene.forearm_length_mm <= 0) return;
  const RigidPose& palm = kin.cam_from_bone[static_cast<int>(HandBone::kPalm)];
  const Eigen::Vector3d y_axis = palm.rotation.col(1);
  const Eigen::Vector3d normal = palm.rotation.col(2);
  const double ra = 0.5 * scene.forearm_width_mm;
  const double rb = shape.forearm_widening * ra;
  const double setback = std::min(shape.forearm_setback * ra, scene.forearm_length_mm);
  const Eigen::Vector3d a = palm.translation - setback * y_axis;
  const Eigen::Vector3d b = palm.translation - scene.forearm_length_mm * y_axis;
  // Camera space → the space where the forearm is round: stretch along the palm normal.
  const Eigen::Matrix3d linear =
      Eigen::Matrix3d::Identity() +
      (1.0 / shape.forearm_flattening - 1.0) * normal * normal.transpose();
  push(makeRoundCone(a, ra, b, rb, &linear), PartLabel::kArm, scene.skin_bgr, out);
}

void appendHandPrimitives(const HandModel& model, const HandKinematics& kinematics,
                          const RenderScene& scene, std::vector<RenderPrimitive>* out,
                          const HandSurfaceShape& shape) {
  appendPalm(model, kinematics, scene, shape, out);
  appendFingers(model, kinematics, scene, shape, out);
  appendForearmPrimitive(kinematics, scene, out, shape);
}

}  // namespace hotrack::internal
