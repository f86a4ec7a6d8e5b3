// Helpers shared by the tests: scratch directories and small sequences on disk.
#pragma once

#include <cstdint>
#include <string>

namespace hotrack_test {

/// A fresh, empty directory under the build tree, removed when the object dies.
class TempDir {
 public:
  explicit TempDir(const std::string& name);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  /// path() + "/" + relative
  std::string file(const std::string& relative) const;

 private:
  std::string path_;
};

/// Writes `text` to `path`, creating parent directories.
void writeTextFile(const std::string& path, const std::string& text);
/// The whole content of a text file ("" if it cannot be read).
std::string readTextFile(const std::string& path);

/// Rewrites the width and height in the IHDR chunk of the PNG file at `path` (the rest of the
/// file, pixel data included, is left as it was). With fix_crc the chunk's CRC is recomputed, so
/// that the header is valid and only a size check can refuse it; without, the CRC is stale.
/// Throws std::runtime_error when the file is not a PNG.
void patchPngSize(const std::string& path, std::uint32_t width, std::uint32_t height, bool fix_crc);

}  // namespace hotrack_test

#include <functional>
#include <vector>

#include <hotrack/sequence.h>

namespace hotrack_test {

/// What writeTestSequence puts on disk.
struct TestSequenceOptions {
  int frames = 4;
  int width = 32;
  int height = 24;
  bool color = true;
  bool labels = true;
  bool groundtruth = true;
};

/// The sequence.yaml content writeTestSequence uses (a box, left hand, HSV range).
hotrack::SequenceInfo testSequenceInfo(const TestSequenceOptions& options);

/// Writes a small valid sequence through hotrack::SequenceWriter: depth(x, y, i) = 500 + x +
/// 10·y + 100·i mm, colour (x, y, i), labels (x + y) % 9, ground truth with the thumb and c0
/// filled and the other points empty. Returns the writer's status.
hotrack::Status writeTestSequence(const std::string& dir, const TestSequenceOptions& options = {});

/// One way of breaking a valid test sequence, and a piece of the error message it must give.
struct BrokenSequenceCase {
  std::string name;
  std::function<void(const std::string& dir)> breakIt;
  std::string expected_message;  ///< a substring of the error (names the file, key or line)
};

/// Every kind of malformed sequence the reader must reject with a message, shared by the
/// library tests (tests/io) and the command-line tests (tests/cli). Each case starts from
/// writeTestSequence(dir) with default options.
std::vector<BrokenSequenceCase> brokenSequenceCases();

}  // namespace hotrack_test
