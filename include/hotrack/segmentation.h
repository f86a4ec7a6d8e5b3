// hotrack/segmentation.h — the first stages of a frame (Sridhar et al., ECCV 2016, §3): the depth
// range cut with its region of interest, and the colour-based object segmentation that splits
// the depth into the part used for the hand and the part used for the object.
//
// Colour is OpenCV's 8-bit HSV: H 0–179 (degrees / 2), S and V 0–255, computed from the frame's
// BGR colour image, which must be registered to depth (same size, pixel for pixel).
#pragma once

#include <cstdint>
#include <vector>

#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/status.h"

namespace hotrack {
namespace internal {
struct SegmentationAccess;  // private: the unchecked entry points (src/segmentation/unchecked.h)
}  // namespace internal

inline namespace HOTRACK_ABI_NAMESPACE {

struct CameraIntrinsics;
class HandRegionFinder;
struct HandRegion;
struct HandRegionHint;
struct HandRegionOptions;

/// An axis-aligned pixel rectangle [x, x + width) × [y, y + height). Empty when width or height
/// is <= 0.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;

  bool empty() const { return width <= 0 || height <= 0; }
  int area() const { return empty() ? 0 : width * height; }
};

/// One colour range of the object. A pixel matches when its S and V lie in [low, high] and its H
/// lies in [h_low, h_high]; when h_low > h_high the hue range wraps around red: H >= h_low or
/// H <= h_high (e.g. 170..10).
struct HOTRACK_EXPORT HsvRange {
  int h_low = 0;     ///< 0 to 179
  int h_high = 179;  ///< 0 to 179; < h_low means the range wraps through 179 → 0
  int s_low = 0;     ///< 0 to 255, <= s_high
  int s_high = 255;  ///< 0 to 255
  int v_low = 0;     ///< 0 to 255, <= v_high
  int v_high = 255;  ///< 0 to 255

  bool contains(int h, int s, int v) const {
    const bool hue = h_low <= h_high ? (h >= h_low && h <= h_high) : (h >= h_low || h <= h_high);
    return hue && s >= s_low && s <= s_high && v >= v_low && v <= v_high;
  }
  /// ok, or an error naming the field, e.g. "hsv.s_low = 300: must be 0 to 255".
  Status validate() const;
};

/// How pickHsvRange widens what it sees in the picked pixels.
struct HOTRACK_EXPORT HsvPickOptions {
  /// Fraction of the picked pixels that may fall outside the range (glints, edges, shadows):
  /// the hue arc may leave that many out, and half of it is trimmed from each end of S and V;
  /// [0, 0.5), default 0.02. Ignored for a single pixel.
  double outlier_fraction = 0.02;
  int hue_margin = 6;          ///< added on each side of the hue arc; 0 to 89, default 6 (12°)
  int saturation_margin = 50;  ///< added on each side of S, clamped to 0–255; 0 to 255, default 50
  /// Added on each side of V, clamped to 0–255; 0 to 255, default 150. Wide because shading
  /// changes V most: the faces of an object turned away from the light are several times
  /// darker than the one picked, with the same hue and saturation.
  int value_margin = 150;

  /// ok, or an error naming the field, e.g. "pick.hue_margin = -1: must be 0 to 89".
  Status validate() const;
};

/// The colour picker: the HSV range covering the pixels of `rect` in a BGR image (the shortest
/// hue arc holding all but outlier_fraction of them, so red objects get a wrapped range), widened
/// by the margins. Error when the image is empty or rect is empty or not inside the image.
HOTRACK_EXPORT Expected<HsvRange> pickHsvRange(const ColorImageView& color, const PixelRect& rect,
                                               const HsvPickOptions& options = {});
/// The same for the single pixel (x, y).
HOTRACK_EXPORT Expected<HsvRange> pickHsvRange(const ColorImageView& color, int x, int y,
                                               const HsvPickOptions& options = {});

/// The depth range cut and the region of interest.
struct HOTRACK_EXPORT DepthRangeOptions {
  /// Depth readings nearer than this are dropped (sensor noise, dust); mm, > 0, default 150.
  double near_mm = 150.0;
  /// Depth readings farther than this are dropped: the background behind the hand; mm,
  /// > near_mm, default 1000 (an arm's reach from a desk camera).
  double far_mm = 1000.0;
  /// Pixels added on every side of the bounding box of the kept pixels to form the region of
  /// interest (so that neighbourhood operations near the hand still see their context);
  /// 0 to 1024, default 8.
  int roi_margin_px = 8;

