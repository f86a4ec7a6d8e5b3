// hotrack/input_overlay.h — pictures of the input stage for looking at: the depth image with the
// object mask and the data mixtures drawn over it.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "hotrack/data_mixture.h"
#include "hotrack/hand_region.h"
#include "hotrack/export.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// A BGR image of the segmented frame's size: kept depth as grey (near bright), object pixels
/// tinted blue, and each data Gaussian as a circle of radius σ in pixels (half its leaf's side)
/// at its leaf's centre of gravity — hand leaves green (or coloured by part label when it is
/// one), object leaves red. `scale` (1 to 8) enlarges the picture so small leaves can be seen.
HOTRACK_EXPORT Expected<cv::Mat> drawInputOverlay(const SegmentedFrame& segmented,
                                                  const DataMixture& hand,
                                                  const DataMixture& object, int scale = 2);

/// A BGR picture of InputPipeline::regionClasses (width × height values of InputRegionClass):
/// no reading black, dropped ("rest": torso, table, clutter, walls) dark grey, hand green, arm
/// orange, object red; `region`'s centre as a cross and its box as a rectangle when found.
/// Error when `classes` does not hold width × height values or a size is not positive.
HOTRACK_EXPORT Expected<cv::Mat> drawInputRegions(const std::vector<std::uint8_t>& classes,
                                                  int width, int height,
                                                  const HandRegion& region,
                                                  const CameraIntrinsics& camera);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
