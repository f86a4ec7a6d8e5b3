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

#include <cstddef>
#include <string>

#include <opencv2/core.hpp>

#include "hotrack/status.h"

namespace hotrack::internal {

/// Largest YAML/JSON file read, bytes.
inline constexpr std::size_t kYamlFileMaxBytes = 1 << 20;

/// ok, or a parse error naming `path` when `text` is larger than kYamlFileMaxBytes, is XML, or
/// holds a NUL byte or an integer that does not fit 32 bits (OpenCV 4.6 wraps those silently:
/// 4294967298 reads as 2), or may nest deeper than the bounds (flow brackets 64 deep; 512 nesting tokens — indentation,
/// "- " and "key:" — on one line). Conservative: counts tokens outside quotes and comments.
/// `what` names the kind of file in messages, e.g. "hand model file".
Status checkYamlText(const std::string& path, const std::string& text, const std::string& what);

/// Reads `path`, checks it with checkYamlText and opens it in `storage` from memory. Errors:
/// kNotFound (no file), kIoError, kParseError (too large, too deep, XML, unparsable). `what`
/// names the kind of file in messages.
Status openCheckedYaml(const std::string& path, const std::string& what, cv::FileStorage* storage);

/// A short description of a cv::Exception from the parser: OpenCV puts the line and reason in
/// err or func depending on the error, and some errors quote the rest of the text.
std::string describeParserError(const cv::Exception& e);

}  // namespace hotrack::internal
