// Frames reduced to the working resolution (working_resolution.h).
#include "tracker/working_resolution.h"

#include <algorithm>
#include <cstring>

namespace hotrack::internal {

int reductionFactor(const CameraIntrinsics& camera, int working_width) {
  if (working_width <= 0 || camera.width <= working_width) return 1;
  return (camera.width + working_width - 1) / working_width;
}

CameraIntrinsics reducedCamera(const CameraIntrinsics& camera, int factor) {
  if (factor <= 1) return camera;
  CameraIntrinsics c = camera;
  c.width = camera.width / factor;
  c.height = camera.height / factor;
  c.fx = camera.fx / factor;
  c.fy = camera.fy / factor;
  c.cx = camera.cx / factor;
  c.cy = camera.cy / factor;
  return c;
}

void reduceFrame(const RgbdFrameView& frame, int factor, RgbdFrame* out) {
  const int w = out->width(), h = out->height();
  std::uint16_t* depth = out->depthData();
  std::uint8_t* color = frame.color.empty() ? nullptr : out->colorData();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      int sx = factor * u, sy = factor * v;
      std::uint16_t d = frame.depth.at(sx, sy);
      for (int by = 0; by < factor && d == 0; ++by) {
        const std::uint16_t* row = frame.depth.row(factor * v + by);
        for (int bx = 0; bx < factor; ++bx) {
          if (row[factor * u + bx] != 0) {
            sx = factor * u + bx, sy = factor * v + by, d = row[sx];
            break;
          }
        }
      }
      const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
      depth[i] = d;
      if (color != nullptr) std::memcpy(color + 3 * i, frame.color.row(sy) + 3 * sx, 3);
    }
  }
  out->depth_scale_mm = frame.depth_scale_mm;
  out->timestamp_s = frame.timestamp_s;
  out->index = frame.index;
}

}  // namespace hotrack::internal
