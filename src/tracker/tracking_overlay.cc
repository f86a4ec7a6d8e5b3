// Pictures of the tracker's result: skeleton, Gaussians and object wireframe over the frame's
// colour and colourised depth.
#include "hotrack/tracking_overlay.h"
#include "core/number_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using internal::numberText;

// Points nearer than this to the camera plane are not drawn (their projection blows up).
constexpr double kMinDepthMm = 1.0;
// OpenCV's sub-pixel drawing: coordinates are multiplied by 2^kShift.
constexpr int kShift = 4;
constexpr double kShiftScale = 1 << kShift;
// Lines are clipped to the picture grown by this margin before they are drawn, so that the
// integer coordinates OpenCV takes never overflow.
constexpr double kMarginPx = 64.0;

Status intField(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    return invalidArgument(std::string("overlay.") + field + " = " + std::to_string(value) +
                           ": must be " + std::to_string(lo) + " to " + std::to_string(hi));
  return Status();
}

bool finite(const Eigen::Vector3d& p) { return p.allFinite(); }

Status checkPoints(const std::array<Eigen::Vector3d, kHandNumKeypoints>& points, const char* name) {
  for (int k = 0; k < kHandNumKeypoints; ++k)
    if (!finite(points[k]))
      return invalidArgument(std::string("overlay: ") + name + "[" + std::to_string(k) +
                             "] is not finite");
  return Status();
}

Status checkGaussians(const std::vector<IsotropicGaussian>& gaussians, const char* name) {
  for (std::size_t i = 0; i < gaussians.size(); ++i) {
    const IsotropicGaussian& g = gaussians[i];
    if (!finite(g.mean))
      return invalidArgument(std::string("overlay: ") + name + "[" + std::to_string(i) +
                             "].mean is not finite");
    if (!(std::isfinite(g.sigma) && g.sigma > 0))
      return invalidArgument(std::string("overlay: ") + name + "[" + std::to_string(i) +
                             "].sigma = " + numberText(g.sigma) + ": must be > 0");
  }
  return Status();
}

// Projection into the scaled picture and clipped drawing.
class Painter {
 public:
  Painter(const CameraIntrinsics& camera, int scale, cv::Mat* image)
      : camera_(camera), scale_(scale), image_(image) {}

  // The picture position of a camera-frame point. Precondition: p.z() >= kMinDepthMm.
  Eigen::Vector2d toPicture(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d uv = camera_.project(p);
    return (uv.array() + 0.5) * scale_ - 0.5;
  }
  double pixelsPerMm(double z) const { return 0.5 * (camera_.fx + camera_.fy) * scale_ / z; }

  // A 3D segment: clipped at the near plane, projected, clipped to the picture, drawn.
  void line(Eigen::Vector3d a, Eigen::Vector3d b, const cv::Scalar& bgr, int thickness) const {
    if (a.z() < kMinDepthMm && b.z() < kMinDepthMm) return;
    if (a.z() < kMinDepthMm) std::swap(a, b);
    if (b.z() < kMinDepthMm) b = a + (b - a) * ((a.z() - kMinDepthMm) / (a.z() - b.z()));
    line2d(toPicture(a), toPicture(b), bgr, thickness);
  }

  // A filled or outlined circle of `radius_px` at a camera-frame point.
  void circle(const Eigen::Vector3d& p, double radius_px, const cv::Scalar& bgr,
              int thickness) const {
    if (!(p.z() >= kMinDepthMm)) return;
    const Eigen::Vector2d c = toPicture(p);
    const double limit = 2.0 * std::max(image_->cols, image_->rows) + kMarginPx;
    if (radius_px > limit || c.x() < -radius_px - kMarginPx || c.y() < -radius_px - kMarginPx ||
        c.x() > image_->cols + radius_px + kMarginPx ||
        c.y() > image_->rows + radius_px + kMarginPx)
      return;
    cv::circle(*image_, fixed(c), static_cast<int>(std::lround(radius_px * kShiftScale)), bgr,
               thickness, cv::LINE_AA, kShift);
  }

