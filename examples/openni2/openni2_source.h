// openni2_source.h — a hotrack::FrameSource over OpenNI2 (docs/openni2.md): a live depth camera
// (Kinect v1 through libfreenect's driver, PrimeSense Carmine, Asus Xtion) or a .oni recording.
//
//   hotrack_openni2::OpenNi2Options options;
//   options.source = "any";                      // or a device URI, or "capture.oni"
//   auto source = hotrack_openni2::OpenNi2Source::open(options);
//   if (!source) { report source.status(); }
//   hotrack::RgbdFrame frame;
//   while ((*source)->next(&frame).ok()) track(frame.view());   // kEndOfStream ends a recording
//
// Capture stays out of the library: this adapter is an example a user copies and adapts. It
// includes OpenNI.h only in its .cc, so this header needs nothing but hotrack's.
//
// What it does:
//  * Depth and colour. Colour is converted to BGR and brought to the depth image's size; with
//    depth-to-colour registration (turned on when the device supports it) the two are pixel
//    for pixel, as hotrack wants. Mirroring is turned off on live devices, and a recording made
//    mirrored is flipped back, so a right hand stays a right hand.
//  * Mode. A live device is asked for width × height depth at fps (320×240 or 640×480 at
//    30 fps); a mode it does not have is an error listing the modes it has. A recording plays in
//    the mode it was recorded in.
//  * Intrinsics. From the stream's horizontal and vertical field of view (the colour stream's
//    when registered, since registration warps depth into the colour camera), unless given.
//  * Sync. Depth and colour frames are paired by timestamp: each depth frame takes the colour
//    frame nearest in time, if it is within max_skew_ms; a depth frame without one is dropped,
//    and so are colour frames older than the one taken (stats() counts both).
//  * End of a recording. Repeat is disabled; the recording has ended when every frame it holds
//    has been read (or, for a damaged one, when nothing came for timeout_ms); next() then
//    returns StatusCode::kEndOfStream, and keeps returning it. By default a recording plays as
//    fast as next() is called, every frame (OpenNI's manual playback speed), however slow the
//    caller.
//  * OpenNI2 2.2 pitfalls guarded against: a file device closed before its player thread has
//    run crashes (so the source waits for a frame, or a moment, before closing one); a colour
//    stream started after the depth stream has reached the end of a file gets no frames (so
//    both streams are started before the first frame is read); a file that is not a recording
//    is refused by its first bytes ("NI10"), and a damaged one by its record headers, before
//    OpenNI sees it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <hotrack/camera.h>
#include <hotrack/frame.h>
#include <hotrack/frame_source.h>
#include <hotrack/status.h>

namespace hotrack_openni2 {

struct OpenNi2Options {
  /// "any" (the first device OpenNI lists), a device URI as OpenNI lists it, or the path of a
  /// .oni recording (a path ending in .oni, or any existing file). Default "any".
  std::string source = "any";
  /// Depth mode of a live device: 320×240 or 640×480; default 640×480, which every OpenNI
  /// camera has. Ignored for a recording.
  int width = 640;
  int height = 480;
  /// Frame rate of a live device, Hz; 30 (the only rate both supported modes share on every
  /// device). Ignored for a recording.
  int fps = 30;
  /// Read colour when the device or recording has it; default true.
  bool color = true;
  /// Turn on depth-to-colour registration when a live device supports it; default true.
  bool registration = true;
  /// Deliver frames at half the depth resolution (640×480 → 320×240, the paper's): depth takes
  /// the top-left pixel of each 2×2 block (averaging would invent depths across edges), colour
  /// is area-averaged. Default false.
  bool half_resolution = false;
  /// The intrinsics of the frames delivered (after half_resolution); its size must match them,
  /// or be 0×0 to take theirs. Unset (default): derived from the stream's field of view.
  std::optional<hotrack::CameraIntrinsics> camera;
  /// Largest time difference between a depth frame and the colour frame paired with it, ms;
  /// 0.1 to 1000, default 20 (just over half a frame at 30 fps).
  double max_skew_ms = 20.0;
  /// How long to wait for a frame, ms; 100 to 60000, default 2000. A live device that sends
  /// nothing for this long is an error; a recording that sends nothing for this long has ended.
  int timeout_ms = 2000;
  /// Play a recording at its recorded speed (frames are dropped when next() is called more
  /// slowly) instead of every frame as fast as it is read; default false.
  bool realtime_playback = false;

