// Core types: enums, camera, poses, frames, annotated points (status.h, camera.h, pose.h,
// scene.h, frame.h, groundtruth.h, hand_model.h's pose and names).
#include "common.h"
#include "fields.h"

#include <cctype>
#include <cstring>

namespace hotrack_py {

namespace {

py::array_t<std::uint16_t> depthView(py::object self) {
  auto& f = self.cast<hotrack::RgbdFrame&>();
  const py::ssize_t h = f.height(), w = f.width();
  if (f.depthData() == nullptr) return py::array_t<std::uint16_t>({h, w});
  return py::array_t<std::uint16_t>({h, w}, {w * 2, py::ssize_t(2)}, f.depthData(), self);
}

py::object colorView(py::object self) {
  auto& f = self.cast<hotrack::RgbdFrame&>();
  if (!f.hasColor()) return py::none();
  const py::ssize_t h = f.height(), w = f.width();
  return py::array_t<std::uint8_t>({h, w, py::ssize_t(3)}, {w * 3, py::ssize_t(3), py::ssize_t(1)},
                                   f.colorData(), self);
}

}  // namespace

std::unique_ptr<hotrack::RgbdFrame> frameFromArraysCopy(const py::handle& depth,
                                                        const py::handle& color, double scale,
                                                        double timestamp_s, std::int64_t index) {
  FrameArrays fa = frameFromArrays(depth, color, scale, timestamp_s, index, nullptr);
  auto frame = std::make_unique<hotrack::RgbdFrame>();
  const int w = fa.view.depth.width, h = fa.view.depth.height;
  frame->resize(w, h, !fa.view.color.empty());
  for (int y = 0; y < h; ++y) {
    std::memcpy(frame->depthData() + std::size_t(y) * w, fa.view.depth.row(y), std::size_t(w) * 2);
    if (!fa.view.color.empty())
      std::memcpy(frame->colorData() + std::size_t(y) * w * 3, fa.view.color.row(y),
                  std::size_t(w) * 3);
  }
  frame->depth_scale_mm = scale;
  frame->timestamp_s = timestamp_s;
  frame->index = index;
  return frame;
}

void bindCore(py::module_& m) {
  // ---- enums ----
  checkedEnum(py::enum_<hotrack::StatusCode>(m, "StatusCode", "The code of a hotrack Status (status.h).")
      .value("OK", hotrack::StatusCode::kOk)
      .value("INVALID_ARGUMENT", hotrack::StatusCode::kInvalidArgument)
      .value("NOT_FOUND", hotrack::StatusCode::kNotFound)
      .value("IO_ERROR", hotrack::StatusCode::kIoError)
      .value("PARSE_ERROR", hotrack::StatusCode::kParseError)
      .value("UNSUPPORTED", hotrack::StatusCode::kUnsupported)
      .value("FAILED_PRECONDITION", hotrack::StatusCode::kFailedPrecondition)
      .value("END_OF_STREAM", hotrack::StatusCode::kEndOfStream)
      .value("INTERNAL", hotrack::StatusCode::kInternal));

  checkedEnum(py::enum_<hotrack::HandSide>(m, "HandSide", "Left or right hand.")
      .value("LEFT", hotrack::HandSide::kLeft)
      .value("RIGHT", hotrack::HandSide::kRight));

  checkedEnum(py::enum_<hotrack::PartLabel>(m, "PartLabel",
                                "Per-pixel and per-Gaussian class labels; the values of labels/*.png "
                                "in the sequence format.")
      .value("BACKGROUND", hotrack::PartLabel::kBackground)
      .value("ARM", hotrack::PartLabel::kArm)
      .value("PALM", hotrack::PartLabel::kPalm)
      .value("THUMB", hotrack::PartLabel::kThumb)
      .value("INDEX", hotrack::PartLabel::kIndex)
      .value("MIDDLE", hotrack::PartLabel::kMiddle)
      .value("RING", hotrack::PartLabel::kRing)
      .value("LITTLE", hotrack::PartLabel::kLittle)
      .value("OBJECT", hotrack::PartLabel::kObject));

  checkedEnum(py::enum_<hotrack::ObjectShape>(m, "ObjectShape", "A primitive object shape.")
      .value("NONE", hotrack::ObjectShape::kNone)
      .value("BOX", hotrack::ObjectShape::kBox)
      .value("CYLINDER", hotrack::ObjectShape::kCylinder)
      .value("SPHERE", hotrack::ObjectShape::kSphere));

  checkedEnum(py::enum_<hotrack::HandFinger>(m, "HandFinger", "Thumb, index, middle, ring, little.")
      .value("THUMB", hotrack::HandFinger::kThumb)
      .value("INDEX", hotrack::HandFinger::kIndex)
      .value("MIDDLE", hotrack::HandFinger::kMiddle)
      .value("RING", hotrack::HandFinger::kRing)
      .value("LITTLE", hotrack::HandFinger::kLittle));

  {
    py::enum_<hotrack::HandBone> e(m, "HandBone", "The 16 bones, parents before children.");
    for (int b = 0; b < hotrack::kHandNumBones; ++b) {
      std::string name = hotrack::handBoneName(static_cast<hotrack::HandBone>(b));
      for (char& ch : name) ch = char(std::toupper(static_cast<unsigned char>(ch)));
      e.value(name.c_str(), static_cast<hotrack::HandBone>(b));
    }
    checkedEnum(e);
  }
  {
    py::enum_<hotrack::HandKeypoint> e(
        m, "HandKeypoint",
        "The 21 keypoints: the wrist, then per finger (thumb … little) its four joints from the "
        "palm out: thumb CMC, MCP, IP, TIP; finger MCP, PIP, DIP, TIP.");
    const char* fingers[] = {"THUMB", "INDEX", "MIDDLE", "RING", "LITTLE"};
    const char* thumb_joints[] = {"CMC", "MCP", "IP", "TIP"};
    const char* finger_joints[] = {"MCP", "PIP", "DIP", "TIP"};
    e.value("WRIST", hotrack::HandKeypoint::kWrist);
    for (int f = 0; f < 5; ++f)
      for (int j = 0; j < 4; ++j) {
        const std::string name =
            std::string(fingers[f]) + "_" + (f == 0 ? thumb_joints[j] : finger_joints[j]);
        e.value(name.c_str(), static_cast<hotrack::HandKeypoint>(1 + 4 * f + j));
      }
    checkedEnum(e);
  }

  m.attr("HAND_NUM_DOFS") = hotrack::kHandNumDofs;
  m.attr("HAND_NUM_KEYPOINTS") = hotrack::kHandNumKeypoints;
  m.attr("HAND_NUM_GAUSSIANS") = hotrack::kHandNumGaussians;
  m.attr("HAND_NUM_FINGERS") = hotrack::kHandNumFingers;
  m.attr("HAND_NUM_BONES") = hotrack::kHandNumBones;
  m.attr("OBJECT_DOF") = hotrack::kObjectDof;
  m.attr("NUM_PART_LABELS") = hotrack::kNumPartLabels;

  m.def(
      "hand_dof_names",
      [] {
        std::vector<std::string> names;
        for (int i = 0; i < hotrack::kHandNumDofs; ++i) names.push_back(hotrack::handDofName(i));
        return names;
      },
      "The 26 hand parameters' names in their fixed order: 'translation_x', …, 'rotation_z', "
      "'thumb_cmc_flexion', …, 'little_dip_flexion' (the order of HandPose.to_vector() and of "
      "TrackResult.hand_params).");
  m.def(
      "part_label_name", [](hotrack::PartLabel l) { return std::string(hotrack::partLabelName(l)); },
      "'background', 'arm', 'palm', 'thumb', … 'object'.");
  m.def(
      "fingertip_keypoint", [](hotrack::HandFinger f) { return hotrack::fingertipKeypoint(f); },
      "The keypoint index of a fingertip: 4, 8, 12, 16, 20.");

  // ---- camera ----
  py::class_<hotrack::CameraIntrinsics>(
      m, "CameraIntrinsics",
      "Pinhole intrinsics of the depth camera. Camera frame: mm, x right, y down, z forward; "
      "pixel (0, 0) covers [-0.5, 0.5)².")
      .def(py::init<>())
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy) {
             hotrack::CameraIntrinsics c;
             c.width = width;
             c.height = height;
             c.fx = fx;
             c.fy = fy;
             c.cx = cx;
             c.cy = cy;
             return c;
           }),
           py::arg("width"), py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"),
           py::arg("cy"))
      .def_readwrite("width", &hotrack::CameraIntrinsics::width,
                     "Image width in pixels; 1 to 8192.")
      .def_readwrite("height", &hotrack::CameraIntrinsics::height,
                     "Image height in pixels; 1 to 8192.")
      .def_readwrite("fx", &hotrack::CameraIntrinsics::fx,
                     "Focal length along x in pixels; (0, 10^5].")
      .def_readwrite("fy", &hotrack::CameraIntrinsics::fy,
                     "Focal length along y in pixels; (0, 10^5].")
      .def_readwrite("cx", &hotrack::CameraIntrinsics::cx,
                     "Principal point x in pixels; inside [0, width].")
      .def_readwrite("cy", &hotrack::CameraIntrinsics::cy,
                     "Principal point y in pixels; inside [0, height].")
      .def(
          "validate", [](const hotrack::CameraIntrinsics& c) { check(c.validate()); },
          "Raises InvalidArgumentError naming the first field out of range.")
      .def(
          "project",
          [](const hotrack::CameraIntrinsics& c, const py::object& p) {
            const Eigen::Vector3d v = toVec3(p, "p");
            if (!(v.z() > 0)) throwInvalid("project: p[2] (z) must be > 0");
            const Eigen::Vector2d uv = c.project(v);
            return py::make_tuple(uv.x(), uv.y());
          },
          py::arg("p"), "Pixel coordinates (u, v) of a camera-frame point (mm); z must be > 0.")
      .def(
          "back_project",
          [](const hotrack::CameraIntrinsics& c, double u, double v, double z) {
            return vec3Copy(c.backProject(u, v, z));
          },
          py::arg("u"), py::arg("v"), py::arg("z"),
          "The camera-frame point at pixel (u, v) whose depth along the optical axis is z (mm).")
      .def("contains", &hotrack::CameraIntrinsics::contains, py::arg("u"), py::arg("v"),
           "True when pixel (u, v), rounded to the nearest pixel, lies inside the image.")
      .def("scaled", &hotrack::CameraIntrinsics::scaled, py::arg("factor"),
           "The intrinsics of the same camera with the image scaled by `factor` (0.5 halves "
           "640×480 to 320×240).")
      .def("__eq__", [](const hotrack::CameraIntrinsics& a,
                        const hotrack::CameraIntrinsics& b) { return a == b; })
      .def("__repr__", [](const hotrack::CameraIntrinsics& c) {
        return py::str("CameraIntrinsics(width={}, height={}, fx={}, fy={}, cx={}, cy={})")
            .format(c.width, c.height, c.fx, c.fy, c.cx, c.cy);
      });

  // ---- poses ----
  py::class_<hotrack::RigidPose> rigid(
      m, "RigidPose",
      "A rigid transform named after the frames it maps: cam_from_object maps object "
      "coordinates to camera coordinates, p_cam = rotation · p_object + translation (mm).");
  rigid.def(py::init<>())
      .def(py::init([](const py::object& rotation, const py::object& translation) {
             hotrack::RigidPose p;
             p.rotation = toMat3(rotation, "rotation");
             p.translation = toVec3(translation, "translation");
             return p;
           }),
           py::arg("rotation"), py::arg("translation"));
  mat3Field(rigid, "rotation", &hotrack::RigidPose::rotation,
            "3×3 rotation matrix (orthonormal, determinant +1); a writable view.");
  vec3Field(rigid, "translation", &hotrack::RigidPose::translation, "Translation in mm.");
  rigid.def_static("identity", &hotrack::RigidPose::identity)
      .def_static(
          "from_quaternion",
          [](const py::object& wxyz, const py::object& t) {
            const Eigen::Vector3d tv = toVec3(t, "t");
            auto q = toArrayN<4>(wxyz, "q (w, x, y, z)");
            return hotrack::RigidPose::fromQuaternion(Eigen::Quaterniond(q[0], q[1], q[2], q[3]),
                                                      tv);
          },
          py::arg("q"), py::arg("t"),
          "From a quaternion (w, x, y, z), normalised here, and a translation in mm.")
      .def_static(
          "from_axis_angle",
          [](const py::object& aa, const py::object& t) {
            return hotrack::RigidPose::fromAxisAngle(toVec3(aa, "axis_angle"), toVec3(t, "t"));
          },
          py::arg("axis_angle"), py::arg("t"),
          "From an axis-angle vector (direction = axis, norm = angle in rad) and a translation.")
      .def_static(
          "from_matrix",
          [](const py::object& m4) {
            auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(m4);
            if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
              PyErr_Clear();
              throwInvalid("from_matrix: expected a 4x4 matrix");
            }
            hotrack::RigidPose p;
            for (int r = 0; r < 3; ++r) {
              for (int c = 0; c < 3; ++c) p.rotation(r, c) = a.at(r, c);
              p.translation[r] = a.at(r, 3);
            }
            return p;
          },
          py::arg("matrix"), "From a 4×4 homogeneous matrix (the rotation is taken as given).")
      .def(
          "matrix", [](const hotrack::RigidPose& p) { return poseMatrix(p); },
          "The 4×4 homogeneous matrix.")
      .def(
          "quaternion",
          [](const hotrack::RigidPose& p) {
            const Eigen::Quaterniond q = p.quaternion();
            return arrayCopy<4>({q.w(), q.x(), q.y(), q.z()});
          },
          "The rotation as a unit quaternion (w, x, y, z).")
      .def(
          "axis_angle", [](const hotrack::RigidPose& p) { return vec3Copy(p.axisAngle()); },
          "The axis-angle vector of the rotation, angle in [0, π].")
      .def("inverse", &hotrack::RigidPose::inverse)
      .def(
          "__mul__",
          [](const hotrack::RigidPose& a, const hotrack::RigidPose& b) { return a * b; },
          py::is_operator(), "Composition: (a_from_b * b_from_c) is a_from_c.")
      .def(
          "transform",
          [](const hotrack::RigidPose& p, const py::object& points) {
            auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
            if (!a || a.ndim() < 1 || a.shape(a.ndim() - 1) != 3) {
              PyErr_Clear();
              throwInvalid("transform: expected points of shape (3,) or (N, 3)");
            }
            if (a.ndim() == 1) return vec3Copy(p * Eigen::Vector3d(a.at(0), a.at(1), a.at(2)));
            if (a.ndim() != 2) throwInvalid("transform: expected points of shape (3,) or (N, 3)");
            py::array_t<double> out({a.shape(0), py::ssize_t(3)});
            auto in = a.unchecked<2>();
            auto o = out.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < a.shape(0); ++i) {
              const Eigen::Vector3d q = p * Eigen::Vector3d(in(i, 0), in(i, 1), in(i, 2));
              for (int k = 0; k < 3; ++k) o(i, k) = q[k];
            }
            return out;
          },
          py::arg("points"), "rotation · p + translation for a point (3,) or points (N, 3).")
      .def(py::pickle(
          [](const hotrack::RigidPose& p) { return py::make_tuple(poseMatrix(p)); },
          [](py::tuple t) {
            auto a = t[0].cast<py::array_t<double>>();
            hotrack::RigidPose p;
            for (int r = 0; r < 3; ++r) {
              for (int c = 0; c < 3; ++c) p.rotation(r, c) = a.at(r, c);
              p.translation[r] = a.at(r, 3);
            }
            return p;
          }))
      .def("__repr__", [](const hotrack::RigidPose& p) {
        const Eigen::Vector3d aa = p.axisAngle();
        return py::str("RigidPose(axis_angle=[{:.6g}, {:.6g}, {:.6g}], translation=[{:.6g}, "
                       "{:.6g}, {:.6g}])")
            .format(aa[0], aa[1], aa[2], p.translation[0], p.translation[1], p.translation[2]);
      });
  m.def("rotation_distance", &hotrack::rotationDistance, py::arg("a"), py::arg("b"),
        "The rotation angle between two poses' rotations, in radians, in [0, π].");

  py::class_<hotrack::HandPose> hand_pose(
      m, "HandPose",
      "The 26 hand parameters: the wrist's translation (camera frame, mm), the cam_from_hand "
      "rotation matrix and the 20 joint angles (rad, DOFs 6 to 25 in order).");
  hand_pose.def(py::init<>());
  vec3Field(hand_pose, "translation", &hotrack::HandPose::translation,
            "The wrist centre (hand-local origin) in the camera frame, mm.");
  mat3Field(hand_pose, "rotation", &hotrack::HandPose::rotation,
            "cam_from_hand rotation: p_cam = rotation · p_hand + translation.");
  arrayField(hand_pose, "angles", &hotrack::HandPose::angles,
             "The 20 joint angles in rad (angles[i] is DOF 6 + i); 0: the rest pose. Not clamped "
             "(the limits are a soft prior, see HandModel.clamped).");
  hand_pose
      .def(
          "apply_increment",
          [](hotrack::HandPose& p, const py::object& delta) {
            const auto d = toArrayN<hotrack::kHandNumDofs>(delta, "delta");
            check(p.applyIncrement(d.data()));
          },
          py::arg("delta"),
          "Applies an increment of 26 values: translation += δ[0:3] (mm); rotation ← "
          "exp([δ[3:6]]×)·rotation (rad, camera axes); angles += δ[6:]. Raises "
          "InvalidArgumentError (pose unchanged) for a value that is not finite.")
      .def(
          "to_vector", [](const hotrack::HandPose& p) { return arrayCopy(p.toVector()); },
          "(translation, axis-angle of rotation with angle in [0, π], angles): 26 values.")
      .def_static(
          "from_vector",
          [](const py::object& v) {
            return hotrack::HandPose::fromVector(toArrayN<hotrack::kHandNumDofs>(v, "v"));
          },
          py::arg("v"), "The inverse of to_vector().")
      .def(py::pickle([](const hotrack::HandPose& p) { return py::make_tuple(arrayCopy(p.toVector())); },
                      [](py::tuple t) {
                        return hotrack::HandPose::fromVector(
                            toArrayN<hotrack::kHandNumDofs>(t[0], "state"));
                      }))
      .def("__repr__", [](const hotrack::HandPose& p) {
        return py::str("HandPose(translation=[{:.6g}, {:.6g}, {:.6g}], ...)")
            .format(p.translation[0], p.translation[1], p.translation[2]);
      });

  py::class_<hotrack::ScenePose>(m, "ScenePose",
                                 "The scene's parameters X: the hand's pose and the object's "
                                 "(cam_from_object).")
      .def(py::init<>())
      .def(py::init([](const hotrack::HandPose& hand, const hotrack::RigidPose& object) {
             return hotrack::ScenePose{hand, object};
           }),
           py::arg("hand"), py::arg("object") = hotrack::RigidPose())
      .def_readwrite("hand", &hotrack::ScenePose::hand)
      .def_readwrite("object", &hotrack::ScenePose::object, "cam_from_object.")
      .def(
          "to_vector", [](const hotrack::ScenePose& p) { return arrayCopy(p.toVector()); },
          "The pose as 32 numbers: HandPose.to_vector(), then the object's translation and "
          "axis-angle rotation.")
      .def(
          "apply_increment",
          [](hotrack::ScenePose& p, const py::object& delta) {
            const auto d = toArrayN<hotrack::kSceneNumParams>(delta, "delta");
            check(p.applyIncrement(d.data()));
          },
          py::arg("delta"), "Applies δ (32 values): the hand's 26, then the object's 6.")
      .def("finite", &hotrack::ScenePose::finite, "False when any value is NaN or infinite.");

  // ---- scene ----
  py::class_<hotrack::ObjectShapeSpec> shape(
      m, "ObjectShapeSpec",
      "A primitive object shape and its size in mm. box: size_mm = edges (a, b, c) along its x, "
      "y, z; cylinder: (diameter, height, unused), axis along z; sphere: (diameter, unused, "
      "unused). Each used size in (0, 10^6] mm.");
  shape.def(py::init<>())
      .def(py::init([](hotrack::ObjectShape s, const py::object& size) {
             hotrack::ObjectShapeSpec spec;
             spec.shape = s;
             if (!size.is_none()) {
               auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(size);
               if (!a || a.ndim() != 1 || a.size() < 1 || a.size() > 3) {
                 PyErr_Clear();
                 throwInvalid("size_mm: expected 1 to 3 numbers");
               }
               for (py::ssize_t i = 0; i < a.size(); ++i) spec.size_mm[i] = a.at(i);
             }
             return spec;
           }),
           py::arg("shape"), py::arg("size_mm") = py::none())
      .def_readwrite("shape", &hotrack::ObjectShapeSpec::shape);
  vec3Field(shape, "size_mm", &hotrack::ObjectShapeSpec::size_mm,
            "Sizes in mm; the unused ones are ignored.");
  shape.def("size_count", &hotrack::ObjectShapeSpec::sizeCount,
            "How many values size_mm uses: 3 box, 2 cylinder, 1 sphere, 0 none.")
      .def(
          "validate", [](const hotrack::ObjectShapeSpec& s) { check(s.validate()); },
          "Raises InvalidArgumentError naming a size that is not positive and finite or above "
          "10^6 mm.")
      .def("__repr__", [](const hotrack::ObjectShapeSpec& s) {
        return py::str("ObjectShapeSpec({}, size_mm=[{}, {}, {}])")
            .format(hotrack::objectShapeName(s.shape), s.size_mm[0], s.size_mm[1], s.size_mm[2]);
      });
  m.def(
      "object_corners_local",
      [](const hotrack::ObjectShapeSpec& s) { return optionalPoints(hotrack::objectCornersLocal(s)); },
      py::arg("spec"),
      "The annotated corners c0, c1, c2 in the object's frame as a (3, 3) array; absent ones "
      "(a cylinder's c1, a sphere's c1 and c2) are rows of NaN.");

  // ---- frames ----
  py::class_<hotrack::RgbdFrame>(
      m, "RgbdFrame",
      "An RGB-D frame that owns its pixels: 16-bit depth (depth_scale_mm per unit, 0 = no "
      "reading) and optional 8-bit BGR colour registered to it. `depth` and `color` are "
      "writable numpy views into the frame (they keep it alive).")
      .def(py::init<>())
      .def(py::init(&frameFromArraysCopy), py::arg("depth"), py::arg("color") = py::none(),
           py::arg("depth_scale_mm") = 1.0, py::arg("timestamp_s") = 0.0,
           py::arg("index") = std::int64_t(-1),
           "A frame holding a copy of `depth` (uint16, (height, width)) and `color` (uint8, "
           "(height, width, 3) BGR, or None).")
      .def_property_readonly("width", &hotrack::RgbdFrame::width)
      .def_property_readonly("height", &hotrack::RgbdFrame::height)
      .def_property_readonly("has_color", &hotrack::RgbdFrame::hasColor)
      .def_property_readonly("depth", &depthView, "(height, width) uint16 view of the depth.")
      .def_property_readonly("color", &colorView,
                             "(height, width, 3) uint8 view of the BGR colour, or None.")
      .def_readwrite("depth_scale_mm", &hotrack::RgbdFrame::depth_scale_mm,
                     "Millimetres per depth unit; > 0.")
      .def_readwrite("timestamp_s", &hotrack::RgbdFrame::timestamp_s, "Capture time in seconds.")
      .def_readwrite("index", &hotrack::RgbdFrame::index,
                     "Frame number within its stream; -1 when unknown.")
      .def("__repr__", [](const hotrack::RgbdFrame& f) {
        return py::str("RgbdFrame({}x{}, color={}, index={})")
            .format(f.width(), f.height(), f.hasColor(), f.index);
      });

  // ---- annotated points (groundtruth.csv, tracked.csv) ----
  py::class_<hotrack::AnnotatedPoints>(
      m, "AnnotatedPoints",
      "The points of one frame in camera mm: five fingertips (thumb … little) and the object "
      "corners c0–c2; absent (not annotated) points are rows of NaN in the arrays.")
      .def(py::init<>())
      .def_readwrite("frame", &hotrack::AnnotatedPoints::frame)
      .def_property(
          "fingertips",
          [](const hotrack::AnnotatedPoints& p) { return optionalPoints(p.fingertips); },
          [](hotrack::AnnotatedPoints& p, const py::object& v) {
            p.fingertips = pointsFromArray<hotrack::kNumFingertips>(v, "fingertips");
          },
          "(5, 3) array; NaN rows are absent points. Assign a new array to change it.")
      .def_property(
          "corners", [](const hotrack::AnnotatedPoints& p) { return optionalPoints(p.corners); },
          [](hotrack::AnnotatedPoints& p, const py::object& v) {
            p.corners = pointsFromArray<hotrack::kNumCorners>(v, "corners");
          },
          "(3, 3) array; NaN rows are absent points.")
      .def_readwrite("extra", &hotrack::AnnotatedPoints::extra,
                     "Values of the extra columns (PointTable.extra_columns order); None = empty. "
                     "A copy: assign a new list to change it.");

  py::class_<hotrack::PointTable>(
      m, "PointTable", "A whole groundtruth.csv (or tracked.csv): its rows in frame order.")
      .def(py::init<>())
      .def_readwrite("extra_columns", &hotrack::PointTable::extra_columns,
                     "Columns after the known 25, in order (a copy: assign to change).")
      .def_readwrite("rows", &hotrack::PointTable::rows,
                     "The rows (a copy: assign a new list to change).")
      .def(
          "find",
          [](const hotrack::PointTable& t, std::int64_t frame) -> py::object {
            const hotrack::AnnotatedPoints* row = t.find(frame);
            if (row == nullptr) return py::none();
            return py::cast(*row);
          },
          py::arg("frame"), "The row of `frame`, or None.")
      .def("__len__", [](const hotrack::PointTable& t) { return t.rows.size(); })
      .def(
          "arrays",
          [](const hotrack::PointTable& t) {
            const py::ssize_t n = py::ssize_t(t.rows.size());
            py::array_t<std::int64_t> frames(n);
            py::array_t<double> tips({n, py::ssize_t(5), py::ssize_t(3)});
            py::array_t<double> corners({n, py::ssize_t(3), py::ssize_t(3)});
            py::array_t<double> extra({n, py::ssize_t(t.extra_columns.size())});
            auto f = frames.mutable_unchecked<1>();
            auto a = tips.mutable_unchecked<3>();
            auto c = corners.mutable_unchecked<3>();
            auto e = extra.mutable_unchecked<2>();
            const double nan = std::numeric_limits<double>::quiet_NaN();
            for (py::ssize_t i = 0; i < n; ++i) {
              const auto& r = t.rows[std::size_t(i)];
              f(i) = r.frame;
              for (int k = 0; k < 5; ++k)
                for (int d = 0; d < 3; ++d) a(i, k, d) = r.fingertips[k] ? (*r.fingertips[k])[d] : nan;
              for (int k = 0; k < 3; ++k)
                for (int d = 0; d < 3; ++d) c(i, k, d) = r.corners[k] ? (*r.corners[k])[d] : nan;
              for (py::ssize_t k = 0; k < py::ssize_t(t.extra_columns.size()); ++k)
                e(i, k) = std::size_t(k) < r.extra.size() && r.extra[std::size_t(k)]
                              ? *r.extra[std::size_t(k)]
                              : nan;
            }
            py::dict d;
            d["frame"] = frames;
            d["fingertips"] = tips;
            d["corners"] = corners;
            d["extra"] = extra;
            return d;
          },
          "The table as arrays: {'frame': (N,), 'fingertips': (N, 5, 3), 'corners': (N, 3, 3), "
          "'extra': (N, len(extra_columns))}; NaN where empty.");
  m.def("point_table_columns", &hotrack::pointTableColumns,
        "The 25 leading column names: frame, thumb_x … little_z, c0_x … c2_z.");
  m.def(
      "read_point_table",
      [](const std::string& path) {
        py::gil_scoped_release nogil;
        return unwrap(hotrack::readPointTable(path));
      },
      py::arg("path"),
      "Reads a CSV of the groundtruth.csv schema (header, cell counts, numbers, increasing "
      "frames are validated; errors name the file, line and column).");
  m.def(
      "write_point_table",
      [](const std::string& path, const hotrack::PointTable& table) {
        py::gil_scoped_release nogil;
        check(hotrack::writePointTable(path, table));
      },
      py::arg("path"), py::arg("table"),
      "Writes a CSV of this schema; empty cells for absent points; 0.001 mm precision.");
}

}  // namespace hotrack_py
