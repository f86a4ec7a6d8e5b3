// source_flags.cc — see source_flags.h.
#include "source_flags.h"

#include <CLI/CLI.hpp>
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

void SourceFlags::add(CLI::App& app) {
  app.add_option("--mode", mode, "Depth mode of a live device: 320x240 or 640x480")
      ->capture_default_str();
  app.add_option("--fps", fps, "Frame rate of a live device: 15, 30 or 60")->capture_default_str();
  app.add_flag("--no-color", no_color, "Read depth only");
  app.add_flag("--no-registration", no_registration,
               "Leave depth-to-colour registration off (it is turned on when supported)");
  app.add_flag("--half", half, "Deliver frames at half size (640x480 -> 320x240)");
  app.add_option("--fx", fx, "Intrinsics of the delivered frames, px (all four, or none to "
                             "derive them from the field of view)");
  app.add_option("--fy", fy, "See --fx");
  app.add_option("--cx", cx, "See --fx");
  app.add_option("--cy", cy, "See --fx");
  app.add_option("--max-skew-ms", max_skew_ms,
                 "Largest depth-colour time difference of a frame pair, ms")
      ->capture_default_str();
  app.add_option("--timeout-ms", timeout_ms, "Wait this long for a frame, ms")
      ->capture_default_str();
  app.add_flag("--realtime", realtime,
               "Play a recording at its recorded speed (default: every frame, as fast as read)");
}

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

void SceneFlags::add(CLI::App& app) {
  app.add_option("--hand", hand, "The tracked hand: left or right")->capture_default_str();
  app.add_option("--hand-scale", hand_scale, "Hand size relative to the default model")
      ->capture_default_str();
  app.add_option("--object", object,
                 "The object: none, box:AxBxC, cylinder:DIAMETERxHEIGHT or sphere:DIAMETER (mm)")
      ->capture_default_str();
  app.add_option("--hsv-low", hsv_low, "The object's colour range, low end: H,S,V (color_picker)");
  app.add_option("--hsv-high", hsv_high, "The object's colour range, high end: H,S,V");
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