  // A circle in 3D (centre, unit normal, radius mm) as a polyline of `segments` pieces.
  void circle3d(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double radius,
                const cv::Scalar& bgr, int thickness, int segments = 48) const {
    Eigen::Vector3d u = normal.unitOrthogonal();
    Eigen::Vector3d v = normal.cross(u);
    Eigen::Vector3d prev = centre + radius * u;
    for (int i = 1; i <= segments; ++i) {
      const double t = 2.0 * M_PI * i / segments;
      const Eigen::Vector3d next = centre + radius * (std::cos(t) * u + std::sin(t) * v);
      line(prev, next, bgr, thickness);
      prev = next;
    }
  }

  cv::Mat* image() const { return image_; }

 private:
  static cv::Point fixed(const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * kShiftScale)),
                     static_cast<int>(std::lround(p.y() * kShiftScale)));
  }

  // Liang–Barsky clipping to the picture grown by kMarginPx, then cv::line.
  void line2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const cv::Scalar& bgr,
              int thickness) const {
    const double lo[2] = {-kMarginPx, -kMarginPx};
    const double hi[2] = {image_->cols + kMarginPx, image_->rows + kMarginPx};
    const Eigen::Vector2d d = b - a;
    double t0 = 0, t1 = 1;
    for (int k = 0; k < 2; ++k) {
      if (d[k] == 0) {
        if (a[k] < lo[k] || a[k] > hi[k]) return;
        continue;
      }
      double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return;
    }
    cv::line(*image_, fixed(a + t0 * d), fixed(a + t1 * d), bgr, thickness, cv::LINE_AA, kShift);
  }

  CameraIntrinsics camera_;
  int scale_;
  cv::Mat* image_;
};

// The four bones of finger f: wrist → first joint → … → tip.
template <typename F>
void forEachBone(int finger, const std::array<Eigen::Vector3d, kHandNumKeypoints>& k, F draw) {
  int from = static_cast<int>(HandKeypoint::kWrist);
  for (int j = 0; j < 4; ++j) {
    const int to = 1 + 4 * finger + j;
    draw(k[from], k[to]);
    from = to;
  }
}

void drawSkeleton(const Painter& painter, const std::array<Eigen::Vector3d, kHandNumKeypoints>& k,
                  const TrackingOverlayOptions& o) {
  const int t = o.bone_thickness_px;
  // Outlines first, then colours, so that no finger's outline cuts another finger's bone.
  for (int f = 0; f < kHandNumFingers; ++f)
    forEachBone(f, k, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      painter.line(a, b, cv::Scalar(0, 0, 0), t + 2);
    });
  for (int f = 0; f < kHandNumFingers; ++f)
    forEachBone(f, k, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      painter.line(a, b, o.finger_bgr[f], t);
    });
  if (o.joint_radius_px > 0) {
    for (const Eigen::Vector3d& p : k) {
      painter.circle(p, o.joint_radius_px + 1, cv::Scalar(0, 0, 0), cv::FILLED);
      painter.circle(p, o.joint_radius_px, o.joint_bgr, cv::FILLED);
    }
  }
}

void drawReference(const Painter& painter, const std::array<Eigen::Vector3d, kHandNumKeypoints>& k,
                   const TrackingOverlayOptions& o) {
  for (int f = 0; f < kHandNumFingers; ++f)
    forEachBone(f, k, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      painter.line(a, b, o.reference_bgr, o.reference_thickness_px);
    });
  if (o.joint_radius_px > 1)
    for (const Eigen::Vector3d& p : k)
      painter.circle(p, 0.5 * o.joint_radius_px, o.reference_bgr, cv::FILLED);
}

void drawGaussians(const Painter& painter, const std::vector<IsotropicGaussian>& gaussians,
                   const std::vector<PartLabel>* parts, const TrackingOverlayOptions& o,
                   const cv::Scalar& default_bgr) {
  for (std::size_t i = 0; i < gaussians.size(); ++i) {
    const IsotropicGaussian& g = gaussians[i];
    if (g.mean.z() < kMinDepthMm) continue;
    cv::Scalar bgr = default_bgr;
    if (parts != nullptr && !parts->empty()) {
      const int part = static_cast<int>((*parts)[i]);
      const int finger = part - static_cast<int>(PartLabel::kThumb);
      if (finger >= 0 && finger < kHandNumFingers) bgr = o.finger_bgr[finger];
    }
    painter.circle(g.mean, std::max(1.0, g.sigma * painter.pixelsPerMm(g.mean.z())), bgr, 1);
  }
}

