// The on-disk sequence format (sequence.h): SequenceInfo, ImageSequenceSource, SequenceWriter.
#include <cstring>
#include <mutex>

#include "common.h"
#include "fields.h"

namespace hotrack_py {

namespace {

// The source with a lock: its calls release the GIL, so two Python threads may call it at once.
struct PySource {
  std::unique_ptr<hotrack::ImageSequenceSource> source;
  std::mutex mutex;
};

struct PyWriter {
  std::unique_ptr<hotrack::SequenceWriter> writer;
  hotrack::CameraIntrinsics camera;
  bool finished = false;
  std::mutex mutex;
};

// Reads frame `index` (or the next one, index < 0) into a new frame; None at the end.
py::object readFrame(PySource& s, std::int64_t index) {
  auto frame = std::make_unique<hotrack::RgbdFrame>();
  hotrack::Status status;
  {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(s.mutex);
    status = index < 0 ? s.source->next(frame.get()) : s.source->read(index, frame.get());
  }
  if (status.code() == hotrack::StatusCode::kEndOfStream) return py::none();
  check(status);
  return py::cast(std::move(frame));
}

}  // namespace

void bindSequence(py::module_& m) {
  m.attr("MAX_SEQUENCE_FRAMES") = hotrack::kMaxSequenceFrames;
  {
    using T = hotrack::SequenceInfo;
    py::class_<T> c(m, "SequenceInfo", "The content of sequence.yaml (docs/sequence-format.md).");
    c.def(py::init<>())
        .def_readwrite("format_version", &T::format_version, "Only 1 is read and written.")
        .def_readwrite("fps", &T::fps, "Nominal frame rate in Hz; > 0.")
        .def_readwrite("depth_scale_mm", &T::depth_scale_mm, "Millimetres per depth unit; > 0.")
        .def_readwrite("camera", &T::camera, "Depth (and registered colour) intrinsics.")
        .def_readwrite("hand_side", &T::hand_side)
        .def_readwrite("hand_scale", &T::hand_scale, "Hand size relative to the default; > 0.")
        .def_readwrite("has_hand_scale", &T::has_hand_scale,
                       "Whether sequence.yaml gives hand.scale (without it the tracker estimates "
                       "the scale).")
        .def_readwrite("object", &T::object, "ObjectShapeSpec; shape NONE without an object.")
        .def_readwrite("has_hsv", &T::has_hsv, "Whether object.hsv_low / hsv_high were given.")
        .def_readwrite("hsv_low", &T::hsv_low, "OpenCV HSV (H 0–179, S, V 0–255); a list copy.")
        .def_readwrite("hsv_high", &T::hsv_high, "A list copy: assign a new list to change it.")
        .def_readwrite("frames", &T::frames, "Number of frames; 0 to MAX_SEQUENCE_FRAMES.")
        .def(
            "validate", [](const T& t) { check(t.validate()); },
            "Raises InvalidArgumentError naming the key ('camera.fx').");
    addCopy(c);
  }
  m.def(
      "read_sequence_info",
      [](const std::string& dir) {
        py::gil_scoped_release nogil;
        return unwrap(hotrack::readSequenceInfo(dir));
      },
      py::arg("dir"),
      "Reads and validates <dir>/sequence.yaml (or .json); errors name the file and the key.");
  m.def(
      "write_sequence_info",
      [](const std::string& dir, const hotrack::SequenceInfo& info) {
        py::gil_scoped_release nogil;
        check(hotrack::writeSequenceInfo(dir, info));
      },
      py::arg("dir"), py::arg("info"), "Writes <dir>/sequence.yaml (validated first).");
  m.def("sequence_frame_path", &hotrack::sequenceFramePath, py::arg("dir"), py::arg("folder"),
        py::arg("index"), "The path of frame `index` in 'depth', 'color' or 'labels'.");

  py::class_<PySource>(
      m, "ImageSequenceSource",
      "Reads a sequence directory frame by frame. open() checks sequence.yaml and that every "
      "depth file exists; each frame is checked against sequence.yaml. Iterating yields "
      "RgbdFrame objects from the cursor to the end.")
      .def_static(
          "open",
          [](const std::string& dir) {
            auto s = std::make_unique<PySource>();
            {
              py::gil_scoped_release nogil;
              s->source = unwrap(hotrack::ImageSequenceSource::open(dir));
            }
            return s;
          },
          py::arg("dir"),
          "Opens a sequence: NotFoundError for a missing directory or file, ParseError naming "
          "the file and key for a malformed one.")
      .def(
          "next", [](PySource& s) { return readFrame(s, -1); },
          "The next frame (a new RgbdFrame), or None after the last one.")
      .def(
          "read",
          [](PySource& s, std::int64_t index) {
            if (index < 0) throwInvalid("read: index " + std::to_string(index) + " is < 0");
            return readFrame(s, index);
          },
          py::arg("index"), "Frame `index` (0 … frame_count − 1) without moving the cursor.")
      .def(
          "read_labels",
          [](PySource& s, std::int64_t index) {
            std::vector<std::uint8_t> labels;
            hotrack::Status status;
            {
              py::gil_scoped_release nogil;
              std::lock_guard<std::mutex> lock(s.mutex);
              status = s.source->readLabels(index, &labels);
            }
            check(status);
            const hotrack::CameraIntrinsics cam = s.source->intrinsics();
            if (labels.size() != std::size_t(cam.width) * std::size_t(cam.height))
              throw StatusError(hotrack::Status(hotrack::StatusCode::kInternal,
                                                "read_labels: unexpected label count"));
            py::array_t<std::uint8_t> out({py::ssize_t(cam.height), py::ssize_t(cam.width)});
            std::memcpy(out.mutable_data(), labels.data(), labels.size());
            return out;
          },
          py::arg("index"),
          "The per-pixel class labels (PartLabel values) of frame `index`, (height, width) uint8; "
          "NotFoundError when the sequence has no labels/.")
      .def(
          "seek",
          [](PySource& s, std::int64_t index) {
            std::lock_guard<std::mutex> lock(s.mutex);
            check(s.source->seek(index));
          },
          py::arg("index"), "Moves the cursor so that next() returns frame `index`.")
      .def_property_readonly("info", [](PySource& s) { return s.source->info(); })
      .def_property_readonly("intrinsics", [](PySource& s) { return s.source->intrinsics(); })
      .def_property_readonly("directory", [](PySource& s) { return s.source->directory(); })
      .def_property_readonly("frame_count", [](PySource& s) { return s.source->frameCount(); })
      .def_property_readonly("has_color", [](PySource& s) { return s.source->hasColor(); })
      .def_property_readonly("has_labels", [](PySource& s) { return s.source->hasLabels(); })
      .def_property_readonly("has_ground_truth",
                             [](PySource& s) { return s.source->hasGroundTruth(); })
      .def(
          "read_ground_truth",
          [](PySource& s) {
            py::gil_scoped_release nogil;
            return unwrap(s.source->readGroundTruth());
          },
          "Reads <dir>/groundtruth.csv as a PointTable; NotFoundError when there is none.")
      .def("__len__", [](PySource& s) { return s.source->frameCount(); })
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", [](PySource& s) {
        py::object f = readFrame(s, -1);
        if (f.is_none()) throw py::stop_iteration();
        return f;
      });

  py::class_<PyWriter>(
      m, "SequenceWriter",
      "Writes a sequence frame by frame: PNG depth (and colour and labels when given), then "
      "sequence.yaml and groundtruth.csv on finish(). Usable as a context manager (finish() on "
      "a clean exit).")
      .def_static(
          "create",
          [](const std::string& dir, const hotrack::SequenceInfo& info) {
            auto w = std::make_unique<PyWriter>();
            w->camera = info.camera;
            py::gil_scoped_release nogil;
            w->writer = unwrap(hotrack::SequenceWriter::create(dir, info));
            return w;
          },
          py::arg("dir"), py::arg("info"),
          "Creates `dir` (and depth/, color/, labels/ as needed); info.frames is ignored.")
      .def(
          "write",
          [](PyWriter& w, const py::object& depth, const py::object& color, const py::object& labels,
             double depth_scale_mm, double timestamp_s, std::int64_t index) {
            FrameArrays fa =
                frameFromArrays(depth, color, depth_scale_mm, timestamp_s, index, &w.camera);
            py::array_t<std::uint8_t> lab;
            if (!labels.is_none()) lab = labelsFromArray(labels, w.camera.width, w.camera.height, "labels");
            const std::uint8_t* lp = labels.is_none() ? nullptr : lab.data();
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(w.mutex);
            check(w.writer->write(fa.view, lp));
          },
          py::arg("depth"), py::arg("color") = py::none(), py::arg("labels") = py::none(),
          py::arg("depth_scale_mm") = 1.0, py::arg("timestamp_s") = 0.0,
          py::arg("index") = std::int64_t(-1),
          "Appends one frame: depth uint16 (height, width) of the camera's size, colour uint8 "
          "(height, width, 3) BGR or None, labels uint8 (height, width) or None. Once the first "
          "frame had colour (or labels), every frame must.")
      .def(
          "write_frame",
          [](PyWriter& w, const hotrack::RgbdFrame& frame, const py::object& labels) {
            py::array_t<std::uint8_t> lab;
            if (!labels.is_none()) lab = labelsFromArray(labels, frame.width(), frame.height(), "labels");
            const std::uint8_t* lp = labels.is_none() ? nullptr : lab.data();
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(w.mutex);
            check(w.writer->write(frame.view(), lp));
          },
          py::arg("frame"), py::arg("labels") = py::none(), "Appends an RgbdFrame.")
      .def(
          "set_ground_truth",
          [](PyWriter& w, hotrack::PointTable table) {
            std::lock_guard<std::mutex> lock(w.mutex);
            w.writer->setGroundTruth(std::move(table));
          },
          py::arg("table"), "The ground truth (PointTable) written on finish().")
      .def(
          "finish",
          [](PyWriter& w) {
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(w.mutex);
            w.finished = true;
            check(w.writer->finish());
          },
          "Writes sequence.yaml and groundtruth.csv. Nothing can be written after it.")
      .def_property_readonly("frames_written",
                             [](PyWriter& w) { return w.writer->framesWritten(); })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PyWriter& w, const py::object& type, const py::object&, const py::object&) {
        if (type.is_none() && !w.finished) {
          py::gil_scoped_release nogil;
          std::lock_guard<std::mutex> lock(w.mutex);
          w.finished = true;
          check(w.writer->finish());
        }
        return false;
      });
}

}  // namespace hotrack_py
