// Opening and closing of a 0/255 mask inside a rectangle with OpenCV's elliptical structuring
// element (cv::getStructuringElement(MORPH_ELLIPSE, 2r + 1)), without allocating: the tracker
// calls it every frame (cv::morphologyEx built its filter and buffers anew each call, about 46
// allocations a frame). Pixels outside the rectangle neither erode nor dilate; where the set
// pixels lie at least 2r + 1 inside it (the segmentation grows the mask's box by that much), the
// result is cv::morphologyEx's, pixel for pixel (tests/segmentation/binary_morphology_test.cc).
#pragma once

#include <cstdint>
#include <vector>

#include "hotrack/segmentation.h"

namespace hotrack::internal {

enum class MorphologyOp { kOpen, kClose };

/// `mask` and `scratch`: width × height, row-major; only `rect` is read and written (scratch's
/// rect is overwritten). `prefix` is reused (grown once to (rect.width + 1) · rect.height).
/// radius 0 does nothing; 1 to 15 otherwise.
void binaryMorphology(std::uint8_t* mask, std::uint8_t* scratch, int width, const PixelRect& rect,
                      MorphologyOp op, int radius, std::vector<std::int32_t>* prefix);

}  // namespace hotrack::internal
