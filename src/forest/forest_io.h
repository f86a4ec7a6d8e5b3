// forest_io.h — the binary file of one Forest (forest.h): versioned, checksummed, and always
// little-endian, so that a file written on one machine loads bit-exactly on any other.
//
// Byte layout, version 2. Every integer and float is little-endian; floats are IEEE-754
// binary32, copied bit for bit. Offsets are from the start of the file; there is no padding.
//
//   offset  size  type    field
//   ------  ----  ------  -----------------------------------------------------------------
//        0     8  char[8] magic "HTRKFRST"
//        8     4  u32     format version (2)
//       12     4  u32     byte-order marker 0x01020304 (on disk: 04 03 02 01)
//       16     8  u64     file size in bytes, this field and the trailer included
//       24     4  u32     layer: 0 hand–arm, 1 parts (ForestLayer)
//       28     4  i32     viewpoint: -1 any (kAnyViewpoint), 0 front … 3 little side
//       32     4  u32     classes C: 3 for the hand–arm layer, 7 for the parts (must match)
//       36     4  u32     tree count T, 1 … 64
//       40     8  u64     provenance.seed
//       48     8  i64     provenance.images (>= 0)
//       56     8  i64     provenance.samples (>= 0)
//       64     4  u32     frame: 0 image axes, 1 forearm frame (Forest::forearm_frame)
//       68     4  u32     length L of provenance.training_set, 0 … 4096
//       72     L  bytes   provenance.training_set (no terminating NUL)
//   then T trees, one after the other, each (N nodes, K leaves):
//       +0     4  u32     node count N, 1 … 2^25
//       +4     4  u32     leaf count K, 1 … N
//       +8    4N  f32[N]  ux      (world mm)
//             4N  f32[N]  uy
//             4N  f32[N]  vx
//             4N  f32[N]  vy
//             4N  f32[N]  threshold (mm)
//             4N  i32[N]  child   (DecisionTree::child: >= 0 split, < 0 leaf)
//           4·K·C f32[K·C] leaf_probs, leaf by leaf
//   last 4 bytes:
//    size−4    4  u32     CRC-32 (IEEE 802.3 / zlib: reflected polynomial 0xEDB88320, initial
//                         value and final xor 0xFFFFFFFF) of bytes [0, size − 4)
//
// Version 1 is the same without the frame field: the length L at 64, the string at 68, the
// rest as above. The loader still reads it (as forearm_frame = false, the only frame there
// was), so that old files keep loading; serialiseForest never writes it, and saving a forest
// loaded from a version-1 file writes version 2.
//
// The magic, version and byte-order marker stay at these offsets in every future version, so
// that any build can say what a file is. The format is canonical: a version-2 file the loader
// accepts is exactly what serialiseForest writes for the forest it returns. (A version-1 file
// is exactly that, less the frame field, with version 1 and its own size and CRC.)
//
// The loader checks, in this order, and names the file and the problem in its error: the
// magic ("not a forest file"), the byte-order marker ("big-endian file", when it reads
// 0x04030201), the version (which one, and that this build reads versions 1 and 2), the size
// against the file's length ("truncated": bytes present vs. expected; "trailing garbage"),
// the checksum ("checksum mismatch"), then the content field by field (e.g. "unknown frame 7
// (0 or 1)"): every count is checked against its cap and against the bytes left BEFORE
// anything is allocated (a corrupt count cannot make it allocate more than the file holds),
// then checkForest (forest.h). It never reads outside the buffer and never aborts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "forest/forest.h"
#include "hotrack/status.h"

namespace hotrack::internal {

inline constexpr char kForestMagic[8] = {'H', 'T', 'R', 'K', 'F', 'R', 'S', 'T'};
/// The version serialiseForest writes.
inline constexpr std::uint32_t kForestFormatVersion = 2;
/// The oldest version the loader still reads (versions kForestOldestReadableVersion …
/// kForestFormatVersion are read; only the newest is written).
inline constexpr std::uint32_t kForestOldestReadableVersion = 1;
inline constexpr std::uint32_t kForestByteOrderMarker = 0x01020304u;

// Caps the loader (and saveForest) enforce; generous for §3's forests (3 trees, depth ≤ 21).
inline constexpr std::uint32_t kForestMaxTrees = 64;
inline constexpr std::uint32_t kForestMaxNodesPerTree = 1u << 25;
inline constexpr std::uint32_t kForestMaxStringBytes = 4096;
/// loadForest reads the whole file into memory; larger files are refused before reading.
inline constexpr std::uint64_t kForestMaxFileBytes = std::uint64_t(1) << 30;

/// CRC-32 (IEEE 802.3: zlib's crc32_z) of `size` bytes, continuing from `crc` (0 to start).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

/// The file's bytes for `forest`, always version kForestFormatVersion. Precondition:
/// checkForest(forest) is empty and the counts are within the caps above (saveForest checks
/// this); otherwise the bytes are well-formed but the loader may reject them.
std::vector<std::uint8_t> serialiseForest(const Forest& forest);

/// The forest in `data[0 … size)` (a version-1 or version-2 file), or a parse error
/// (kUnsupported for another version or byte order) whose message starts with "<what>: " and
/// says which check failed.
Expected<Forest> parseForest(const std::uint8_t* data, std::size_t size, const std::string& what);

/// Writes `forest` to `path` atomically: to a temporary file in the same directory, flushed,
/// then renamed over `path`, so a reader sees the old file or the new one, never half of one.
/// Fails (writing nothing) if the forest is invalid or over a cap, or the directory is missing.
// Exported (not in an installed header) for `hotrack train-forest`, which links the shared
// library like any user's program.
hotrack::Status saveForest(const Forest& forest, const std::string& path);

/// Reads and parses the forest file at `path` (parseForest's checks). A missing file is
/// kNotFound; a directory or an unreadable file is kIoError.
hotrack::Expected<Forest> loadForest(const std::string& path);

}  // namespace hotrack::internal
