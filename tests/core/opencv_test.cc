// Tests of hotrack/opencv.h: zero-copy conversion between cv::Mat and RgbdFrameView.
#include <gtest/gtest.h>
#include <hotrack/opencv.h>

#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

namespace {

using hotrack::RgbdFrameView;
using hotrack::StatusCode;

cv::Mat rampDepth(int rows, int cols) {
  cv::Mat depth(rows, cols, CV_16UC1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) depth.at<std::uint16_t>(y, x) = std::uint16_t(1000 * y + x);
  return depth;
}

cv::Mat rampColor(int rows, int cols) {
  cv::Mat color(rows, cols, CV_8UC3);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      color.at<cv::Vec3b>(y, x) = cv::Vec3b(std::uint8_t(x), std::uint8_t(y), std::uint8_t(x + y));
  return color;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(FrameViewFromMats, IsZeroCopy) {
  const cv::Mat depth = rampDepth(48, 64);
  const cv::Mat color = rampColor(48, 64);
  const hotrack::Expected<RgbdFrameView> v =
      hotrack::frameViewFromMats(depth, color, 0.125, 3.5, 17);
  ASSERT_TRUE(v.ok()) << v.status().toString();
  EXPECT_EQ(static_cast<const void*>(v->depth.data), static_cast<const void*>(depth.data));
  EXPECT_EQ(static_cast<const void*>(v->color.data), static_cast<const void*>(color.data));
  EXPECT_EQ(v->depth.width, 64);
  EXPECT_EQ(v->depth.height, 48);
  EXPECT_EQ(v->depth.strideBytes(), 128u);
  EXPECT_EQ(v->color.width, 64);
  EXPECT_EQ(v->color.height, 48);
  EXPECT_EQ(v->color.strideBytes(), 192u);
  EXPECT_EQ(v->depth_scale_mm, 0.125);
  EXPECT_EQ(v->timestamp_s, 3.5);
  EXPECT_EQ(v->index, 17);
  EXPECT_EQ(v->depth.at(5, 7), 7005);
  EXPECT_DOUBLE_EQ(v->depthMm(5, 7), 7005 * 0.125);
}

TEST(FrameViewFromMats, DefaultsWithoutColour) {
  const cv::Mat depth = rampDepth(4, 5);
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(depth, cv::Mat());
  ASSERT_TRUE(v.ok()) << v.status().toString();
  EXPECT_TRUE(v->color.empty());
  EXPECT_EQ(v->depth_scale_mm, 1.0);
  EXPECT_EQ(v->timestamp_s, 0.0);
  EXPECT_EQ(v->index, -1);
}

TEST(FrameViewFromMats, RespectsTheStrideOfARoi) {
  const cv::Mat full_depth = rampDepth(40, 60);
  const cv::Mat full_color = rampColor(40, 60);
  const cv::Rect roi(7, 5, 20, 10);
  const cv::Mat depth = full_depth(roi);
  const cv::Mat color = full_color(roi);
  ASSERT_FALSE(depth.isContinuous());

  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(depth, color);
  ASSERT_TRUE(v.ok()) << v.status().toString();
  EXPECT_EQ(v->depth.width, 20);
  EXPECT_EQ(v->depth.height, 10);
  EXPECT_EQ(v->depth.strideBytes(), 120u);  // the parent's row: 60 · 2
  EXPECT_EQ(v->color.strideBytes(), 180u);  // 60 · 3
  EXPECT_EQ(static_cast<const void*>(v->depth.data), static_cast<const void*>(depth.data));
  EXPECT_EQ(static_cast<const void*>(v->color.data), static_cast<const void*>(color.data));
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 20; ++x) {
      ASSERT_EQ(v->depth.at(x, y), full_depth.at<std::uint16_t>(y + 5, x + 7)) << x << "," << y;
      const std::uint8_t* px = v->color.row(y) + 3 * x;
      const cv::Vec3b expected = full_color.at<cv::Vec3b>(y + 5, x + 7);
      ASSERT_EQ(px[0], expected[0]);
      ASSERT_EQ(px[1], expected[1]);
      ASSERT_EQ(px[2], expected[2]);
    }
  }
}

TEST(FrameViewFromMats, RejectsAnEmptyDepth) {
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(cv::Mat(), rampColor(4, 4));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(v.status().message(), "depth")) << v.status().message();
  EXPECT_TRUE(contains(v.status().message(), "empty")) << v.status().message();
}

TEST(FrameViewFromMats, RejectsAnEightBitDepth) {
  const cv::Mat depth(4, 4, CV_8UC1, cv::Scalar(3));
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(depth, cv::Mat());
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(v.status().message(), "CV_16UC1")) << v.status().message();
  EXPECT_TRUE(contains(v.status().message(), "depth")) << v.status().message();
}

TEST(FrameViewFromMats, RejectsAThreeChannelDepth) {
  const cv::Mat depth(4, 4, CV_16UC3, cv::Scalar(1, 2, 3));
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(depth, cv::Mat());
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(v.status().message(), "CV_16UC1")) << v.status().message();
  EXPECT_TRUE(contains(v.status().message(), "3 channel")) << v.status().message();
}

TEST(FrameViewFromMats, RejectsAFourChannelColour) {
  const cv::Mat color(4, 4, CV_8UC4, cv::Scalar(1, 2, 3, 4));
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(rampDepth(4, 4), color);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(v.status().message(), "colour")) << v.status().message();
  EXPECT_TRUE(contains(v.status().message(), "CV_8UC3")) << v.status().message();
}

