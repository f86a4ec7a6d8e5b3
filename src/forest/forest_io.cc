// The forest file (layout in forest_io.h). Scalars are assembled by shifts, never by casting
// the buffer, so the code never reads unaligned and works on any host byte order; arrays are
// block copies where the host is little-endian, like the file.
#include "forest/forest_io.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#define HOTRACK_FOREST_IO_POSIX 1
#endif

// On a little-endian host the arrays are copied as blocks; elsewhere value by value (and
// with -DHOTRACK_FOREST_IO_PORTABLE, to test that path on a little-endian machine).
#if !defined(HOTRACK_FOREST_IO_PORTABLE) && \
    ((defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__) || defined(_WIN32))
#define HOTRACK_FOREST_IO_LITTLE_ENDIAN_HOST 1
#endif

#include <zlib.h>

#include "io/file_check.h"

namespace fs = std::filesystem;

namespace hotrack::internal {

namespace {

// Header: magic 8, version 4, marker 4, size 8, layer 4, viewpoint 4, classes 4, trees 4,
// seed 8, images 8, samples 8, frame 4 (version 2 on), string length 4.
constexpr std::size_t kPrefixBytes = 24;  // through the size field: what every check needs first
constexpr std::size_t kHeaderBytes = 72;  // before the training-set string (version 2)
// Version 1's header, without the frame field (read, never written).
constexpr std::size_t kHeaderBytesV1 = 68;
constexpr std::size_t kTrailerBytes = 4;
constexpr std::size_t kSizeOffset = 16;
constexpr std::uint64_t kTreeHeadBytes = 8;
constexpr std::uint64_t kBytesPerNode = 6 * 4;  // ux, uy, vx, vy, threshold, child

std::uint32_t readU32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

std::uint64_t readU64(const std::uint8_t* p) {
  return std::uint64_t(readU32(p)) | std::uint64_t(readU32(p + 4)) << 32;
}

std::string hex32(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", static_cast<unsigned>(v));
  return text;
}

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>* out) : out_(out) {}
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_->push_back(std::uint8_t(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    u32(std::uint32_t(v));
    u32(std::uint32_t(v >> 32));
  }
  void bytes(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out_->push_back(static_cast<std::uint8_t>(p[i]));
  }
  // Exactly n values (float or int32); past the end of `values` (only in an invalid forest)
  // it writes zeros.
  template <typename T>
  void array(const std::vector<T>& values, std::size_t n) {
    static_assert(sizeof(T) == 4, "4-byte values only");
    const std::size_t at = out_->size(), have = std::min(n, values.size());
    out_->resize(at + 4 * n);  // zeros
#ifdef HOTRACK_FOREST_IO_LITTLE_ENDIAN_HOST
    if (have > 0) std::memcpy(out_->data() + at, values.data(), 4 * have);
#else
    for (std::size_t i = 0; i < have; ++i) {
      std::uint32_t bits;
      std::memcpy(&bits, &values[i], 4);
      for (int b = 0; b < 4; ++b)
        (*out_)[at + 4 * i + std::size_t(b)] = std::uint8_t(bits >> (8 * b));
    }
#endif
  }

 private:
  std::vector<std::uint8_t>* out_;
};

// Reads from [pos, end) only. Every read is checked; callers also check a whole array's
// byte count against remaining() before allocating it.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t pos, std::size_t end)
      : data_(data), pos_(pos), end_(end) {}
  std::size_t pos() const { return pos_; }
  std::uint64_t remaining() const { return end_ - pos_; }
  bool u32(std::uint32_t* v) {
    if (remaining() < 4) return false;
    *v = readU32(data_ + pos_);
    pos_ += 4;
    return true;
  }
  bool u64(std::uint64_t* v) {
    if (remaining() < 8) return false;
    *v = readU64(data_ + pos_);
    pos_ += 8;
    return true;
  }
  bool bytes(std::size_t n, std::string* s) {
    if (remaining() < n) return false;
    s->assign(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return true;
  }
  template <typename T>
  bool array(std::size_t n, std::vector<T>* values) {
    if (remaining() / 4 < n) return false;
    static_assert(sizeof(T) == 4, "4-byte values only");
    values->resize(n);
#ifdef HOTRACK_FOREST_IO_LITTLE_ENDIAN_HOST
    if (n > 0) std::memcpy(values->data(), data_ + pos_, 4 * n);
#else
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t bits = readU32(data_ + pos_ + 4 * i);
      std::memcpy(&(*values)[i], &bits, 4);  // float or int32: the same 4 bytes
    }
#endif
    pos_ += 4 * n;
    return true;
  }

