// hotrack/status.h — the error values returned by every fallible call: Status and Expected<T>.
//
// No exception crosses the public API. A failed call returns a Status whose message names
// what was wrong: the option or key, the file and line, or the frame index.
//
// Both types are [[nodiscard]]: a call whose Status or Expected is dropped is a compiler warning.
// Where ignoring one is right, say so with `(void)call();` and a comment why.
//
// Reading the value of an Expected that holds an error (`*e`, `e->`, `e.value()`) is a
// programming error, as with Abseil's StatusOr, but a defined one in every build type: it prints
// "hotrack: Expected<T> accessed without a value: <status>" to stderr and calls std::abort().
// (The library throws no exceptions, so unlike StatusOr::value() nothing is thrown.) Check ok()
// first, or use valueOr().
#pragma once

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

// [[nodiscard]] is given on a declaration of its own because GCC does not accept it beside the
// GNU visibility attribute that HOTRACK_EXPORT expands to; the attribute carries over to the
// definition.
class [[nodiscard]] Status;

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

// Not "internal": hotrack::internal (outside the ABI namespace) is the library's private
// namespace, and a second one here would make `internal::` ambiguous inside the library.
namespace status_detail {
/// Prints "hotrack: Expected<T> accessed without a value: <status>" to stderr and aborts: the
/// defined failure of reading the value of an Expected that holds an error.
[[noreturn]] HOTRACK_EXPORT void dieOnExpectedWithoutValue(const Status& status);
}  // namespace status_detail

/// A value of type T, or the Status that says why there is none.
/// Invariant: exactly one of a value and a non-ok status is held.
///
/// The value is read with value(), * or ->; on an rvalue (`std::move(e).value()`,
/// `std::move(*e)`, `*std::move(e)`) it is moved out, so a move-only T such as std::unique_ptr can
/// be taken: `std::unique_ptr<Tracker> t = std::move(*Tracker::create(options));`. Reading the
/// value of an Expected that holds an error prints its status to stderr and aborts (see above).
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Expected(Status status) : status_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    if (status_.ok()) status_ = Status(StatusCode::kInternal, "Expected built from an ok Status");
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// ok when a value is held.
  const Status& status() const { return status_; }

  /// The value. Precondition: ok(); without a value, prints the status and aborts.
  T& value() & {
    checkHasValue();
    return *value_;
  }
  const T& value() const& {
    checkHasValue();
    return *value_;
  }
  T&& value() && {
    checkHasValue();
    return std::move(*value_);
  }
  const T&& value() const&& {
    checkHasValue();
    return std::move(*value_);
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  const T&& operator*() const&& { return std::move(*this).value(); }
  // No rvalue operator->: a member of a temporary is reached through the lvalue overloads,
  // and moving out is spelled std::move(*e) or std::move(e).value().
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  /// The value, or `fallback` when there is none.
  T valueOr(T fallback) const& { return ok() ? *value_ : std::move(fallback); }
  /// The same on an rvalue: the value is moved out (so a move-only T works).
  T valueOr(T fallback) && { return ok() ? std::move(*value_) : std::move(fallback); }

 private:
  void checkHasValue() const {
    if (!value_.has_value()) status_detail::dieOnExpectedWithoutValue(status_);
  }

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
