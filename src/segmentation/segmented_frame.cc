// The depth range cut, the region of interest and the colour-based object segmentation (§3:
// "Object pixels are removed to obtain a new depth map D̂_t").
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/option_check.h"
#include "hotrack/segmentation.h"
#include "segmentation/binary_morphology.h"
#include "segmentation/color_mask.h"
#include "segmentation/depth_cut.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

Status DepthRangeOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(internal::checkPositive("depth.near_mm", near_mm));
  if (!std::isfinite(far_mm) || far_mm <= near_mm)
    return internal::fieldError("depth.far_mm", far_mm,
                                "must be > near_mm = " + internal::numberText(near_mm));
  return internal::checkIntRange("depth.roi_margin_px", roi_margin_px, 0, 1024);
}

Status ObjectSegmentationOptions::validate() const {
  if (colors.size() > 8)
    return invalidArgument("object.colors has " + std::to_string(colors.size()) +
                           " ranges: at most 8");
  for (std::size_t i = 0; i < colors.size(); ++i)
    HOTRACK_RETURN_IF_ERROR(internal::validateHsvRange(colors[i], "object.colors", int(i)));
  HOTRACK_RETURN_IF_ERROR(internal::checkIntRange("object.open_radius_px", open_radius_px, 0, 15));
  HOTRACK_RETURN_IF_ERROR(
      internal::checkIntRange("object.close_radius_px", close_radius_px, 0, 15));
  if (min_blob_pixels < 0)
    return internal::fieldError("object.min_blob_pixels", min_blob_pixels, "must be >= 0");
  return Status();
}

void SegmentedFrame::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  width_ = width;
  height_ = height;
  const std::size_t n = std::size_t(width) * std::size_t(height);
  hand_depth_.assign(n, 0.0f);
  object_depth_.assign(n, 0.0f);
  object_mask_.assign(n, 0);
  scratch_mask_.assign(n, 0);
  // The morphology's row counts for the largest rectangle, so no frame grows them.
  morphology_prefix_.assign((std::size_t(width) + 1) * std::size_t(height), 0);
  hsv_.assign(n * 3, 0);
  roi_ = PixelRect{};
}

void SegmentedFrame::setRoiAround(int x_min, int x_max, int y_min, int y_max, int margin_px) {
  roi_.x = std::max(0, x_min - margin_px);
  roi_.y = std::max(0, y_min - margin_px);
  roi_.width = std::min(width_, x_max + margin_px + 1) - roi_.x;
  roi_.height = std::min(height_, y_max + margin_px + 1) - roi_.y;
}

void SegmentedFrame::clearRoi() {
  for (int y = roi_.y; y < roi_.y + roi_.height; ++y) {
    const std::size_t begin = std::size_t(y) * width_ + roi_.x;
    std::fill_n(hand_depth_.begin() + begin, roi_.width, 0.0f);
    std::fill_n(object_depth_.begin() + begin, roi_.width, 0.0f);
    std::fill_n(object_mask_.begin() + begin, roi_.width, 0);
  }
  roi_ = PixelRect{};
  hand_pixels_ = 0;
  object_pixels_ = 0;
  plane_pixels_ = 0;
  dropped_pixels_ = 0;
}

namespace {

// What compute() validates before its work: the options, then the frame.
Status checkComputeInputs(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
                          const ObjectSegmentationOptions& object_options) {
  HOTRACK_RETURN_IF_ERROR(depth_options.validate());
  HOTRACK_RETURN_IF_ERROR(object_options.validate());
  return frame.validate();
}

}  // namespace

Status SegmentedFrame::compute(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
                               const ObjectSegmentationOptions& object_options) {
  clearRoi();
  HOTRACK_RETURN_IF_ERROR(checkComputeInputs(frame, depth_options, object_options));
  return cut(frame, depth_options, object_options);
}

Status SegmentedFrame::compute(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
                               const ObjectSegmentationOptions& object_options,
                               const SupportPlaneOptions& plane_options) {
  clearRoi();
  HOTRACK_RETURN_IF_ERROR(plane_options.validate());
  HOTRACK_RETURN_IF_ERROR(checkComputeInputs(frame, depth_options, object_options));
  return computeUnchecked(frame, depth_options, object_options, plane_options);
}

Status SegmentedFrame::computeUnchecked(const RgbdFrameView& frame,
                                        const DepthRangeOptions& depth_options,
                                        const ObjectSegmentationOptions& object_options,
                                        const SupportPlaneOptions& plane_options) {
  clearRoi();
  HOTRACK_RETURN_IF_ERROR(cut(frame, depth_options, object_options));
  removePlane(plane_options);
  return Status();
}