 private:
  const std::uint8_t* data_;
  std::size_t pos_;
  std::size_t end_;
};

Status invalid(const std::string& what, const std::string& problem) {
  return parseError(what + ": invalid forest file: " + problem);
}

std::size_t headerBytes(std::uint32_t version) {
  return version >= 2 ? kHeaderBytes : kHeaderBytesV1;
}

// "versions 1 and 2" (or "version 2", "versions 1 … 3"): what this build reads.
std::string readableVersions() {
  const std::string oldest = std::to_string(kForestOldestReadableVersion);
  const std::string newest = std::to_string(kForestFormatVersion);
  if (kForestOldestReadableVersion == kForestFormatVersion) return "version " + newest;
  if (kForestOldestReadableVersion + 1 == kForestFormatVersion)
    return "versions " + oldest + " and " + newest;
  return "versions " + oldest + " … " + newest;
}

// Everything after the checksum check: the header fields and the trees, with each count
// checked against its cap and the bytes left before it is used to allocate. `version` is one
// the loader reads (1 has no frame field).
Expected<Forest> parseContent(const std::uint8_t* data, std::size_t end, std::uint32_t version,
                              const std::string& what) {
  ByteReader in(data, kPrefixBytes, end);
  std::uint32_t layer = 0, viewpoint = 0, classes = 0, trees = 0, frame = 0, length = 0;
  std::uint64_t seed = 0, images = 0, samples = 0;
  if (!in.u32(&layer) || !in.u32(&viewpoint) || !in.u32(&classes) || !in.u32(&trees) ||
      !in.u64(&seed) || !in.u64(&images) || !in.u64(&samples) ||
      (version >= 2 && !in.u32(&frame)) || !in.u32(&length)) {
    return invalid(what, "the header ends early (the file declares " + std::to_string(end + 4) +
                             " bytes, the header alone takes " +
                             std::to_string(headerBytes(version) + kTrailerBytes) + ")");
  }
  if (layer > 1) return invalid(what, "unknown layer " + std::to_string(layer) + " (0 or 1)");
  Forest forest;
  forest.layer = static_cast<ForestLayer>(layer);
  forest.viewpoint = static_cast<std::int32_t>(viewpoint);
  if (forest.viewpoint < kAnyViewpoint || forest.viewpoint > 3)
    return invalid(what, "unknown viewpoint " + std::to_string(forest.viewpoint) + " (-1 … 3)");
  if (classes != std::uint32_t(forest.classes()))
    return invalid(what, std::to_string(classes) + " classes, but the layer has " +
                             std::to_string(forest.classes()));
  if (trees < 1 || trees > kForestMaxTrees)
    return invalid(what,
                   std::to_string(trees) + " trees (1 … " + std::to_string(kForestMaxTrees) + ")");
  forest.provenance.seed = seed;
  forest.provenance.images = static_cast<std::int64_t>(images);
  forest.provenance.samples = static_cast<std::int64_t>(samples);
  if (forest.provenance.images < 0 || forest.provenance.samples < 0)
    return invalid(what, "negative provenance image or sample count");
  if (frame > 1) return invalid(what, "unknown frame " + std::to_string(frame) + " (0 or 1)");
  forest.forearm_frame = frame == 1;
  if (length > kForestMaxStringBytes)
    return invalid(what, "training-set string of " + std::to_string(length) + " bytes (at most " +
                             std::to_string(kForestMaxStringBytes) + ")");
  if (!in.bytes(length, &forest.provenance.training_set))
    return invalid(what,
                   "training-set string of " + std::to_string(length) + " bytes runs past the end");

  forest.trees.resize(trees);
  for (std::uint32_t t = 0; t < trees; ++t) {
    const std::string tree = "tree " + std::to_string(t) + ": ";
    std::uint32_t nodes = 0, leaves = 0;
    if (!in.u32(&nodes) || !in.u32(&leaves))
      return invalid(what, tree + "its node and leaf counts run past the end");
    if (nodes < 1 || nodes > kForestMaxNodesPerTree)
      return invalid(what, tree + std::to_string(nodes) + " nodes (1 … " +
                               std::to_string(kForestMaxNodesPerTree) + ")");
    if (leaves < 1 || leaves > nodes)
      return invalid(what, tree + std::to_string(leaves) + " leaves (1 … its " +
                               std::to_string(nodes) + " nodes)");
    // Both counts are capped, so this cannot overflow: < 2^25 · (24 + 4 · 7).
    const std::uint64_t need = kBytesPerNode * nodes + 4ull * leaves * classes;
    if (need > in.remaining())
      return invalid(what, tree + std::to_string(nodes) + " nodes and " + std::to_string(leaves) +
                               " leaves need " + std::to_string(need) + " bytes, only " +
                               std::to_string(in.remaining()) + " are left");
    DecisionTree& dt = forest.trees[t];
    // The budget above covers every read, so these cannot fail; checked anyway.
    if (!in.array(nodes, &dt.ux) || !in.array(nodes, &dt.uy) || !in.array(nodes, &dt.vx) ||
        !in.array(nodes, &dt.vy) || !in.array(nodes, &dt.threshold) ||
        !in.array(nodes, &dt.child) || !in.array(std::size_t(leaves) * classes, &dt.leaf_probs))
      return invalid(what, tree + "its arrays run past the end");
    if (std::uint32_t(dt.leafCount()) != leaves)
      return invalid(what, tree + "declares " + std::to_string(leaves) +
                               " leaves, its nodes have " + std::to_string(dt.leafCount()));
  }
  if (in.remaining() != 0)
    return invalid(what, std::to_string(in.remaining()) +
                             " unused bytes between the last tree and the checksum");
  const std::string problem = checkForest(forest);
  if (!problem.empty()) return invalid(what, problem);
  return forest;
}

