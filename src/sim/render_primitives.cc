// Ray intersections of the render primitives, for rays t·(x', y', 1) from the camera centre
// (so t is the depth z). The round cone follows Íñigo Quílez's formulation ("Round cone -
// intersection", iquilezles.org), rederived for a direction that is not unit length: its
// lateral surface is the cone tangent to both end spheres, a quadratic in t, valid where the
// hit's axial coordinate lies between the two tangent circles; elsewhere the hit is on an end
// sphere. Everything that depends only on the primitive is computed once in makeRoundCone.
#include "sim/render_primitives.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hotrack::internal {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void setBound(RenderPrimitive* p, const Eigen::Vector3d& centre, double radius) {
  p->bound_centre = centre;
  p->bound_radius = radius;
}

bool accept(double t, double max_z) { return t > 0 && t < max_z; }

bool intersectSphere(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z,
                     RayHit* hit) {
  if (p.m5 <= 0) return false;  // the camera is inside: nothing sensible to draw
  const double m4 = ray.squaredNorm();
  const double b = ray.dot(p.a);
  const double disc = b * b - m4 * p.m5;
  if (disc < 0) return false;
  const double t = (b - std::sqrt(disc)) / m4;
  if (!accept(t, max_z)) return false;
  hit->z = t;
  hit->normal = (t * ray - p.a) / p.ra;
  return true;
}

bool intersectRoundCone(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z,
                        RayHit* hit) {
  const Eigen::Vector3d d = p.has_linear ? Eigen::Vector3d(p.rotation * ray) : ray;
  // With o the ray origin (0 here): oa = o − a, ob = o − b.
  const double m2 = p.ba.dot(d);
  const double m3 = -p.a.dot(d);  // oa·d
  const double m4 = d.squaredNorm();
  const double m6 = -p.b.dot(d);  // ob·d
  const double k2 = p.d2 * m4 - m2 * m2;
  const double k1 = p.d2 * m3 - p.m1 * m2 + m2 * p.rr * p.ra;
  const double h = k1 * k1 - p.k0 * k2;
  if (h < 0 && k2 > 0) return false;  // misses the infinite tangent cone, hence the body
  Eigen::Vector3d local_normal;
  double t = kInf;
  bool lateral = false;
  if (h >= 0 && k2 != 0) {
    const double tl = (-std::sqrt(h) - k1) / k2;  // the entering root, whatever k2's sign
    const double y = p.m1 - p.ra * p.rr + tl * m2;
    if (y > 0 && y < p.d2) {
      // The body is convex: an entry on the lateral surface is THE entry.
      if (!accept(tl, max_z)) return false;
      t = tl;
      local_normal = p.d2 * (t * d - p.a) - p.ba * y;
      lateral = true;
    }
  }
  if (!lateral) {
    // Entry on an end sphere: the nearer of the two spheres' entries in front of the camera.
    const double h1 = m3 * m3 - m4 * (p.m5 - p.ra * p.ra);
    const double h2 = m6 * m6 - m4 * (p.m7 - p.rb * p.rb);
    Eigen::Vector3d centre = p.a;
    double radius = p.ra;
    if (h1 >= 0) {
      const double t1 = (-m3 - std::sqrt(h1)) / m4;
      if (t1 > 0) {
        t = t1;
        centre = p.a;
        radius = p.ra;
      }
    }
    if (h2 >= 0) {
      const double t2 = (-m6 - std::sqrt(h2)) / m4;
      if (t2 > 0 && t2 < t) {
        t = t2;
        centre = p.b;
        radius = p.rb;
      }
    }
    if (!accept(t, max_z)) return false;
    local_normal = (t * d - centre) / radius;
  }
  hit->z = t;
  // The gradient of f(L·p) is Lᵀ·∇f: normals go back through the transpose.
  hit->normal =
      p.has_linear ? Eigen::Vector3d(p.rotation.transpose() * local_normal) : local_normal;
  hit->normal.normalize();
  return true;
}

