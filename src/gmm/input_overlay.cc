// A picture of the input stage: the segmented depth with the data Gaussians over it.
#include "hotrack/input_overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

// BGR per label: background, arm, palm, thumb, index, middle, ring, little, object, hand.
const cv::Scalar kLabelColors[] = {
    {80, 80, 80},  {0, 128, 255}, {0, 255, 0},   {255, 0, 255}, {255, 255, 0},
    {0, 255, 255}, {255, 128, 0}, {128, 0, 255}, {0, 0, 255},   {0, 255, 0},
};

void drawMixture(const DataMixture& m, int scale, cv::Mat* image) {
  for (int i = 0; i < m.size(); ++i) {
    const int label = std::min<int>(m.label()[i], kDataLabelHand);
    const cv::Point centre(static_cast<int>(std::lround((m.u()[i] + 0.5f) * scale - 0.5f)),
                           static_cast<int>(std::lround((m.v()[i] + 0.5f) * scale - 0.5f)));
    // σ = a/2 is half the leaf's side in pixels.
    const int radius = std::max(1, static_cast<int>(std::lround(0.5 * m.sidePx()[i] * scale)));
    cv::circle(*image, centre, radius, kLabelColors[label], 1, cv::LINE_AA);
  }
}

}  // namespace

Expected<cv::Mat> drawInputOverlay(const SegmentedFrame& segmented, const DataMixture& hand,
                                   const DataMixture& object, int scale) {
  if (scale < 1 || scale > 8)
    return invalidArgument("overlay scale = " + std::to_string(scale) + ": must be 1 to 8");
  const int w = segmented.width(), h = segmented.height();
  if (w <= 0 || h <= 0) return invalidArgument("overlay: the segmented frame is empty");
  // Grey from the kept depth, scaled over its own range: near bright, far dark, none black.
  float lo = 0, hi = 0;
  bool any = false;
  for (int i = 0; i < w * h; ++i) {
    const float z = std::max(segmented.handDepthMm()[i], segmented.objectDepthMm()[i]);
    if (z <= 0) continue;
    lo = any ? std::min(lo, z) : z;
    hi = any ? std::max(hi, z) : z;
    any = true;
  }
  cv::Mat small(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      const float z = std::max(segmented.handDepthMm()[i], segmented.objectDepthMm()[i]);
      if (z <= 0) continue;
      const auto g =
          static_cast<std::uint8_t>(255.0f - 175.0f * (z - lo) / std::max(hi - lo, 1.0f));
      cv::Vec3b& p = small.at<cv::Vec3b>(y, x);
      p = segmented.objectMask()[i] ? cv::Vec3b(g, std::uint8_t(g / 2), std::uint8_t(g / 2))
                                    : cv::Vec3b(g, g, g);
    }
  }
  cv::Mat image;
  cv::resize(small, image, cv::Size(w * scale, h * scale), 0, 0, cv::INTER_NEAREST);
  drawMixture(hand, scale, &image);
  drawMixture(object, scale, &image);
  return image;
}

Expected<cv::Mat> drawInputRegions(const std::vector<std::uint8_t>& classes, int width,
                                   int height, const HandRegion& region,
                                   const CameraIntrinsics& camera) {
  if (width <= 0 || height <= 0 || classes.size() != std::size_t(width) * std::size_t(height))
    return invalidArgument("drawInputRegions: " + std::to_string(classes.size()) +
                           " classes for a " + std::to_string(width) + "x" +
                           std::to_string(height) + " image");
  // BGR per InputRegionClass: none, rest, hand, arm, object.
  const cv::Vec3b colors[] = {{0, 0, 0}, {70, 70, 70}, {0, 220, 0}, {0, 140, 255}, {0, 0, 255}};
  cv::Mat out(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint8_t c = classes[std::size_t(y) * std::size_t(width) + std::size_t(x)];
      out.at<cv::Vec3b>(y, x) = colors[std::min<int>(c, 4)];
    }
  }
  if (region.found) {
    const PixelRect& b = region.box;
    cv::rectangle(out, cv::Rect(b.x, b.y, b.width, b.height), cv::Scalar(255, 255, 255), 1);
    if (region.centre_mm.z() > 0 && camera.fx > 0) {
      const Eigen::Vector2d c = camera.project(region.centre_mm);
      cv::drawMarker(out, cv::Point(int(std::lround(c.x())), int(std::lround(c.y()))),
                     cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 12, 2);
    }
  }
  return out;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
