// segmentation/unchecked.h — the per-frame entry points of the segmentation without the
// validation of their options, camera and frame, for a caller that validated them once: the
// tracker (TrackerOptions::validate in Tracker::create, the frame in Tracker::track), through
// InputPipeline. Each public function (SegmentedFrame::compute, SegmentedFrame::keepHandRegion,
// HandRegionFinder::find) validates, then calls the same function as these: one
// implementation. What depends on the frame's contents or the caller's hint (object colours for
// a frame without colour, the hint's centres, the region of interest) is still checked.
#pragma once

#include <cstdint>

#include "hotrack/camera.h"
#include "hotrack/frame.h"
#include "hotrack/hand_region.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"

namespace hotrack::internal {

struct SegmentationAccess {
  /// SegmentedFrame::compute with plane options; the options and the frame must be valid.
  static Status compute(SegmentedFrame& segmented, const RgbdFrameView& frame,
                        const DepthRangeOptions& depth_options,
                        const ObjectSegmentationOptions& object_options,
                        const SupportPlaneOptions& plane_options) {
    return segmented.computeUnchecked(frame, depth_options, object_options, plane_options);
  }
  /// SegmentedFrame::keepHandRegion; the options and the camera must be valid.
  static Status keepHandRegion(SegmentedFrame& segmented, HandRegionFinder& finder,
                               const CameraIntrinsics& camera, const HandRegionOptions& options,
                               const HandRegionHint& hint, HandRegion* region) {
    return segmented.keepHandRegionUnchecked(finder, camera, options, hint, region);
  }
  /// HandRegionFinder::find; the options and the camera must be valid, `region` not null.
  static Status find(HandRegionFinder& finder, const CameraIntrinsics& camera, const PixelRect& roi,
                     const HandRegionOptions& options, const HandRegionHint& hint,
                     float* hand_depth_mm, float* object_depth_mm, std::uint8_t* object_mask,
                     HandRegion* region) {
    return finder.findUnchecked(camera, roi, options, hint, hand_depth_mm, object_depth_mm,
                                object_mask, region);
  }
};

}  // namespace hotrack::internal