bool intersectBox(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z, RayHit* hit) {
  const Eigen::Vector3d d = p.rotation.transpose() * ray;
  const Eigen::Vector3d& o = p.local_origin;
  double t_near = -kInf;
  double t_far = kInf;
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (std::abs(o[i]) > p.half[i]) return false;
      continue;
    }
    double t1 = (-p.half[i] - o[i]) / d[i];
    double t2 = (p.half[i] - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      axis = i;
    }
    t_far = std::min(t_far, t2);
  }
  if (axis < 0 || t_near > t_far || !accept(t_near, max_z)) return false;
  hit->z = t_near;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[axis] = d[axis] > 0 ? -1.0 : 1.0;
  hit->normal = p.rotation * n;
  return true;
}

bool intersectCylinder(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z,
                       RayHit* hit) {
  const Eigen::Vector3d d = p.rotation.transpose() * ray;
  const Eigen::Vector3d& o = p.local_origin;
  const double radius = p.half.x();
  const double half_height = p.half.y();
  double t = kInf;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-24) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - radius * radius;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double tl = (-b - std::sqrt(disc)) / a;
      const double z = o.z() + tl * d.z();
      if (tl > 0 && std::abs(z) <= half_height) {
        t = tl;
        n = Eigen::Vector3d(o.x() + tl * d.x(), o.y() + tl * d.y(), 0) / radius;
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (const double cap : {-half_height, half_height}) {
      const double tc = (cap - o.z()) / d.z();
      if (tc <= 0 || tc >= t) continue;
      const double x = o.x() + tc * d.x();
      const double y = o.y() + tc * d.y();
      if (x * x + y * y <= radius * radius) {
        t = tc;
        n = Eigen::Vector3d(0, 0, cap > 0 ? 1.0 : -1.0);
      }
    }
  }
  if (!accept(t, max_z)) return false;
  hit->z = t;
  hit->normal = p.rotation * n;
  return true;
}

bool insidePolygon(const RenderPrimitive& p, double x, double y) {
  for (int k = 0; k < p.num_edges; ++k) {
    const Eigen::Vector3d& e = p.edges[k];
    if (e.x() * x + e.y() * y > e.z()) return false;
  }
  return true;
}

bool intersectSlab(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z,
                   RayHit* hit) {
  const Eigen::Vector3d normal = p.rotation.col(2);
  const double dn = normal.dot(ray);
  const double an = p.local_origin.z();
  // Only the face toward the camera can be the entry: a ray entering through a side wall
  // is inside an edge capsule there, which is nearer.
  double offset;
  double sign;
  if (an - p.ra > 0 && dn > 0) {
    offset = an - p.ra;
    sign = -1;
  } else if (an + p.ra < 0 && dn < 0) {
    offset = an + p.ra;
    sign = 1;
  } else {
    return false;
  }
  const double t = offset / dn;
  if (!accept(t, max_z)) return false;
  const double x = t * p.rotation.col(0).dot(ray) - p.local_origin.x();
  const double y = t * p.rotation.col(1).dot(ray) - p.local_origin.y();
  if (!insidePolygon(p, x, y)) return false;
  hit->z = t;
  hit->normal = sign * normal;
  return true;
}

bool intersectPlane(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z,
                    RayHit* hit) {
  const double dn = p.a.dot(ray);
  if (std::abs(dn) < 1e-15) return false;
  const double t = p.ra / dn;
  if (!accept(t, max_z)) return false;
  hit->z = t;
  hit->normal = dn > 0 ? Eigen::Vector3d(-p.a) : p.a;  // the side the camera sees
  return true;
}

}  // namespace

RenderPrimitive makeSphere(const Eigen::Vector3d& centre, double radius) {
  RenderPrimitive p;
  p.kind = PrimitiveKind::kSphere;
  p.a = centre;
  p.ra = radius;
  p.m5 = centre.squaredNorm() - radius * radius;
  setBound(&p, centre, radius);
  return p;
}

