// Geometry shared by the scripted sequences and the training generator (see the header).
#include "sim/scripted_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/render_hand.h"

namespace hotrack::internal {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Signed distance of a 2D or 3D "rounded box" query: q = |p| − half extents.
template <int N>
double boxDistance(const Eigen::Matrix<double, N, 1>& q) {
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace

double shapeSignedDistance(const ObjectShapeSpec& shape, const Eigen::Vector3d& p) {
  switch (shape.shape) {
    case ObjectShape::kBox: return boxDistance<3>(p.cwiseAbs() - shape.size_mm / 2.0);
    case ObjectShape::kCylinder: {
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - shape.size_mm[0] / 2.0,
                              std::abs(p.z()) - shape.size_mm[1] / 2.0);
      return boxDistance<2>(q);
    }
    case ObjectShape::kSphere: return p.norm() - shape.size_mm[0] / 2.0;
    case ObjectShape::kNone: break;
  }
  return kInf;
}

namespace {

constexpr double kGolden = 0.6180339887498949;

// The minimum of a convex function on [lo, hi] by golden-section search, to `tolerance`.
template <typename F>
double goldenMinimum(F f, double lo, double hi, double tolerance) {
  if (!(hi > lo)) return f(lo);
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > tolerance) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({f1, f2, f(lo), f(hi)});
}

// A round cone's ends in camera coordinates (a flattened one is unflattened).
void coneEnds(const RenderPrimitive& p, Eigen::Vector3d* a, Eigen::Vector3d* b) {
  if (!p.has_linear) {
    *a = p.a;
    *b = p.b;
    return;
  }
  const Eigen::Matrix3d inverse = p.rotation.inverse();
  *a = inverse * p.a;
  *b = inverse * p.b;
}

}  // namespace

double primitiveShapeDistance(const RenderPrimitive& p, const ObjectShapeSpec& shape,
                              const RigidPose& cam_from_object) {
  if (shape.shape == ObjectShape::kNone) return kInf;
  const RigidPose object_from_cam = cam_from_object.inverse();
  auto sd = [&](const Eigen::Vector3d& x_cam) {
    return shapeSignedDistance(shape, object_from_cam * x_cam);
  };
  constexpr double kTolerance = 0.01;  // mm
  switch (p.kind) {
    case PrimitiveKind::kSphere: return sd(p.a) - p.ra;
    case PrimitiveKind::kRoundCone: {
      // The convex hull of two balls is the union of the balls with linearly interpolated
      // centre and radius; sd(c(t)) − r(t) is convex in t.
      Eigen::Vector3d a, b;
      coneEnds(p, &a, &b);
      const double length = std::max((b - a).norm(), 1e-9);
      return goldenMinimum(
          [&](double t) { return sd(a + t * (b - a)) - ((1 - t) * p.ra + t * p.rb); }, 0.0, 1.0,
          kTolerance / length);
    }
    case PrimitiveKind::kSlab: {
      // The faces: the polygon swept ±ra along its normal (the edge capsules are primitives of
      // their own). min over the polygon of sd − ra, by nested searches over x then y.
      if (p.num_edges < 3) return kInf;
      const Eigen::Vector3d x_axis = p.rotation.col(0), y_axis = p.rotation.col(1);
      double x_lo = kInf, x_hi = -kInf;
      for (int k = 0; k < p.num_edges; ++k) {
        x_lo = std::min(x_lo, p.corners[k].x());
        x_hi = std::max(x_hi, p.corners[k].x());
      }
      auto along_y = [&](double x) {
        double y_lo = -kInf, y_hi = kInf;
        for (int k = 0; k < p.num_edges; ++k) {
          const Eigen::Vector3d& e = p.edges[k];  // e.x·x + e.y·y <= e.z
          if (std::abs(e.y()) < 1e-12) continue;
          const double bound = (e.z() - e.x() * x) / e.y();
          if (e.y() > 0) {
            y_hi = std::min(y_hi, bound);
          } else {
            y_lo = std::max(y_lo, bound);
          }
        }
        if (!(y_hi >= y_lo)) {
          const double mid = 0.5 * (y_lo + y_hi);
          y_lo = y_hi = std::isfinite(mid) ? mid : 0.0;
        }
        return goldenMinimum([&](double y) { return sd(p.a + x * x_axis + y * y_axis); }, y_lo,
                             y_hi, kTolerance);
      };
      return goldenMinimum(along_y, x_lo, x_hi, kTolerance) - p.ra;
    }
    default: break;
  }
  return kInf;
}

Status handSurface(const HandModel& model, const HandPose& pose, const RenderScene& scene,
                   HandKinematics* kinematics, std::vector<RenderPrimitive>* primitives) {
  HOTRACK_RETURN_IF_ERROR(model.evaluate(pose, kinematics, false));
  primitives->clear();
  appendHandPrimitives(model, *kinematics, scene, primitives);
  return Status();
}

double handShapeDistance(const std::vector<RenderPrimitive>& primitives,
                         const ObjectShapeSpec& shape, const RigidPose& cam_from_object,
                         PartLabel label) {
  double best = kInf;
  for (const RenderPrimitive& p : primitives) {
    if (label != PartLabel::kBackground && p.label != static_cast<std::uint8_t>(label)) continue;
    best = std::min(best, primitiveShapeDistance(p, shape, cam_from_object));
  }
  return best;
}

