// Tests of hotrack/frame.h: DepthImageView / ColorImageView addressing, RgbdFrameView
// validation and RgbdFrame buffers.
#include <gtest/gtest.h>
#include <hotrack/frame.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace {

using hotrack::RgbdFrame;
using hotrack::RgbdFrameView;
using hotrack::StatusCode;

// A tightly packed w×h depth buffer and a matching colour buffer.
struct Images {
  Images(int w, int h)
      : width(w), height(h), depth(std::size_t(w) * h), color(std::size_t(w) * h * 3) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) depth[std::size_t(y) * w + x] = std::uint16_t(1000 + 10 * y + x);
  }
  RgbdFrameView view(bool with_color) const {
    RgbdFrameView v;
    v.depth.data = depth.data();
    v.depth.width = width;
    v.depth.height = height;
    if (with_color) {
      v.color.data = color.data();
      v.color.width = width;
      v.color.height = height;
    }
    return v;
  }
  int width;
  int height;
  std::vector<std::uint16_t> depth;
  std::vector<std::uint8_t> color;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(RgbdFrameView, ValidFrameIsOk) {
  const Images img(8, 6);
  const hotrack::Status with = img.view(true).validate();
  EXPECT_TRUE(with.ok()) << with.toString();
  const hotrack::Status without = img.view(false).validate();
  EXPECT_TRUE(without.ok()) << without.toString();
  EXPECT_TRUE(img.view(true).validate(8, 6).ok());
}

TEST(RgbdFrameView, DefaultsAndDefaultIsInvalid) {
  const RgbdFrameView v;
  EXPECT_EQ(v.depth_scale_mm, 1.0);
  EXPECT_EQ(v.timestamp_s, 0.0);
  EXPECT_EQ(v.index, -1);
  EXPECT_TRUE(v.color.empty());
  EXPECT_FALSE(v.validate().ok());
}

TEST(RgbdFrameView, RejectsNullDepth) {
  const Images img(8, 6);
  RgbdFrameView v = img.view(true);
  v.depth.data = nullptr;
  const hotrack::Status s = v.validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "depth")) << s.message();
  EXPECT_TRUE(contains(s.message(), "null")) << s.message();
}

TEST(RgbdFrameView, RejectsZeroSize) {
  const Images img(8, 6);
  for (int which = 0; which < 3; ++which) {
    SCOPED_TRACE(which);
    RgbdFrameView v = img.view(false);
    if (which == 0) v.depth.width = 0;
    if (which == 1) v.depth.height = 0;
    if (which == 2) v.depth.width = -4;
    const hotrack::Status s = v.validate();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(contains(s.message(), "empty")) << s.message();
    EXPECT_TRUE(
        contains(s.message(), std::to_string(v.depth.width) + "x" + std::to_string(v.depth.height)))
        << s.message();
  }
}

TEST(RgbdFrameView, RejectsAStrideShorterThanARow) {
  const Images img(8, 6);
  RgbdFrameView v = img.view(false);
  v.depth.stride_bytes = 15;  // a row is 16 bytes
  const hotrack::Status s = v.validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "stride")) << s.message();
  EXPECT_TRUE(contains(s.message(), "15")) << s.message();
  EXPECT_TRUE(contains(s.message(), "16")) << s.message();

  v.depth.stride_bytes = 16;  // exactly a row
  EXPECT_TRUE(v.validate().ok());
  v.depth.stride_bytes = 0;  // packed
  EXPECT_TRUE(v.validate().ok());
}

// 16-bit rows at odd byte offsets would be read misaligned (undefined behaviour; found by
// tests/fuzz/tracker_fuzz.cc, regression inputs corpus/tracker/crash-*-depth*).
TEST(RgbdFrameView, RejectsAnOddDepthStrideOrAMisalignedDepthImage) {
  const Images img(8, 6);
  std::vector<std::uint16_t> padded(std::size_t(9) * 6 + 1);
  RgbdFrameView v = img.view(false);
  v.depth.data = padded.data();
  v.depth.stride_bytes = 17;  // a row is 16 bytes
  hotrack::Status s = v.validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "stride 17 bytes is odd")) << s.message();
  v.depth.stride_bytes = 18;
  EXPECT_TRUE(v.validate().ok());

  v.depth.data = reinterpret_cast<const std::uint16_t*>(
      reinterpret_cast<const unsigned char*>(padded.data()) + 1);
  s = v.validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "2-byte aligned")) << s.message();
}

