// Reading a YAML or JSON file for cv::FileStorage safely.
//
// Why: OpenCV 4.6's YAML and JSON parsers recurse once per nesting level, with no limit, so a
// file such as "a: a: a: …" or "[[[[…]]]]" nested ~10⁵ deep overflows the stack and kills the
// process (a segmentation fault, not a cv::Exception). Every file the library reads with
// FileStorage (sequence.yaml, hand and object models) is small and nests a few levels, so a
// generous bound on size and nesting rejects such input without ever rejecting a real file.
// Compressed (.gz) and XML files are refused for the same reason: their content cannot be
// checked here. The bytes checked are the bytes parsed (from memory), so the check cannot be
// bypassed by a file changing in between.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include <opencv2/core.hpp>

#include "hotrack/status.h"

namespace hotrack::internal {

/// Largest YAML/JSON file read, bytes.
inline constexpr std::size_t kYamlFileMaxBytes = 1 << 20;

/// ok, or a parse error naming `path` when `text` is larger than kYamlFileMaxBytes, is XML, or
/// holds a NUL byte or an integer that does not fit 32 bits (OpenCV 4.6 wraps those silently:
/// 4294967298 reads as 2), or may nest deeper than the bounds (flow brackets 64 deep; 512 nesting tokens — indentation,
/// "- " and "key:" — on one line), or (YAML) has a line indented less than its first line of
/// content or content after a "..." end-of-document line (OpenCV 4.6's YAML parser can loop
/// forever on either). Conservative: counts tokens outside quotes and comments.
/// `what` names the kind of file in messages, e.g. "hand model file".
Status checkYamlText(const std::string& path, const std::string& text, const std::string& what);

/// Reads `path`, checks it with checkYamlText and opens it in `storage` from memory. Errors:
/// kNotFound (no file), kIoError (a directory, FIFO, symbolic-link loop or unreadable file:
/// io/file_check.h; a failed read), kParseError (too large, too deep, XML, unparsable). `what`
/// names the kind of file in messages.
Status openCheckedYaml(const std::string& path, const std::string& what, cv::FileStorage* storage);

/// A short description of a cv::Exception from the parser: OpenCV puts the line and reason in
/// err or func depending on the error, and some errors quote the rest of the text.
std::string describeParserError(const cv::Exception& e);

/// Typed reads out of a FileStorage tree; each error names the file and the dotted key, e.g.
/// "seq/sequence.yaml: key 'camera.fx' must be a number".
class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  Status error(const std::string& key, const std::string& what) const {
    return parseError(file_ + ": key '" + key + "' " + what);
  }

  // parent[name]; a missing key is an error when required (else *out is a none node).
  Status child(const cv::FileNode& parent, const char* name, const std::string& key, bool required,
               cv::FileNode* out) const {
    *out = parent.isMap() ? parent[name] : cv::FileNode();
    if (out->isNone() && required) return error(key, "is missing");
    return Status();
  }

  Status real(const cv::FileNode& n, const std::string& key, double* out) const {
    if (!n.isInt() && !n.isReal()) return error(key, "must be a number");
    *out = static_cast<double>(n);
    if (!std::isfinite(*out)) return error(key, "must be a finite number");
    return Status();
  }

  // Any 32-bit integer (checkYamlText refuses integer literals beyond it); the caller checks the
  // key's own range, so that its message can say what the range is and why.
  Status integer(const cv::FileNode& n, const std::string& key, int* out) const {
    double v = 0;
    HOTRACK_RETURN_IF_ERROR(real(n, key, &v));
    if (v != std::floor(v)) return error(key, "must be an integer");
    if (v < -2147483648.0 || v > 2147483647.0)
      return error(key, "is " + cv::format("%.17g", v) +
                            ": must be an integer from -2147483648 to 2147483647");
    *out = static_cast<int>(v);
    return Status();
  }

  Status string(const cv::FileNode& n, const std::string& key, std::string* out) const {
    if (!n.isString()) return error(key, "must be a string");
    *out = static_cast<std::string>(n);
    return Status();
  }

  // A sequence of exactly `count` numbers.
  Status reals(const cv::FileNode& n, const std::string& key, int count, double* out) const {
    if (!n.isSeq())
      return error(key, "must be a sequence of " + std::to_string(count) + " numbers");
    if (n.size() != std::size_t(count))
      return error(
          key, "has " + std::to_string(n.size()) + " values, expected " + std::to_string(count));
    for (int i = 0; i < count; ++i)
      HOTRACK_RETURN_IF_ERROR(real(n[i], key + "[" + std::to_string(i) + "]", &out[i]));
    return Status();
  }

  Status vector3(const cv::FileNode& n, const std::string& key, Eigen::Vector3d* out) const {
    return reals(n, key, 3, out->data());
  }

  // A required key of a map, read with one of the typed reads above.
  template <typename T, typename Read>
  Status field(const cv::FileNode& map, const char* name, const std::string& prefix, T* out,
               Read read) const {
    const std::string key = prefix + name;
    cv::FileNode n;
    HOTRACK_RETURN_IF_ERROR(child(map, name, key, true, &n));
    return (this->*read)(n, key, out);
  }

 private:
  std::string file_;
};

}  // namespace hotrack::internal