RenderPrimitive makeRoundCone(const Eigen::Vector3d& a, double ra, const Eigen::Vector3d& b,
                              double rb, const Eigen::Matrix3d* linear) {
  RenderPrimitive p;
  p.kind = PrimitiveKind::kRoundCone;
  p.has_linear = linear != nullptr;
  if (linear) p.rotation = *linear;
  p.a = p.has_linear ? Eigen::Vector3d(p.rotation * a) : a;
  p.b = p.has_linear ? Eigen::Vector3d(p.rotation * b) : b;
  p.ra = ra;
  p.rb = rb;
  p.ba = p.b - p.a;
  p.m0 = p.ba.squaredNorm();
  p.rr = ra - rb;
  p.d2 = p.m0 - p.rr * p.rr;
  // One sphere inside the other (or both the same): the hull is the bigger sphere. Drawn as a
  // cone with a tiny axis, which the lateral test then never claims.
  if (p.d2 <= 1e-9 * std::max(1.0, ra * ra + rb * rb)) {
    const bool keep_a = ra >= rb;
    const Eigen::Vector3d c = keep_a ? p.a : p.b;
    const double r = std::max(ra, rb);
    p.a = c;
    p.b = c;
    p.ra = p.rb = r;
    p.ba.setZero();
    p.m0 = 0;
    p.rr = 0;
    p.d2 = 0;
  }
  p.m1 = -p.ba.dot(p.a);
  p.m5 = p.a.squaredNorm();
  p.m7 = p.b.squaredNorm();
  p.k0 = p.d2 * p.m5 - p.m1 * p.m1 + 2 * p.m1 * p.rr * p.ra - p.m0 * p.ra * p.ra;
  // The bound in camera space. A linear map that only shrinks (the flattened forearm) keeps
  // the cone inside the round one through the original end points.
  setBound(&p, 0.5 * (a + b), 0.5 * (a - b).norm() + std::max(ra, rb));
  return p;
}

RenderPrimitive makeBox(const RigidPose& cam_from_box, const Eigen::Vector3d& size) {
  RenderPrimitive p;
  p.kind = PrimitiveKind::kBox;
  p.a = cam_from_box.translation;
  p.rotation = cam_from_box.rotation;
  p.half = 0.5 * size;
  p.local_origin = -(p.rotation.transpose() * p.a);
  setBound(&p, p.a, p.half.norm());
  return p;
}

RenderPrimitive makeCylinder(const RigidPose& cam_from_cylinder, double diameter, double height) {
  RenderPrimitive p;
  p.kind = PrimitiveKind::kCylinder;
  p.a = cam_from_cylinder.translation;
  p.rotation = cam_from_cylinder.rotation;
  p.half = Eigen::Vector3d(0.5 * diameter, 0.5 * height, 0);
  p.local_origin = -(p.rotation.transpose() * p.a);
  setBound(&p, p.a, std::hypot(p.half.x(), p.half.y()));
  return p;
}

