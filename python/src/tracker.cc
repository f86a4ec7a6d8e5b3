// The tracker (tracker.h), its result, the part classifiers it takes (part_classifier.h,
// forest_classifier.h) and the tracked.csv writer (tracked_table.h).
//
// Tracker.track() checks the arrays while holding the GIL, then releases it for the C++ call:
// two trackers track in parallel from two Python threads. Each tracker has a mutex, so one
// tracker called from two threads at once serialises instead of racing.
#include <mutex>
#include <type_traits>
#include <unordered_map>

#include "common.h"
#include "fields.h"

namespace hotrack_py {

namespace {

// Which tracker each part classifier given from Python serves: a classifier is not thread-safe,
// so one shared by two trackers (tracking in two threads) is refused.
std::mutex g_classifier_mutex;
std::unordered_map<const void*, const void*> g_classifier_owner;

struct PyTracker {
  std::unique_ptr<hotrack::Tracker> tracker;
  hotrack::CameraIntrinsics camera;
  std::mutex mutex;
  const void* classifier = nullptr;  // the one set_part_classifier gave, registered above

  void releaseClassifier() {
    if (classifier == nullptr) return;
    std::lock_guard<std::mutex> lock(g_classifier_mutex);
    auto it = g_classifier_owner.find(classifier);
    if (it != g_classifier_owner.end() && it->second == this) g_classifier_owner.erase(it);
    classifier = nullptr;
  }
  ~PyTracker() { releaseClassifier(); }  // no call runs: nothing holds this tracker any more
};

// Runs f() on the tracker without the GIL and under the tracker's lock.
template <typename F>
auto locked(PyTracker& t, F&& f) {
  py::gil_scoped_release nogil;
  std::lock_guard<std::mutex> lock(t.mutex);
  return f(*t.tracker);
}

constexpr int kNumEnergies = int(hotrack::kProposalEnergyNames.size());
constexpr int kNumStages = int(hotrack::kStageNames.size());

bool isTracked(const hotrack::TrackResult& r) { return hotrack::hasPose(r.status); }

struct PyTableWriter {
  std::unique_ptr<hotrack::TrackedTableWriter> writer;
  bool closed = false;
  std::mutex mutex;
};

}  // namespace

void bindTracker(py::module_& m) {
  checkedEnum(
      py::enum_<hotrack::TrackStatus>(m, "TrackStatus", "What happened to a frame.")
          .value("TRACKED", hotrack::TrackStatus::kTracked, "optimised from the last pose")
          .value("INITIALIZED", hotrack::TrackStatus::kInitialized,
                 "the tracker (re)started on this frame from the frame alone")
          .value("NO_HAND", hotrack::TrackStatus::kNoHand,
                 "no hand in view; the pose is the last one")
          .value("LOST", hotrack::TrackStatus::kLost,
                 "tracked, but poorly explained for lost_frames frames: re-initialises next"));
  m.def(
      "track_status_name",
      [](hotrack::TrackStatus s) { return std::string(hotrack::trackStatusName(s)); },
      py::arg("status"), "'tracked', 'initialised', 'no_hand', 'lost'.");
  m.attr("ENERGY_NAMES") = py::cast(std::vector<std::string>(
      std::begin(hotrack::kProposalEnergyNames), std::end(hotrack::kProposalEnergyNames)));
  m.attr("STAGE_NAMES") = py::cast(
      std::vector<std::string>(std::begin(hotrack::kStageNames), std::end(hotrack::kStageNames)));

  {
    using T = hotrack::ProposalEnergies;
    py::class_<T> c(m, "ProposalEnergies",
                    "Every term's unweighted energy for one proposal at its optimum (0 for a term "
                    "not in use).");
    c.def_readonly("align", &T::align, "E_align (Eq. 3), proposal 0's objective.")
        .def_readonly("label", &T::label, "E_label (Eq. 4), proposal 1's objective.")
        .def_readonly("val", &T::val, "E_val (§6), the selection.")
        .def_readonly("alignment", &T::alignment)
        .def_readonly("semantic", &T::semantic)
        .def_readonly("joint_limits", &T::joint_limits)
        .def_readonly("temporal", &T::temporal)
        .def_readonly("contact", &T::contact)
        .def_readonly("occlusion", &T::occlusion)
        .def_readonly("silhouette", &T::silhouette, "E_f.")
        .def_readonly("hand_silhouette", &T::hand_silhouette, "E_fh.")
        .def_readonly("coverage", &T::coverage, "E_d.")
        .def_readonly("evaluations", &T::evaluations, "Energy evaluations the optimiser made.")
        .def(
            "to_dict",
            [](const T& e) {
              py::dict d;
              for (int i = 0; i < kNumEnergies; ++i)
                d[hotrack::kProposalEnergyNames[i]] = hotrack::proposalEnergy(e, i);
              d["evaluations"] = e.evaluations;
              return d;
            },
            "{name: value} in ENERGY_NAMES order, and 'evaluations'.");
  }
  {
    using T = hotrack::StageTimes;
    py::class_<T> c(m, "StageTimes", "Milliseconds spent in each stage of track(), wall clock.");
    c.def_readonly("segment", &T::segment, "Depth cut and colour segmentation.")
        .def_readonly("classify", &T::classify, "The part classifier (0 without one).")
        .def_readonly("mixture", &T::mixture, "The quadtree data mixtures.")
        .def_readonly("visibility", &T::visibility, "Occlusion map, contacts, self-overlap.")
        .def_readonly("optimize", &T::optimize, "Both proposals and the selection.")
        .def_readonly("initialize", &T::initialize, "Automatic initialisation (0 when tracked).")
        .def_readonly("total", &T::total, "The whole track() call.")
        .def(
            "to_dict",
            [](const T& t) {
              py::dict d;
              for (int i = 0; i < kNumStages; ++i)
                d[hotrack::kStageNames[i]] = hotrack::stageTime(t, i);
              return d;
            },
            "{stage: ms} in STAGE_NAMES order.");
  }

  {
    using T = hotrack::TrackResult;
    py::class_<T> c(m, "TrackResult",
                    "The outcome of one track() call. Arrays are copies (float64, camera mm).");
    c.def_readonly("status", &T::status, "TrackStatus.")
        .def_property_readonly(
            "status_name",
            [](const T& r) { return std::string(hotrack::trackStatusName(r.status)); },
            "'tracked', 'initialised', 'no_hand' or 'lost'.")
        .def_property_readonly("tracked", &isTracked,
                               "True when the frame has a pose (TRACKED, INITIALIZED or LOST), as "
                               "`hotrack track` counts it.")
        .def_readonly("frame_index", &T::frame_index, "The index given with the frame.")
        .def_readonly("hand", &T::hand, "The hand's pose (HandPose).")
        .def_property_readonly(
            "hand_params", [](const T& r) { return arrayCopy(r.hand_params); },
            "(26,): the 26 hand parameters, hand.to_vector() (hand_dof_names() order).")
        .def_property_readonly(
            "keypoints", [](const T& r) { return pointRows(r.keypoints); },
            "(21, 3): the keypoints (HandKeypoint order), camera mm.")
        .def_property_readonly(
            "fingertips", [](const T& r) { return pointRows(r.fingertips); },
            "(5, 3): thumb … little fingertips, camera mm.")
        .def_readonly("has_object", &T::has_object)
        .def_readonly("object", &T::object, "cam_from_object (RigidPose); see has_object.")
        .def_property_readonly(
            "object_pose",
            [](const T& r) -> py::object {
              if (!r.has_object) return py::none();
              return poseMatrix(r.object);
            },
            "(4, 4) cam_from_object, or None without an object.")
        .def_property_readonly(
            "corners", [](const T& r) { return optionalPoints(r.corners); },
            "(3, 3): the object's corners c0–c2 in camera mm; NaN rows where absent.")
        .def_readonly("chosen_proposal", &T::chosen_proposal, "0 = E_align, 1 = E_label.")
        .def_property_readonly(
            "proposals",
            [](const T& r) {
              return py::make_tuple(py::cast(r.proposals[0]), py::cast(r.proposals[1]));
            },
            "(ProposalEnergies of proposal 0, of proposal 1).")
        .def_property_readonly(
            "energies",
            [](const T& r) {
              py::dict d;
              for (int i = 0; i < kNumEnergies; ++i) {
                py::array_t<double> v(2);
                v.mutable_at(0) = hotrack::proposalEnergy(r.proposals[0], i);
                v.mutable_at(1) = hotrack::proposalEnergy(r.proposals[1], i);
                d[hotrack::kProposalEnergyNames[i]] = v;
              }
              return d;
            },
            "{term name: (2,) array of proposal 0's and 1's value}, ENERGY_NAMES order.")
        .def_readonly("confidence", &T::confidence,
                      "Cosine similarity of data and model at the chosen pose, [0, 1].")
        .def_readonly("hand_data_gaussians", &T::hand_data_gaussians)
        .def_readonly("object_data_gaussians", &T::object_data_gaussians)
        .def_readonly("touches", &T::touches, "Size of the contact set used.")
        .def_readonly("object_turned", &T::object_turned)
        .def_readonly("hand_scale", &T::hand_scale, "The hand model's scale after this frame.")
        .def_readonly("hand_scale_frozen", &T::hand_scale_frozen)
        .def_readonly("ms", &T::ms, "StageTimes.")
        .def_property_readonly(
            "stage_ms",
            [](const T& r) {
              py::dict d;
              for (int i = 0; i < kNumStages; ++i)
                d[hotrack::kStageNames[i]] = hotrack::stageTime(r.ms, i);
              return d;
            },
            "{stage: ms}, STAGE_NAMES order.")
        .def("__repr__", [](const T& r) {
          return py::str(
                     "TrackResult(frame_index={}, status={}, confidence={:.3f}, "
                     "has_object={}, total_ms={:.2f})")
              .format(r.frame_index, hotrack::trackStatusName(r.status), r.confidence, r.has_object,
                      r.ms.total);
        });
  }

  // ---- part classifiers ----
  py::class_<hotrack::PartClassifier, std::shared_ptr<hotrack::PartClassifier>>(
      m, "PartClassifier",
      "A per-pixel hand-part classifier (§3) for Tracker.set_part_classifier. One classifier "
      "serves one tracker (it is not thread-safe).")
      .def_property_readonly(
          "name", [](const hotrack::PartClassifier& c) { return std::string(c.name()); });
  py::class_<hotrack::OracleLabelClassifier, hotrack::PartClassifier,
             std::shared_ptr<hotrack::OracleLabelClassifier>>(
      m, "OracleLabelClassifier",
      "The oracle: each hand pixel's label from the sequence's labels/ (the answer key: for "
      "ablations and tests).")
      .def_static(
          "from_sequence",
          [](const std::string& dir, const hotrack::OracleLabelOptions& options) {
            py::gil_scoped_release nogil;
            return std::shared_ptr<hotrack::OracleLabelClassifier>(
                unwrap(hotrack::OracleLabelClassifier::fromSequence(dir, options)));
          },
          py::arg("dir"), py::arg("options") = hotrack::OracleLabelOptions(),
          "Opens the sequence; NotFoundError without labels/.");
  py::class_<hotrack::ForestClassifier, hotrack::PartClassifier,
             std::shared_ptr<hotrack::ForestClassifier>>(
      m, "ForestClassifier", "The two-layer forest classifier (the tracker's default).")
      .def_static(
          "load",
          [](const hotrack::ForestClassifierOptions& options, hotrack::HandSide side) {
            py::gil_scoped_release nogil;
            return std::shared_ptr<hotrack::ForestClassifier>(
                unwrap(hotrack::ForestClassifier::load(options, side)));
          },
          py::arg("options") = hotrack::ForestClassifierOptions(),
          py::arg("side") = hotrack::HandSide::kRight,
          "Loads the six forests for a hand of `side` (a left hand uses the mirrored forests); "
          "errors name the file and what is wrong with it.")
      .def_property_readonly("hand_side", &hotrack::ForestClassifier::handSide,
                             "The hand the forests are for (load's side).");

  // ---- the tracker ----
  py::class_<PyTracker> tracker(
      m, "Tracker",
      "The tracker: a hand and the object it holds, one RGB-D frame at a time (Sridhar et al., "
      "ECCV 2016). One per camera stream. track() releases the GIL; calls on one tracker from "
      "several threads are serialised.");
  auto create = [](const hotrack::TrackerOptions& options) {
    auto t = std::make_unique<PyTracker>();
    t->camera = options.camera;
    py::gil_scoped_release nogil;
    t->tracker = unwrap(hotrack::Tracker::create(options));
    return t;
  };
  tracker.def(py::init(create), py::arg("options"), "Same as Tracker.create(options).")
      .def_static("create", create, py::arg("options"),
                  "Validates the options and builds the tracker (loading the forests, starting "
                  "its worker thread when two_threads). Raises InvalidArgumentError naming the "
                  "bad option, an OSError subclass when the forest files are missing.")
      .def(
          "track",
          [](PyTracker& t, const py::object& depth, const py::object& color, double depth_scale_mm,
             double timestamp_s, std::int64_t index) {
            FrameArrays fa =
                frameFromArrays(depth, color, depth_scale_mm, timestamp_s, index, &t.camera);
            auto result = std::make_unique<hotrack::TrackResult>();
            const hotrack::Status status =
                locked(t, [&](hotrack::Tracker& tr) { return tr.track(fa.view, result.get()); });
            check(status);
            return result;
          },
          py::arg("depth"), py::arg("color") = py::none(), py::kw_only(),
          py::arg("depth_scale_mm") = 1.0, py::arg("timestamp_s") = 0.0,
          py::arg("index") = std::int64_t(-1),
          "Tracks one frame and returns a TrackResult. depth: uint16 (height, width) of the "
          "camera's size, 0 = no reading, depth_scale_mm per unit; color: uint8 (height, width, "
          "3) BGR registered to the depth, or None. Arrays whose rows are contiguous (any "
          "C-contiguous array, or a crop of one) are read in place; others are copied first. A "
          "wrong dtype, ndim, shape or an empty image raises InvalidArgumentError (a ValueError) "
          "naming what was expected; the tracker is then unchanged. A frame without a hand is "
          "not an error: status NO_HAND. The GIL is released while tracking.")
      .def(
          "track_frame",
          [](PyTracker& t, const hotrack::RgbdFrame& frame) {
            if (frame.width() != t.camera.width || frame.height() != t.camera.height)
              throwInvalid("frame: " + std::to_string(frame.width()) + "x" +
                           std::to_string(frame.height()) +
                           " does not match the camera: " + std::to_string(t.camera.width) + "x" +
                           std::to_string(t.camera.height) + " (width x height)");
            auto result = std::make_unique<hotrack::TrackResult>();
            const hotrack::Status status = locked(
                t, [&](hotrack::Tracker& tr) { return tr.track(frame.view(), result.get()); });
            check(status);
            return result;
          },
          py::arg("frame"), "Tracks an RgbdFrame (from ImageSequenceSource, Renderer, …).")
      .def(
          "reset", [](PyTracker& t) { locked(t, [](hotrack::Tracker& tr) { tr.reset(); }); },
          "Forgets the history: the next frame initialises.")
      .def(
          "set_pose",
          [](PyTracker& t, const hotrack::ScenePose& pose) {
            check(locked(t, [&](hotrack::Tracker& tr) { return tr.setPose(pose); }));
          },
          py::arg("pose"),
          "Starts from a known pose (ScenePose): the next frame is tracked from it. Raises "
          "InvalidArgumentError (tracker unchanged) for a pose that is not finite, a rotation "
          "that is not one, or a hand not in front of the camera.")
      .def(
          "set_pose",
          [](PyTracker& t, const hotrack::HandPose& hand, const hotrack::RigidPose& object) {
            const hotrack::ScenePose pose{hand, object};
            check(locked(t, [&](hotrack::Tracker& tr) { return tr.setPose(pose); }));
          },
          py::arg("hand"), py::arg("object") = hotrack::RigidPose(),
          "The same with the hand's pose and the object's cam_from_object.")
      .def(
          "set_hand_model",
          [](PyTracker& t, const hotrack::HandModel& model) {
            check(locked(t, [&](hotrack::Tracker& tr) { return tr.setHandModel(model); }));
          },
          py::arg("model"), "Replaces the hand model; resets the tracker.")
      .def(
          "set_object_model",
          [](PyTracker& t, const hotrack::ObjectModel& model) {
            locked(t, [&](hotrack::Tracker& tr) { tr.setObjectModel(model); });
          },
          py::arg("model"), "Sets the object (an empty ObjectModel: hand only); resets.")
      .def(
          "set_part_classifier",
          [](PyTracker& t, std::shared_ptr<hotrack::PartClassifier> classifier) {
            const void* key = classifier.get();
            if (key != nullptr && key != t.classifier) {
              std::lock_guard<std::mutex> lock(g_classifier_mutex);
              auto it = g_classifier_owner.find(key);
              if (it != g_classifier_owner.end() && it->second != &t)
                throwInvalid(
                    "set_part_classifier: this classifier serves another tracker (a "
                    "classifier is not thread-safe: make one per tracker)");
              g_classifier_owner[key] = &t;
            }
            locked(t, [&](hotrack::Tracker& tr) { tr.setPartClassifier(classifier); });
            if (key != t.classifier) {
              t.releaseClassifier();
              t.classifier = key;
            }
          },
          py::arg("classifier"),
          "The part classifier for E_s (OracleLabelClassifier, ForestClassifier), or None for "
          "none. The tracker keeps it alive; do not share one between trackers.")
      .def_property_readonly(
          "options",
          [](PyTracker& t) { return locked(t, [](hotrack::Tracker& tr) { return tr.options(); }); },
          "The options it was created with (a copy).")
      .def_property_readonly(
          "hand_model",
          [](PyTracker& t) {
            return locked(t, [](hotrack::Tracker& tr) { return tr.handModel(); });
          },
          "The hand model in use (its scale moves with estimate_hand_scale).")
      .def_property_readonly(
          "object_model",
          [](PyTracker& t) {
            return locked(t, [](hotrack::Tracker& tr) { return tr.objectModel(); });
          },
          "The object model in use (empty: hand only).")
      .def_property_readonly(
          "camera", [](PyTracker& t) { return t.camera; },
          "The camera whose frames track() takes.");
  tracker.def_property_readonly(
      "working_camera",
      [](PyTracker& t) {
        return locked(t, [](hotrack::Tracker& tr) { return tr.workingCamera(); });
      },
      "The camera the input stage works at (options.camera, reduced by a whole factor when "
      "wider than options.working_width).");

  // ---- tracked.csv ----
  {
    using T = hotrack::TrackedTableLayout;
    py::class_<T> c(m, "TrackedTableLayout",
                    "The names of tracked.csv's energy and stage columns (without 'energy_' / "
                    "'ms_').");
    c.def(py::init<>())
        .def_readwrite("energies", &T::energies)
        .def_readwrite("stages", &T::stages)
        .def_static("default", &hotrack::TrackedTableLayout::forTracker,
                    "The layout `hotrack track` writes: p0_align … p1_coverage, segment … total.")
        .def("validate", [](const T& t) { check(t.validate()); });
  }
  m.def("tracked_table_columns", &hotrack::trackedTableColumns, py::arg("layout"),
        "The full header of tracked.csv for `layout`.");
  {
    using T = hotrack::TrackedRow;
    py::class_<T> c(m, "TrackedRow", "One row of tracked.csv.");
    c.def(py::init<>())
        .def_static(
            "from_result",
            [](const hotrack::TrackResult& r, const py::object& frame) {
              return hotrack::TrackedRow::fromResult(
                  r, frame.is_none() ? std::max<std::int64_t>(r.frame_index, 0)
                                     : frame.cast<std::int64_t>());
            },
            py::arg("result"), py::arg("frame") = py::none(),
            "The row `hotrack track` writes for a result (frame: result.frame_index by default).")
        .def_readwrite("frame", &T::frame)
        .def_readwrite("status", &T::status)
        .def_readwrite("proposal", &T::proposal, "-1: none (written empty).")
        .def_property(
            "fingertips", [](const T& r) { return optionalPoints(r.fingertips); },
            [](T& r, const py::object& v) {
              r.fingertips = pointsFromArray<hotrack::kNumFingertips>(v, "fingertips");
            },
            "(5, 3); NaN rows are empty cells.")
        .def_property(
            "corners", [](const T& r) { return optionalPoints(r.corners); },
            [](T& r, const py::object& v) {
              r.corners = pointsFromArray<hotrack::kNumCorners>(v, "corners");
            },
            "(3, 3); NaN rows are empty cells.")
        .def_readwrite("confidence", &T::confidence, "A float or None.")
        .def_readwrite("energies", &T::energies, "[(name, value)] (a copy: assign to change).")
        .def_readwrite("stage_ms", &T::stage_ms, "[(name, ms)] (a copy: assign to change).")
        .def_readwrite("hand_params", &T::hand_params, "26 values or None.")
        .def_readwrite("cam_from_object", &T::cam_from_object, "A RigidPose or None.");
  }
  py::class_<PyTableWriter>(m, "TrackedTableWriter",
                            "Writes tracked.csv row by row, flushing after each. Usable as a "
                            "context manager (close() on exit).")
      .def_static(
          "open",
          [](const std::string& path, const py::object& layout) {
            std::optional<hotrack::TrackedTableLayout> l;
            if (layout.is_none())
              l = hotrack::TrackedTableLayout::forTracker();
            else
              l = layout.cast<hotrack::TrackedTableLayout>();
            auto w = std::make_unique<PyTableWriter>();
            py::gil_scoped_release nogil;
            w->writer = unwrap(hotrack::TrackedTableWriter::open(path, l));
            return w;
          },
          py::arg("path"), py::arg("layout") = py::none(),
          "Creates (truncates) `path`; layout None: TrackedTableLayout.default(), the columns "
          "of `hotrack track`.")
      .def(
          "write",
          [](PyTableWriter& w, const hotrack::TrackedRow& row) {
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(w.mutex);
            check(w.writer->write(row));
          },
          py::arg("row"), "Appends one TrackedRow.")
      .def(
          "write_result",
          [](PyTableWriter& w, const hotrack::TrackResult& r, const py::object& frame) {
            const hotrack::TrackedRow row = hotrack::TrackedRow::fromResult(
                r, frame.is_none() ? (r.frame_index >= 0 ? r.frame_index : w.writer->rowsWritten())
                                   : frame.cast<std::int64_t>());
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(w.mutex);
            check(w.writer->write(row));
          },
          py::arg("result"), py::arg("frame") = py::none(),
          "Appends the row `hotrack track` writes for a TrackResult.")
      .def(
          "close",
          [](PyTableWriter& w) {
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(w.mutex);
            w.closed = true;
            check(w.writer->close());
          },
          "Writes the header if no row did, flushes and closes.")
      .def_property_readonly("path", [](PyTableWriter& w) { return w.writer->path(); })
      .def_property_readonly("rows_written",
                             [](PyTableWriter& w) { return w.writer->rowsWritten(); })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__",
           [](PyTableWriter& w, const py::object& type, const py::object&, const py::object&) {
             hotrack::Status status;
             {
               py::gil_scoped_release nogil;
               std::lock_guard<std::mutex> lock(w.mutex);
               if (w.closed) return false;
               w.closed = true;
               status = w.writer->close();
             }
             if (type.is_none()) check(status);  // else the exception in flight says more
             return false;
           });
}

}  // namespace hotrack_py
