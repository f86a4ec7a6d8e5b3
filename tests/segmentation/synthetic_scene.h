// A small synthetic RGB-D scene for the input-stage tests and benchmarks, built pixel by pixel
// (no renderer): a skin-coloured hand (palm ellipse and a finger) holding a coloured ball, over a
// far background, with the true object mask.
#pragma once

#include <hotrack/camera.h>
#include <hotrack/frame.h>
#include <hotrack/segmentation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace hotrack_test {

struct SyntheticScene {
  int width = 0;
  int height = 0;
  hotrack::CameraIntrinsics camera;
  std::vector<std::uint16_t> depth;       ///< mm (scale 1), 0 = no reading
  std::vector<std::uint8_t> color;        ///< BGR, registered to depth
  std::vector<std::uint8_t> object_mask;  ///< 1 where the ball is seen (in front of the hand)

  hotrack::RgbdFrameView view() const {
    hotrack::RgbdFrameView v;
    v.depth.data = depth.data();
    v.depth.width = width;
    v.depth.height = height;
    v.color.data = color.data();
    v.color.width = width;
    v.color.height = height;
    return v;
  }
  int objectPixels() const {
    return static_cast<int>(std::count(object_mask.begin(), object_mask.end(), 1));
  }
};

/// BGR of the ball: saturated blue (H ≈ 110 in OpenCV units) or red (H ≈ 0–2, across the wrap).
enum class BallColor { kBlue, kRed };

/// A width × height scene (any size; the shapes scale with it): camera f = 0.9·width, centred;
/// background wall at 1800 mm (beyond the default far cut) in grey-green; palm ellipse at
/// ~450 mm; the ball (radius 0.14·width px) in front of the palm at ~400 mm; a finger crossing
/// the ball at ~380 mm, so the ball's mask has a finger-shaped bite.
inline SyntheticScene makeScene(int width, int height, BallColor ball = BallColor::kBlue) {
  SyntheticScene s;
  s.width = width;
  s.height = height;
  s.camera.width = width;
  s.camera.height = height;
  s.camera.fx = s.camera.fy = 0.9 * width;
  s.camera.cx = 0.5 * width - 0.5;
  s.camera.cy = 0.5 * height - 0.5;
  const std::size_t n = std::size_t(width) * height;
  s.depth.assign(n, 1800);
  s.color.assign(n * 3, 0);
  s.object_mask.assign(n, 0);
  const double w = width;
  const double pcx = 0.45 * w, pcy = 0.55 * height, pa = 0.28 * w, pb = 0.3 * height;
  const double bcx = 0.55 * w, bcy = 0.45 * height, br = 0.14 * w;
  const double fx0 = 0.3 * w, fy0 = 0.2 * height, fx1 = 0.75 * w, fy1 = 0.6 * height;
  const double finger_half = 0.035 * w;
  const std::uint8_t ball_bgr[2][3] = {{200, 70, 30}, {30, 25, 210}};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * width + x;
      std::uint8_t* c = &s.color[i * 3];
      // Background: dull grey-green, little saturation.
      c[0] = 90, c[1] = 110, c[2] = 100;
      const double dx = (x - pcx) / pa, dy = (y - pcy) / pb;
      if (dx * dx + dy * dy <= 1.0) {  // palm, slightly tilted
        s.depth[i] = static_cast<std::uint16_t>(450 + 0.1 * (x - pcx));
        c[0] = 120, c[1] = 150, c[2] = 215;  // skin
      }
      const double bx = x - bcx, by = y - bcy;
      if (bx * bx + by * by <= br * br) {  // the ball's front surface
        const double r = std::sqrt(br * br - bx * bx - by * by) / br;
        s.depth[i] = static_cast<std::uint16_t>(400 - 25 * r);
        // Shaded by the angle to the camera so V varies over the ball like on a real one.
        const double shade = 0.6 + 0.4 * r;
        const std::uint8_t* b = ball_bgr[ball == BallColor::kRed ? 1 : 0];
        for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(b[k] * shade);
        s.object_mask[i] = 1;
      }
      // The finger: a thick segment from (fx0, fy0) to (fx1, fy1), in front of the ball.
      const double ux = fx1 - fx0, uy = fy1 - fy0, len2 = ux * ux + uy * uy;
      const double t = std::clamp(((x - fx0) * ux + (y - fy0) * uy) / len2, 0.0, 1.0);
      const double ex = x - (fx0 + t * ux), ey = y - (fy0 + t * uy);
      if (ex * ex + ey * ey <= finger_half * finger_half) {
        s.depth[i] = 375;
        c[0] = 115, c[1] = 145, c[2] = 210;
        s.object_mask[i] = 0;
      }
    }
  }
  return s;
}

/// Sensor-like noise: Gaussian colour noise of `color_sigma` per channel, a fraction
/// `speckle` of pixels set to random colours, and a fraction `holes` of depth readings dropped.
inline void addNoise(SyntheticScene* s, double color_sigma, double speckle, double holes,
                     unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, color_sigma);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t i = 0; i < s->depth.size(); ++i) {
    std::uint8_t* c = &s->color[i * 3];
    const bool spot = unit(rng) < speckle;
    for (int k = 0; k < 3; ++k) {
      const double v = spot ? byte(rng) : c[k] + noise(rng);
      c[k] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
    if (unit(rng) < holes) s->depth[i] = 0;
  }
}

/// Intersection over union of a 0/255 mask and a 0/1 truth mask.
inline double iou(const std::uint8_t* mask, const std::vector<std::uint8_t>& truth) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const bool a = mask[i] != 0, b = truth[i] != 0;
    both += a && b;
    either += a || b;
  }
  return either == 0 ? 1.0 : double(both) / double(either);
}

}  // namespace hotrack_test
