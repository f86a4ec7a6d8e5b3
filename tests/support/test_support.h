// Helpers shared by the tests: scratch directories and small sequences on disk.
#pragma once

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

}  // namespace hotrack_test
