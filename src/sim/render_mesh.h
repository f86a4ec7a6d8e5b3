// A z-buffer triangle rasteriser for the skinned mesh hand, writing into the same buffers as
// the renderer's ray casts (depth z along the optical axis, shade, owner) so that the nearest
// surface wins whichever drew it. Private to src/sim.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "hotrack/camera.h"

namespace hotrack::internal {

/// The renderer's per-pixel buffers (width × height, row-major), updated where a triangle is
/// nearer than z: z, shade = |cos| between the interpolated normal and the ray, owner.
struct DepthTarget {
  double* z = nullptr;
  float* shade = nullptr;
  int* owner = nullptr;
};

/// Draws triangles (vertices in the camera frame, mm; unit vertex normals) at the pixel centres
/// inside each one's projection, depth and normals interpolated perspective-correctly; a pixel
/// drawn by triangle t gets owner = owner_base + labels[t]. Triangles reaching within 1 mm of
/// the camera plane are skipped. No allocation.
void rasteriseTriangles(const CameraIntrinsics& camera,
                        const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<Eigen::Vector3d>& normals,
                        const std::vector<std::array<int, 3>>& triangles,
                        const std::vector<std::uint8_t>& labels, int owner_base,
                        const DepthTarget& target);

}  // namespace hotrack::internal
