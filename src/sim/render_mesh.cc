// Triangle rasterisation by edge functions over each triangle's pixel box. A pixel centre on a
// shared edge is inside both triangles (inclusive test): drawn twice at the same depth rather
// than never, so a closed mesh has no cracks.
#include "sim/render_mesh.h"

#include <algorithm>
#include <cmath>

namespace hotrack::internal {

namespace {
constexpr double kNearZ = 1.0;  // mm
}  // namespace

void rasteriseTriangles(const CameraIntrinsics& camera,
                        const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<Eigen::Vector3d>& normals,
                        const std::vector<std::array<int, 3>>& triangles,
                        const std::vector<std::uint8_t>& labels, int owner_base,
                        const DepthTarget& target) {
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const std::array<int, 3>& tri = triangles[t];
    const Eigen::Vector3d& p0 = vertices[std::size_t(tri[0])];
    const Eigen::Vector3d& p1 = vertices[std::size_t(tri[1])];
    const Eigen::Vector3d& p2 = vertices[std::size_t(tri[2])];
    if (p0.z() < kNearZ || p1.z() < kNearZ || p2.z() < kNearZ) continue;
    // Pixel coordinates: pixel u's centre is at u (the renderer's rays are (u − cx) / fx).
    const double u0 = camera.fx * p0.x() / p0.z() + camera.cx,
                 v0 = camera.fy * p0.y() / p0.z() + camera.cy;
    const double u1 = camera.fx * p1.x() / p1.z() + camera.cx,
                 v1 = camera.fy * p1.y() / p1.z() + camera.cy;
    const double u2 = camera.fx * p2.x() / p2.z() + camera.cx,
                 v2 = camera.fy * p2.y() / p2.z() + camera.cy;
    const double area = (u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0);
    if (std::abs(area) < 1e-12) continue;  // seen edge-on: no pixel centre inside
    const int ua = std::max(0, int(std::ceil(std::min({u0, u1, u2}))));
    const int ub = std::min(camera.width - 1, int(std::floor(std::max({u0, u1, u2}))));
    const int va = std::max(0, int(std::ceil(std::min({v0, v1, v2}))));
    const int vb = std::min(camera.height - 1, int(std::floor(std::max({v0, v1, v2}))));
    if (ua > ub || va > vb) continue;
    const double inv_area = 1.0 / area;
    const double iz0 = 1.0 / p0.z(), iz1 = 1.0 / p1.z(), iz2 = 1.0 / p2.z();
    const Eigen::Vector3d& n0 = normals[std::size_t(tri[0])];
    const Eigen::Vector3d& n1 = normals[std::size_t(tri[1])];
    const Eigen::Vector3d& n2 = normals[std::size_t(tri[2])];
    const int owner = owner_base + labels[t];
    for (int v = va; v <= vb; ++v) {
      const std::size_t row = std::size_t(v) * std::size_t(camera.width);
      for (int u = ua; u <= ub; ++u) {
        // Barycentric weights of the pixel centre (signed areas over the triangle's).
        const double b0 = ((u1 - u) * (v2 - v) - (u2 - u) * (v1 - v)) * inv_area;
        const double b1 = ((u2 - u) * (v0 - v) - (u0 - u) * (v2 - v)) * inv_area;
        const double b2 = 1.0 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        // 1/z is affine in screen space; attributes are, divided by z.
        const double iz = b0 * iz0 + b1 * iz1 + b2 * iz2;
        const double z = 1.0 / iz;
        const std::size_t i = row + std::size_t(u);
        if (!(z < target.z[i])) continue;
        const Eigen::Vector3d n = (b0 * iz0) * n0 + (b1 * iz1) * n1 + (b2 * iz2) * n2;
        const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
        const double length = n.norm() * ray.norm();
        target.z[i] = z;
        target.owner[i] = owner;
        target.shade[i] = length > 0 ? float(std::abs(n.dot(ray)) / length) : 0.0f;
      }
    }
  }
}

}  // namespace hotrack::internal
