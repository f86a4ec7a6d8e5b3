// The occlusion map of the model Gaussians: f_i (§5, "approximated by rendering an occlusion map
// with each Gaussian as a circle (radius equal to its standard deviation)") and f̂_i of the
// occlusion prior (§7, Eq. 11). See hotrack/visibility.h for the rules.
#include "hotrack/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/option_check.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

Status VisibilityOptions::validate() const {
  if (!(resolution_scale > 0 && resolution_scale <= 1))
    return internal::fieldError("visibility.resolution_scale", resolution_scale,
                                "must be in (0, 1]");
  if (prior_occluders != OcclusionPriorOccluders::kObject &&
      prior_occluders != OcclusionPriorOccluders::kAll)
    return internal::fieldError("visibility.prior_occluders", static_cast<int>(prior_occluders),
                                "must be kObject or kAll");
  return Status();
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kMinDepthMm = 1.0;  // nearer centres are at or behind the camera: not drawn

struct Disc {
  double cu = 0, cv = 0, r = 0;  // centre and radius in map pixels
  float z = 0;                   // depth of the whole disc, mm
  bool drawable = false;         // false: f = 0 (behind the camera or projecting to infinity)
};

Disc discOf(const IsotropicGaussian& g, const CameraIntrinsics& cam) {
  Disc d;
  const double z = g.mean.z();
  if (z <= kMinDepthMm) return d;
  d.cu = cam.fx * g.mean.x() / z + cam.cx;
  d.cv = cam.fy * g.mean.y() / z + cam.cy;
  d.r = g.sigma * 0.5 * (cam.fx + cam.fy) / z;
  d.z = static_cast<float>(z);
  d.drawable = std::abs(d.cu) < 1e9 && std::abs(d.cv) < 1e9 && d.r < 1e9;
  return d;
}

// Calls span(v, u0, u1) for each row v of the disc inside the w × h map, with its pixels
// u0..u1 (inclusive) inside the map, and returns the number of pixels of the whole disc, inside
// the map or not (see the header: outside pixels are never visible). A disc holding no pixel
// centre is its nearest pixel.
template <typename Span>
std::int64_t rasterDisc(const Disc& d, int w, int h, Span&& span) {
  const double r2 = d.r * d.r;
  // A disc much larger than the map: its size is π r² to a fraction of a percent, and only the
  // rows crossing the map need drawing.
  const bool huge = d.r > 2.0 * (w + h);
  std::int64_t total = huge ? std::llround(kPi * r2) : 0;
  double v_lo = std::ceil(d.cv - d.r), v_hi = std::floor(d.cv + d.r);
  if (huge) {
    v_lo = std::max(v_lo, 0.0);
    v_hi = std::min(v_hi, double(h - 1));
  }
  for (double vv = v_lo; vv <= v_hi; vv += 1.0) {
    const double dv = vv - d.cv, half2 = r2 - dv * dv;
    if (half2 < 0) continue;
    const double half = std::sqrt(half2);
    const double u_lo = std::ceil(d.cu - half), u_hi = std::floor(d.cu + half);
    if (u_hi < u_lo) continue;
    if (!huge) total += static_cast<std::int64_t>(u_hi - u_lo) + 1;
    if (vv < 0 || vv > h - 1) continue;
    const int u0 = static_cast<int>(std::max(u_lo, 0.0));
    const int u1 = static_cast<int>(std::min(u_hi, double(w - 1)));
    if (u0 <= u1) span(static_cast<int>(vv), u0, u1);
  }
  if (total == 0) {
    total = 1;
    const double u = std::round(d.cu), v = std::round(d.cv);
    if (u >= 0 && u <= w - 1 && v >= 0 && v <= h - 1) {
      const int ui = static_cast<int>(u);
      span(static_cast<int>(v), ui, ui);
    }
  }
  return total;
}

Status checkGaussians(const IsotropicGaussian* g, int count, const char* name) {
  if (count < 0)
    return invalidArgument(std::string(name) + " count = " + std::to_string(count) +
                           ": must be >= 0");
  if (count > 0 && g == nullptr)
    return invalidArgument(std::string(name) + " is null but its count is " +
                           std::to_string(count));
  for (int i = 0; i < count; ++i) {
    // The key is built only on failure: this runs every frame.
    auto key = [&](const char* field) {
      return std::string(name) + "[" + std::to_string(i) + "]." + field;
    };
    if (!g[i].mean.allFinite()) return invalidArgument(key("mean") + " is not finite");
    if (!std::isfinite(g[i].sigma) || g[i].sigma <= 0)
      return internal::fieldError(key("sigma"), g[i].sigma, "must be > 0");
  }
  return Status();
}

}  // namespace

Status VisibilityMap::compute(const CameraIntrinsics& camera, const IsotropicGaussian* hand,
                              int hand_count, const IsotropicGaussian* object, int object_count,
                              const VisibilityOptions& options) {
  Status valid = options.validate();
  if (valid.ok()) valid = camera.validate();
  if (!valid.ok()) {
    visibility_.clear();
    occlusion_weights_.clear();
    hand_count_ = 0;
    return valid;
  }
  return computeUnchecked(camera, hand, hand_count, object, object_count, options);
}