double distanceToRenderedSurface(const CameraIntrinsics& camera, const std::uint16_t* depth,
                                 const Eigen::Vector3d& p) {
  if (!(p.z() > 0)) return kInf;
  const Eigen::Vector2d uv = camera.project(p);
  const int u0 = static_cast<int>(std::lround(uv.x()));
  const int v0 = static_cast<int>(std::lround(uv.y()));
  double best = kInf;
  for (int v = v0 - 1; v <= v0 + 1; ++v) {
    for (int u = u0 - 1; u <= u0 + 1; ++u) {
      if (u < 0 || v < 0 || u >= camera.width || v >= camera.height) continue;
      const std::uint16_t d = depth[std::size_t(v) * camera.width + u];
      if (d == 0) continue;
      best = std::min(best, (camera.backProject(u, v, d) - p).norm());
    }
  }
  return best;
}

bool pointVisible(const CameraIntrinsics& camera, const std::uint16_t* depth,
                  const Eigen::Vector3d& p, double tolerance_mm) {
  if (!(p.z() > 0)) return false;
  const Eigen::Vector2d uv = camera.project(p);
  if (!camera.contains(uv.x(), uv.y())) return false;
  const int u = static_cast<int>(std::lround(uv.x()));
  const int v = static_cast<int>(std::lround(uv.y()));
  const std::uint16_t d = depth[std::size_t(v) * camera.width + u];
  if (d != 0 && double(d) < p.z() - tolerance_mm) return false;  // something in front of it
  return distanceToRenderedSurface(camera, depth, p) <= tolerance_mm;
}

HandModelSpec perturbedHandSpec(HandSide side, double scale, double length_sigma,
                                double width_sigma, SynthRng* rng) {
  HandModelSpec spec = HandModelSpec::defaults(side, scale);
  auto factor = [&](double sigma) {
    const double n = std::clamp(rng->normal(), -2.0, 2.0);
    return 1.0 + sigma * n;
  };
  std::array<double, kHandNumBones> length_factor{}, width_factor{};
  for (int b = 0; b < kHandNumBones; ++b) {
    length_factor[b] = factor(length_sigma);
    width_factor[b] = factor(width_sigma);
  }
  const double palm_breadth = width_factor[0];
  for (int b = 0; b < kHandNumBones; ++b) {
    HandBoneSpec& bone = spec.bones[b];
    bone.length_mm *= length_factor[b];
    bone.width_mm *= width_factor[b];
    if (bone.parent == "palm") {
      bone.origin_mm.x() *= palm_breadth;
      bone.origin_mm.y() *= length_factor[0];
    }
  }
  for (HandGaussianSpec& g : spec.gaussians) {
    int b = 0;
    for (int i = 0; i < kHandNumBones; ++i)
      if (spec.bones[i].name == g.bone) b = i;
    if (b == 0) {
      g.offset_mm.x() *= palm_breadth;
      g.offset_mm.y() *= length_factor[0];
      g.sigma_mm *= palm_breadth;
    } else if (g.fingertip) {
      // Keep the tip Gaussian's sphere ending at the fingertip.
      g.sigma_mm *= width_factor[b];
      g.offset_mm.y() = spec.bones[b].length_mm - g.sigma_mm;
    } else {
      g.offset_mm.y() *= length_factor[b];
      g.sigma_mm *= width_factor[b];
    }
  }
  return spec;
}

std::array<int, 3> bgrToHsv(const std::array<std::uint8_t, 3>& bgr) {
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  const double max = std::max({b, g, r}), min = std::min({b, g, r});
  const double delta = max - min;
  double h = 0;
  if (delta > 0) {
    if (max == r) {
      h = 60.0 * (g - b) / delta;
    } else if (max == g) {
      h = 120.0 + 60.0 * (b - r) / delta;
    } else {
      h = 240.0 + 60.0 * (r - g) / delta;
    }
  }
  if (h < 0) h += 360.0;
  const double s = max > 0 ? 255.0 * delta / max : 0.0;
  return {static_cast<int>(std::lround(h / 2.0)) % 180, static_cast<int>(std::lround(s)),
          static_cast<int>(std::lround(max))};
}

void hsvRangeOfColor(const std::array<std::uint8_t, 3>& bgr, std::array<int, 3>* low,
                     std::array<int, 3>* high) {
  const std::array<int, 3> hsv = bgrToHsv(bgr);
  // Hue ranges do not wrap in OpenCV's inRange: keep the range inside 0–179.
  (*low)[0] = std::max(0, hsv[0] - 10);
  (*high)[0] = std::min(179, hsv[0] + 10);
  (*low)[1] = std::clamp(static_cast<int>(std::lround(0.6 * hsv[1])), 0, 255);
  (*high)[1] = 255;
  (*low)[2] = 40;
  (*high)[2] = 255;
}

Eigen::Matrix3d handAxes(const Eigen::Vector3d& fingers, const Eigen::Vector3d& palm_normal) {
  const Eigen::Vector3d y = fingers.normalized();
  const Eigen::Vector3d z = (palm_normal - palm_normal.dot(y) * y).normalized();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

RigidPose mirrorPose(const RigidPose& pose) {
  const Eigen::Matrix3d m = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  RigidPose out;
  out.rotation = m * pose.rotation * m;
  out.translation = m * pose.translation;
  return out;
}

HandPose mirrorPose(const HandPose& pose) {
  const Eigen::Matrix3d m = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  HandPose out = pose;
  out.rotation = m * pose.rotation * m;
  out.translation = m * pose.translation;
  return out;
}

}  // namespace hotrack::internal