TEST(RgbdFrameView, RejectsAColourStrideShorterThanARow) {
  const Images img(8, 6);
  RgbdFrameView v = img.view(true);
  v.color.stride_bytes = 23;  // a row is 24 bytes
  const hotrack::Status s = v.validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "colour stride")) << s.message();
  v.color.stride_bytes = 24;
  EXPECT_TRUE(v.validate().ok());
}

TEST(RgbdFrameView, RejectsANonPositiveOrNonFiniteScale) {
  const Images img(8, 6);
  for (double scale : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(scale);
    RgbdFrameView v = img.view(false);
    v.depth_scale_mm = scale;
    const hotrack::Status s = v.validate();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(contains(s.message(), "depth_scale_mm")) << s.message();
  }
  RgbdFrameView v = img.view(false);
  v.depth_scale_mm = 0.125;
  EXPECT_TRUE(v.validate().ok());
}

TEST(RgbdFrameView, RejectsAColourImageOfAnotherSize) {
  const Images img(8, 6);
  for (int which = 0; which < 2; ++which) {
    SCOPED_TRACE(which);
    RgbdFrameView v = img.view(true);
    if (which == 0) v.color.width = 7;
    if (which == 1) v.color.height = 12;
    const hotrack::Status s = v.validate();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(contains(s.message(), "colour")) << s.message();
    EXPECT_TRUE(
        contains(s.message(), std::to_string(v.color.width) + "x" + std::to_string(v.color.height)))
        << s.message();
    EXPECT_TRUE(contains(s.message(), "8x6")) << s.message();
  }
}

TEST(RgbdFrameView, RejectsANonFiniteTimestamp) {
  const Images img(8, 6);
  for (double t :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(t);
    RgbdFrameView v = img.view(true);
    v.timestamp_s = t;
    const hotrack::Status s = v.validate();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(contains(s.message(), "timestamp")) << s.message();
  }
  RgbdFrameView v = img.view(true);
  v.timestamp_s = -3.5;  // finite, even negative, is allowed
  EXPECT_TRUE(v.validate().ok());
}

TEST(RgbdFrameView, ValidateWithSizeRejectsAWrongSize) {
  const Images img(8, 6);
  const RgbdFrameView v = img.view(true);
  EXPECT_TRUE(v.validate(8, 6).ok());
  const hotrack::Status s = v.validate(640, 480);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "8x6")) << s.message();
  EXPECT_TRUE(contains(s.message(), "640x480")) << s.message();
  EXPECT_FALSE(v.validate(6, 8).ok());
  EXPECT_FALSE(v.validate(8, 7).ok());
}

TEST(RgbdFrameView, ValidateWithSizeStillChecksTheRest) {
  const Images img(8, 6);
  RgbdFrameView v = img.view(false);
  v.depth_scale_mm = -1;
  const hotrack::Status s = v.validate(8, 6);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.message(), "depth_scale_mm")) << s.message();
}

TEST(RgbdFrameView, DepthMmAppliesTheScale) {
  const Images img(8, 6);
  RgbdFrameView v = img.view(false);
  EXPECT_EQ(v.depth.at(3, 2), 1023);
  EXPECT_DOUBLE_EQ(v.depthMm(3, 2), 1023.0);
  v.depth_scale_mm = 0.125;
  EXPECT_DOUBLE_EQ(v.depthMm(3, 2), 127.875);
  v.depth_scale_mm = 2.0;
  EXPECT_DOUBLE_EQ(v.depthMm(7, 5), 2.0 * 1057);
}

TEST(RgbdFrameView, DepthMmOfNoReadingIsZero) {
  Images img(4, 4);
  img.depth[5] = 0;  // (1, 1)
  RgbdFrameView v = img.view(false);
  v.depth_scale_mm = 0.25;
  EXPECT_EQ(v.depthMm(1, 1), 0.0);
}

