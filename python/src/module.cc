// The extension module hotrack._hotrack: the exception classes, the numpy helpers of common.h,
// and the module definition that calls each part's bind function.
#include <pybind11/functional.h>

#include <cstring>

#include "common.h"

namespace hotrack_py {

namespace {

// The exception classes, created once at import and never freed (as the module lives).
PyObject* g_error = nullptr;
PyObject* g_invalid_argument = nullptr;
PyObject* g_not_found = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_parse_error = nullptr;
PyObject* g_unsupported = nullptr;
PyObject* g_failed_precondition = nullptr;
PyObject* g_end_of_stream = nullptr;
PyObject* g_internal = nullptr;

PyObject* newException(py::module_& m, const char* name, const char* doc,
                       std::initializer_list<PyObject*> bases) {
  py::tuple base_tuple(bases.size());
  std::size_t i = 0;
  for (PyObject* b : bases) base_tuple[i++] = py::reinterpret_borrow<py::object>(b);
  const std::string full = std::string("hotrack.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, base_tuple.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  Py_INCREF(type);  // one reference for the module, one kept here
  m.add_object(name, py::reinterpret_steal<py::object>(type));
  return type;
}

PyObject* exceptionFor(hotrack::StatusCode code) {
  switch (code) {
    case hotrack::StatusCode::kInvalidArgument: return g_invalid_argument;
    case hotrack::StatusCode::kNotFound: return g_not_found;
    case hotrack::StatusCode::kIoError: return g_io_error;
    case hotrack::StatusCode::kParseError: return g_parse_error;
    case hotrack::StatusCode::kUnsupported: return g_unsupported;
    case hotrack::StatusCode::kFailedPrecondition: return g_failed_precondition;
    case hotrack::StatusCode::kEndOfStream: return g_end_of_stream;
    case hotrack::StatusCode::kInternal: return g_internal;
    case hotrack::StatusCode::kOk: break;
  }
  return g_error;
}

void raiseStatus(const hotrack::Status& status) {
  PyObject* type = exceptionFor(status.code());
  PyObject* exc = PyObject_CallFunction(type, "s", status.message().c_str());
  if (exc == nullptr) return;  // the call set an error of its own
  PyObject* code = PyUnicode_FromString(hotrack::statusCodeName(status.code()));
  if (code != nullptr) {
    PyObject_SetAttrString(exc, "code", code);
    Py_DECREF(code);
  }
  PyErr_SetObject(type, exc);
  Py_DECREF(exc);
}

}  // namespace

void registerErrors(py::module_& m) {
  g_error = newException(m, "Error",
                         "Base class of every error the library reports (a non-ok hotrack::Status). "
                         "`code` is the status code's name, e.g. 'invalid argument'; str(e) is "
                         "the library's message, naming what was wrong.",
                         {PyExc_Exception});
  g_invalid_argument = newException(
      m, "InvalidArgumentError",
      "An argument or option is out of range or of the wrong size, or an array of the wrong "
      "dtype, shape or size (StatusCode.kInvalidArgument). A ValueError.",
      {g_error, PyExc_ValueError});
  g_not_found = newException(m, "NotFoundError",
                             "A file, key or item does not exist (kNotFound). A FileNotFoundError "
                             "(so an OSError).",
                             {g_error, PyExc_FileNotFoundError});
  g_io_error = newException(m, "IoError",
                            "A file could not be read or written (kIoError): permission, a "
                            "directory where a file belongs, a full disk. An OSError.",
                            {g_error, PyExc_OSError});
  g_parse_error = newException(m, "ParseError",
                               "A file exists but its content is malformed (kParseError). A "
                               "RuntimeError.",
                               {g_error, PyExc_RuntimeError});
  g_unsupported = newException(m, "UnsupportedError",
                               "A valid request this build cannot serve (kUnsupported). A "
                               "RuntimeError.",
                               {g_error, PyExc_RuntimeError});
  g_failed_precondition = newException(
      m, "FailedPreconditionError",
      "The call is not allowed in the current state (kFailedPrecondition), e.g. writing after "
      "finish(), or a progress callback that returned False. A RuntimeError.",
      {g_error, PyExc_RuntimeError});
  g_end_of_stream = newException(m, "EndOfStreamError",
                                 "A frame source has no more frames (kEndOfStream). Iteration "
                                 "and next() report it as the end, not as this error.",
                                 {g_error, PyExc_RuntimeError});
  g_internal = newException(m, "InternalError",
                            "A broken invariant inside the library (kInternal; a bug, please "
                            "report it). A RuntimeError.",
                            {g_error, PyExc_RuntimeError});

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const StatusError& e) {
      raiseStatus(e.status());
    }
  });
}

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

