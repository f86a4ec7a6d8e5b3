// io/png_header.h — the size and pixel format of a PNG, read from its header alone (private).
//
// Why: decoding allocates what the header claims. A 1.7 MB PNG whose IHDR says 30000 × 30000
// at 16 bits makes the decoder allocate 1.8 GB before anything could compare that with
// sequence.yaml. The header is at a fixed place (PNG spec §5.2–5.3, §11.2.2): the 8-byte
// signature, then the IHDR chunk — length 13 (4 bytes), "IHDR", width and height (4 bytes
// each, big-endian), bit depth, colour type, compression, filter and interlace method (1 byte
// each) and the chunk's CRC-32 (4 bytes): 33 bytes in all. The frame readers check it first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "hotrack/status.h"

namespace hotrack::internal {

/// Bytes from the start of the file to the end of the IHDR chunk's CRC.
inline constexpr std::size_t kPngHeaderBytes = 33;

/// What the IHDR chunk says.
struct PngHeader {
  std::uint32_t width = 0;   ///< 1 to 2^31 − 1
  std::uint32_t height = 0;  ///< 1 to 2^31 − 1
  int bit_depth = 0;         ///< 1, 2, 4, 8 or 16 (per the colour type)
  int color_type = 0;        ///< 0 grey, 2 RGB, 3 palette, 4 grey + alpha, 6 RGB + alpha
  int interlace = 0;         ///< 0 none, 1 Adam7

  /// Samples per pixel as stored: 1, 3, 1 (palette indices), 2 or 4.
  int channels() const;
  /// E.g. "16-bit unsigned, 1 channel(s)" — the wording the frame readers use for a decoded
  /// image — or "8-bit palette" / "4-bit unsigned, 1 channel(s)".
  std::string describe() const;
};

/// The CRC-32 of PNG chunks (ISO 3309 / ITU-T V.42, the one zlib computes), of `size` bytes.
std::uint32_t pngCrc32(const std::uint8_t* data, std::size_t size);

/// Parses the first `size` bytes of a file as a PNG header. Errors (kParseError, messages start
/// with `path`): fewer than 33 bytes ("truncated"), not the PNG signature, a first chunk that
/// is not a 13-byte IHDR, a CRC that does not match, a zero or oversized width or height, a bit
/// depth, colour type or method the PNG spec does not allow.
Expected<PngHeader> parsePngHeader(const std::uint8_t* data, std::size_t size,
                                   const std::string& path);

}  // namespace hotrack::internal
