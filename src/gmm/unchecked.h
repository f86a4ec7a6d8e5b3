// gmm/unchecked.h — the per-frame entry points of the input stage and the visibility without the
// validation of their options, camera and frame, for a caller that validated them once: the
// tracker (TrackerOptions::validate in Tracker::create, the frame in Tracker::track). Each
// public function (InputPipeline::segment, VisibilityMap::compute, buildDataMixture) validates,
// then calls the same function as these: one implementation. What depends on the frame or the
// call (the hint, the Gaussians, the sizes of the images and the region of interest) is still
// checked.
#pragma once

#include <cstdint>

#include "hotrack/camera.h"
#include "hotrack/data_mixture.h"
#include "hotrack/frame.h"
#include "hotrack/hand_region.h"
#include "hotrack/input_pipeline.h"
#include "hotrack/status.h"
#include "hotrack/visibility.h"

namespace hotrack::internal {

struct GmmAccess {
  /// InputPipeline::segment; the options, the camera and the frame (of the camera's size) must
  /// be valid.
  static Status segment(InputPipeline& pipeline, const RgbdFrameView& frame,
                        const CameraIntrinsics& camera, const InputOptions& options,
                        const HandRegionHint& hint) {
    return pipeline.segmentUnchecked(frame, camera, options, hint);
  }
  /// VisibilityMap::compute; the options and the camera must be valid.
  static Status computeVisibility(VisibilityMap& map, const CameraIntrinsics& camera,
                                  const IsotropicGaussian* hand, int hand_count,
                                  const IsotropicGaussian* object, int object_count,
                                  const VisibilityOptions& options) {
    return map.computeUnchecked(camera, hand, hand_count, object, object_count, options);
  }
};

/// buildDataMixture; the options and the camera must be valid, `mixture` not null.
Status buildDataMixtureUnchecked(const DepthMmView& depth, const PixelRect& roi,
                                 const CameraIntrinsics& camera, const QuadtreeOptions& options,
                                 const PartHistogramView* histograms, std::uint8_t default_label,
                                 DataMixture* mixture);

}  // namespace hotrack::internal
