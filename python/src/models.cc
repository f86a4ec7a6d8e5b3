// The hand and object models (hand_model.h, object_model.h) and the mesh hand (mesh_hand.h).
#include "common.h"
#include "fields.h"

namespace hotrack_py {

namespace {

py::dict kinematicsDict(const hotrack::HandKinematics& k) {
  py::dict d;
  d["keypoints"] = pointRows(k.keypoints);
  py::array_t<double> means({py::ssize_t(hotrack::kHandNumGaussians), py::ssize_t(3)});
  py::array_t<double> sigmas(hotrack::kHandNumGaussians);
  auto mu = means.mutable_unchecked<2>();
  auto s = sigmas.mutable_unchecked<1>();
  for (int g = 0; g < hotrack::kHandNumGaussians; ++g) {
    for (int i = 0; i < 3; ++i) mu(g, i) = k.gaussians[std::size_t(g)].mean[i];
    s(g) = k.gaussians[std::size_t(g)].sigma;
  }
  d["gaussian_means"] = means;
  d["gaussian_sigmas"] = sigmas;
  py::list bones;
  for (const auto& b : k.cam_from_bone) bones.append(py::cast(b));
  d["cam_from_bone"] = bones;
  if (k.hasJacobians()) {
    // 51 points × 3 rows × 26 columns (Eigen's block is column-major 3×26 per point).
    py::array_t<double> jac({py::ssize_t(hotrack::kHandNumPoints), py::ssize_t(3),
                             py::ssize_t(hotrack::kHandNumDofs)});
    auto j = jac.mutable_unchecked<3>();
    const double* data = k.jacobianData();
    for (int p = 0; p < hotrack::kHandNumPoints; ++p)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < hotrack::kHandNumDofs; ++c)
          j(p, r, c) = data[std::size_t(p) * 3 * hotrack::kHandNumDofs + std::size_t(c) * 3 + r];
    d["jacobians"] = jac;
  }
  return d;
}

py::dict gaussiansDict(const std::vector<hotrack::IsotropicGaussian>& gs) {
  py::array_t<double> means({py::ssize_t(gs.size()), py::ssize_t(3)});
  py::array_t<double> sigmas(py::ssize_t(gs.size()));
  auto mu = means.mutable_unchecked<2>();
  auto s = sigmas.mutable_unchecked<1>();
  for (py::ssize_t g = 0; g < py::ssize_t(gs.size()); ++g) {
    for (int i = 0; i < 3; ++i) mu(g, i) = gs[std::size_t(g)].mean[i];
    s(g) = gs[std::size_t(g)].sigma;
  }
  py::dict d;
  d["means"] = means;
  d["sigmas"] = sigmas;
  return d;
}

}  // namespace

