// source_flags.h — the command-line flags track_openni2 and openni2_record share: how to open
// the source (OpenNi2Options) and what the scene holds (hand, object, its colour range), which
// both turn into a hotrack::SequenceInfo. add() is a template on the CLI11 app so that only the
// programs' own files compile CLI11 (a slow header), not this one's .cc as well.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <hotrack/scene.h>
#include <hotrack/sequence.h>
#include <hotrack/status.h>

#include "openni2_source.h"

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

  template <typename App>  // CLI::App
  void add(App& app);
  /// The options for `source`; an error names the flag.
  hotrack::Expected<OpenNi2Options> toOptions(const std::string& source) const;
  /// Opens `source` with these options.
  hotrack::Expected<std::unique_ptr<OpenNi2Source>> open(const std::string& source) const;
};

struct SceneFlags {
  std::string hand = "right";
  double hand_scale = 1.0;
  std::string object = "none";  // none, box:AxBxC, cylinder:DxH, sphere:D (mm)
  std::string hsv_low, hsv_high;  // "H,S,V", both or neither

  template <typename App>  // CLI::App
  void add(App& app);
  /// Fills the hand, object and colour range of `info`; an error names the flag.
  hotrack::Status apply(hotrack::SequenceInfo* info) const;
  /// What `source` delivers (fps, depth scale, intrinsics) with this scene: the description
  /// a recording gets and a tracker is configured from.
  hotrack::Expected<hotrack::SequenceInfo> describe(const OpenNi2Source& source) const;
};

/// Parses "none", "box:40x60x90", "cylinder:60x120" or "sphere:80" (sizes in mm).
hotrack::Expected<hotrack::ObjectShapeSpec> parseObjectSpec(const std::string& text);
/// Parses "H,S,V" (OpenCV HSV: H 0–179, S and V 0–255); `flag` names it in errors.
hotrack::Expected<std::array<int, 3>> parseHsv(const std::string& text, const std::string& flag);

template <typename App>
void SourceFlags::add(App& app) {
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

template <typename App>
void SceneFlags::add(App& app) {
  app.add_option("--hand", hand, "The tracked hand: left or right")->capture_default_str();
  app.add_option("--hand-scale", hand_scale, "Hand size relative to the default model")
      ->capture_default_str();
  app.add_option("--object", object,
                 "The object: none, box:AxBxC, cylinder:DIAMETERxHEIGHT or sphere:DIAMETER (mm)")
      ->capture_default_str();
  app.add_option("--hsv-low", hsv_low, "The object's colour range, low end: H,S,V (color_picker)");
  app.add_option("--hsv-high", hsv_high, "The object's colour range, high end: H,S,V");
}

}  // namespace hotrack_openni2