TEST(FrameViewFromMats, RejectsAColourOfAnotherSize) {
  const hotrack::Expected<RgbdFrameView> v =
      hotrack::frameViewFromMats(rampDepth(48, 64), rampColor(24, 32));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(v.status().message(), "colour")) << v.status().message();
  EXPECT_TRUE(contains(v.status().message(), "32x24")) << v.status().message();
  EXPECT_TRUE(contains(v.status().message(), "64x48")) << v.status().message();
}

TEST(FrameViewFromMats, RejectsABadScaleOrTimestamp) {
  const cv::Mat depth = rampDepth(4, 4);
  const hotrack::Expected<RgbdFrameView> scale = hotrack::frameViewFromMats(depth, cv::Mat(), 0.0);
  ASSERT_FALSE(scale.ok());
  EXPECT_TRUE(contains(scale.status().message(), "depth_scale_mm")) << scale.status().message();
  const hotrack::Expected<RgbdFrameView> time =
      hotrack::frameViewFromMats(depth, cv::Mat(), 1.0, std::numeric_limits<double>::quiet_NaN());
  ASSERT_FALSE(time.ok());
  EXPECT_TRUE(contains(time.status().message(), "timestamp")) << time.status().message();
}

TEST(DepthMat, WrapsWithoutCopying) {
  const cv::Mat depth = rampDepth(6, 9);
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(depth, cv::Mat());
  ASSERT_TRUE(v.ok());
  const cv::Mat wrapped = hotrack::depthMat(*v);
  EXPECT_EQ(wrapped.type(), CV_16UC1);
  EXPECT_EQ(wrapped.rows, 6);
  EXPECT_EQ(wrapped.cols, 9);
  EXPECT_EQ(wrapped.data, depth.data);
  EXPECT_EQ(wrapped.step[0], depth.step[0]);
  EXPECT_EQ(cv::norm(wrapped, depth, cv::NORM_INF), 0.0);
}

TEST(DepthMat, KeepsTheStrideOfAView) {
  const cv::Mat full = rampDepth(20, 30);
  const cv::Mat roi = full(cv::Rect(3, 4, 10, 8));
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(roi, cv::Mat());
  ASSERT_TRUE(v.ok());
  const cv::Mat wrapped = hotrack::depthMat(*v);
  EXPECT_EQ(wrapped.data, roi.data);
  EXPECT_EQ(wrapped.step[0], 60u);
  EXPECT_EQ(wrapped.at<std::uint16_t>(7, 9), full.at<std::uint16_t>(11, 12));
  EXPECT_EQ(cv::norm(wrapped, roi, cv::NORM_INF), 0.0);
}

TEST(DepthMat, OfAPackedViewWithZeroStride) {
  std::uint16_t pixels[6] = {1, 2, 3, 4, 5, 6};
  RgbdFrameView v;
  v.depth.data = pixels;
  v.depth.width = 3;
  v.depth.height = 2;
  const cv::Mat wrapped = hotrack::depthMat(v);
  EXPECT_EQ(static_cast<const void*>(wrapped.data), static_cast<const void*>(pixels));
  EXPECT_EQ(wrapped.step[0], 6u);
  EXPECT_EQ(wrapped.at<std::uint16_t>(1, 0), 4);
  EXPECT_EQ(wrapped.at<std::uint16_t>(1, 2), 6);
}

TEST(ColorMat, WrapsWithoutCopying) {
  const cv::Mat depth = rampDepth(6, 9);
  const cv::Mat color = rampColor(6, 9);
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(depth, color);
  ASSERT_TRUE(v.ok());
  const cv::Mat wrapped = hotrack::colorMat(*v);
  EXPECT_EQ(wrapped.type(), CV_8UC3);
  EXPECT_EQ(wrapped.rows, 6);
  EXPECT_EQ(wrapped.cols, 9);
  EXPECT_EQ(wrapped.data, color.data);
  EXPECT_EQ(wrapped.step[0], color.step[0]);
  EXPECT_EQ(cv::norm(wrapped, color, cv::NORM_INF), 0.0);
}

TEST(ColorMat, OfAViewWithoutColourIsEmpty) {
  const cv::Mat depth = rampDepth(6, 9);
  const hotrack::Expected<RgbdFrameView> v = hotrack::frameViewFromMats(depth, cv::Mat());
  ASSERT_TRUE(v.ok());
  const cv::Mat wrapped = hotrack::colorMat(*v);
  EXPECT_TRUE(wrapped.empty());
  EXPECT_EQ(wrapped.data, nullptr);
}

TEST(OpenCvInterop, RoundTripThroughAnRgbdFrame) {
  hotrack::RgbdFrame frame;
  frame.resize(5, 4, true);
  for (int i = 0; i < 20; ++i) frame.depthData()[i] = std::uint16_t(i + 1);
  for (int i = 0; i < 60; ++i) frame.colorData()[i] = std::uint8_t(i);
  const RgbdFrameView v = frame.view();
  const cv::Mat d = hotrack::depthMat(v);
  const cv::Mat c = hotrack::colorMat(v);
  EXPECT_EQ(static_cast<const void*>(d.data), static_cast<const void*>(frame.depthData()));
  EXPECT_EQ(static_cast<const void*>(c.data), static_cast<const void*>(frame.colorData()));
  EXPECT_EQ(d.at<std::uint16_t>(2, 3), 14);
  EXPECT_EQ(c.at<cv::Vec3b>(1, 2)[1], 22);  // byte (1·5 + 2)·3 + 1

  const hotrack::Expected<RgbdFrameView> back = hotrack::frameViewFromMats(d, c);
  ASSERT_TRUE(back.ok()) << back.status().toString();
  EXPECT_EQ(back->depth.data, v.depth.data);
  EXPECT_EQ(back->color.data, v.color.data);
}

}  // namespace
