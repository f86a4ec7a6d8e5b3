// The PNG header reader (src/io/png_header.h): what the frame readers check before decoding.
#include "io/png_header.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace {

using hotrack::StatusCode;
using hotrack::internal::kPngHeaderBytes;
using hotrack::internal::parsePngHeader;
using hotrack::internal::pngCrc32;
using Bytes = std::vector<std::uint8_t>;

Bytes encodePng(const cv::Mat& image) {
  Bytes png;
  EXPECT_TRUE(cv::imencode(".png", image, png));
  return png;
}

void put32(Bytes* b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + std::size_t(i)] = std::uint8_t(v >> (24 - 8 * i));
}

// Recomputes the IHDR CRC after an edit, so that only the edited field can be refused.
void fixCrc(Bytes* b) { put32(b, 29, pngCrc32(b->data() + 12, 17)); }

std::string errorOf(const Bytes& b) {
  auto h = parsePngHeader(b.data(), b.size(), "f.png");
  EXPECT_FALSE(h.ok());
  if (h.ok()) return "";
  EXPECT_EQ(h.status().code(), StatusCode::kParseError);
  EXPECT_EQ(h.status().message().rfind("f.png: cannot decode image: ", 0), 0u)
      << h.status().message();
  return h.status().message();
}

bool contains(const std::string& s, const std::string& piece) {
  return s.find(piece) != std::string::npos;
}

TEST(PngCrc32, MatchesTheStandardCheckValue) {
  const std::string text = "123456789";  // the CRC-32 check value of ISO 3309 / zlib
  EXPECT_EQ(pngCrc32(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), 0xCBF43926u);
  EXPECT_EQ(pngCrc32(nullptr, 0), 0u);
}

TEST(PngHeader, ReadsSizeDepthAndColourTypeOfRealFiles) {
  struct Case {
    cv::Mat image;
    int bit_depth, color_type, channels;
    const char* text;
  } cases[] = {
      {cv::Mat(24, 32, CV_16UC1, cv::Scalar(500)), 16, 0, 1, "16-bit unsigned, 1 channel(s)"},
      {cv::Mat(5, 7, CV_8UC1, cv::Scalar(3)), 8, 0, 1, "8-bit unsigned, 1 channel(s)"},
      {cv::Mat(240, 320, CV_8UC3, cv::Scalar(1, 2, 3)), 8, 2, 3, "8-bit unsigned, 3 channel(s)"},
      {cv::Mat(2, 3, CV_16UC3, cv::Scalar(1, 2, 3)), 16, 2, 3, "16-bit unsigned, 3 channel(s)"},
      {cv::Mat(2, 3, CV_8UC4, cv::Scalar(1, 2, 3, 4)), 8, 6, 4, "8-bit unsigned, 4 channel(s)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Bytes png = encodePng(c.image);
    auto h = parsePngHeader(png.data(), png.size(), "f.png");
    ASSERT_TRUE(h.ok()) << h.status().toString();
    EXPECT_EQ(h->width, std::uint32_t(c.image.cols));
    EXPECT_EQ(h->height, std::uint32_t(c.image.rows));
    EXPECT_EQ(h->bit_depth, c.bit_depth);
    EXPECT_EQ(h->color_type, c.color_type);
    EXPECT_EQ(h->channels(), c.channels);
    EXPECT_EQ(h->describe(), c.text);
    // The header alone suffices: nothing after byte 33 is read.
    auto first = parsePngHeader(png.data(), kPngHeaderBytes, "f.png");
    ASSERT_TRUE(first.ok()) << first.status().toString();
    EXPECT_EQ(first->width, h->width);
  }
}

TEST(PngHeader, AHeaderClaimingAHugeImageIsReadAsSuch) {
  // A few hundred bytes that claim 30000 × 30000 at 16 bits: the size is known without decoding.
  Bytes png = encodePng(cv::Mat(24, 32, CV_16UC1, cv::Scalar(500)));
  put32(&png, 16, 30000);
  put32(&png, 20, 30000);
  fixCrc(&png);
  auto h = parsePngHeader(png.data(), png.size(), "f.png");
  ASSERT_TRUE(h.ok()) << h.status().toString();
  EXPECT_EQ(h->width, 30000u);
  EXPECT_EQ(h->height, 30000u);
  EXPECT_EQ(h->bit_depth, 16);
}

TEST(PngHeader, TruncatedFilesAreRefused) {
  const Bytes png = encodePng(cv::Mat(4, 4, CV_16UC1, cv::Scalar(1)));
  for (std::size_t n :
       {std::size_t(0), std::size_t(1), std::size_t(8), std::size_t(20), kPngHeaderBytes - 1}) {
    SCOPED_TRACE(n);
    const Bytes cut(png.begin(), png.begin() + std::ptrdiff_t(n));
    const std::string message = errorOf(cut);
    EXPECT_TRUE(contains(message, "truncated (" + std::to_string(n) + " bytes")) << message;
  }
}

TEST(PngHeader, OtherFilesAreRefusedByTheirSignature) {
  Bytes jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::Mat(8, 8, CV_8UC3, cv::Scalar(9, 9, 9)), jpeg));
  const std::string text = "not a png at all, but longer than thirty-three bytes";
  for (const Bytes& b : {jpeg, Bytes(text.begin(), text.end()), Bytes{'G', 'I', 'F'}}) {
    const std::string message = errorOf(b);
    EXPECT_TRUE(contains(message, "not a PNG file")) << message;
  }
}

TEST(PngHeader, DamagedHeadersAreRefusedNamingWhatIsWrong) {
  const Bytes good = encodePng(cv::Mat(24, 32, CV_16UC1, cv::Scalar(500)));
  struct Case {
    const char* name;
    void (*damage)(Bytes*);
    const char* expected;
  } cases[] = {
      {"stale crc", [](Bytes* b) { put32(b, 16, 30000); }, "IHDR chunk's CRC does not match"},
      {"crc flipped", [](Bytes* b) { (*b)[32] ^= 1; }, "IHDR chunk's CRC does not match"},
      {"first chunk not IHDR", [](Bytes* b) { (*b)[12] = 'X'; }, "not a 13-byte IHDR"},
      {"IHDR length", [](Bytes* b) { put32(b, 8, 14); }, "not a 13-byte IHDR"},
      {"zero width",
       [](Bytes* b) {
         put32(b, 16, 0);
         fixCrc(b);
       },
       "size of 0x24"},
      {"width over 2^31-1",
       [](Bytes* b) {
         put32(b, 16, 0x80000000u);
         fixCrc(b);
       },
       "size of 2147483648x24"},
      {"bit depth 3",
       [](Bytes* b) {
         (*b)[24] = 3;
         fixCrc(b);
       },
       "colour type 0 with bit depth 3"},
      {"colour type 5",
       [](Bytes* b) {
         (*b)[25] = 5;
         fixCrc(b);
       },
       "colour type 5 with bit depth 16"},
      {"16-bit palette",
       [](Bytes* b) {
         (*b)[25] = 3;
         fixCrc(b);
       },
       "colour type 3 with bit depth 16"},
      {"compression",
       [](Bytes* b) {
         (*b)[26] = 1;
         fixCrc(b);
       },
       "unknown compression"},
      {"interlace 2",
       [](Bytes* b) {
         (*b)[28] = 2;
         fixCrc(b);
       },
       "interlace"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Bytes b = good;
    c.damage(&b);
    const std::string message = errorOf(b);
    EXPECT_TRUE(contains(message, c.expected)) << message;
  }
}

}  // namespace