TEST(DepthImageView, PackedStrideIsTwiceTheWidth) {
  hotrack::DepthImageView d;
  d.width = 13;
  EXPECT_EQ(d.strideBytes(), 26u);
  d.stride_bytes = 64;
  EXPECT_EQ(d.strideBytes(), 64u);
}

TEST(ColorImageView, PackedStrideIsThreeTimesTheWidth) {
  hotrack::ColorImageView c;
  EXPECT_TRUE(c.empty());
  c.width = 13;
  EXPECT_EQ(c.strideBytes(), 39u);
  c.stride_bytes = 48;
  EXPECT_EQ(c.strideBytes(), 48u);
}

TEST(DepthImageView, StridedViewAddressesRows) {
  // A 5×4 view into a buffer whose rows are 7 values (14 bytes) long, starting at column 1.
  constexpr int kBufferWidth = 7;
  std::vector<std::uint16_t> buffer(kBufferWidth * 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < kBufferWidth; ++x)
      buffer[y * kBufferWidth + x] = std::uint16_t(100 * y + x);

  RgbdFrameView v;
  v.depth.data = buffer.data() + 1;
  v.depth.width = 5;
  v.depth.height = 4;
  v.depth.stride_bytes = kBufferWidth * sizeof(std::uint16_t);
  ASSERT_TRUE(v.validate().ok()) << v.validate().toString();
  for (int y = 0; y < 4; ++y) {
    EXPECT_EQ(v.depth.row(y), buffer.data() + y * kBufferWidth + 1);
    for (int x = 0; x < 5; ++x) EXPECT_EQ(v.depth.at(x, y), 100 * y + x + 1) << x << "," << y;
  }
  v.depth_scale_mm = 0.5;
  EXPECT_DOUBLE_EQ(v.depthMm(4, 3), 0.5 * 305);
}

TEST(DepthImageView, StrideWithPaddingThatIsNotAWholePixel) {
  // Rows of 3 pixels padded to 10 bytes (e.g. an odd alignment from a driver).
  std::vector<unsigned char> bytes(10 * 3, 0);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      const std::uint16_t value = std::uint16_t(10 * y + x + 1);
      std::memcpy(bytes.data() + 10 * y + 2 * x, &value, 2);
    }
  hotrack::DepthImageView d;
  // 10 is even, so every row stays 2-byte aligned.
  d.data = reinterpret_cast<const std::uint16_t*>(bytes.data());
  d.width = 3;
  d.height = 3;
  d.stride_bytes = 10;
  EXPECT_EQ(reinterpret_cast<const unsigned char*>(d.row(2)), bytes.data() + 20);
  EXPECT_EQ(d.at(2, 1), 13);
  EXPECT_EQ(d.at(0, 2), 21);
}

TEST(ColorImageView, StridedViewAddressesRows) {
  constexpr std::size_t kStride = 32;
  std::vector<std::uint8_t> buffer(kStride * 5);
  hotrack::ColorImageView c;
  c.data = buffer.data();
  c.width = 6;
  c.height = 5;
  c.stride_bytes = kStride;
  EXPECT_FALSE(c.empty());
  for (int y = 0; y < 5; ++y) EXPECT_EQ(c.row(y), buffer.data() + y * kStride);
}

TEST(RgbdFrame, DefaultIsEmpty) {
  const RgbdFrame f;
  EXPECT_EQ(f.width(), 0);
  EXPECT_EQ(f.height(), 0);
  EXPECT_FALSE(f.hasColor());
  EXPECT_EQ(f.colorData(), nullptr);
  EXPECT_EQ(f.depth_scale_mm, 1.0);
  EXPECT_EQ(f.timestamp_s, 0.0);
  EXPECT_EQ(f.index, -1);
  const RgbdFrameView v = f.view();
  EXPECT_EQ(v.depth.data, nullptr);
  EXPECT_FALSE(v.validate().ok());
}

TEST(RgbdFrame, ResizeSetsSizeAndColour) {
  RgbdFrame f;
  f.resize(16, 9, true);
  EXPECT_EQ(f.width(), 16);
  EXPECT_EQ(f.height(), 9);
  EXPECT_TRUE(f.hasColor());
  EXPECT_NE(f.depthData(), nullptr);
  EXPECT_NE(f.colorData(), nullptr);

  f.resize(16, 9, false);
  EXPECT_FALSE(f.hasColor());
  EXPECT_EQ(f.colorData(), nullptr);
  EXPECT_EQ(static_cast<const RgbdFrame&>(f).colorData(), nullptr);
}

