// hotrack/opencv.h — zero-copy interop between hotrack frames and cv::Mat (header only).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "hotrack/frame.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// A frame view over OpenCV images, nothing copied: depth must be CV_16UC1; colour, if not
/// empty, CV_8UC3 BGR of the same size. The Mats must outlive the view.
inline Expected<RgbdFrameView> frameViewFromMats(const cv::Mat& depth, const cv::Mat& color,
                                                 double depth_scale_mm = 1.0,
                                                 double timestamp_s = 0.0,
                                                 std::int64_t index = -1) {
  if (depth.empty()) return invalidArgument("depth image is empty");
  if (depth.type() != CV_16UC1)
    return invalidArgument("depth image must be CV_16UC1 (16-bit, 1 channel), got type " +
                           std::to_string(depth.type()) + " with " +
                           std::to_string(depth.channels()) + " channel(s)");
  RgbdFrameView view;
  view.depth.data = depth.ptr<std::uint16_t>();
  view.depth.width = depth.cols;
  view.depth.height = depth.rows;
  view.depth.stride_bytes = depth.step[0];
  if (!color.empty()) {
    if (color.type() != CV_8UC3)
      return invalidArgument("colour image must be CV_8UC3 (8-bit BGR), got type " +
                             std::to_string(color.type()));
    view.color.data = color.ptr<std::uint8_t>();
    view.color.width = color.cols;
    view.color.height = color.rows;
    view.color.stride_bytes = color.step[0];
  }
  view.depth_scale_mm = depth_scale_mm;
  view.timestamp_s = timestamp_s;
  view.index = index;
  Status status = view.validate();
  if (!status.ok()) return status;
  return view;
}

/// A CV_16UC1 Mat header over the view's depth pixels (no copy; read it, do not write it).
inline cv::Mat depthMat(const RgbdFrameView& view) {
  return cv::Mat(view.depth.height, view.depth.width, CV_16UC1,
                 const_cast<std::uint16_t*>(view.depth.data), view.depth.strideBytes());
}

/// A CV_8UC3 Mat header over the view's colour pixels, or an empty Mat when there is none.
inline cv::Mat colorMat(const RgbdFrameView& view) {
  if (view.color.empty()) return cv::Mat();
  return cv::Mat(view.color.height, view.color.width, CV_8UC3,
                 const_cast<std::uint8_t*>(view.color.data), view.color.strideBytes());
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
