// source_flags.cc — see source_flags.h.
#include "source_flags.h"

#include <cstdio>
#include <sstream>
#include <vector>

namespace hotrack_openni2 {

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, sep)) parts.push_back(part);
  return parts;
}

bool parseNumber(const std::string& text, double* value) {
  try {
    std::size_t used = 0;
    *value = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

hotrack::Expected<OpenNi2Options> SourceFlags::toOptions(const std::string& source) const {
  OpenNi2Options o;
  o.source = source;
  const auto x = mode.find('x');
  double w = 0, h = 0;
  if (x == std::string::npos || !parseNumber(mode.substr(0, x), &w) ||
      !parseNumber(mode.substr(x + 1), &h)) {
    return hotrack::invalidArgument("--mode " + mode + ": must be WIDTHxHEIGHT, 320x240 or 640x480");
  }
  o.width = int(w);
  o.height = int(h);
  o.fps = fps;
  o.color = !no_color;
  o.registration = !no_registration;
  o.half_resolution = half;
  o.max_skew_ms = max_skew_ms;
  o.timeout_ms = timeout_ms;
  o.realtime_playback = realtime;
  const int given = (fx > 0) + (fy > 0) + (cx >= 0) + (cy >= 0);
  if (given != 0 && given != 4)
    return hotrack::invalidArgument("--fx --fy --cx --cy: give all four intrinsics or none");
  if (given == 4) {
    // Size 0x0: the delivered frames' (a recording's mode is known only once it is open).
    hotrack::CameraIntrinsics c;
    c.fx = fx;
    c.fy = fy;
    c.cx = cx;
    c.cy = cy;
    o.camera = c;
  }
  hotrack::Status status = o.validate();
  if (!status.ok()) return status;
  return o;
}

hotrack::Expected<std::unique_ptr<OpenNi2Source>> SourceFlags::open(
    const std::string& source) const {
  auto options = toOptions(source);
  if (!options) return options.status();
  return OpenNi2Source::open(*options);
}

hotrack::Expected<hotrack::SequenceInfo> SceneFlags::describe(const OpenNi2Source& source) const {
  hotrack::SequenceInfo info;
  info.fps = source.fps();
  info.depth_scale_mm = source.depthScaleMm();
  info.camera = source.intrinsics();
  const hotrack::Status status = apply(&info);
  if (!status.ok()) return status;
  return info;
}

hotrack::Status SceneFlags::apply(hotrack::SequenceInfo* info) const {
  auto side = hotrack::parseHandSide(hand);
  if (!side) return side.status().withContext("--hand");
  info->hand_side = *side;
  info->hand_scale = hand_scale;
  auto shape = parseObjectSpec(object);
  if (!shape) return shape.status();
  info->object = *shape;
  if (hsv_low.empty() != hsv_high.empty())
    return hotrack::invalidArgument("--hsv-low and --hsv-high: give both or neither");
  info->has_hsv = !hsv_low.empty();
  if (info->has_hsv) {
    auto low = parseHsv(hsv_low, "--hsv-low");
    if (!low) return low.status();
    auto high = parseHsv(hsv_high, "--hsv-high");
    if (!high) return high.status();
    info->hsv_low = *low;
    info->hsv_high = *high;
  }
  return hotrack::Status();
}

hotrack::Expected<hotrack::ObjectShapeSpec> parseObjectSpec(const std::string& text) {
  hotrack::ObjectShapeSpec spec;
  const auto colon = text.find(':');
  auto shape = hotrack::parseObjectShape(text.substr(0, colon));
  if (!shape) return shape.status().withContext("--object " + text);
  spec.shape = *shape;
  if (spec.shape == hotrack::ObjectShape::kNone) return spec;
  const std::vector<std::string> sizes =
      colon == std::string::npos ? std::vector<std::string>() : split(text.substr(colon + 1), 'x');
  if (int(sizes.size()) != spec.sizeCount()) {
    return hotrack::invalidArgument("--object " + text + ": a " + hotrack::objectShapeName(spec.shape) +
                                    " needs " + std::to_string(spec.sizeCount()) +
                                    " sizes in mm (box:AxBxC, cylinder:DxH, sphere:D)");
  }
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (!parseNumber(sizes[i], &spec.size_mm[Eigen::Index(i)]))
      return hotrack::invalidArgument("--object " + text + ": \"" + sizes[i] + "\" is not a number");
  }
  hotrack::Status status = spec.validate();
  if (!status.ok()) return status.withContext("--object " + text);
  return spec;
}

hotrack::Expected<std::array<int, 3>> parseHsv(const std::string& text, const std::string& flag) {
  const std::vector<std::string> parts = split(text, ',');
  std::array<int, 3> hsv{};
  const int high[3] = {179, 255, 255};
  if (parts.size() != 3) return hotrack::invalidArgument(flag + " " + text + ": must be H,S,V");
  for (int i = 0; i < 3; ++i) {
    double v = 0;
    if (!parseNumber(parts[std::size_t(i)], &v) || v != int(v) || v < 0 || v > high[i]) {
      return hotrack::invalidArgument(flag + " " + text +
                                      ": must be H,S,V with H 0-179 and S, V 0-255 (OpenCV HSV)");
    }
    hsv[std::size_t(i)] = int(v);
  }
  return hsv;
}

}  // namespace hotrack_openni2
