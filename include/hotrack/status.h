// hotrack/status.h — the error values returned by every fallible call: Status and Expected<T>.
//
// No exception crosses the public API. A failed call returns a Status whose message names
// what was wrong: the option or key, the file and line, or the frame index.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

#include "hotrack/export.h"
#include "hotrack/version.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     ///< an argument or option is out of range or of the wrong size
  kNotFound,            ///< a file, key or item does not exist
  kIoError,             ///< a file could not be read or written
  kParseError,          ///< a file exists but its content is malformed
  kUnsupported,         ///< a valid request this build or version cannot serve
  kFailedPrecondition,  ///< the call is not allowed in the current state
  kEndOfStream,         ///< a frame source has no more frames; not a failure
  kInternal,            ///< a broken invariant inside the library (a bug: please report)
};

/// The name of a code, e.g. "invalid argument".
HOTRACK_EXPORT const char* statusCodeName(StatusCode code);

/// The outcome of a call: ok, or a code with a message naming what was wrong.
/// Invariant: ok() if and only if code() == StatusCode::kOk, and then message() is empty.
class HOTRACK_EXPORT Status {
 public:
  Status() = default;  ///< ok
  Status(StatusCode code, std::string message);

  static Status okStatus() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  /// "ok", or "<code name>: <message>".
  std::string toString() const;

  /// The same status with "context: " put before the message (ok stays ok). Used to
  /// say where a nested error happened, e.g. "depth/000007.png: ...".
  Status withContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// Short constructors for the common codes.
HOTRACK_EXPORT Status invalidArgument(std::string message);
HOTRACK_EXPORT Status notFound(std::string message);
HOTRACK_EXPORT Status ioError(std::string message);
HOTRACK_EXPORT Status parseError(std::string message);
HOTRACK_EXPORT Status endOfStream(std::string message);

/// A value of type T, or the Status that says why there is none.
/// Invariant: exactly one of a value and a non-ok status is held.
template <typename T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Expected(Status status) : status_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    if (status_.ok()) status_ = Status(StatusCode::kInternal, "Expected built from an ok Status");
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// ok when a value is held.
  const Status& status() const { return status_; }

  /// The value. Precondition: ok().
  T& value() & {
    assert(ok());
    return *value_;
  }
  const T& value() const& {
    assert(ok());
    return *value_;
  }
  T&& value() && {
    assert(ok());
    return std::move(*value_);
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  /// The value, or `fallback` when there is none.
  T valueOr(T fallback) const& { return ok() ? *value_ : std::move(fallback); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

/// Returns early from the enclosing function when `expr` yields a non-ok Status.
#define HOTRACK_RETURN_IF_ERROR(expr)             \
  do {                                            \
    ::hotrack::Status hotrack_status_ = (expr);   \
    if (!hotrack_status_.ok()) return hotrack_status_; \
  } while (false)
