// The sensor noise model (render.h documents it). Every decision is taken on a copy of the
// noise-free depth, so that one pixel's noise never changes another's silhouette, normal or
// flying-pixel depth, and the result does not depend on the order pixels are visited in.
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include "hotrack/render.h"
#include "sim/noise_random.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

constexpr double kPi = 3.14159265358979323846;

Status rangeError(const char* field, double value, const char* rule) {
  std::ostringstream out;
  out << "noise." << field << " = " << value << ": " << rule;
  return invalidArgument(out.str());
}

Status checkRange(const char* field, double value, double lo, double hi) {
  if (std::isfinite(value) && value >= lo && value <= hi) return Status();
  std::ostringstream rule;
  rule << "must be in [" << lo << ", " << hi << "]";
  return rangeError(field, value, rule.str().c_str());
}

// Round half up of a value in [0, 2^52): an inlined conversion, not a libm call, and the same
// everywhere.
std::int64_t roundNonNegative(double x) { return static_cast<std::int64_t>(x + 0.5); }

// One pixel's noise-free neighbourhood: depths in mm of the 4 neighbours (left, right, up,
// down), 0 for no reading, −1 outside the image (the border is no silhouette).
struct Neighbours {
  double z[4];
};

Neighbours neighbours(const std::vector<std::uint16_t>& clean, int width, int height, int u, int v,
                      double scale) {
  const std::size_t i = std::size_t(v) * width + u;
  Neighbours n;
  n.z[0] = u > 0 ? clean[i - 1] * scale : -1;
  n.z[1] = u + 1 < width ? clean[i + 1] * scale : -1;
  n.z[2] = v > 0 ? clean[i - width] * scale : -1;
  n.z[3] = v + 1 < height ? clean[i + width] * scale : -1;
  return n;
}

// The largest depth jump to a neighbour (+inf next to a pixel without a reading) and the
// neighbour's depth across the largest finite jump (0: none).
struct Jump {
  double largest = 0;
  double far_mm = 0;
};

Jump largestJump(const Neighbours& n, double z) {
  Jump jump;
  double largest_finite = -1;
  for (const double zn : n.z) {
    if (zn < 0) continue;
    if (zn == 0) {
      jump.largest = std::numeric_limits<double>::infinity();
      continue;
    }
    const double j = std::abs(zn - z);
    if (j > jump.largest) jump.largest = j;
    if (j > largest_finite) {
      largest_finite = j;
      jump.far_mm = zn;
    }
  }
  return jump;
}

// Back-projection for the normals, principal point at the image centre: pixel (u, v) at depth
// z is (ray_x[u]·z, ray_y[v]·z, z).
struct Pinhole {
  std::vector<double> ray_x;
  std::vector<double> ray_y;

  Pinhole(double f, int width, int height) : ray_x(std::size_t(width)), ray_y(std::size_t(height)) {
    for (int u = 0; u < width; ++u) ray_x[u] = (u - 0.5 * (width - 1)) / f;
    for (int v = 0; v < height; ++v) ray_y[v] = (v - 0.5 * (height - 1)) / f;
  }
  Eigen::Vector3d point(int u, int v, double z) const { return {ray_x[u] * z, ray_y[v] * z, z}; }
};

// A tangent along one image axis: the central difference where both neighbours lie on this
// pixel's surface (within jump_mm), else the one-sided difference to the neighbour with the
// smaller depth step. Not a same-surface test alone: on a surface seen nearly edge-on the
// steps between pixels exceed any fixed jump, and that surface must still read as grazing.
// False when neither neighbour has a reading.
bool tangent(const Pinhole& camera, const Eigen::Vector3d& centre, double z, double zm, double zp,
             int du, int dv, int u, int v, double jump_mm, Eigen::Vector3d* t) {
  const bool has_m = zm > 0;
  const bool has_p = zp > 0;
  if (!has_m && !has_p) return false;
  const double step_m = has_m ? std::abs(zm - z) : std::numeric_limits<double>::infinity();
  const double step_p = has_p ? std::abs(zp - z) : std::numeric_limits<double>::infinity();
  const bool use_m = step_m <= jump_mm || step_m <= step_p;
  const bool use_p = step_p <= jump_mm || step_p < step_m;
  const Eigen::Vector3d m = use_m ? camera.point(u - du, v - dv, zm) : centre;
  const Eigen::Vector3d p = use_p ? camera.point(u + du, v + dv, zp) : centre;
  *t = p - m;
  return true;
}

// Whether the surface at (u, v) is seen at more than the grazing angle: the angle between the
// ray and the normal of the back-projected neighbourhood. A pixel without any neighbour with
// a reading along some axis has no normal and is kept.
bool grazing(const Pinhole& camera, const Neighbours& n, int u, int v, double z, double jump_mm,
             double min_cosine_squared) {
  const Eigen::Vector3d centre = camera.point(u, v, z);
  Eigen::Vector3d tu, tv;
  if (!tangent(camera, centre, z, n.z[0], n.z[1], 1, 0, u, v, jump_mm, &tu)) return false;
  if (!tangent(camera, centre, z, n.z[2], n.z[3], 0, 1, u, v, jump_mm, &tv)) return false;
  const Eigen::Vector3d normal = tu.cross(tv);
  const double along = normal.dot(centre);
  // cos² θ = (n·p)² / (|n|²|p|²), compared without a square root.
  return along * along < min_cosine_squared * normal.squaredNorm() * centre.squaredNorm();
}

