// hotrack/frame_source.h — where frames come from. The library knows only this interface:
// an image sequence on disk (hotrack/sequence.h), a camera adapter (examples/openni2), or a
// user's own source all look the same to the tracker.
#pragma once

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

class HOTRACK_EXPORT FrameSource {
 public:
  virtual ~FrameSource();

  /// Reads the next frame into `frame`, reusing its buffers. Returns ok with a frame;
  /// StatusCode::kEndOfStream (not a failure) when there are no more frames; any other code is
  /// an error whose message names the frame and what was wrong. After an error the source may
  /// be asked for the next frame again.
  virtual Status next(RgbdFrame* frame) = 0;

  /// The intrinsics of the depth camera, valid for every frame this source gives.
  virtual CameraIntrinsics intrinsics() const = 0;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
