// Shared by the binding's translation units: the Status → exception bridge and the numpy
// conversions every part uses. Nothing here is part of the library's API.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <hotrack/hotrack.h>

namespace hotrack_py {

namespace py = pybind11;

/// A non-ok Status on its way to Python; the translator (errors.cc) raises the exception class
/// of its code with the library's message.
class StatusError : public std::exception {
 public:
  explicit StatusError(hotrack::Status status)
      : status_(std::move(status)), what_(status_.toString()) {}
  const hotrack::Status& status() const { return status_; }
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  hotrack::Status status_;
  std::string what_;
};

/// Throws StatusError when `status` is not ok.
inline void check(const hotrack::Status& status) {
  if (!status.ok()) throw StatusError(status);
}

/// The value of `e`, or throws its status.
template <typename T>
T unwrap(hotrack::Expected<T>&& e) {
  if (!e.ok()) throw StatusError(e.status());
  return std::move(e).value();
}

/// Throws an invalid-argument StatusError (raised as hotrack.InvalidArgumentError, a ValueError).
[[noreturn]] inline void throwInvalid(const std::string& message) {
  throw StatusError(hotrack::invalidArgument(message));
}

// ---- numpy helpers ----

/// A (rows, 3) float64 array of points; absent ones are rows of NaN.
template <std::size_t N>
py::array_t<double> optionalPoints(const std::array<std::optional<Eigen::Vector3d>, N>& points) {
  py::array_t<double> out({py::ssize_t(N), py::ssize_t(3)});
  auto a = out.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < N; ++i)
    for (int k = 0; k < 3; ++k)
      a(py::ssize_t(i), k) = points[i] ? (*points[i])[k] : std::numeric_limits<double>::quiet_NaN();
  return out;
}

/// The inverse of optionalPoints: a (N, 3) array-like; a row with a NaN is absent (all three
/// must then be NaN). `what` names the argument in the error.
template <std::size_t N>
std::array<std::optional<Eigen::Vector3d>, N> pointsFromArray(const py::handle& value,
                                                               const std::string& what) {
  auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!arr) {
    PyErr_Clear();
    throwInvalid(what + ": expected an array of shape (" + std::to_string(N) + ", 3) of numbers");
  }
  if (arr.ndim() != 2 || arr.shape(0) != py::ssize_t(N) || arr.shape(1) != 3)
    throwInvalid(what + ": expected shape (" + std::to_string(N) + ", 3), got " +
                 std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(
                     arr.shape(), arr.shape() + arr.ndim()))))));
  std::array<std::optional<Eigen::Vector3d>, N> out{};
  auto a = arr.template unchecked<2>();
  for (std::size_t i = 0; i < N; ++i) {
    const int nans = int(std::isnan(a(py::ssize_t(i), 0))) + int(std::isnan(a(py::ssize_t(i), 1))) +
                     int(std::isnan(a(py::ssize_t(i), 2)));
    if (nans == 3) continue;
    if (nans != 0)
      throwInvalid(what + "[" + std::to_string(i) +
                   "]: a point is all NaN (absent) or all numbers, not partly NaN");
    out[i] = Eigen::Vector3d(a(py::ssize_t(i), 0), a(py::ssize_t(i), 1), a(py::ssize_t(i), 2));
  }
  return out;
}

/// A (rows, 3) array of points (copied).
template <typename Container>
py::array_t<double> pointRows(const Container& points) {
  py::array_t<double> out({py::ssize_t(points.size()), py::ssize_t(3)});
  auto a = out.template mutable_unchecked<2>();
  py::ssize_t i = 0;
  for (const Eigen::Vector3d& p : points) {
    for (int k = 0; k < 3; ++k) a(i, k) = p[k];
    ++i;
  }
  return out;
}

/// "(240, 320)" for an array's shape.
std::string shapeText(const py::array& a);
/// "uint16", "float32", …
std::string dtypeText(const py::array& a);

/// Depth (and optional colour) arrays as a frame view. Zero-copy when each row is contiguous
/// (rows may be strided, e.g. a crop); otherwise the array is copied into `depth_copy` /
/// `color_copy`. Keeps the arrays alive while it lives. Errors (ValueError) name the array and
/// what was expected: dtype uint16 / uint8, ndim 2 / 3, 3 channels, the colour's size equal to
/// the depth's, an empty image, and — when `expected` is given — the camera's size.
struct FrameArrays {
  py::array depth;
  py::array color;
  hotrack::RgbdFrameView view;
};
FrameArrays frameFromArrays(const py::handle& depth, const py::handle& color,
                            double depth_scale_mm, double timestamp_s, std::int64_t index,
                            const hotrack::CameraIntrinsics* expected);

/// Makes `Enum(value)` from Python refuse values that are not the enum's (pybind11's own
/// constructor casts any integer, and the library indexes tables with some enums).
template <typename E>
void checkedEnum(py::enum_<E>& e) {
  std::vector<long long> values;
  for (auto item : py::dict(e.attr("__members__"))) values.push_back(py::int_(py::reinterpret_borrow<py::object>(item.second)).cast<long long>());
  const std::string name = py::str(e.attr("__name__"));
  e.def(py::init([values, name](long long v) {
          if (std::find(values.begin(), values.end(), v) == values.end())
            throwInvalid(name + "(" + std::to_string(v) + "): not a value of " + name);
          return static_cast<E>(v);
        }),
        py::arg("value"), py::prepend());
}

/// A new RgbdFrame holding a copy of the arrays (checked as frameFromArrays does).
std::unique_ptr<hotrack::RgbdFrame> frameFromArraysCopy(const py::handle& depth,
                                                        const py::handle& color, double scale,
                                                        double timestamp_s, std::int64_t index);

/// Adds copy(), __copy__ and __deepcopy__ (a C++ copy) to a bound value type.
template <typename Class>
Class& addCopy(Class& cls) {
  using T = typename Class::type;
  cls.def("copy", [](const T& t) { return T(t); }, "A copy.");
  cls.def("__copy__", [](const T& t) { return T(t); });
  cls.def("__deepcopy__", [](const T& t, py::dict) { return T(t); }, py::arg("memo"));
  return cls;
}

/// A (height, width) uint8 array checked like frameFromArrays' (name `what`), C-contiguous
/// (copied when it is not).
py::array_t<std::uint8_t> labelsFromArray(const py::handle& labels, int width, int height,
                                          const std::string& what);

/// Wraps a Python progress callable (or None) for a SynthProgressCallback: the callable is
/// called with (stage, done, total) holding the GIL; a Python exception in it stops the write,
/// and rethrow() raises it again after the library call returned.
class ProgressBridge {
 public:
  explicit ProgressBridge(py::object callable) : callable_(std::move(callable)) {}
  hotrack::SynthProgressCallback callback();
  void rethrow();

 private:
  py::object callable_;
  std::exception_ptr error_;
};

// ---- the parts of the module ----
void registerErrors(py::module_& m);
void bindCore(py::module_& m);
void bindOptions(py::module_& m);
void bindModels(py::module_& m);
void bindSequence(py::module_& m);
void bindEval(py::module_& m);
void bindSynth(py::module_& m);
void bindTracker(py::module_& m);

}  // namespace hotrack_py