Status SegmentedFrame::cut(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
                           const ObjectSegmentationOptions& object_options) {
  const bool segment_object = !object_options.colors.empty();
  if (segment_object && frame.color.empty())
    return invalidArgument("the frame has no colour image but object.colors has " +
                           std::to_string(object_options.colors.size()) +
                           " range(s): the object cannot be segmented");
  const int w = frame.depth.width, h = frame.depth.height;
  resize(w, h);
  margin_px_ = depth_options.roi_margin_px;

  // Pass 1: the bounding box of the kept readings. The range cut is done on the raw values
  // (raw · scale in [near, far]), so the loop is compares only.
  const double scale = frame.depth_scale_mm;
  const internal::RawDepthCut cut = internal::rawDepthCut(depth_options, scale);
  if (cut.empty()) return Status();  // the range holds no raw value: nothing is kept
  const std::uint16_t lo = cut.lo, hi = cut.hi;
  // kept(d) ⇔ lo <= d <= hi, as one unsigned compare so that the counting loop vectorises.
  const auto range = static_cast<std::uint16_t>(hi - lo);
  auto kept = [lo, range](std::uint16_t d) { return static_cast<std::uint16_t>(d - lo) <= range; };
  int x_min = w, x_max = -1, y_min = h, y_max = -1;
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* row = frame.depth.row(y);
    int count = 0;
    for (int x = 0; x < w; ++x) count += kept(row[x]) ? 1 : 0;
    if (count == 0) continue;
    int first = 0, last = w - 1;
    while (!kept(row[first])) ++first;
    while (!kept(row[last])) --last;
    x_min = std::min(x_min, first);
    x_max = std::max(x_max, last);
    y_min = std::min(y_min, y);
    y_max = y;
  }
  if (x_max < 0) return Status();  // no reading in range: not an error at this stage
  setRoiAround(x_min, x_max, y_min, y_max, depth_options.roi_margin_px);

  // A local copy: the loops below write through uint8_t pointers, which could alias a member
  // and would stop the compiler from vectorising them.
  const PixelRect roi = roi_;

  // Pass 2: the object mask inside the region of interest: object-coloured kept pixels, opened
  // (speckle), closed (holes), without blobs too small to be the object.
  if (segment_object) {
    internal::bgrToHsvInto(frame.color, roi, hsv_.data(), w);
    const internal::HsvMatcher matcher(object_options.colors);
    int mx0 = w, mx1 = -1, my0 = h, my1 = -1;  // bounding box of the object-coloured pixels
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
      const std::uint16_t* depth = frame.depth.row(y);
      const std::uint8_t* hsv = hsv_.data() + std::size_t(y) * w * 3;
      std::uint8_t* mask = object_mask_.data() + std::size_t(y) * w;
      int first = -1, last = -1;
      for (int x = roi.x; x < roi.x + roi.width; ++x) {
        const std::uint8_t* p = hsv + 3 * x;
        const bool on = kept(depth[x]) & matcher.matches(p[0], p[1], p[2]);
        mask[x] = on ? 255 : 0;
        first = (on & (first < 0)) ? x : first;
        last = on ? x : last;
      }
      if (first < 0) continue;
      mx0 = std::min(mx0, first);
      mx1 = std::max(mx1, last);
      my0 = std::min(my0, y);
      my1 = y;
    }
    // The clean-up only needs the mask's bounding box grown by what the opening and closing
    // can reach (a closing with a convex element stays inside the box; the margin gives its
    // dilation room), not the whole region of interest.
    if (mx1 >= 0) {
      const int g = 2 * (object_options.open_radius_px + object_options.close_radius_px) + 1;
      PixelRect work;
      work.x = std::max(roi.x, mx0 - g);
      work.y = std::max(roi.y, my0 - g);
      work.width = std::min(roi.x + roi.width, mx1 + g + 1) - work.x;
      work.height = std::min(roi.y + roi.height, my1 + g + 1) - work.y;
      internal::binaryMorphology(object_mask_.data(), scratch_mask_.data(), w, work,
                                 internal::MorphologyOp::kOpen, object_options.open_radius_px,
                                 &morphology_prefix_);
      internal::binaryMorphology(object_mask_.data(), scratch_mask_.data(), w, work,
                                 internal::MorphologyOp::kClose, object_options.close_radius_px,
                                 &morphology_prefix_);
      if (object_options.min_blob_pixels > 1)
        internal::removeSmallBlobs(object_mask_.data(), w, work, object_options.min_blob_pixels,
                                   &blob_stack_, &blob_pixels_);
    }
  }

  // Pass 3: split the kept depth into hand and object (in mm); the closing may have added mask
  // pixels without a reading, which are dropped so the mask means "object pixel with depth".
  const auto scale_f = static_cast<float>(scale);
  int hand_pixels = 0, object_pixels = 0;
  const int rx = roi.x, ry = roi.y, rw = roi.width, rh = roi.height;  // not address-taken
  for (int y = ry; y < ry + rh; ++y) {
    const std::uint16_t* depth = frame.depth.row(y) + rx;
    const std::size_t base = std::size_t(y) * w + rx;
    std::uint8_t* mask = object_mask_.data() + base;
    float* hand = hand_depth_.data() + base;
    float* object = object_depth_.data() + base;
    for (int x = 0; x < rw; ++x) {
      // Written as selects of one unconditional product, the form the compiler vectorises.
      const bool keep = kept(depth[x]);
      const float mm = static_cast<float>(depth[x]) * scale_f;
      const bool is_object = keep & (mask[x] != 0);
      mask[x] = is_object ? 255 : 0;
      hand[x] = (keep & !is_object) ? mm : 0.0f;
      object[x] = is_object ? mm : 0.0f;
      hand_pixels += (keep & !is_object) ? 1 : 0;
      object_pixels += is_object ? 1 : 0;
    }
  }
  hand_pixels_ = hand_pixels;
  object_pixels_ = object_pixels;
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
