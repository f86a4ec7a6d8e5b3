#include "hotrack/status.h"

#include <cstdio>
#include <cstdlib>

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

namespace status_detail {

void dieOnExpectedWithoutValue(const Status& status) {
  // stdio rather than iostream: this may run before or after static initialisation, and must
  // print even when the program's streams are in a bad state.
  std::fprintf(stderr, "hotrack: Expected<T> accessed without a value: %s\n",
               status.toString().c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace status_detail

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