  /// ok, or an error naming the field ("openni2.width = 800: the depth mode must be 320x240 or
  /// 640x480").
  hotrack::Status validate() const;
};

/// What the source has seen since it was opened.
struct OpenNi2Stats {
  std::int64_t frames = 0;         ///< frames delivered by next()
  std::int64_t depth_read = 0;     ///< depth frames read from OpenNI
  std::int64_t color_read = 0;     ///< colour frames read from OpenNI
  std::int64_t depth_dropped = 0;  ///< depth frames without a colour frame within max_skew_ms
  std::int64_t color_dropped = 0;  ///< colour frames passed over (stale, or the queue was full)
  double max_skew_ms = 0;          ///< largest |depth − colour| time difference of a pair
};

class OpenNi2Source final : public hotrack::FrameSource {
 public:
  /// Opens the device or recording and starts its streams. Errors:
  ///   kNotFound      no device ("any" with none listed, an unknown URI), a missing file;
  ///   kParseError    a file that is not an OpenNI recording, or one OpenNI cannot open;
  ///   kUnsupported   a depth mode the device does not have (the message lists those it has),
  ///                  a pixel format this adapter does not read, no field of view and no
  ///                  intrinsics given, OpenNI failing to initialise;
  ///   kInvalidArgument  invalid options, intrinsics of another size than the frames.
  static hotrack::Expected<std::unique_ptr<OpenNi2Source>> open(const OpenNi2Options& options);
  ~OpenNi2Source() override;
  OpenNi2Source(const OpenNi2Source&) = delete;
  OpenNi2Source& operator=(const OpenNi2Source&) = delete;

  /// The next synchronised frame (index counts the frames delivered from 0; timestamp_s is the
  /// depth frame's, in seconds). kEndOfStream at the end of a recording; kIoError when a live
  /// device sends nothing for timeout_ms or no colour frame pairs for two seconds of depth.
  hotrack::Status next(hotrack::RgbdFrame* frame) override;
  hotrack::CameraIntrinsics intrinsics() const override;

  bool isRecording() const;
  /// Depth frames the recording holds; -1 for a live device.
  std::int64_t recordingFrames() const;
  bool hasColor() const;
  /// True when colour is registered to depth by the device (live, registration on); false for
  /// a live device without it; for a recording, whatever it was recorded with (unknown here).
  bool registered() const;
  double fps() const;
  /// Millimetres per depth unit of the frames: 1, or 0.1 for 100 µm depth.
  double depthScaleMm() const;
  /// One line: the source, modes, registration and how the intrinsics were found.
  const std::string& description() const;
  OpenNi2Stats stats() const;

 private:
  struct Impl;
  explicit OpenNi2Source(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Whether `source` names a recording rather than a device: it ends in ".oni" (any case) or is
/// an existing regular file.
bool isRecordingPath(const std::string& source);

/// ok when `path` is a readable file that is laid out like an OpenNI recording: the 24-byte ONI
/// header (the magic "NI10", a format version OpenNI2 plays: 1.0.0.4 to 1.0.1.0), then records
/// whose headers and sizes are sound, up to the end record. Otherwise kNotFound (no such file),
/// kIoError (not a regular file, unreadable) or kParseError (not a recording, an unknown
/// version, damaged, truncated), naming the file. OpenNI's player trusts those sizes, and a
/// damaged file can make it throw or read past its buffers.
hotrack::Status checkRecordingFile(const std::string& path);

}  // namespace hotrack_openni2