Status VisibilityMap::computeUnchecked(const CameraIntrinsics& camera,
                                       const IsotropicGaussian* hand, int hand_count,
                                       const IsotropicGaussian* object, int object_count,
                                       const VisibilityOptions& options) {
  visibility_.clear();
  occlusion_weights_.clear();
  hand_count_ = 0;
  HOTRACK_RETURN_IF_ERROR(checkGaussians(hand, hand_count, "hand"));
  HOTRACK_RETURN_IF_ERROR(checkGaussians(object, object_count, "object"));
  const CameraIntrinsics cam =
      options.resolution_scale == 1.0 ? camera : camera.scaled(options.resolution_scale);
  if (cam.width < 1 || cam.height < 1)
    return internal::fieldError("visibility.resolution_scale", options.resolution_scale,
                                "makes the " + std::to_string(camera.width) + "x" +
                                    std::to_string(camera.height) + " image empty");

  // Buffers: resized with the map, else only the box drawn last time is reset.
  const std::size_t pixels = std::size_t(cam.width) * std::size_t(cam.height);
  if (cam.width != width_ || cam.height != height_) {
    width_ = cam.width;
    height_ = cam.height;
    map_.assign(pixels, -1);
    depth_.assign(pixels, kInf);
    object_depth_.assign(pixels, kInf);
  } else {
    for (int y = dirty_y0_; y <= dirty_y1_; ++y) {
      const std::size_t b = std::size_t(y) * width_ + dirty_x0_;
      const auto n = std::size_t(dirty_x1_ - dirty_x0_ + 1);
      std::fill_n(map_.begin() + b, n, -1);
      std::fill_n(depth_.begin() + b, n, kInf);
      std::fill_n(object_depth_.begin() + b, n, kInf);
    }
  }
  dirty_x0_ = width_;
  dirty_y0_ = height_;
  dirty_x1_ = dirty_y1_ = -1;
  auto touch = [this](int v, int u0, int u1) {
    dirty_x0_ = std::min(dirty_x0_, u0);
    dirty_x1_ = std::max(dirty_x1_, u1);
    dirty_y0_ = std::min(dirty_y0_, v);
    dirty_y1_ = std::max(dirty_y1_, v);
  };

  const int n = hand_count + object_count;
  hand_count_ = hand_count;
  totals_.assign(std::size_t(n), 0);
  hat_counts_.assign(std::size_t(hand_count), 0);
  visibility_.assign(std::size_t(n), 0.0f);
  occlusion_weights_.assign(std::size_t(hand_count), 0.0f);
  auto gaussian = [&](int i) -> const IsotropicGaussian& {
    return i < hand_count ? hand[i] : object[i - hand_count];
  };
  const int w = width_, h = height_;

  // The nearest object disc per pixel: the occluders of f̂_i.
  const bool object_prior = options.prior_occluders == OcclusionPriorOccluders::kObject;
  if (object_prior) {
    for (int i = hand_count; i < n; ++i) {
      const Disc d = discOf(gaussian(i), cam);
      if (!d.drawable) continue;
      rasterDisc(d, w, h, [&](int v, int u0, int u1) {
        float* z = object_depth_.data() + std::size_t(v) * w;
        for (int u = u0; u <= u1; ++u) z[u] = std::min(z[u], d.z);
        touch(v, u0, u1);
      });
    }
  }
  // All discs, nearest wins; in index order with a strict test, so ties go to the lower index.
  for (int i = 0; i < n; ++i) {
    const Disc d = discOf(gaussian(i), cam);
    if (!d.drawable) continue;
    const bool count_hat = object_prior && i < hand_count;
    std::int64_t hat = 0;
    totals_[std::size_t(i)] = rasterDisc(d, w, h, [&](int v, int u0, int u1) {
      const std::size_t row = std::size_t(v) * w;
      float* depth = depth_.data() + row;
      std::int32_t* map = map_.data() + row;
      for (int u = u0; u <= u1; ++u) {
        const bool nearer = d.z < depth[u];
        depth[u] = nearer ? d.z : depth[u];
        map[u] = nearer ? i : map[u];
      }
      if (count_hat) {
        const float* occluder = object_depth_.data() + row;
        for (int u = u0; u <= u1; ++u) hat += occluder[u] >= d.z ? 1 : 0;
      }
      touch(v, u0, u1);
    });
    if (count_hat) hat_counts_[std::size_t(i)] = hat;
  }
  for (int i = 0; i < hand_count && object_prior; ++i) {
    const auto k = std::size_t(i);
    occlusion_weights_[k] =
        totals_[k] > 0 ? static_cast<float>(double(hat_counts_[k]) / double(totals_[k])) : 0.0f;
  }
  // f_i = the pixels each disc won over all its pixels.
  for (int y = dirty_y0_; y <= dirty_y1_; ++y) {
    const std::int32_t* row = map_.data() + std::size_t(y) * w;
    for (int x = dirty_x0_; x <= dirty_x1_; ++x)
      if (row[x] >= 0) visibility_[std::size_t(row[x])] += 1.0f;
  }
  for (int i = 0; i < n; ++i) {
    const auto k = std::size_t(i);
    visibility_[k] = totals_[k] > 0
                         ? std::min(1.0f, static_cast<float>(visibility_[k] / double(totals_[k])))
                         : 0.0f;
  }
  if (!object_prior)
    std::copy(visibility_.begin(), visibility_.begin() + hand_count, occlusion_weights_.begin());
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
