#include "io/file_check.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace hotrack::internal {

namespace fs = std::filesystem;

namespace {
std::string withArticle(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string("aeiou").find(noun[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + noun;
}
}  // namespace

bool pathExists(const std::string& path) {
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(path, ec);
  return link.type() != fs::file_type::not_found && link.type() != fs::file_type::none;
}

Status checkReadableFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // follows symbolic links
  if (status.type() == fs::file_type::not_found) {
    std::error_code link_ec;
    if (fs::is_symlink(fs::symlink_status(path, link_ec)))
      return notFound(path + ": " + what + " not found (a symbolic link to a missing file)");
    return notFound(path + ": " + what + " not found");
  }
  if (ec) {
    if (ec == std::errc::too_many_symbolic_link_levels)
      return ioError(path + ": symbolic link loop (too many levels of symbolic links)");
    if (ec == std::errc::permission_denied)
      return ioError(path + ": permission denied (a folder on the path cannot be searched)");
    return ioError(path + ": cannot be read (" + ec.message() + ")");
  }
  switch (status.type()) {
    case fs::file_type::regular: break;
    case fs::file_type::directory:
      return ioError(path + ": is a directory, not " + withArticle(what));
    case fs::file_type::fifo: return ioError(path + ": is a FIFO (named pipe), not a regular file");
    case fs::file_type::socket: return ioError(path + ": is a socket, not a regular file");
    case fs::file_type::block:
    case fs::file_type::character: return ioError(path + ": is a device, not a regular file");
    default: return ioError(path + ": is not a regular file");
  }
  // Root passes every permission check here; the read that follows still reports a failure.
  if (::access(path.c_str(), R_OK) != 0) {
    const int error = errno;
    if (error == EACCES) return ioError(path + ": permission denied (the file cannot be read)");
    return ioError(path + ": cannot be read (" + std::strerror(error) + ")");
  }
  return Status();
}

}  // namespace hotrack::internal