std::string uniqueSuffix() {
  static std::atomic<unsigned> counter{0};
  std::string s = ".tmp";
#ifdef HOTRACK_FOREST_IO_POSIX
  s += "-" + std::to_string(::getpid());
#endif
  return s + "-" + std::to_string(counter++);
}

// Writes all bytes to `path` and makes them durable (fsync where there is one).
Status writeWhole(const std::string& path, const std::vector<std::uint8_t>& bytes,
                  const std::string& target) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    return ioError(target + ": cannot open '" + path + "' for writing (" + std::strerror(errno) +
                   ")");
  }
  int err = 0;  // the first failure's errno (EIO if the call set none)
  const auto failed = [] { return errno != 0 ? errno : EIO; };
  errno = 0;
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size())
    err = failed();
  if (err == 0 && std::fflush(f) != 0) err = failed();
#ifdef HOTRACK_FOREST_IO_POSIX
  if (err == 0 && ::fsync(::fileno(f)) != 0) err = failed();
#endif
  if (std::fclose(f) != 0 && err == 0) err = failed();
  if (err != 0) return ioError(target + ": write failed (" + std::strerror(err) + ")");
  return Status();
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  return static_cast<std::uint32_t>(::crc32_z(crc, data, size));  // zlib's
}

std::vector<std::uint8_t> serialiseForest(const Forest& forest) {
  const std::size_t classes = std::size_t(forest.classes());
  std::uint64_t total = kHeaderBytes + forest.provenance.training_set.size() + kTrailerBytes;
  for (const DecisionTree& t : forest.trees)
    total += kTreeHeadBytes + kBytesPerNode * t.child.size() +
             4ull * std::size_t(t.leafCount()) * classes;
  std::vector<std::uint8_t> out;
  out.reserve(std::size_t(total));
  ByteWriter w(&out);
  w.bytes(kForestMagic, sizeof kForestMagic);
  w.u32(kForestFormatVersion);
  w.u32(kForestByteOrderMarker);
  w.u64(total);
  w.u32(static_cast<std::uint32_t>(forest.layer));
  w.u32(static_cast<std::uint32_t>(std::int32_t(forest.viewpoint)));
  w.u32(std::uint32_t(classes));
  w.u32(std::uint32_t(forest.trees.size()));
  w.u64(forest.provenance.seed);
  w.u64(static_cast<std::uint64_t>(forest.provenance.images));
  w.u64(static_cast<std::uint64_t>(forest.provenance.samples));
  w.u32(forest.forearm_frame ? 1u : 0u);
  w.u32(std::uint32_t(forest.provenance.training_set.size()));
  w.bytes(forest.provenance.training_set.data(), forest.provenance.training_set.size());
  for (const DecisionTree& t : forest.trees) {
    const std::size_t n = t.child.size();
    const std::size_t leaves = std::size_t(t.leafCount());
    w.u32(std::uint32_t(n));
    w.u32(std::uint32_t(leaves));
    w.array(t.ux, n);
    w.array(t.uy, n);
    w.array(t.vx, n);
    w.array(t.vy, n);
    w.array(t.threshold, n);
    w.array(t.child, n);
    w.array(t.leaf_probs, leaves * classes);
  }
  w.u32(crc32(out.data(), out.size()));
  return out;
}

