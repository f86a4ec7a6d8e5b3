// source_flags.h — the command-line flags track_openni2 and openni2_record share: how to open
// the source (OpenNi2Options) and what the scene holds (hand, object, its colour range), which
// both turn into a hotrack::SequenceInfo.
#pragma once

#include <array>
#include <string>

#include <hotrack/scene.h>
#include <hotrack/sequence.h>
#include <hotrack/status.h>

#include "openni2_source.h"

namespace CLI {
class App;
}

namespace hotrack_openni2 {

struct SourceFlags {
  std::string mode = "640x480";  // --mode WxH
  int fps = 30;
  bool no_color = false;
  bool no_registration = false;
  bool half = false;
  double fx = 0, fy = 0, cx = -1, cy = -1;  // all four or none
  double max_skew_ms = 20.0;
  int timeout_ms = 2000;
  bool realtime = false;

  void add(CLI::App& app);
  /// The options for `source`; an error names the flag.
  hotrack::Expected<OpenNi2Options> toOptions(const std::string& source) const;
};

struct SceneFlags {
  std::string hand = "right";
  double hand_scale = 1.0;
  std::string object = "none";  // none, box:AxBxC, cylinder:DxH, sphere:D (mm)
  std::string hsv_low, hsv_high;  // "H,S,V", both or neither

  void add(CLI::App& app);
  /// Fills the hand, object and colour range of `info`; an error names the flag.
  hotrack::Status apply(hotrack::SequenceInfo* info) const;
};

/// Parses "none", "box:40x60x90", "cylinder:60x120" or "sphere:80" (sizes in mm).
hotrack::Expected<hotrack::ObjectShapeSpec> parseObjectSpec(const std::string& text);
/// Parses "H,S,V" (OpenCV HSV: H 0–179, S and V 0–255); `flag` names it in errors.
hotrack::Expected<std::array<int, 3>> parseHsv(const std::string& text, const std::string& flag);

}  // namespace hotrack_openni2