RenderPrimitive makeSlab(const Eigen::Vector3d& origin, const Eigen::Vector3d& x_axis,
                         const Eigen::Vector3d& y_axis, double half_thickness,
                         const Eigen::Vector2d* corners, int num_corners) {
  RenderPrimitive p;
  p.kind = PrimitiveKind::kSlab;
  p.a = origin;
  p.ra = half_thickness;
  p.rotation.col(0) = x_axis;
  p.rotation.col(1) = y_axis;
  p.rotation.col(2) = x_axis.cross(y_axis);
  p.local_origin = p.rotation.transpose() * origin;
  num_corners = std::clamp(num_corners, 0, kMaxSlabCorners);
  // Orientation-free: the polygon's signed area says which side of each edge is inside.
  double area = 0;
  for (int k = 0; k < num_corners; ++k) {
    const Eigen::Vector2d& c0 = corners[k];
    const Eigen::Vector2d& c1 = corners[(k + 1) % num_corners];
    area += c0.x() * c1.y() - c1.x() * c0.y();
  }
  const double orientation = area >= 0 ? 1.0 : -1.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int k = 0; k < num_corners; ++k) {
    const Eigen::Vector2d& c0 = corners[k];
    const Eigen::Vector2d& c1 = corners[(k + 1) % num_corners];
    const Eigen::Vector2d edge = c1 - c0;
    // Outward normal of a counter-clockwise edge is (ey, −ex).
    Eigen::Vector2d n(edge.y() * orientation, -edge.x() * orientation);
    n.normalize();
    p.edges[k] = Eigen::Vector3d(n.x(), n.y(), n.dot(c0));
    p.corners[k] = c0;
    centre += origin + c0.x() * x_axis + c0.y() * y_axis;
  }
  p.num_edges = num_corners;
  if (num_corners > 0) centre /= num_corners;
  double radius = 0;
  for (int k = 0; k < num_corners; ++k) {
    const Eigen::Vector3d c = origin + corners[k].x() * x_axis + corners[k].y() * y_axis;
    radius = std::max(radius, (c - centre).norm());
  }
  setBound(&p, centre, radius + half_thickness);
  return p;
}

RenderPrimitive makePlane(const Eigen::Vector3d& unit_normal, double offset) {
  RenderPrimitive p;
  p.kind = PrimitiveKind::kPlane;
  p.a = unit_normal;
  p.ra = offset;
  p.bound_radius = -1;
  return p;
}

bool intersect(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z, RayHit* hit) {
  switch (p.kind) {
    case PrimitiveKind::kSphere: return intersectSphere(p, ray, max_z, hit);
    case PrimitiveKind::kRoundCone: return intersectRoundCone(p, ray, max_z, hit);
    case PrimitiveKind::kBox: return intersectBox(p, ray, max_z, hit);
    case PrimitiveKind::kCylinder: return intersectCylinder(p, ray, max_z, hit);
    case PrimitiveKind::kSlab: return intersectSlab(p, ray, max_z, hit);
    case PrimitiveKind::kPlane: return intersectPlane(p, ray, max_z, hit);
  }
  return false;
}

bool screenBox(const CameraIntrinsics& camera, const Eigen::Vector3d& centre, double radius,
               int* u0, int* u1, int* v0, int* v1) {
  if (centre.z() + radius <= 0) return false;
  double u_min = -kInf, u_max = kInf, v_min = -kInf, v_max = kInf;
  const double z = centre.z();
  const double denom = z * z - radius * radius;
  if (z - radius > 1e-3 && denom > 0) {
    // The slopes k = x/z of the two planes through the camera's y axis tangent to the sphere:
    // k²(z² − r²) − 2k·x·z + (x² − r²) = 0; the same for y.
    auto range = [&](double x, double f, double c, double* lo, double* hi) {
      const double root = radius * std::sqrt(x * x + z * z - radius * radius);
      *lo = c + f * (x * z - root) / denom;
      *hi = c + f * (x * z + root) / denom;
    };
    range(centre.x(), camera.fx, camera.cx, &u_min, &u_max);
    range(centre.y(), camera.fy, camera.cy, &v_min, &v_max);
  }
  // One pixel of margin for rounding; pixel centres are at integers.
  const double lo_u = std::max(u_min - 1, -1.0);
  const double hi_u = std::min(u_max + 1, double(camera.width));
  const double lo_v = std::max(v_min - 1, -1.0);
  const double hi_v = std::min(v_max + 1, double(camera.height));
  *u0 = std::max(0, int(std::ceil(lo_u)));
  *u1 = std::min(camera.width - 1, int(std::floor(hi_u)));
  *v0 = std::max(0, int(std::ceil(lo_v)));
  *v1 = std::min(camera.height - 1, int(std::floor(hi_v)));
  return *u0 <= *u1 && *v0 <= *v1;
}

}  // namespace hotrack::internal
