#include "model/hand_file_guard.h"

#include <cstddef>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {
constexpr int kMaxFlowDepth = 64;
constexpr int kMaxLineNesting = 512;
}  // namespace

Status checkHandFileText(const std::string& path, const std::string& text) {
  if (text.size() > kHandFileMaxBytes)
    return parseError(path + ": " + std::to_string(text.size()) +
                      " bytes is too large for a hand model file (at most 1 MiB)");
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return parseError(path + ": file has no content");
  if (text[first] == '<') return parseError(path + ": XML is not read; use YAML or JSON");
  // JSON (what OpenCV parses when the text starts with '{') nests by brackets only; in YAML a
  // "key:" or "- " can open a level too.
  const bool json = text[first] == '{';

  int flow_depth = 0;
  int line = 1;
  int line_nesting = 0;
  bool leading = true;  // still in the line's indentation
  char quote = 0;       // the open quote character, or 0
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const char prev = i > 0 ? text[i - 1] : '\n';
    const char next = i + 1 < text.size() ? text[i + 1] : '\n';
    if (c == '\n') {
      ++line;
      line_nesting = 0;
      leading = true;
      comment = false;
      // Quotes end at the line end for this count: if the parser sees a longer string, we only
      // count more tokens than it nests (safe), never fewer.
      quote = 0;
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == '\\' && quote == '"') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    if (leading && (c == ' ' || c == '\t')) {
      ++line_nesting;
    } else {
      leading = false;
    }
    const bool token_start = prev == ' ' || prev == '\t' || prev == '\n' || prev == ':' ||
                             prev == ',' || prev == '[' || prev == '{';
    switch (c) {
      case '"':
      case '\'':
        // Only a quote that starts a token opens a quoted string (YAML); one inside a plain
        // word ("it's") is an ordinary character.
        if (token_start) quote = c;
        break;
      case '#':
        // A YAML comment; JSON has none, so there every character counts.
        if (!json && (prev == ' ' || prev == '\t' || prev == '\n')) comment = true;
        break;
      case '[':
      case '{':
        if (++flow_depth > kMaxFlowDepth)
          return parseError(path + " line " + std::to_string(line) +
                            ": nested more than 64 brackets deep: not a hand model file");
        break;
      case ']':
      case '}': --flow_depth; break;
      case ':':
        if (!json) ++line_nesting;
        break;
      case '-':
        if (!json && (next == ' ' || next == '\t' || next == '\n')) ++line_nesting;
        break;
      default: break;
    }
    if (line_nesting > kMaxLineNesting)
      return parseError(path + " line " + std::to_string(line) +
                        ": nested too deep (over 512 levels on one line): not a hand model file");
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
