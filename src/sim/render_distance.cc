// Signed distances to the render primitives: the reference the intersection tests are checked
// against, and a way to measure the rendered geometry (e.g. how deep a fingertip sinks into the
// object).
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/render_primitives.h"

namespace hotrack::internal {

namespace {

// Distance from a point to the segment p–q, in 2D.
double segmentDistance2d(const Eigen::Vector2d& point, const Eigen::Vector2d& p,
                         const Eigen::Vector2d& q) {
  const Eigen::Vector2d pq = q - p;
  const double s = std::clamp((point - p).dot(pq) / pq.squaredNorm(), 0.0, 1.0);
  return (point - p - s * pq).norm();
}

double roundConeDistance(const RenderPrimitive& p, const Eigen::Vector3d& point) {
  const Eigen::Vector3d q = p.has_linear ? Eigen::Vector3d(p.rotation * point) : point;
  // In the meridian half-plane (h along the axis from a, ρ from the axis): the hull of the
  // circles (0, 0; ra) and (L, 0; rb), whose upper tangent has unit normal (rr, √d2) / L.
  if (p.m0 <= 0) return (q - p.a).norm() - p.ra;  // degenerated to a sphere
  const double length = std::sqrt(p.m0);
  const Eigen::Vector3d axis = p.ba / length;
  const Eigen::Vector3d pa = q - p.a;
  const double h = pa.dot(axis);
  const double rho = (pa - h * axis).norm();
  const double nh = p.rr / length;
  const double nrho = std::sqrt(p.d2) / length;
  const double s = h * nrho - rho * nh;  // position along the tangent line
  if (s < 0) return std::hypot(h, rho) - p.ra;
  if (s > length * nrho) return std::hypot(h - length, rho) - p.rb;
  return nh * h + nrho * rho - p.ra;
}

}  // namespace

double signedDistance(const RenderPrimitive& p, const Eigen::Vector3d& point) {
  switch (p.kind) {
    case PrimitiveKind::kSphere: return (point - p.a).norm() - p.ra;
    case PrimitiveKind::kRoundCone: return roundConeDistance(p, point);
    case PrimitiveKind::kBox: {
      const Eigen::Vector3d q = (p.rotation.transpose() * (point - p.a)).cwiseAbs() - p.half;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case PrimitiveKind::kCylinder: {
      const Eigen::Vector3d l = p.rotation.transpose() * (point - p.a);
      const Eigen::Vector2d w(std::hypot(l.x(), l.y()) - p.half.x(), std::abs(l.z()) - p.half.y());
      return std::min(w.maxCoeff(), 0.0) + w.cwiseMax(0.0).norm();
    }
    case PrimitiveKind::kSlab: {
      // The prism: the polygon's 2D signed distance extruded by ±ra.
      const Eigen::Vector3d l = p.rotation.transpose() * point - p.local_origin;
      const Eigen::Vector2d q(l.x(), l.y());
      double edge_distance = std::numeric_limits<double>::infinity();
      double inside_margin = -std::numeric_limits<double>::infinity();
      for (int k = 0; k < p.num_edges; ++k) {
        const Eigen::Vector3d& e = p.edges[k];
        inside_margin = std::max(inside_margin, e.x() * q.x() + e.y() * q.y() - e.z());
        edge_distance = std::min(
            edge_distance, segmentDistance2d(q, p.corners[k], p.corners[(k + 1) % p.num_edges]));
      }
      const double d2d = inside_margin > 0 ? edge_distance : -edge_distance;
      const Eigen::Vector2d w(d2d, std::abs(l.z()) - p.ra);
      return std::min(w.maxCoeff(), 0.0) + w.cwiseMax(0.0).norm();
    }
    case PrimitiveKind::kPlane: return p.a.dot(point) - p.ra;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace hotrack::internal
