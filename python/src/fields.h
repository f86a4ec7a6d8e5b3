// Helpers for binding struct fields: Eigen vectors and matrices as writable numpy views into the
// struct (the view keeps the owner alive), fixed-size std::arrays as numpy copies, and the
// conversions with a ValueError naming the field when the shape is wrong.
#pragma once

#include <string>

#include "common.h"

namespace hotrack_py {

inline Eigen::Vector3d toVec3(const py::handle& value, const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    throwInvalid(what + ": expected 3 numbers");
  }
  if (a.size() != 3 || a.ndim() != 1)
    throwInvalid(what + ": expected 3 numbers (shape (3,)), got shape " + shapeText(a));
  return Eigen::Vector3d(a.at(0), a.at(1), a.at(2));
}

inline Eigen::Matrix3d toMat3(const py::handle& value, const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    throwInvalid(what + ": expected a 3x3 matrix");
  }
  if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
    throwInvalid(what + ": expected shape (3, 3), got " + shapeText(a));
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a.at(r, c);
  return m;
}

template <std::size_t N>
std::array<double, N> toArrayN(const py::handle& value, const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    throwInvalid(what + ": expected " + std::to_string(N) + " numbers");
  }
  if (a.ndim() != 1 || a.size() != py::ssize_t(N))
    throwInvalid(what + ": expected " + std::to_string(N) + " numbers (shape (" +
                 std::to_string(N) + ",)), got shape " + shapeText(a));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = a.at(py::ssize_t(i));
  return out;
}

template <std::size_t N>
py::array_t<double> arrayCopy(const std::array<double, N>& v) {
  py::array_t<double> out{py::ssize_t(N)};
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

inline py::array_t<double> vec3Copy(const Eigen::Vector3d& v) {
  py::array_t<double> out(3);
  std::copy(v.data(), v.data() + 3, out.mutable_data());
  return out;
}

inline py::array_t<double> mat3Copy(const Eigen::Matrix3d& m) {
  py::array_t<double> out({3, 3});
  auto a = out.mutable_unchecked<2>();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a(r, c) = m(r, c);
  return out;
}

/// A Vector3d field as a writable (3,) view; assigning takes any 3 numbers.
template <typename C, typename... Extra>
void vec3Field(py::class_<C, Extra...>& cls, const char* name, Eigen::Vector3d C::*pm,
               const char* doc) {
  const std::string field = name;
  cls.def_property(
      name,
      [pm](py::object self) {
        C& c = self.cast<C&>();
        return py::array_t<double>({py::ssize_t(3)}, {py::ssize_t(sizeof(double))},
                                   (c.*pm).data(), self);
      },
      [pm, field](C& c, const py::object& v) { c.*pm = toVec3(v, field); }, doc);
}

/// A Matrix3d field as a writable (3, 3) view (Eigen's column-major storage, so the view's
/// strides are Fortran order); assigning takes any 3x3 array.
template <typename C, typename... Extra>
void mat3Field(py::class_<C, Extra...>& cls, const char* name, Eigen::Matrix3d C::*pm,
               const char* doc) {
  const std::string field = name;
  cls.def_property(
      name,
      [pm](py::object self) {
        C& c = self.cast<C&>();
        const py::ssize_t d = sizeof(double);
        return py::array_t<double>({py::ssize_t(3), py::ssize_t(3)}, {d, 3 * d}, (c.*pm).data(),
                                   self);
      },
      [pm, field](C& c, const py::object& v) { c.*pm = toMat3(v, field); }, doc);
}

/// A std::array<double, N> field as a writable (N,) view.
template <typename C, std::size_t N, typename... Extra>
void arrayField(py::class_<C, Extra...>& cls, const char* name, std::array<double, N> C::*pm,
                const char* doc) {
  const std::string field = name;
  cls.def_property(
      name,
      [pm](py::object self) {
        C& c = self.cast<C&>();
        return py::array_t<double>({py::ssize_t(N)}, {py::ssize_t(sizeof(double))},
                                   (c.*pm).data(), self);
      },
      [pm, field](C& c, const py::object& v) { c.*pm = toArrayN<N>(v, field); }, doc);
}

/// A 4x4 homogeneous matrix of a pose.
inline py::array_t<double> poseMatrix(const hotrack::RigidPose& p) {
  py::array_t<double> out({4, 4});
  auto a = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = 0.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) a(r, c) = p.rotation(r, c);
    a(r, 3) = p.translation[r];
  }
  a(3, 3) = 1.0;
  return out;
}

}  // namespace hotrack_py
