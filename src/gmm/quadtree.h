// The quadtree kernel behind buildDataMixture (§5, "Input Depth Data"); see
// hotrack/data_mixture.h for the rules. Private: callers validate the arguments first.
#pragma once

#include <cstdint>

#include "hotrack/camera.h"
#include "hotrack/data_mixture.h"
#include "hotrack/segmentation.h"

namespace hotrack::internal {

/// Side of the blocks the image is cut into: the largest leaf of a depth-4 tree.
inline constexpr int kQuadtreeBlock = 8;

/// Appends the leaves of every 8×8 block meeting `roi` to `mixture` (which must have room for
/// one entry per valid pixel of the roi) and does not finish it. Preconditions: options valid,
/// roi inside the depth image, histograms (if any) and camera of the depth's size.
void appendQuadtreeLeaves(const DepthMmView& depth, const PixelRect& roi,
                          const CameraIntrinsics& camera, const QuadtreeOptions& options,
                          const PartHistogramView* histograms, std::uint8_t default_label,
                          DataMixture* mixture);

}  // namespace hotrack::internal
