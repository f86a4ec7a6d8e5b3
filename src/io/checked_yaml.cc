#include "io/checked_yaml.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/file_check.h"

namespace hotrack::internal {

namespace {

// cv::FileStorage (OpenCV 4.6) reads integers into 32 bits without an overflow check, so
// "n_gaussians: 4294967308" would silently read as 12. This finds the first integer literal
// outside comments and quoted strings that does not fit 32 bits; returns its 1-based line, or 0.
int lineOfOversizedInteger(const std::string& text, std::string* literal) {
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1])))) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;  // YAML comment
    } else if (c == '"' || c == '\'') {
      while (i + 1 < text.size() && text[i + 1] != c && text[i + 1] != '\n') ++i;
      ++i;  // past the closing quote (or the end of the line)
      if (i < text.size() && text[i] == '\n') ++line;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      const bool starts_token = i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) ||
                                            text[i - 1] == '.' || text[i - 1] == '_');
      std::size_t end = i;
      while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
      const bool ends_integer =
          end == text.size() || !(std::isalnum(static_cast<unsigned char>(text[end])) ||
                                  text[end] == '.' || text[end] == '_');
      if (starts_token && ends_integer) {
        std::size_t first = i;
        while (first + 1 < end && text[first] == '0') ++first;  // leading zeros
        const std::string digits = text.substr(first, end - first);
        const bool negative = i > 0 && text[i - 1] == '-';
        const std::string limit = negative ? "2147483648" : "2147483647";
        if (digits.size() > limit.size() || (digits.size() == limit.size() && digits > limit)) {
          *literal = (negative ? "-" : "") + text.substr(i, end - i);
          return line;
        }
      }
      i = end - 1;
    }
  }
  return 0;
}

// OpenCV 4.6's YAML parser loops forever on some malformed streams (found by the fuzz target
// tests/fuzz/hand_model_fuzz.cc): after the first document ends before the text does, its
// search for the next one does not advance past a '-' that does not start "---"
// (persistence_yml.cpp, YAMLParser::parse). The first document ends early at a line indented
// less than its first line of content ("%YAML:1.0\n a: 1\n-x\n-" hangs; a '%' line counts),
// at a "..." or a "---" line ("%YAML:1.0\na: 1\n...\n-", "%YAML:1.0\n - a\n---\n - x"), and
// content on the "---" line itself sets the indentation ("%YAML:1.0\n---  a: 1\n-x\n-").
// None of it occurs in a file this library reads (one document: directives and "---" on lines
// of their own, then the content), so such a text is refused before it is parsed: ok, or a
// parse error naming the line. Blank lines and comments are not counted.
Status checkDocumentLayout(const std::string& path, const std::string& text,
                           const std::string& what) {
  std::size_t first_indent = std::string::npos;  // of the first line of content
  int first_line = 0;
  int end_marker_line = 0;  // the line of a "..." (the end of the document), or 0
  int line = 0;
  const auto refuse = [&](const std::string& why) {
    return parseError(path + " line " + std::to_string(line) + ": " + why + ": not a " + what);
  };
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    const std::size_t content = text.find_first_not_of(" \t\r", start);
    const std::size_t at = content < end ? content : end;
    const std::size_t indent = at - start;
    const auto startsWith = [&](const char* s) {
      return text.compare(at, std::char_traits<char>::length(s), s) == 0;
    };
    const bool content_line = at != end && text[at] != '#';
    start = end + 1;
    if (!content_line) continue;
    if (first_indent == std::string::npos) {  // before the content: directives and "---"
      if (indent == 0 && text[at] == '%') continue;
      if (startsWith("---")) {
        const std::size_t after = text.find_first_not_of(" \t\r", at + 3);
        if (after < end && text[after] != '#') return refuse("content on the '---' line");
        continue;
      }
    }
    if (end_marker_line != 0)
      return refuse("content after the end of the document ('...' on line " +
                    std::to_string(end_marker_line) + ")");
    if (startsWith("...")) {
      end_marker_line = line;
    } else if (first_indent == std::string::npos) {
      first_indent = indent;
      first_line = line;
    } else if (startsWith("---")) {
      return refuse("a second document");
    } else if (indent < first_indent) {
      return refuse("indented less than the first line of content (line " +
                    std::to_string(first_line) + ")");
    }
  }
  return Status();
}

}  // namespace

namespace {
constexpr int kMaxFlowDepth = 64;
constexpr int kMaxLineNesting = 512;
}  // namespace

Status checkYamlText(const std::string& path, const std::string& text, const std::string& what) {
  if (text.size() > kYamlFileMaxBytes)
    return parseError(path + ": " + std::to_string(text.size()) + " bytes is too large for a " +
                      what + " (at most 1 MiB)");
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return parseError(path + ": file has no content");
  if (text[first] == '<') return parseError(path + ": XML is not read; use YAML or JSON");
  // JSON (what OpenCV parses when the text starts with '{') nests by brackets only; in YAML a
  // "key:" or "- " can open a level too.
  const bool json = text[first] == '{';
  if (text.find('\0') != std::string::npos)
    return parseError(path + ": holds NUL bytes, not a YAML or JSON text file");
  if (!json) HOTRACK_RETURN_IF_ERROR(checkDocumentLayout(path, text, what));
  {
    std::string literal;
    if (const int line = lineOfOversizedInteger(text, &literal))
      return parseError(path + " line " + std::to_string(line) + ": integer " + literal +
                        " does not fit 32 bits");
  }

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
                            ": nested more than 64 brackets deep: not a " + what);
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
                        ": nested too deep (over 512 levels on one line): not a " + what);
  }
  return Status();
}

Status openCheckedYaml(const std::string& path, const std::string& what, cv::FileStorage* storage) {
  namespace fs = std::filesystem;
  std::error_code ec;
  HOTRACK_RETURN_IF_ERROR(checkReadableFile(path, what));
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return ioError(path + ": cannot read its size (" + ec.message() + ")");
  if (size == 0) return parseError(path + ": file is empty");
  if (size > kYamlFileMaxBytes)
    return parseError(path + ": " + std::to_string(size) + " bytes is too large for a " + what +
                      " (at most 1 MiB)");
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) return ioError(path + ": cannot be read");
    text = bytes.str();
  }
  HOTRACK_RETURN_IF_ERROR(checkYamlText(path, text, what));
  try {
    if (!storage->open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY))
      return parseError(path + ": not a readable YAML or JSON file");
  } catch (const cv::Exception& e) {
    return parseError(path + ": malformed YAML/JSON (" + describeParserError(e) + ")");
  } catch (const std::exception& e) {  // e.g. std::bad_alloc
    return parseError(path + ": cannot be read (" + e.what() + ")");
  }
  return Status();
}

std::string describeParserError(const cv::Exception& e) {
  std::string what = e.err + (e.func.empty() ? "" : ": ") + e.func;
  if (what.size() > 240) what = what.substr(0, 240) + " …";
  return what;
}

}  // namespace hotrack::internal
