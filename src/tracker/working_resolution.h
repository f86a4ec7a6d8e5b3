// The working resolution (issue 20 §1): frames wider than TrackerOptions::working_width are
// reduced by a whole factor before the input stage, so that a 640×480 sensor costs what the
// paper's 320×240 does and the forests, trained at 320×240, see features of the size they
// were trained on (their offsets are pixels at unit depth: at twice the focal length each
// reaches half as far on the hand).
#pragma once

#include "hotrack/camera.h"
#include "hotrack/frame.h"

namespace hotrack::internal {

/// The smallest whole factor k with width / k <= working_width; 1 when working_width is 0
/// (full resolution) or the camera is no wider.
int reductionFactor(const CameraIntrinsics& camera, int working_width);

/// The camera of the reduced frame: reduced pixel (u, v) is the full frame's pixel (k·u, k·v),
/// so fx, fy, cx and cy divide by k exactly (pixel centres at whole coordinates, camera.h).
CameraIntrinsics reducedCamera(const CameraIntrinsics& camera, int factor);

/// Writes `frame` reduced by `factor` into `out` (sized by the caller to the reduced camera, with
/// colour when the frame has colour; nothing is allocated here). Each reduced pixel takes the
/// full frame's pixel (k·u, k·v), or when that one has no depth the first of its k×k block that
/// has, with that pixel's colour: sampling rather than averaging keeps the depth edges sharp (an
/// average of hand and wall is a point in the air), and the fallback keeps speckle holes of
/// real sensors from growing k times.
void reduceFrame(const RgbdFrameView& frame, int factor, RgbdFrame* out);

}  // namespace hotrack::internal
