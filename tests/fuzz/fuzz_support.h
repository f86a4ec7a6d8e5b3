// fuzz/fuzz_support.h — what the libFuzzer targets of tests/fuzz share: a scratch directory of
// the process's own (the readers under test read files), writing the fuzz input there, and a
// failure that libFuzzer reports as a crash (with the input saved).
#pragma once

#include <hotrack/status.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace hotrack_fuzz {

/// Prints `what` (and `detail`) and aborts: libFuzzer then saves the input as crash-<sha1>.
[[noreturn]] inline void fail(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "\nFUZZ CHECK FAILED: %s\n%s\n", what, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

/// A fresh directory under $TMPDIR (else /dev/shm when it is there, else /tmp), one per process
/// (so that -jobs/-workers runs do not share it), removed when the process exits normally. The
/// file readers' targets write every input there: in memory (/dev/shm is a tmpfs) that costs
/// microseconds, on a busy disk it can cost ten times the parsing.
inline const std::string& scratchDir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string base = "/tmp";
    std::error_code ec;
    if (tmp != nullptr && *tmp != '\0') {
      base = tmp;
    } else if (std::filesystem::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0) {
      base = "/dev/shm";
    }
    std::string pattern = base + "/hotrack-fuzz-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) fail("mkdtemp failed", pattern);
    return pattern;
  }();
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchDir(), ec);
    });
    return true;
  }();
  (void)cleanup;
  return dir;
}

/// scratchDir()/name, created as a directory.
inline std::string scratchSubdir(const std::string& name) {
  const std::string dir = scratchDir() + "/" + name;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) fail("cannot create a scratch directory", dir + ": " + ec.message());
  return dir;
}

/// Writes exactly these bytes to `path` (replacing it).
inline void writeFile(const std::string& path, const void* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) fail("cannot open a scratch file for writing", path);
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !written) fail("cannot write a scratch file", path);
}

/// Whether `s`'s message starts with `prefix` (every reader's errors name the file first).
inline bool messageStartsWith(const hotrack::Status& s, const std::string& prefix) {
  return s.message().compare(0, prefix.size(), prefix) == 0;
}

}  // namespace hotrack_fuzz