void drawWireframe(const Painter& painter, const ObjectShapeSpec& shape, const RigidPose& pose,
                   const cv::Scalar& bgr, int thickness) {
  const Eigen::Vector3d& s = shape.size_mm;
  switch (shape.shape) {
    case ObjectShape::kNone: return;
    case ObjectShape::kBox: {
      // Corner i has x, y, z at +half where bits 0, 1, 2 of i are set; an edge joins corners
      // that differ in one bit.
      std::array<Eigen::Vector3d, 8> corners;
      for (int i = 0; i < 8; ++i)
        corners[i] =
            pose * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * s.x(), (i & 2 ? 0.5 : -0.5) * s.y(),
                                   (i & 4 ? 0.5 : -0.5) * s.z());
      for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
          if (!(i & bit)) painter.line(corners[i], corners[i | bit], bgr, thickness);
      return;
    }
    case ObjectShape::kCylinder: {
      const double r = 0.5 * s.x(), h = 0.5 * s.y();
      const Eigen::Vector3d axis = pose.rotation.col(2);
      painter.circle3d(pose * Eigen::Vector3d(0, 0, -h), axis, r, bgr, thickness);
      painter.circle3d(pose * Eigen::Vector3d(0, 0, h), axis, r, bgr, thickness);
      for (int k = 0; k < 4; ++k) {
        const double t = 0.5 * M_PI * k;
        const Eigen::Vector3d rim(r * std::cos(t), r * std::sin(t), 0);
        painter.line(pose * (rim - Eigen::Vector3d(0, 0, h)),
                     pose * (rim + Eigen::Vector3d(0, 0, h)), bgr, thickness);
      }
      return;
    }
    case ObjectShape::kSphere: {
      // The outline is the circle where the cone from the camera touches the sphere: centre
      // c·(1 − r²/d²), radius r·√(d² − r²)/d, in the plane normal to c.
      const double r = 0.5 * s.x();
      const Eigen::Vector3d& c = pose.translation;
      const double d = c.norm();
      if (d <= r * (1 + 1e-9)) return;  // the camera is inside
      painter.circle3d(c * (1 - r * r / (d * d)), c / d, r * std::sqrt(d * d - r * r) / d, bgr,
                       thickness, 64);
      return;
    }
  }
}

void drawText(cv::Mat* image, const std::string& text, int scale, const cv::Scalar& bgr) {
  if (text.empty()) return;
  const double font_scale = 0.4 * scale;
  const int thickness = std::max(1, scale / 2);
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
  const int pad = 3 * scale;
  cv::rectangle(*image, cv::Rect(0, 0, size.width + 2 * pad, size.height + baseline + 2 * pad),
                cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(*image, text, cv::Point(pad, pad + size.height), cv::FONT_HERSHEY_SIMPLEX, font_scale,
              bgr, thickness, cv::LINE_AA);
}

void drawAll(const Painter& painter, const TrackingOverlayInput& in,
             const TrackingOverlayOptions& o) {
  drawGaussians(painter, in.object_gaussians, nullptr, o, o.object_bgr);
  // The rim first, so the wireframe shows on the colourised depth too.
  drawWireframe(painter, in.object_shape, in.cam_from_object, cv::Scalar(0, 0, 0), 3);
  drawWireframe(painter, in.object_shape, in.cam_from_object, o.wireframe_bgr, 1);
  drawGaussians(painter, in.hand_gaussians, &in.hand_gaussian_parts, o, o.palm_bgr);
  if (in.hand_keypoints) drawSkeleton(painter, *in.hand_keypoints, o);
  if (in.reference_keypoints) drawReference(painter, *in.reference_keypoints, o);
  drawText(painter.image(), in.text, o.scale, o.text_bgr);
}

// 0–255 over [near, far]: near 255, far 0, clamped.
std::uint8_t nearness(double z, double near, double far) {
  const double t = (far - z) / (far - near);
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(t, 0.0, 1.0)));
}

}  // namespace

Status TrackingOverlayOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(intField("scale", scale, 1, 8));
  HOTRACK_RETURN_IF_ERROR(intField("bone_thickness_px", bone_thickness_px, 1, 20));
  HOTRACK_RETURN_IF_ERROR(intField("reference_thickness_px", reference_thickness_px, 1, 20));
  HOTRACK_RETURN_IF_ERROR(intField("joint_radius_px", joint_radius_px, 0, 20));
  if (!(std::isfinite(depth_near_mm) && depth_near_mm > 0))
    return invalidArgument("overlay.depth_near_mm = " + numberText(depth_near_mm) +
                           ": must be > 0");
  if (!(std::isfinite(depth_far_mm) && depth_far_mm > depth_near_mm))
    return invalidArgument("overlay.depth_far_mm = " + numberText(depth_far_mm) +
                           ": must be > depth_near_mm = " + numberText(depth_near_mm));
  return Status();
}