  /// ok, or an error naming the field, e.g. "depth.far_mm = 100: must be > near_mm = 150".
  Status validate() const;
};

/// Removal of a supporting plane (a table under the hand) from the hand's pixels, after the
/// depth cut. A table inside the depth cut is most of the foreground in a grasp from above: every
/// later stage (the forests above all) would spend most of its time on it, and the region of
/// interest would span it. The plane is found by RANSAC on a grid of the hand's pixels, in the
/// space (x, y, 1/depth), where a plane of the scene is a plane too (no intrinsics needed), and
/// refit by least squares on its inliers. It is removed only when it is large and nothing
/// much lies behind it (a table hides what is below it; a palm held up to the camera has its
/// forearm behind it and is too small anyway).
struct HOTRACK_EXPORT SupportPlaneOptions {
  /// Look for the plane; default true. SegmentedFrame::compute without plane options (its
  /// two-argument form) never removes one.
  bool enabled = true;
  /// A pixel within this depth of the plane, along its ray, is on the plane; mm, 1 to 100,
  /// default 10 (sensor noise is 1–4 mm at 0.3–1 m; a finger resting on the table shows its top
  /// 12–20 mm above it).
  double tolerance_mm = 10.0;
  /// The plane must hold at least this share of the image's pixels; 0 to 1, default 0.15
  /// (11520 px at 320×240). A hand held flat with its forearm is a plane too, of up to about
  /// 9000 px at 30 cm on that camera.
  double min_area_fraction = 0.15;
  /// ... and at least this share of the hand's kept pixels; 0 to 1, default 0.25.
  double min_inlier_fraction = 0.25;
  /// ... and something must lie in front of it (what it supports): at least this share of the
  /// image's pixels nearer than the plane; 0 to 1, default 0.005 (384 px at 320×240).
  double min_front_fraction = 0.005;
  /// Off-plane pixels behind the plane may be at most this share of those in front of it;
  /// 0 to 1, default 0.1.
  double max_behind_fraction = 0.1;
  /// RANSAC draws; 1 to 10000, default 64 (the table is usually most of the grid: 64 draws
  /// miss a plane of 30 % of the points with probability 0.2 %). Deterministic: the same
  /// frame gives the same plane.
  int iterations = 64;
  /// ok, or an error naming the field, e.g. "plane.tolerance_mm = 0: must be 1 to 100".
  Status validate() const;
};

/// Colour-based object segmentation (§3).
struct HOTRACK_EXPORT ObjectSegmentationOptions {
  /// The object's colour ranges; a pixel is object-coloured when it matches any of them (at most
  /// 8). Empty: no object is segmented and every kept pixel belongs to the hand.
  std::vector<HsvRange> colors;
  /// Radius of the elliptical opening that removes speckle from the colour mask; px, 0 (off) to
  /// 15, default 1 (a 3×3 cross).
  int open_radius_px = 1;
  /// Radius of the elliptical closing that fills small holes (specular glints, fingers' edges)
  /// after the opening; px, 0 (off) to 15, default 2.
  int close_radius_px = 2;
  /// 8-connected object blobs with fewer pixels are dropped (stray object-coloured spots on the
  /// hand, sleeve or background); >= 0, default 40.
  int min_blob_pixels = 40;

  /// ok, or an error naming the field, e.g. "object.colors[1].h_low = 200: must be 0 to 179".
  Status validate() const;
};

/// One frame after the depth range cut and the object segmentation. All images are width ×
/// height, row-major, tightly packed, and are 0 outside roi(). Reuse one SegmentedFrame from
/// frame to frame: once it has seen the largest frame size it does not allocate again (OpenCV's
/// morphology may still use its own scratch memory).
class HOTRACK_EXPORT SegmentedFrame {
 public:
  /// Cuts the depth to [near_mm, far_mm] (0 readings are invalid), finds the region of interest,
  /// thresholds the colour inside it, cleans the mask and removes the object's pixels from the
  /// hand depth. Object pixels are object-coloured pixels with a kept depth reading.
  ///
  /// Errors (invalid argument, outputs empty): an invalid frame or options — a null or empty
  /// depth image, a colour image of another size ("colour image is 320x200 but depth is
  /// 320x240") — or object colours given for a frame without colour. A frame without any depth
  /// reading in range is not an error here: the outputs are all zero and roi() is empty.
  Status compute(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
                 const ObjectSegmentationOptions& object_options);
  /// The same, then the supporting plane removed from the hand's pixels when plane_options
  /// finds one (SupportPlaneOptions), and roi() shrunk to what is left (with its margin).
  Status compute(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
                 const ObjectSegmentationOptions& object_options,
                 const SupportPlaneOptions& plane_options);

