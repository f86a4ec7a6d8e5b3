// The allocation-free opening and closing equal cv::morphologyEx with the same elliptical
// element, pixel for pixel, on random masks inside random rectangles of a larger image, under
// the segmentation's precondition: the set pixels lie at least 2r + 1 inside the rectangle and
// nothing outside it is set (it is the mask's bounding box grown by that much), so how either
// treats the rectangle's border does not matter.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "segmentation/binary_morphology.h"

namespace hotrack::internal {
namespace {

TEST(BinaryMorphology, EqualsOpenCvOpeningAndClosing) {
  std::mt19937 rng(7);
  const int width = 97, height = 61;
  std::vector<std::int32_t> prefix;
  int cases = 0, differing = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<std::uint8_t> mask(std::size_t(width) * height), scratch(mask.size(), 0);
    // Blobs and speckle, so both operations have something to remove and to fill.
    const double density = std::uniform_real_distribution<double>(0.2, 0.8)(rng);
    for (auto& m : mask) m = std::bernoulli_distribution(density)(rng) ? 255 : 0;
    cv::Mat whole(height, width, CV_8UC1, mask.data());
    cv::GaussianBlur(whole, whole, cv::Size(5, 5), 1.5);
    cv::threshold(whole, whole, 127, 255, cv::THRESH_BINARY);
    PixelRect rect;
    rect.x = std::uniform_int_distribution<int>(0, 30)(rng);
    rect.y = std::uniform_int_distribution<int>(0, 20)(rng);
    rect.width = std::uniform_int_distribution<int>(1, width - rect.x)(rng);
    rect.height = std::uniform_int_distribution<int>(1, height - rect.y)(rng);
    for (int radius : {1, 2, 3, 5, 8}) {
      std::vector<std::uint8_t> inside = mask;
      const int g = 2 * radius + 1;
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          const bool in = x >= rect.x + g && x < rect.x + rect.width - g && y >= rect.y + g &&
                          y < rect.y + rect.height - g;
          if (!in) inside[std::size_t(y) * width + x] = 0;
        }
      }
      for (MorphologyOp op : {MorphologyOp::kOpen, MorphologyOp::kClose}) {
        std::vector<std::uint8_t> ours = inside;
        binaryMorphology(ours.data(), scratch.data(), width, rect, op, radius, &prefix);
        std::vector<std::uint8_t> theirs = inside;
        cv::Mat t(height, width, CV_8UC1, theirs.data());
        const cv::Rect r(rect.x, rect.y, rect.width, rect.height);
        cv::Mat roi = t(r), out;
        const cv::Mat kernel = cv::getStructuringElement(
            cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
        cv::morphologyEx(roi, out, op == MorphologyOp::kOpen ? cv::MORPH_OPEN : cv::MORPH_CLOSE,
                         kernel);
        out.copyTo(roi);
        ++cases;
        differing += ours != theirs;
        EXPECT_EQ(ours, theirs) << "trial " << trial << " radius " << radius << " op "
                                << int(op) << " rect " << rect.x << "," << rect.y << " "
                                << rect.width << "x" << rect.height;
      }
    }
  }
  EXPECT_EQ(differing, 0) << "of " << cases;
}

TEST(BinaryMorphology, RadiusZeroAndEmptyRectDoNothing) {
  std::vector<std::uint8_t> mask = {0, 255, 0, 255, 255, 0}, scratch(6, 0), before = mask;
  std::vector<std::int32_t> prefix;
  PixelRect rect{0, 0, 3, 2};
  binaryMorphology(mask.data(), scratch.data(), 3, rect, MorphologyOp::kOpen, 0, &prefix);
  EXPECT_EQ(mask, before);
  binaryMorphology(mask.data(), scratch.data(), 3, PixelRect{}, MorphologyOp::kClose, 2, &prefix);
  EXPECT_EQ(mask, before);
}

}  // namespace
}  // namespace hotrack::internal