Status drawTrackingOverlay(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                           const TrackingOverlayInput& in, const TrackingOverlayOptions& options,
                           cv::Mat* colour_out, cv::Mat* depth_out) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (colour_out == nullptr && depth_out == nullptr)
    return invalidArgument("overlay: both outputs are null, nothing to draw into");
  HOTRACK_RETURN_IF_ERROR(camera.validate());
  HOTRACK_RETURN_IF_ERROR(frame.validate(camera.width, camera.height).withContext("overlay"));
  if (in.hand_keypoints) HOTRACK_RETURN_IF_ERROR(checkPoints(*in.hand_keypoints, "hand_keypoints"));
  if (in.reference_keypoints)
    HOTRACK_RETURN_IF_ERROR(checkPoints(*in.reference_keypoints, "reference_keypoints"));
  HOTRACK_RETURN_IF_ERROR(checkGaussians(in.hand_gaussians, "hand_gaussians"));
  HOTRACK_RETURN_IF_ERROR(checkGaussians(in.object_gaussians, "object_gaussians"));
  if (!in.hand_gaussian_parts.empty() && in.hand_gaussian_parts.size() != in.hand_gaussians.size())
    return invalidArgument("overlay: " + std::to_string(in.hand_gaussian_parts.size()) +
                           " hand_gaussian_parts for " + std::to_string(in.hand_gaussians.size()) +
                           " hand_gaussians");
  if (in.object_shape.shape != ObjectShape::kNone) {
    HOTRACK_RETURN_IF_ERROR(in.object_shape.validate().withContext("overlay: object_shape"));
    if (!in.cam_from_object.rotation.allFinite() || !in.cam_from_object.translation.allFinite())
      return invalidArgument("overlay: cam_from_object is not finite");
  }

  const int w = camera.width, h = camera.height, s = options.scale;
  const double near = options.depth_near_mm, far = options.depth_far_mm;
  if (colour_out != nullptr) {
    cv::Mat base(h, w, CV_8UC3);
    for (int y = 0; y < h; ++y) {
      cv::Vec3b* out = base.ptr<cv::Vec3b>(y);
      if (!frame.color.empty()) {
        const std::uint8_t* row = frame.color.row(y);
        for (int x = 0; x < w; ++x) out[x] = cv::Vec3b(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
        continue;
      }
      // No colour: the depth as grey, near bright, far dim, none black.
      for (int x = 0; x < w; ++x) {
        const double z = frame.depthMm(x, y);
        const auto g =
            static_cast<std::uint8_t>(z > 0 ? 80 + nearness(z, near, far) * 175 / 255 : 0);
        out[x] = cv::Vec3b(g, g, g);
      }
    }
    if (s == 1) {
      base.copyTo(*colour_out);
    } else {
      cv::resize(base, *colour_out, cv::Size(w * s, h * s), 0, 0, cv::INTER_NEAREST);
    }
    drawAll(Painter(camera, s, colour_out), in, options);
  }
  if (depth_out != nullptr) {
    cv::Mat grey(h, w, CV_8UC1), coloured;
    for (int y = 0; y < h; ++y) {
      std::uint8_t* out = grey.ptr<std::uint8_t>(y);
      for (int x = 0; x < w; ++x) out[x] = nearness(frame.depthMm(x, y), near, far);
    }
    cv::applyColorMap(grey, coloured, cv::COLORMAP_JET);
    for (int y = 0; y < h; ++y) {
      cv::Vec3b* out = coloured.ptr<cv::Vec3b>(y);
      for (int x = 0; x < w; ++x)
        if (frame.depth.at(x, y) == 0) out[x] = cv::Vec3b(0, 0, 0);
    }
    if (s == 1) {
      coloured.copyTo(*depth_out);
    } else {
      cv::resize(coloured, *depth_out, cv::Size(w * s, h * s), 0, 0, cv::INTER_NEAREST);
    }
    drawAll(Painter(camera, s, depth_out), in, options);
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
