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

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
