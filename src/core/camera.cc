#include "hotrack/camera.h"

#include <cmath>
#include <sstream>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {
constexpr int kMaxImageSide = 8192;
constexpr double kMaxFocalPx = 1e5;

std::string fieldMessage(const char* field, double value, const char* rule) {
  std::ostringstream out;
  out << "camera." << field << " = " << value << ": " << rule;
  return out.str();
}
}  // namespace

Status CameraIntrinsics::validate() const {
  if (width < 1 || width > kMaxImageSide)
    return invalidArgument(fieldMessage("width", width, "must be 1 to 8192"));
  if (height < 1 || height > kMaxImageSide)
    return invalidArgument(fieldMessage("height", height, "must be 1 to 8192"));
  if (!std::isfinite(fx) || fx <= 0) return invalidArgument(fieldMessage("fx", fx, "must be > 0"));
  if (!std::isfinite(fy) || fy <= 0) return invalidArgument(fieldMessage("fy", fy, "must be > 0"));
  // A focal length of 10^5 px is a field of view of 0.4° at 640 px: no depth camera. Above it
  // (fx = 1e300 was accepted and failed later as "no hand data") the value is a mistake.
  if (fx > kMaxFocalPx) return invalidArgument(fieldMessage("fx", fx, "must be at most 100000 px"));
  if (fy > kMaxFocalPx) return invalidArgument(fieldMessage("fy", fy, "must be at most 100000 px"));
  if (!std::isfinite(cx) || cx < 0 || cx > width)
    return invalidArgument(fieldMessage("cx", cx, "must lie in [0, width]"));
  if (!std::isfinite(cy) || cy < 0 || cy > height)
    return invalidArgument(fieldMessage("cy", cy, "must lie in [0, height]"));
  return Status();
}

CameraIntrinsics CameraIntrinsics::scaled(double factor) const {
  CameraIntrinsics c = *this;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  c.fx = fx * factor;
  c.fy = fy * factor;
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  return c;
}

bool operator==(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
