#include "io/png_header.h"

#include <cstring>

#include <zlib.h>

namespace hotrack::internal {

namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint32_t kMaxSide = 0x7fffffffu;  // PNG spec §11.2.2: at most 2^31 − 1

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

// The bit depths the PNG spec (table 11.1) allows for a colour type; false for an unknown type.
bool allowedDepth(int color_type, int bit_depth) {
  switch (color_type) {
    case 0:
      return bit_depth == 1 || bit_depth == 2 || bit_depth == 4 || bit_depth == 8 ||
             bit_depth == 16;
    case 3: return bit_depth == 1 || bit_depth == 2 || bit_depth == 4 || bit_depth == 8;
    case 2:
    case 4:
    case 6: return bit_depth == 8 || bit_depth == 16;
    default: return false;
  }
}

}  // namespace

int PngHeader::channels() const {
  switch (color_type) {
    case 2: return 3;
    case 4: return 2;
    case 6: return 4;
    default: return 1;  // grey, palette
  }
}

std::string PngHeader::describe() const {
  if (color_type == 3) return std::to_string(bit_depth) + "-bit palette";
  return std::to_string(bit_depth) + "-bit unsigned, " + std::to_string(channels()) + " channel(s)";
}

std::uint32_t pngCrc32(const std::uint8_t* data, std::size_t size) {
  return static_cast<std::uint32_t>(::crc32_z(0, data, size));  // zlib's, as libpng's
}

Expected<PngHeader> parsePngHeader(const std::uint8_t* data, std::size_t size,
                                   const std::string& path) {
  const std::string prefix = path + ": cannot decode image: ";
  const std::size_t signature_bytes = size < sizeof(kSignature) ? size : sizeof(kSignature);
  if (signature_bytes > 0 && std::memcmp(data, kSignature, signature_bytes) != 0)
    return parseError(prefix + "not a PNG file (it does not start with the PNG signature)");
  if (size < kPngHeaderBytes)
    return parseError(prefix + "truncated (" + std::to_string(size) + " bytes; a PNG's header " +
                      "alone is " + std::to_string(kPngHeaderBytes) + ")");
  const std::uint8_t* chunk = data + 8;
  if (bigEndian32(chunk) != 13 || std::memcmp(chunk + 4, "IHDR", 4) != 0)
    return parseError(prefix + "the first chunk is not a 13-byte IHDR (a corrupt PNG)");
  const std::uint8_t* ihdr = chunk + 8;
  const std::uint32_t stored_crc = bigEndian32(ihdr + 13);
  if (pngCrc32(chunk + 4, 17) != stored_crc)
    return parseError(prefix + "the IHDR chunk's CRC does not match (a corrupt PNG)");
  PngHeader header;
  header.width = bigEndian32(ihdr);
  header.height = bigEndian32(ihdr + 4);
  header.bit_depth = ihdr[8];
  header.color_type = ihdr[9];
  header.interlace = ihdr[12];
  if (header.width == 0 || header.height == 0 || header.width > kMaxSide ||
      header.height > kMaxSide)
    return parseError(prefix + "the header gives a size of " + std::to_string(header.width) + "x" +
                      std::to_string(header.height) + " (each side must be 1 to 2^31-1)");
  if (!allowedDepth(header.color_type, header.bit_depth))
    return parseError(prefix + "the header gives colour type " + std::to_string(header.color_type) +
                      " with bit depth " + std::to_string(header.bit_depth) +
                      ", which PNG does not allow");
  if (ihdr[10] != 0 || ihdr[11] != 0 || header.interlace > 1)
    return parseError(prefix + "the header gives an unknown compression, filter or interlace " +
                      "method");
  return header;
}

}  // namespace hotrack::internal