Expected<Forest> parseForest(const std::uint8_t* data, std::size_t size, const std::string& what) {
  if (size == 0) return parseError(what + ": not a forest file (it is empty)");
  if (data == nullptr) return Status(StatusCode::kInternal, what + ": parseForest given no data");
  const std::size_t magic = size < 8 ? size : 8;
  if (std::memcmp(data, kForestMagic, magic) != 0)
    return parseError(what + ": not a forest file (it does not start with the magic bytes " +
                      "\"HTRKFRST\")");
  if (size < kPrefixBytes)
    return parseError(what + ": truncated: " + std::to_string(size) +
                      " bytes present, a forest file's header alone takes at least " +
                      std::to_string(kHeaderBytesV1) + " bytes");
  const std::uint32_t marker = readU32(data + 12);
  if (marker == 0x04030201u)
    return Status(StatusCode::kUnsupported,
                  what + ": big-endian file (wrong endianness: its byte-order marker reads " +
                      hex32(marker) + "); forest files are little-endian");
  if (marker != kForestByteOrderMarker)
    return parseError(what + ": corrupt header: byte-order marker " + hex32(marker) +
                      ", expected " + hex32(kForestByteOrderMarker));
  const std::uint32_t version = readU32(data + 8);
  if (version < kForestOldestReadableVersion || version > kForestFormatVersion)
    return Status(StatusCode::kUnsupported, what + ": wrong version: forest file format version " +
                                                std::to_string(version) + "; this build reads " +
                                                readableVersions());
  const std::uint64_t declared = readU64(data + kSizeOffset);
  const std::size_t minimum = headerBytes(version) + kTrailerBytes;
  if (declared < minimum)
    return parseError(what + ": corrupt header: it declares a file of " + std::to_string(declared) +
                      " bytes, less than the " + std::to_string(minimum) + "-byte minimum");
  if (size < declared)
    return parseError(what + ": truncated: " + std::to_string(size) + " bytes present, " +
                      std::to_string(declared) + " expected");
  if (size > declared)
    return parseError(what + ": trailing garbage: " + std::to_string(size - declared) +
                      " bytes after the " + std::to_string(declared) +
                      " bytes the header declares");
  const std::size_t body = size - kTrailerBytes;
  const std::uint32_t stored = readU32(data + body);
  const std::uint32_t computed = crc32(data, body);
  if (stored != computed)
    return parseError(what + ": checksum mismatch: the file is corrupt (CRC-32 stored " +
                      hex32(stored) + ", computed " + hex32(computed) + ")");
  return parseContent(data, body, version, what);
}