std::string dtypeText(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

namespace {

py::array toArray(const py::handle& value, const std::string& what, const std::string& expected) {
  if (py::isinstance<py::array>(value)) return py::reinterpret_borrow<py::array>(value);
  py::array a = py::array::ensure(value);
  if (!a) throwInvalid(what + ": expected " + expected + ", got an object of type " +
                       std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  return a;
}

// A C-contiguous, aligned copy of `a` with the same dtype.
py::array contiguousCopy(const py::array& a) {
  py::array out(a.dtype(), std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
  py::module_::import("numpy").attr("copyto")(out, a);
  return out;
}

constexpr py::ssize_t kMaxSide = 1 << 16;

}  // namespace

FrameArrays frameFromArrays(const py::handle& depth, const py::handle& color,
                            double depth_scale_mm, double timestamp_s, std::int64_t index,
                            const hotrack::CameraIntrinsics* expected) {
  FrameArrays out;
  const std::string depth_expected = "a 2-D numpy array of dtype uint16, shape (height, width)";
  py::array d = toArray(depth, "depth", depth_expected);
  if (!py::array_t<std::uint16_t>::check_(d))
    throwInvalid("depth: expected dtype uint16 (native byte order), got " + dtypeText(d) +
                 " (" + depth_expected + ")");
  if (d.ndim() != 2)
    throwInvalid("depth: expected " + depth_expected + ", got ndim " + std::to_string(d.ndim()) +
                 ", shape " + shapeText(d));
  const py::ssize_t h = d.shape(0), w = d.shape(1);
  if (h == 0 || w == 0) throwInvalid("depth: the image is empty, shape " + shapeText(d));
  if (h > kMaxSide || w > kMaxSide)
    throwInvalid("depth: shape " + shapeText(d) + " is too large (at most 65536 per side)");
  if (expected != nullptr && (h != expected->height || w != expected->width))
    throwInvalid("depth: shape " + shapeText(d) + " does not match the camera: expected (" +
                 std::to_string(expected->height) + ", " + std::to_string(expected->width) +
                 ") (height, width)");
  const bool depth_rows_ok =
      d.strides(1) == 2 && (h == 1 || (d.strides(0) >= 2 * w && d.strides(0) % 2 == 0)) &&
      reinterpret_cast<std::uintptr_t>(d.data()) % alignof(std::uint16_t) == 0;
  out.depth = depth_rows_ok ? d : contiguousCopy(d);
  out.view.depth.data = static_cast<const std::uint16_t*>(out.depth.data());
  out.view.depth.width = int(w);
  out.view.depth.height = int(h);
  out.view.depth.stride_bytes = h == 1 ? 0 : std::size_t(out.depth.strides(0));

  if (!color.is_none()) {
    const std::string color_expected =
        "a 3-D numpy array of dtype uint8, shape (height, width, 3), BGR";
    py::array c = toArray(color, "color", color_expected);
    if (!py::array_t<std::uint8_t>::check_(c))
      throwInvalid("color: expected dtype uint8, got " + dtypeText(c) + " (" + color_expected +
                   ")");
    if (c.ndim() != 3 || c.shape(2) != 3)
      throwInvalid("color: expected " + color_expected + ", got shape " + shapeText(c));
    if (c.shape(0) != h || c.shape(1) != w)
      throwInvalid("color: shape " + shapeText(c) + " does not match the depth image: expected (" +
                   std::to_string(h) + ", " + std::to_string(w) + ", 3)");
    const bool color_rows_ok = c.strides(2) == 1 && c.strides(1) == 3 &&
                               (h == 1 || c.strides(0) >= 3 * w);
    out.color = color_rows_ok ? c : contiguousCopy(c);
    out.view.color.data = static_cast<const std::uint8_t*>(out.color.data());
    out.view.color.width = int(w);
    out.view.color.height = int(h);
    out.view.color.stride_bytes = h == 1 ? 0 : std::size_t(out.color.strides(0));
  }
  out.view.depth_scale_mm = depth_scale_mm;
  out.view.timestamp_s = timestamp_s;
  out.view.index = index;
  return out;
}

py::array_t<std::uint8_t> labelsFromArray(const py::handle& labels, int width, int height,
                                          const std::string& what) {
  const std::string expected = "a 2-D numpy array of dtype uint8, shape (height, width)";
  py::array a = toArray(labels, what, expected);
  if (!py::array_t<std::uint8_t>::check_(a))
    throwInvalid(what + ": expected dtype uint8, got " + dtypeText(a) + " (" + expected + ")");
  if (a.ndim() != 2 || a.shape(0) != height || a.shape(1) != width)
    throwInvalid(what + ": expected shape (" + std::to_string(height) + ", " +
                 std::to_string(width) + "), got " + shapeText(a));
  const bool contiguous = a.strides(1) == 1 && (height == 1 || a.strides(0) == width);
  return py::array_t<std::uint8_t>(contiguous ? a : contiguousCopy(a));
}

hotrack::SynthProgressCallback ProgressBridge::callback() {
  if (callable_.is_none()) return {};
  return [this](const hotrack::SynthProgress& p) -> bool {
    py::gil_scoped_acquire gil;
    if (error_) return false;
    try {
      py::object r = callable_(p.stage, p.done, p.total);
      return r.is_none() || r.cast<bool>();
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  };
}

void ProgressBridge::rethrow() {
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

}  // namespace hotrack_py

PYBIND11_MODULE(_hotrack, m) {
  namespace py = pybind11;
  m.doc() =
      "hotrack: real-time joint tracking of a hand and the rigid object it manipulates from one "
      "RGB-D camera (Sridhar et al., ECCV 2016). The native part of the `hotrack` package; "
      "import `hotrack`, not this module. Millimetres and radians; the camera frame is x right, "
      "y down, z forward.";
  m.attr("__version__") = hotrack::versionString();
  m.attr("HEADER_VERSION") = HOTRACK_VERSION_STRING;
  m.def("version_string", &hotrack::versionString,
        "The version of the linked library, 'MAJOR.MINOR.PATCH'.");
  hotrack_py::registerErrors(m);
  // For the tests: whether frameFromArrays reads the arrays in place (True) or copies them.
  m.def(
      "_frame_arrays_in_place",
      [](const py::object& depth, const py::object& color) {
        hotrack_py::FrameArrays fa = hotrack_py::frameFromArrays(depth, color, 1.0, 0.0, -1, nullptr);
        return py::make_tuple(fa.depth.ptr() == depth.ptr(),
                              color.is_none() ? py::object(py::none())
                                              : py::bool_(fa.color.ptr() == color.ptr()));
      },
      py::arg("depth"), py::arg("color") = py::none());
  hotrack_py::bindCore(m);
  hotrack_py::bindSequence(m);  // before the options: TrackerOptions.for_sequence takes one
  hotrack_py::bindOptions(m);
  hotrack_py::bindModels(m);
  hotrack_py::bindEval(m);
  hotrack_py::bindSynth(m);
  hotrack_py::bindTracker(m);
}