  /// After compute(): keeps only the hand that `finder` finds (hotrack/hand_region.h) among the
  /// hand and object pixels, drops the rest (torso, table, clutter, walls) and shrinks roi() to
  /// what is kept (with its margin). `region` receives what was found. With options.enabled
  /// false nothing changes (region->found is then true when any pixel is kept). Errors as
  /// HandRegionFinder::find; the outputs are then all zero.
  Status keepHandRegion(HandRegionFinder& finder, const CameraIntrinsics& camera,
                        const HandRegionOptions& options, const HandRegionHint& hint,
                        HandRegion* region);

  int width() const { return width_; }
  int height() const { return height_; }
  /// The bounding box of the kept pixels grown by roi_margin_px and clipped to the image; empty
  /// when no pixel was kept.
  const PixelRect& roi() const { return roi_; }
  /// Depth in mm of the hand's pixels (kept, not object), 0 elsewhere.
  const float* handDepthMm() const { return hand_depth_.data(); }
  /// Depth in mm of the object's pixels, 0 elsewhere.
  const float* objectDepthMm() const { return object_depth_.data(); }
  /// 255 at object pixels, 0 elsewhere.
  const std::uint8_t* objectMask() const { return object_mask_.data(); }
  int handPixelCount() const { return hand_pixels_; }
  int objectPixelCount() const { return object_pixels_; }
  /// Pixels removed as the supporting plane (0 when none was found or removal is off).
  int planePixelCount() const { return plane_pixels_; }
  /// Pixels dropped by keepHandRegion (0 before it or when it is off).
  int droppedPixelCount() const { return dropped_pixels_; }

 private:
  friend struct internal::SegmentationAccess;
  // compute() with plane options and keepHandRegion() without validating their options, camera
  // and frame, for a caller that has (segmentation/unchecked.h); the public ones validate, then
  // call these.
  Status computeUnchecked(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
                          const ObjectSegmentationOptions& object_options,
                          const SupportPlaneOptions& plane_options);
  Status keepHandRegionUnchecked(HandRegionFinder& finder, const CameraIntrinsics& camera,
                                 const HandRegionOptions& options, const HandRegionHint& hint,
                                 HandRegion* region);
  // The depth cut, the region of interest and the object's pixels, on a cleared frame.
  Status cut(const RgbdFrameView& frame, const DepthRangeOptions& depth_options,
             const ObjectSegmentationOptions& object_options);
  // The supporting plane's removal after cut() (support_plane.cc).
  void removePlane(const SupportPlaneOptions& plane_options);
  void resize(int width, int height);
  void clearRoi();
  // roi_ = the box [x_min, x_max] × [y_min, y_max] grown by margin_px, clipped to the image.
  void setRoiAround(int x_min, int x_max, int y_min, int y_max, int margin_px);

  int width_ = 0;
  int height_ = 0;
  PixelRect roi_;
  int hand_pixels_ = 0;
  int object_pixels_ = 0;
  int plane_pixels_ = 0;
  int dropped_pixels_ = 0;
  int margin_px_ = 0;  // the last compute()'s roi_margin_px
  std::vector<float> hand_depth_;
  std::vector<float> object_depth_;
  std::vector<std::uint8_t> object_mask_;
  // Scratch, kept to avoid allocating per frame.
  std::vector<std::uint8_t> hsv_;
  std::vector<std::uint8_t> scratch_mask_;
  std::vector<std::int32_t> blob_stack_;
  std::vector<std::int32_t> morphology_prefix_;
  std::vector<std::int32_t> blob_pixels_;
  std::vector<float> plane_points_;  // RANSAC grid: x, y, 1/d per point
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