Status saveForest(const Forest& forest, const std::string& path) {
  const std::string problem = checkForest(forest);
  if (!problem.empty())
    return invalidArgument(path + ": cannot save an invalid forest: " + problem);
  if (forest.trees.size() > kForestMaxTrees)
    return invalidArgument(path + ": cannot save " + std::to_string(forest.trees.size()) +
                           " trees (at most " + std::to_string(kForestMaxTrees) + ")");
  for (std::size_t t = 0; t < forest.trees.size(); ++t) {
    if (forest.trees[t].child.size() > kForestMaxNodesPerTree)
      return invalidArgument(path + ": cannot save tree " + std::to_string(t) + " of " +
                             std::to_string(forest.trees[t].child.size()) + " nodes (at most " +
                             std::to_string(kForestMaxNodesPerTree) + ")");
  }
  if (forest.provenance.training_set.size() > kForestMaxStringBytes)
    return invalidArgument(path + ": cannot save a training-set string of " +
                           std::to_string(forest.provenance.training_set.size()) +
                           " bytes (at most " + std::to_string(kForestMaxStringBytes) + ")");
  if (forest.provenance.images < 0 || forest.provenance.samples < 0)
    return invalidArgument(path + ": cannot save a negative provenance image or sample count");

  std::error_code ec;
  if (fs::is_directory(path, ec)) return ioError(path + ": is a directory, not a forest file");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return ioError(path + ": cannot write: the directory '" + parent.string() + "' does not exist");

  const std::vector<std::uint8_t> bytes = serialiseForest(forest);
  const std::string temp = path + uniqueSuffix();
  Status written = writeWhole(temp, bytes, path);
  if (written.ok()) {
    fs::rename(temp, path, ec);
    if (ec) written = ioError(path + ": cannot rename '" + temp + "' to it (" + ec.message() + ")");
  }
  if (!written.ok()) fs::remove(temp, ec);
  return written;
}

Expected<Forest> loadForest(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) return notFound(path + ": no such forest file");
  // A directory, FIFO, socket, link loop or unreadable file, each by name (issue 21 defect 8:
  // a FIFO said "cannot be read (Operation not supported)").
  HOTRACK_RETURN_IF_ERROR(checkReadableFile(path, "forest file"));
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) return ioError(path + ": cannot be read (" + ec.message() + ")");
  if (bytes > kForestMaxFileBytes)
    return parseError(path + ": " + std::to_string(bytes) + " bytes is too large for a forest " +
                      "file (at most " + std::to_string(kForestMaxFileBytes) + ")");
  std::vector<std::uint8_t> data;
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) return ioError(path + ": cannot be opened for reading (" + std::strerror(errno) + ")");
    data.resize(std::size_t(bytes));
    in.read(reinterpret_cast<char*>(data.data()), std::streamsize(bytes));
    if (std::uintmax_t(in.gcount()) != bytes)
      return ioError(path + ": read failed (" + std::to_string(in.gcount()) + " of " +
                     std::to_string(bytes) + " bytes read)");
    // A file that grew while being read: what was read is checked against its own size field.
  } catch (const std::exception& e) {  // e.g. std::bad_alloc
    return ioError(path + ": cannot be read (" + e.what() + ")");
  }
  return parseForest(data.data(), data.size(), path);
}

}  // namespace hotrack::internal
