// Generated data: the renderer and sensor noise (render.h), the benchmark sequences and the
// forests' training images (synth.h).
#include <cstring>
#include <mutex>

#include "common.h"
#include "fields.h"

namespace hotrack_py {

namespace {

// A RenderScene that owns what the C++ struct points at (the hand model, the mesh): Python
// cannot keep a raw pointer's target alive, so the scene keeps copies (both are cheap: they
// share their immutable data). `scene`'s pointers stay null; resolved() fills them.
struct PyRenderScene {
  hotrack::RenderScene scene;
  std::optional<hotrack::HandModel> hand_model;
  std::optional<hotrack::MeshHand> hand_mesh;

  hotrack::RenderScene resolved() const {
    hotrack::RenderScene s = scene;
    s.hand_model = hand_model ? &*hand_model : nullptr;
    s.hand_mesh = hand_mesh ? &*hand_mesh : nullptr;
    return s;
  }
  static PyRenderScene from(const hotrack::RenderScene& s) {
    PyRenderScene out;
    out.scene = s;
    out.scene.hand_model = nullptr;
    out.scene.hand_mesh = nullptr;
    if (s.hand_model != nullptr) out.hand_model = *s.hand_model;
    if (s.hand_mesh != nullptr) out.hand_mesh = *s.hand_mesh;
    return out;
  }
};

struct PyRenderer {
  std::optional<hotrack::Renderer> renderer;
  std::mutex mutex;
};

struct PyTrainingGenerator {
  std::optional<hotrack::TrainingImageGenerator> generator;
  std::mutex mutex;
};

py::array_t<std::uint8_t> labelImage(const std::vector<std::uint8_t>& labels, int width,
                                     int height) {
  py::array_t<std::uint8_t> out({py::ssize_t(height), py::ssize_t(width)});
  if (labels.size() == std::size_t(width) * std::size_t(height))
    std::memcpy(out.mutable_data(), labels.data(), labels.size());
  else
    std::memset(out.mutable_data(), 0, std::size_t(width) * std::size_t(height));
  return out;
}

#define RW(field, doc) def_readwrite(#field, &T::field, doc)

void bindRender(py::module_& m) {
  {
    using T = hotrack::RenderPlane;
    py::class_<T> c(m, "RenderPlane",
                    "A background plane: points p with normal·p = offset_mm (camera frame).");
    c.def(py::init<>());
    vec3Field(c, "normal", &T::normal, "Unit length; either side may face the camera.");
    c.RW(offset_mm, "e.g. -900: a wall at z = 900 mm (normal (0, 0, -1)).")
        .RW(bgr, "Albedo, [b, g, r] (a copy: assign to change).");
    addCopy(c);
  }
  {
    using T = hotrack::RenderClutter;
    py::class_<T> c(m, "RenderClutter",
                    "A solid that is not the tracked hand or object (a torso, a jar), drawn with "
                    "its own label.");
    c.def(py::init<>())
        .RW(shape, "ObjectShapeSpec: box, cylinder or sphere.")
        .RW(cam_from_shape, "RigidPose.")
        .RW(bgr, "Albedo.")
        .RW(label, "BACKGROUND (default) or ARM.");
    addCopy(c);
  }
  {
    using T = PyRenderScene;
    py::class_<T> c(m, "RenderScene", "What to draw in one frame.");
    c.def(py::init<>())
        .def_property(
            "hand_model",
            [](const T& s) -> py::object {
              return s.hand_model ? py::cast(*s.hand_model) : py::object(py::none());
            },
            [](T& s, const std::optional<hotrack::HandModel>& h) { s.hand_model = h; },
            "The hand's geometry (a HandModel; the scene keeps a copy), or None: no hand.")
        .def_property(
            "hand_pose", [](const T& s) { return s.scene.hand_pose; },
            [](T& s, const hotrack::HandPose& p) { s.scene.hand_pose = p; }, "HandPose (a copy).")
        .def_property(
            "hand_mesh",
            [](const T& s) -> py::object {
              return s.hand_mesh ? py::cast(*s.hand_mesh) : py::object(py::none());
            },
            [](T& s, const std::optional<hotrack::MeshHand>& h) { s.hand_mesh = h; },
            "A MeshHand to draw the hand as a skinned mesh, or None (capsules).")
        .def_property(
            "draw_forearm", [](const T& s) { return s.scene.draw_forearm; },
            [](T& s, bool v) { s.scene.draw_forearm = v; })
        .def_property(
            "forearm_length_mm", [](const T& s) { return s.scene.forearm_length_mm; },
            [](T& s, double v) { s.scene.forearm_length_mm = v; }, "0 to 600, default 220.")
        .def_property(
            "forearm_width_mm", [](const T& s) { return s.scene.forearm_width_mm; },
            [](T& s, double v) { s.scene.forearm_width_mm = v; }, "10 to 150, default 58.")
        .def_property(
            "skin_bgr", [](const T& s) { return s.scene.skin_bgr; },
            [](T& s, const std::array<std::uint8_t, 3>& v) { s.scene.skin_bgr = v; })
        .def_property(
            "object", [](const T& s) { return s.scene.object; },
            [](T& s, const hotrack::ObjectShapeSpec& v) { s.scene.object = v; },
            "ObjectShapeSpec; shape NONE: no object (a copy: assign to change).")
        .def_property(
            "cam_from_object", [](const T& s) { return s.scene.cam_from_object; },
            [](T& s, const hotrack::RigidPose& v) { s.scene.cam_from_object = v; })
        .def_property(
            "object_bgr", [](const T& s) { return s.scene.object_bgr; },
            [](T& s, const std::array<std::uint8_t, 3>& v) { s.scene.object_bgr = v; })
        .def_property(
            "planes", [](const T& s) { return s.scene.planes; },
            [](T& s, const std::vector<hotrack::RenderPlane>& v) { s.scene.planes = v; },
            "Background planes (a list copy: assign to change).")
        .def_property(
            "clutter", [](const T& s) { return s.scene.clutter; },
            [](T& s, const std::vector<hotrack::RenderClutter>& v) { s.scene.clutter = v; },
            "Other solids (a list copy: assign to change).")
        .def(
            "validate", [](const T& s) { check(s.resolved().validate()); },
            "Raises InvalidArgumentError naming the field out of range.");
    addCopy(c);
  }
  py::class_<PyRenderer>(m, "Renderer",
                         "A CPU ray-caster of synthetic RGB-D frames with per-pixel labels: the "
                         "hand as a surface along the skeleton (never the tracker's Gaussians).")
      .def_static(
          "create",
          [](const hotrack::CameraIntrinsics& camera) {
            auto r = std::make_unique<PyRenderer>();
            r->renderer.emplace(unwrap(hotrack::Renderer::create(camera)));
            return r;
          },
          py::arg("camera"))
      .def_property_readonly("camera",
                             [](PyRenderer& r) { return r.renderer->camera(); })
      .def(
          "render",
          [](PyRenderer& r, const PyRenderScene& scene) {
            auto frame = std::make_unique<hotrack::RgbdFrame>();
            std::vector<std::uint8_t> labels;
            const hotrack::RenderScene s = scene.resolved();
            hotrack::Status status;
            {
              py::gil_scoped_release nogil;
              std::lock_guard<std::mutex> lock(r.mutex);
              status = r.renderer->render(s, frame.get(), &labels);
            }
            check(status);
            const int w = frame->width(), h = frame->height();
            return py::make_tuple(py::cast(std::move(frame)), labelImage(labels, w, h));
          },
          py::arg("scene"),
          "Renders the scene: (RgbdFrame with depth in whole mm and shaded BGR colour, labels "
          "(height, width) uint8 PartLabel values). No noise: see apply_sensor_noise.");

  {
    using T = hotrack::SensorNoiseOptions;
    py::class_<T> c(m, "SensorNoiseOptions",
                    "A depth sensor's imperfections (the paper's sensors at 320×240, 0.2–1.2 m).");
    c.def(py::init<>())
        .RW(enabled, "Default True.")
        .RW(depth_sigma_at_1m_mm, "Depth noise σ at 1 m, growing with z²; mm, 0 to 50, 3.")
        .RW(quantise_to_mm, "Round to whole mm (True) or dither to the depth unit.")
        .RW(silhouette_jump_mm, "A depth jump above this makes a silhouette pixel; mm, 30.")
        .RW(silhouette_dropout, "Probability of dropping a silhouette pixel; 0 to 1, 0.5.")
        .RW(grazing_angle_deg, "Pixels seen at more than this angle are dropped; 0 to 90, 80.")
        .RW(focal_length_px, "For the grazing-angle normals; 0: 0.7 × the width.")
        .RW(random_dropout, "Probability of dropping any pixel; 0 to 1, 0.005.")
        .RW(flying_pixel_probability, "Flying pixels at silhouettes; 0 to 1, 0.")
        .RW(color_sigma, "Colour noise σ per channel, 8-bit units; 0 to 50, 3.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  m.def(
      "apply_sensor_noise",
      [](const hotrack::SensorNoiseOptions& options, std::uint64_t seed, hotrack::RgbdFrame& frame) {
        py::gil_scoped_release nogil;
        check(hotrack::applySensorNoise(options, seed, &frame));
      },
      py::arg("options"), py::arg("seed"), py::arg("frame"),
      "Applies the noise model to the frame in place, deterministically for a seed.");
}

void bindBenchmark(py::module_& m) {
  m.def("default_synth_camera", &hotrack::defaultSynthCamera,
        "The generated data's camera: 320×240, fx 224.502, fy 230.494, cx 160, cy 120.");
  checkedEnum(py::enum_<hotrack::BenchmarkSequence>(m, "BenchmarkSequence",
                                        "The six scripted benchmark sequences (§8).")
      .value("RIGID", hotrack::BenchmarkSequence::kRigid)
      .value("ROTATE", hotrack::BenchmarkSequence::kRotate)
      .value("OCCLUSION", hotrack::BenchmarkSequence::kOcclusion)
      .value("GRASP1", hotrack::BenchmarkSequence::kGrasp1)
      .value("GRASP2", hotrack::BenchmarkSequence::kGrasp2)
      .value("PINCH", hotrack::BenchmarkSequence::kPinch));
  m.def("all_benchmark_sequences", &hotrack::allBenchmarkSequences, "The six in the paper's order.");
  m.def(
      "benchmark_sequence_name",
      [](hotrack::BenchmarkSequence k) { return std::string(hotrack::benchmarkSequenceName(k)); },
      py::arg("kind"), "'Rigid', 'Rotate', 'Occlusion', 'Grasp1', 'Grasp2', 'Pinch'.");
  m.def(
      "parse_benchmark_sequence",
      [](const std::string& text) { return unwrap(hotrack::parseBenchmarkSequence(text)); },
      py::arg("text"), "Parses a name above (case-insensitive).");

  {
    using T = hotrack::BenchmarkOptions;
    py::class_<T> c(m, "BenchmarkOptions",
                    "How a benchmark sequence is written (the progress callback is an argument "
                    "of write_benchmark_sequence instead).");
    c.def(py::init<>())
        .RW(frames, "Frames to write; 0: the script's own length; else 1 to 100000.")
        .RW(fps, "Hz, 1 to 240, default 30.")
        .RW(seed, "Seed of the sensor noise (the motion does not depend on it).")
        .RW(noise, "Sensor noise on depth and colour; default True.")
        .RW(noise_options, "SensorNoiseOptions.")
        .RW(camera, "Default default_synth_camera().")
        .RW(write_color, "Default True.")
        .RW(write_labels, "Default True.")
        .RW(distractor_person, "A person behind the hand; default False.")
        .RW(distractor_table, "Things on a table near the hand; default False.")
        .RW(distractor_lookalike, "One of them of the object's colour; default False.")
        .RW(hand_scale, "0: each script's own (0.94–1.08); else 0.5 to 2.")
        .RW(hand_mesh, "A MeshHand to draw instead of the capsule hand, or None.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  py::class_<hotrack::BenchmarkFrameState>(m, "BenchmarkFrameState",
                                           "The camera-frame state of one frame of a script.")
      .def(py::init<>())
      .def_readwrite("hand_pose", &hotrack::BenchmarkFrameState::hand_pose)
      .def_readwrite("cam_from_object", &hotrack::BenchmarkFrameState::cam_from_object);

  py::class_<hotrack::BenchmarkScript>(
      m, "BenchmarkScript",
      "One scripted sequence: its hand, object and motion, evaluated at any time.")
      .def_static(
          "create",
          [](hotrack::BenchmarkSequence kind, const py::object& hand_scale) {
            if (hand_scale.is_none()) return unwrap(hotrack::BenchmarkScript::create(kind));
            return unwrap(hotrack::BenchmarkScript::create(kind, hand_scale.cast<double>()));
          },
          py::arg("kind"), py::arg("hand_scale") = py::none(),
          "Builds the script (hand_scale None: the script's own, else 0.5 to 2).")
      .def_property_readonly("kind", &hotrack::BenchmarkScript::kind)
      .def_property_readonly("natural_frame_count", &hotrack::BenchmarkScript::naturalFrameCount)
      .def_property_readonly("duration", &hotrack::BenchmarkScript::duration, "Seconds.")
      .def_property_readonly("hand_model", &hotrack::BenchmarkScript::handModel,
                             "The true (perturbed) hand.")
      .def_property_readonly("object", &hotrack::BenchmarkScript::object)
      .def_property_readonly("object_bgr", &hotrack::BenchmarkScript::objectBgr)
      .def_property_readonly("planes", &hotrack::BenchmarkScript::planes)
      .def(
          "state_at",
          [](const hotrack::BenchmarkScript& s, double t) { return unwrap(s.stateAt(t)); },
          py::arg("t"), "The state at time t seconds (modulo the duration; t >= 0).")
      .def(
          "scene_at",
          [](const hotrack::BenchmarkScript& s, double t) {
            return PyRenderScene::from(unwrap(s.sceneAt(t)));
          },
          py::arg("t"), "The RenderScene at time t (it keeps its own copy of the hand model).")
      .def("sequence_info", &hotrack::BenchmarkScript::sequenceInfo, py::arg("options"),
           "sequence.yaml's content for these options.");
  m.def("benchmark_extra_columns", &hotrack::benchmarkExtraColumns,
        "The 33 extra ground-truth column names: hand_tx … hand_rz, hand_<joint> × 20, "
        "object_qw … object_tz.");
  m.def(
      "benchmark_ground_truth_row",
      [](const hotrack::HandModel& hand_model, const hotrack::BenchmarkFrameState& state,
         const hotrack::ObjectShapeSpec& object, const hotrack::CameraIntrinsics& camera,
         const py::object& rendered_depth_mm, std::int64_t frame) {
        py::array_t<std::uint16_t> depth;
        const std::uint16_t* dp = nullptr;
        if (!rendered_depth_mm.is_none()) {
          FrameArrays fa = frameFromArrays(rendered_depth_mm, py::none(), 1.0, 0.0, -1, &camera);
          depth = py::array_t<std::uint16_t, py::array::c_style | py::array::forcecast>(fa.depth);
          dp = depth.data();
        }
        return unwrap(
            hotrack::benchmarkGroundTruthRow(hand_model, state, object, camera, dp, frame));
      },
      py::arg("hand_model"), py::arg("state"), py::arg("object"), py::arg("camera"),
      py::arg("rendered_depth_mm") = py::none(), py::arg("frame") = 0,
      "The ground-truth row of one frame: points hidden in the noise-free rendered depth "
      "((height, width) uint16, or None: all present) are absent.");
  m.def(
      "write_benchmark_sequence",
      [](hotrack::BenchmarkSequence kind, const std::string& dir, hotrack::BenchmarkOptions options,
         const py::object& progress) {
        ProgressBridge bridge(progress);
        options.progress = bridge.callback();
        hotrack::Status status;
        {
          py::gil_scoped_release nogil;
          status = hotrack::writeBenchmarkSequence(kind, dir, options);
        }
        bridge.rethrow();
        check(status);
      },
      py::arg("kind"), py::arg("dir"), py::arg("options") = hotrack::BenchmarkOptions(),
      py::arg("progress") = py::none(),
      "Renders and writes one sequence into `dir`. progress(stage, done, total) is called after "
      "every frame; returning False stops the write (FailedPreconditionError), an exception in "
      "it stops the write and is raised again.");
  m.def(
      "write_benchmark",
      [](const std::string& dir, hotrack::BenchmarkOptions options, const py::object& progress) {
        ProgressBridge bridge(progress);
        options.progress = bridge.callback();
        hotrack::Status status;
        {
          py::gil_scoped_release nogil;
          status = hotrack::writeBenchmark(dir, options);
        }
        bridge.rethrow();
        check(status);
      },
      py::arg("dir"), py::arg("options") = hotrack::BenchmarkOptions(),
      py::arg("progress") = py::none(), "Writes all six as dir/Rigid, dir/Rotate, … dir/Pinch.");
}

void bindTraining(py::module_& m) {
  checkedEnum(py::enum_<hotrack::HandViewpoint>(m, "HandViewpoint",
                                    "The side of the hand that faces the camera (§3).")
      .value("FRONT", hotrack::HandViewpoint::kFront)
      .value("BACK", hotrack::HandViewpoint::kBack)
      .value("THUMB_SIDE", hotrack::HandViewpoint::kThumbSide)
      .value("LITTLE_SIDE", hotrack::HandViewpoint::kLittleSide));
  m.def(
      "hand_viewpoint_name",
      [](hotrack::HandViewpoint v) { return std::string(hotrack::handViewpointName(v)); },
      py::arg("viewpoint"), "'front', 'back', 'thumb', 'little'.");
  m.def("classify_hand_viewpoint", &hotrack::classifyHandViewpoint, py::arg("model"),
        py::arg("pose"), "The viewpoint class of a hand pose.");
  {
    using T = hotrack::TrainingSetOptions;
    py::class_<T> c(m, "TrainingSetOptions",
                    "The forests' training set (§3); the progress callback is an argument of "
                    "write_training_set instead.");
    c.def(py::init<>())
        .RW(count, "Number of images; 1 to 10^7, default 1000.")
        .RW(seed, "Seed of everything.")
        .RW(hand_side, "Default RIGHT.")
        .RW(hand_scale_min, "[0.5, 2], default 0.9.")
        .RW(hand_scale_max, "[0.5, 2], default 1.1.")
        .RW(scripted_fraction, "Share of scripted articulations; 0 to 1, 0.3.")
        .RW(object_probability, "Share of images with an object; 0 to 1, 0.9.")
        .RW(table_probability, "Share with a table under the hand; 0 to 1, 0.5.")
        .RW(person_probability, "Share with a person behind the hand; 0 to 1, 0.")
        .RW(table_objects_probability, "Share of table images with things on it; 0.")
        .RW(min_distance_mm, "Palm distance from the camera; mm, 200 to 1500, 300.")
        .RW(max_distance_mm, "mm, default 700.")
        .RW(noise, "Sensor noise; default True.")
        .RW(noise_options, "SensorNoiseOptions.")
        .RW(camera, "Default default_synth_camera().")
        .RW(hand_mesh, "A MeshHand, or None.")
        .RW(hand_mesh_probability, "Share drawn with hand_mesh; 0 to 1, 1.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::TrainingImage;
    py::class_<T> c(m, "TrainingImage", "One generated training image.");
    c.def_readonly("frame", &T::frame, "RgbdFrame.")
        .def_property_readonly(
            "labels",
            [](const T& t) { return labelImage(t.labels, t.frame.width(), t.frame.height()); },
            "(height, width) uint8 PartLabel values (a copy).")
        .def_readonly("viewpoint", &T::viewpoint)
        .def_readonly("from_script", &T::from_script)
        .def_readonly("hand_scale", &T::hand_scale)
        .def_readonly("hand_model", &T::hand_model)
        .def_readonly("hand_pose", &T::hand_pose)
        .def_readonly("object", &T::object, "ObjectShapeSpec; shape NONE: no object.")
        .def_readonly("cam_from_object", &T::cam_from_object)
        .def_readonly("points", &T::points, "AnnotatedPoints: fingertips and corners.")
        .def_readonly("mesh_hand", &T::mesh_hand);
  }
  py::class_<PyTrainingGenerator>(
      m, "TrainingImageGenerator",
      "Generates training images one at a time; image i depends only on (options, i).")
      .def_static(
          "create",
          [](const hotrack::TrainingSetOptions& options) {
            auto g = std::make_unique<PyTrainingGenerator>();
            g->generator.emplace(unwrap(hotrack::TrainingImageGenerator::create(options)));
            return g;
          },
          py::arg("options"))
      .def(
          "generate",
          [](PyTrainingGenerator& g, std::int64_t index) {
            auto image = std::make_unique<hotrack::TrainingImage>();
            hotrack::Status status;
            {
              py::gil_scoped_release nogil;
              std::lock_guard<std::mutex> lock(g.mutex);
              status = g.generator->generate(index, image.get());
            }
            check(status);
            return image;
          },
          py::arg("index"), "Makes image `index` (any index >= 0).");
  m.def("training_extra_columns", &hotrack::trainingExtraColumns,
        "The extra ground-truth column names of a training set.");
  m.def(
      "write_training_set",
      [](const std::string& dir, hotrack::TrainingSetOptions options, const py::object& progress) {
        ProgressBridge bridge(progress);
        options.progress = bridge.callback();
        hotrack::Status status;
        {
          py::gil_scoped_release nogil;
          status = hotrack::writeTrainingSet(dir, options);
        }
        bridge.rethrow();
        check(status);
      },
      py::arg("dir"), py::arg("options"), py::arg("progress") = py::none(),
      "Writes options.count images into `dir` as one sequence, with groundtruth.csv and "
      "training.yaml.");
}

#undef RW

}  // namespace

void bindSynth(py::module_& m) {
  bindRender(m);
  bindBenchmark(m);
  bindTraining(m);
}

}  // namespace hotrack_py