TEST(RgbdFrame, ResizeToNegativeIsEmpty) {
  RgbdFrame f;
  f.resize(-3, 5, true);
  EXPECT_EQ(f.width(), 0);
  EXPECT_FALSE(f.hasColor());
  EXPECT_FALSE(f.view().validate().ok());
}

TEST(RgbdFrame, ResizeKeepsTheBuffers) {
  RgbdFrame f;
  f.resize(64, 48, true);
  const std::uint16_t* depth = f.depthData();
  const std::uint8_t* color = f.colorData();
  f.depthData()[0] = 4321;
  f.colorData()[0] = 77;

  // Same size: nothing moves, the pixels are kept.
  f.resize(64, 48, true);
  EXPECT_EQ(f.depthData(), depth);
  EXPECT_EQ(f.colorData(), color);
  EXPECT_EQ(f.depthData()[0], 4321);
  EXPECT_EQ(f.colorData()[0], 77);

  // Smaller: std::vector never reallocates when shrinking.
  f.resize(32, 24, true);
  EXPECT_EQ(f.width(), 32);
  EXPECT_EQ(f.height(), 24);
  EXPECT_EQ(f.depthData(), depth);
  EXPECT_EQ(f.colorData(), color);

  // Back to the original size: within capacity, so still no reallocation.
  f.resize(64, 48, true);
  EXPECT_EQ(f.depthData(), depth);
  EXPECT_EQ(f.colorData(), color);

  // Dropping colour and getting it back reuses the colour capacity too (clear() keeps it).
  f.resize(64, 48, false);
  EXPECT_EQ(f.depthData(), depth);
  // Had the colour buffer been freed, this same-size block would likely take its place and
  // the colour would come back elsewhere.
  const std::vector<std::uint8_t> blocker(64 * 48 * 3);
  f.resize(64, 48, true);
  EXPECT_EQ(f.colorData(), color);
  EXPECT_NE(f.colorData(), blocker.data());
}

TEST(RgbdFrame, ViewReflectsTheFrame) {
  RgbdFrame f;
  f.resize(10, 7, true);
  f.depth_scale_mm = 0.125;
  f.timestamp_s = 12.5;
  f.index = 42;
  for (int i = 0; i < 70; ++i) f.depthData()[i] = std::uint16_t(i * 8);

  const RgbdFrameView v = f.view();
  EXPECT_EQ(v.depth.data, f.depthData());
  EXPECT_EQ(v.depth.width, 10);
  EXPECT_EQ(v.depth.height, 7);
  EXPECT_EQ(v.depth.strideBytes(), 20u);
  EXPECT_EQ(v.color.data, f.colorData());
  EXPECT_FALSE(v.color.empty());
  EXPECT_EQ(v.color.width, 10);
  EXPECT_EQ(v.color.height, 7);
  EXPECT_EQ(v.color.strideBytes(), 30u);
  EXPECT_EQ(v.depth_scale_mm, 0.125);
  EXPECT_EQ(v.timestamp_s, 12.5);
  EXPECT_EQ(v.index, 42);
  const hotrack::Status s = v.validate(10, 7);
  EXPECT_TRUE(s.ok()) << s.toString();
  EXPECT_EQ(v.depth.at(3, 2), 23 * 8);
  EXPECT_DOUBLE_EQ(v.depthMm(3, 2), 23.0);

  f.resize(10, 7, false);
  const RgbdFrameView no_color = f.view();
  EXPECT_TRUE(no_color.color.empty());
  EXPECT_EQ(no_color.color.width, 0);
  EXPECT_EQ(no_color.color.height, 0);
  EXPECT_TRUE(no_color.validate().ok());
}

TEST(RgbdFrame, ViewOfAnInvalidScaleIsRejected) {
  RgbdFrame f;
  f.resize(4, 4, false);
  f.depth_scale_mm = 0.0;
  EXPECT_FALSE(f.view().validate().ok());
}

}  // namespace
