#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

const char* statusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kInvalidArgument: return "invalid argument";
    case StatusCode::kNotFound: return "not found";
    case StatusCode::kIoError: return "i/o error";
    case StatusCode::kParseError: return "parse error";
    case StatusCode::kUnsupported: return "unsupported";
    case StatusCode::kFailedPrecondition: return "failed precondition";
    case StatusCode::kEndOfStream: return "end of stream";
    case StatusCode::kInternal: return "internal error";
  }
  return "unknown status code";
}

Status::Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {
  if (code_ == StatusCode::kOk) message_.clear();
}

std::string Status::toString() const {
  if (ok()) return "ok";
  return std::string(statusCodeName(code_)) + ": " + message_;
}

Status Status::withContext(const std::string& context) const {
  if (ok()) return *this;
  return Status(code_, context + ": " + message_);
}

Status invalidArgument(std::string message) {
  return Status(StatusCode::kInvalidArgument, std::move(message));
}
Status notFound(std::string message) { return Status(StatusCode::kNotFound, std::move(message)); }
Status ioError(std::string message) { return Status(StatusCode::kIoError, std::move(message)); }
Status parseError(std::string message) {
  return Status(StatusCode::kParseError, std::move(message));
}
Status endOfStream(std::string message) {
  return Status(StatusCode::kEndOfStream, std::move(message));
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
