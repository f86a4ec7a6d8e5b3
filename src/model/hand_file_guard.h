// A check of a model file's raw text before cv::FileStorage parses it.
//
// Why: OpenCV 4.6's YAML and JSON parsers recurse once per nesting level, with no limit, so a
// file such as "a: a: a: …" or "[[[[…]]]]" nested ~10⁵ deep overflows the stack and kills the
// process (a segmentation fault, not a cv::Exception). A hand model file is ~7 KB and nests at
// most 4 levels, so a generous bound on size and nesting rejects such input without ever
// rejecting a real model file. Compressed (.gz) and XML files are refused for the same reason:
// their content cannot be checked here.
#pragma once

#include <string>

#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// Largest model file read, bytes.
inline constexpr std::size_t kHandFileMaxBytes = 1 << 20;

/// ok, or a parse error naming `path` when `text` is larger than kHandFileMaxBytes, is XML, or
/// may nest deeper than the bounds (flow brackets 64 deep; 512 nesting tokens — indentation,
/// "- " and "key:" — on one line). Conservative: counts tokens outside quotes and comments.
Status checkHandFileText(const std::string& path, const std::string& text);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