void bindModels(py::module_& m) {
  // ---- hand model description ----
  py::class_<hotrack::HandAngleLimit>(m, "HandAngleLimit",
                                      "Lower and upper limit of one joint angle, rad.")
      .def(py::init<>())
      .def(py::init([](double lower, double upper) { return hotrack::HandAngleLimit{lower, upper}; }),
           py::arg("lower"), py::arg("upper"))
      .def_readwrite("lower", &hotrack::HandAngleLimit::lower)
      .def_readwrite("upper", &hotrack::HandAngleLimit::upper)
      .def("__repr__", [](const hotrack::HandAngleLimit& l) {
        return py::str("HandAngleLimit({}, {})").format(l.lower, l.upper);
      });
  m.def("default_hand_angle_limits", &hotrack::defaultHandAngleLimits,
        "The anatomical limits of the 20 joint angles of the default model (rad).");

  {
    using T = hotrack::HandBoneSpec;
    py::class_<T> c(m, "HandBoneSpec", "One bone, for a RIGHT hand at scale 1.");
    c.def(py::init<>())
        .def_readwrite("name", &T::name, "A hand_bone name; each of the 16 exactly once.")
        .def_readwrite("parent", &T::parent, "The parent bone's name; 'none' for the palm.")
        .def_readwrite("length_mm", &T::length_mm, "mm, in [1, 500].")
        .def_readwrite("width_mm", &T::width_mm, "mm, in [1, 500].");
    vec3Field(c, "origin_mm", &T::origin_mm,
              "Bones attached to the palm only: the base joint in the palm frame, mm.");
    vec3Field(c, "rest_rotation", &T::rest_rotation,
              "Bones attached to the palm only: the rest rotation (axis-angle, rad).");
    c.def("__eq__", [](const T& a, const T& b) { return a == b; });
    addCopy(c);
  }
  {
    using T = hotrack::HandGaussianSpec;
    py::class_<T> c(m, "HandGaussianSpec", "One of the 30 Gaussians, for a RIGHT hand at scale 1.");
    c.def(py::init<>())
        .def_readwrite("bone", &T::bone, "The bone it is rigidly attached to.")
        .def_readwrite("sigma_mm", &T::sigma_mm, "mm, in [0.1, 200].")
        .def_readwrite("part", &T::part, "Its PartLabel (PALM, or the finger's).")
        .def_readwrite("fingertip", &T::fingertip, "Exactly one per finger.");
    vec3Field(c, "offset_mm", &T::offset_mm, "Centre in the bone frame, mm.");
    c.def("__eq__", [](const T& a, const T& b) { return a == b; });
    addCopy(c);
  }
  {
    using T = hotrack::HandModelSpec;
    py::class_<T> c(m, "HandModelSpec",
                    "Everything a hand model file holds; HandModel.create validates and builds it. "
                    "bones, limits and gaussians are lists (copies: assign a new list to change "
                    "them).");
    c.def(py::init<>())
        .def_readwrite("side", &T::side)
        .def_readwrite("scale", &T::scale, "Uniform size factor; [0.3, 3], default 1.")
        .def_readwrite("bones", &T::bones, "16 HandBoneSpec.")
        .def_readwrite("limits", &T::limits, "20 HandAngleLimit, indexed like HandPose.angles.")
        .def_readwrite("gaussians", &T::gaussians, "Exactly 30 HandGaussianSpec.")
        .def_static("defaults", &T::defaults, py::arg("side") = hotrack::HandSide::kRight,
                    py::arg("scale") = 1.0,
                    "The default adult hand (wrist to middle fingertip 185 mm at scale 1).")
        .def(
            "validate", [](const T& t) { check(t.validate()); },
            "Raises InvalidArgumentError naming the key ('bones[3].length', …).")
        .def("__eq__", [](const T& a, const T& b) { return a == b; });
    addCopy(c);
  }

  py::class_<hotrack::HandGaussianInfo>(m, "HandGaussianInfo",
                                        "What the tracker knows of one Gaussian of a built model.")
      .def_readonly("bone", &hotrack::HandGaussianInfo::bone)
      .def_readonly("part", &hotrack::HandGaussianInfo::part)
      .def_readonly("fingertip", &hotrack::HandGaussianInfo::fingertip)
      .def_readonly("sigma_mm", &hotrack::HandGaussianInfo::sigma_mm, "Scaled by the model's scale.")
      .def_readonly("dof_mask", &hotrack::HandGaussianInfo::dof_mask,
                    "Bit d set iff joint-angle DOF d (6–25) moves this Gaussian.");

  // ---- HandModel ----
  py::class_<hotrack::HandModel>(
      m, "HandModel",
      "A validated, immutable hand model: 26 DOFs, 30 Gaussians on 16 bones (§5), forward "
      "kinematics with analytic Jacobians. Copies share their data.")
      .def(py::init<>(), "The default right hand at scale 1.")
      .def_static(
          "create", [](const hotrack::HandModelSpec& spec) { return unwrap(hotrack::HandModel::create(spec)); },
          py::arg("spec"), "Validates `spec` (errors name the key) and builds it.")
      .def_static(
          "default_model",
          [](hotrack::HandSide side, double scale) {
            return unwrap(hotrack::HandModel::defaultModel(side, scale));
          },
          py::arg("side") = hotrack::HandSide::kRight, py::arg("scale") = 1.0,
          "HandModelSpec.defaults(side, scale), built; an error only when scale is outside "
          "[0.3, 3].")
      .def_static(
          "load",
          [](const std::string& path) {
            py::gil_scoped_release nogil;
            return unwrap(hotrack::HandModel::load(path));
          },
          py::arg("path"),
          "Reads a model file (YAML or JSON). Errors name the file and the key; a malformed file "
          "is a ParseError, a missing one a NotFoundError.")
      .def(
          "save",
          [](const hotrack::HandModel& h, const std::string& path) {
            py::gil_scoped_release nogil;
            check(h.save(path));
          },
          py::arg("path"),
          "Writes the model file (YAML unless the path ends in .json); load gives an equal spec.")
      .def_property_readonly("spec", &hotrack::HandModel::spec,
                             "The HandModelSpec it was built from (a copy).")
      .def_property_readonly("side", &hotrack::HandModel::side)
      .def_property_readonly("scale", &hotrack::HandModel::scale)
      .def(
          "limit",
          [](const hotrack::HandModel& h, int i) {
            if (i < 0 || i >= hotrack::kHandNumAngles)
              throwInvalid("limit: angle index " + std::to_string(i) + " is not in [0, 20)");
            return h.limit(i);
          },
          py::arg("i"), "The limits of joint angle i (0–19).")
      .def("clamped", &hotrack::HandModel::clamped, py::arg("pose"),
           "The pose with every joint angle clamped into its limits.")
      .def("within_limits", &hotrack::HandModel::withinLimits, py::arg("pose"))
      .def(
          "gaussian",
          [](const hotrack::HandModel& h, int g) {
            if (g < 0 || g >= hotrack::kHandNumGaussians)
              throwInvalid("gaussian: index " + std::to_string(g) + " is not in [0, 30)");
            return h.gaussian(g);
          },
          py::arg("g"), "Gaussian g (0–29) as HandGaussianInfo.")
      .def("fingertip_gaussian", &hotrack::HandModel::fingertipGaussian, py::arg("finger"))
      .def("bone_length", &hotrack::HandModel::boneLength, py::arg("bone"),
           "A bone's length in mm, scaled.")
      .def(
          "evaluate",
          [](const hotrack::HandModel& h, const hotrack::HandPose& pose, bool with_jacobians) {
            hotrack::HandKinematics k;
            check(h.evaluate(pose, &k, with_jacobians));
            return kinematicsDict(k);
          },
          py::arg("pose"), py::arg("with_jacobians") = false,
          "Forward kinematics: {'keypoints': (21, 3), 'gaussian_means': (30, 3), "
          "'gaussian_sigmas': (30,), 'cam_from_bone': [16 RigidPose], and with_jacobians "
          "'jacobians': (51, 3, 26) (keypoints 0–20, then Gaussian centres)}; camera mm. Raises "
          "InvalidArgumentError for a pose that is not finite or whose rotation is not one.");

  // ---- ObjectModel ----
  checkedEnum(py::enum_<hotrack::ObjectPointKind>(m, "ObjectPointKind",
                                      "What a point set given to ObjectModel.from_points samples.")
      .value("SURFACE", hotrack::ObjectPointKind::kSurface)
      .value("INTERIOR", hotrack::ObjectPointKind::kInterior));
  {
    using T = hotrack::ObjectFitOptions;
    py::class_<T> c(m, "ObjectFitOptions", "How the object's Gaussians are fitted.");
    c.def(py::init<>())
        .def_readwrite("n_gaussians", &T::n_gaussians, "N_o; [1, 256], default 32.")
        .def_readwrite("seed", &T::seed, "Seed; [0, 2147483647], default 1.")
        .def_readwrite("samples_per_gaussian", &T::samples_per_gaussian, "[16, 4096], 256.")
        .def_readwrite("coverage_quantile", &T::coverage_quantile, "[0.5, 1], default 0.98.")
        .def_readwrite("voxel_mm", &T::voxel_mm, "from_points only; 0 = automatic.")
        .def("validate", [](const T& t) { check(t.validate()); })
        .def("__eq__", [](const T& a, const T& b) { return a == b; });
    addCopy(c);
  }
  py::class_<hotrack::ObjectModel>(
      m, "ObjectModel",
      "A rigid object: N_o isotropic Gaussians in the object's own frame (labelled OBJECT) and "
      "its annotated corners (docs/sequence-format.md).")
      .def(py::init<>(), "An empty model (no Gaussians: hand only).")
      .def_static(
          "from_shape",
          [](const hotrack::ObjectShapeSpec& spec, const hotrack::ObjectFitOptions& options) {
            py::gil_scoped_release nogil;
            return unwrap(hotrack::ObjectModel::fromShape(spec, options));
          },
          py::arg("spec"), py::arg("options") = hotrack::ObjectFitOptions(),
          "Fits the Gaussians to a primitive shape centred at the origin.")
      .def_static(
          "from_points",
          [](const py::object& points, hotrack::ObjectPointKind kind,
             const hotrack::ObjectFitOptions& options) {
            auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
            if (!a || a.ndim() != 2 || a.shape(1) != 3) {
              PyErr_Clear();
              throwInvalid("points: expected an array of shape (N, 3)");
            }
            std::vector<Eigen::Vector3d> pts(std::size_t(a.shape(0)));
            auto r = a.unchecked<2>();
            for (py::ssize_t i = 0; i < a.shape(0); ++i)
              pts[std::size_t(i)] = Eigen::Vector3d(r(i, 0), r(i, 1), r(i, 2));
            py::gil_scoped_release nogil;
            return unwrap(hotrack::ObjectModel::fromPoints(pts, kind, options));
          },
          py::arg("points"), py::arg("kind") = hotrack::ObjectPointKind::kSurface,
          py::arg("options") = hotrack::ObjectFitOptions(),
          "Fits the Gaussians to the volume that (N, 3) points (object frame, mm) describe.")
      .def_static(
          "load",
          [](const std::string& path) {
            py::gil_scoped_release nogil;
            return unwrap(hotrack::ObjectModel::load(path));
          },
          py::arg("path"),
          "Reads a model file: NotFoundError without a file, IoError when unreadable, "
          "ParseError naming the key when malformed.")
      .def(
          "save",
          [](const hotrack::ObjectModel& o, const std::string& path) {
            py::gil_scoped_release nogil;
            check(o.save(path));
          },
          py::arg("path"), "Writes the model file (YAML; JSON when the path ends in .json).")
      .def_property_readonly("empty", &hotrack::ObjectModel::empty)
      .def_property_readonly("gaussian_count", &hotrack::ObjectModel::gaussianCount)
      .def_property_readonly("shape", &hotrack::ObjectModel::shape)
      .def_property_readonly("fit_options", &hotrack::ObjectModel::fitOptions)
      .def(
          "local_gaussians",
          [](const hotrack::ObjectModel& o) { return gaussiansDict(o.localGaussians()); },
          "{'means': (N, 3), 'sigmas': (N,)} in the object's frame.")
      .def_property_readonly(
          "local_corners",
          [](const hotrack::ObjectModel& o) { return optionalPoints(o.localCorners()); },
          "(3, 3): c0, c1, c2 in the object's frame; NaN rows are absent.")
      .def(
          "gaussians_in_camera",
          [](const hotrack::ObjectModel& o, const hotrack::RigidPose& pose) {
            return gaussiansDict(o.gaussiansInCamera(pose));
          },
          py::arg("cam_from_object"), "The Gaussians placed by the pose.")
      .def(
          "corners_in_camera",
          [](const hotrack::ObjectModel& o, const hotrack::RigidPose& pose) {
            return optionalPoints(o.cornersInCamera(pose));
          },
          py::arg("cam_from_object"), "The corners placed by the pose, (3, 3) with NaN rows.")
      .def("__eq__", [](const hotrack::ObjectModel& a, const hotrack::ObjectModel& b) {
        return a.equals(b);
      });
  m.def(
      "object_apply_increment",
      [](const hotrack::RigidPose& pose, const py::object& delta) {
        const auto d = toArrayN<hotrack::kObjectDof>(delta, "delta6");
        hotrack::RigidPose out = pose;
        check(hotrack::applyIncrement(&out, d.data()));
        return out;
      },
      py::arg("cam_from_object"), py::arg("delta6"),
      "The pose after the object's 6-parameter increment (translation mm, then rotation about "
      "camera axes, left-multiplied).");

  // ---- MeshHand ----
  py::class_<hotrack::MeshHand>(
      m, "MeshHand",
      "A skinned triangle-mesh hand (glTF 2.0 .glb with the 25 WebXR hand joints) for the "
      "renderer, e.g. models/meshes/webxr-generic-hand/right.glb.")
      .def_static(
          "load",
          [](const std::string& path) {
            py::gil_scoped_release nogil;
            return unwrap(hotrack::MeshHand::load(path));
          },
          py::arg("path"), "Reads a .glb; errors name the path and what was wrong.")
      .def_property_readonly("side", &hotrack::MeshHand::side)
      .def("mirrored", &hotrack::MeshHand::mirrored, "The same mesh reflected: the other hand.")
      .def_property_readonly("vertex_count", &hotrack::MeshHand::vertexCount)
      .def_property_readonly("triangle_count", &hotrack::MeshHand::triangleCount);
}

}  // namespace hotrack_py