std::uint16_t toUnits(double z_mm, double scale, bool quantise, internal::PortableRandom* rng) {
  if (!(z_mm > 0)) return 0;
  const double units = quantise ? double(roundNonNegative(double(roundNonNegative(z_mm)) / scale))
                                : std::floor(z_mm / scale + rng->uniform());
  if (!(units >= 1 && units <= 65535)) return 0;  // out of the sensor's range: no reading
  return static_cast<std::uint16_t>(units);
}

void noiseColour(const SensorNoiseOptions& options, std::uint64_t seed, RgbdFrame* frame) {
  std::uint8_t* color = frame->colorData();
  if (color == nullptr || options.color_sigma <= 0) return;
  // Its own stream, so that the depth's noise does not depend on whether colour is present.
  internal::PortableRandom rng(internal::splitMix64(seed));
  const std::size_t n = std::size_t(frame->width()) * std::size_t(frame->height()) * 3;
  for (std::size_t i = 0; i < n; ++i) {
    const double value = color[i] + options.color_sigma * rng.roughNormal();
    color[i] = value <= 0     ? 0
               : value >= 255 ? 255
                              : static_cast<std::uint8_t>(roundNonNegative(value));
  }
}

}  // namespace

Status SensorNoiseOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(checkRange("depth_sigma_at_1m_mm", depth_sigma_at_1m_mm, 0, 50));
  if (!std::isfinite(silhouette_jump_mm) || silhouette_jump_mm <= 0)
    return rangeError("silhouette_jump_mm", silhouette_jump_mm, "must be > 0");
  HOTRACK_RETURN_IF_ERROR(checkRange("silhouette_dropout", silhouette_dropout, 0, 1));
  HOTRACK_RETURN_IF_ERROR(checkRange("grazing_angle_deg", grazing_angle_deg, 0, 90));
  if (!std::isfinite(focal_length_px) || focal_length_px < 0)
    return rangeError("focal_length_px", focal_length_px, "must be > 0, or 0 for 0.7 × width");
  HOTRACK_RETURN_IF_ERROR(checkRange("random_dropout", random_dropout, 0, 1));
  HOTRACK_RETURN_IF_ERROR(checkRange("flying_pixel_probability", flying_pixel_probability, 0, 1));
  HOTRACK_RETURN_IF_ERROR(checkRange("color_sigma", color_sigma, 0, 50));
  return Status();
}

Status applySensorNoise(const SensorNoiseOptions& options, std::uint64_t seed, RgbdFrame* frame) {
  if (frame == nullptr) return invalidArgument("applySensorNoise: frame is null");
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (!options.enabled) return Status();
  const double scale = frame->depth_scale_mm;
  if (!std::isfinite(scale) || scale <= 0)
    return invalidArgument("applySensorNoise: frame depth_scale_mm = " + std::to_string(scale) +
                           ": must be > 0");
  const int width = frame->width();
  const int height = frame->height();
  std::uint16_t* depth = frame->depthData();
  const std::vector<std::uint16_t> clean(depth, depth + std::size_t(width) * height);

  const bool test_grazing = options.grazing_angle_deg < 90;
  const Pinhole camera(options.focal_length_px > 0 ? options.focal_length_px : 0.7 * width,
                       test_grazing ? width : 0, test_grazing ? height : 0);
  const double min_cosine = std::cos(options.grazing_angle_deg * kPi / 180);
  const double jump_mm = options.silhouette_jump_mm;
  internal::PortableRandom rng(seed);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = std::size_t(v) * width + u;
      if (clean[i] == 0) continue;
      double z = clean[i] * scale;
      if (options.random_dropout > 0 && rng.uniform() < options.random_dropout) {
        depth[i] = 0;
        continue;
      }
      const Neighbours n = neighbours(clean, width, height, u, v, scale);
      if (test_grazing && grazing(camera, n, u, v, z, jump_mm, min_cosine * min_cosine)) {
        depth[i] = 0;
        continue;
      }
      const Jump jump = largestJump(n, z);
      if (jump.largest > jump_mm) {
        if (rng.uniform() < options.silhouette_dropout) {
          depth[i] = 0;
          continue;
        }
        if (options.flying_pixel_probability > 0 && jump.far_mm > 0 &&
            std::abs(jump.far_mm - z) > jump_mm &&
            rng.uniform() < options.flying_pixel_probability) {
          z += rng.uniform() * (jump.far_mm - z);
        }
      }
      const double sigma = options.depth_sigma_at_1m_mm * (z / 1000) * (z / 1000);
      if (sigma > 0) z += sigma * rng.normal();
      depth[i] = toUnits(z, scale, options.quantise_to_mm, &rng);
    }
  }
  noiseColour(options, seed, frame);
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
