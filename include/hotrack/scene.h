// hotrack/scene.h — what a sequence shows: the hand side and the object's shape, with the
// object's annotated corner points as the sequence format defines them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "hotrack/export.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

enum class HandSide { kLeft, kRight };

/// "left" or "right".
HOTRACK_EXPORT const char* handSideName(HandSide side);
/// Parses "left" or "right"; anything else is an error naming the text.
HOTRACK_EXPORT Expected<HandSide> parseHandSide(const std::string& text);

/// Per-pixel and per-Gaussian class labels; the values are those of labels/*.png in the
/// sequence format.
enum class PartLabel : std::uint8_t {
  kBackground = 0,
  kArm = 1,
  kPalm = 2,
  kThumb = 3,
  kIndex = 4,
  kMiddle = 5,
  kRing = 6,
  kLittle = 7,
  kObject = 8,
};
inline constexpr int kNumPartLabels = 9;

/// "background", "arm", "palm", "thumb", "index", "middle", "ring", "little" or "object".
HOTRACK_EXPORT const char* partLabelName(PartLabel label);

/// An unnormalised isotropic 3D Gaussian w·exp(−|x−mean|² / (2σ²)), the building block of
/// every model and data mixture (§5). Millimetres.
struct IsotropicGaussian {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double sigma = 1.0;   ///< standard deviation in mm; > 0
  double weight = 1.0;  ///< mixture weight; >= 0
};

enum class ObjectShape { kNone, kBox, kCylinder, kSphere };

/// "none", "box", "cylinder" or "sphere".
HOTRACK_EXPORT const char* objectShapeName(ObjectShape shape);
/// Parses "box", "cylinder", "sphere" (and "none"); anything else is an error naming the text.
HOTRACK_EXPORT Expected<ObjectShape> parseObjectShape(const std::string& text);

/// The largest object size, mm (1 km): what ObjectModel::fromShape and the object model file
/// accept, beyond which the fit's volumes and squared distances lose their precision.
inline constexpr double kMaxObjectSizeMm = 1e6;

/// A primitive object shape and its size in millimetres.
/// box: size_mm = edge lengths (a, b, c) along the box's x, y, z;
/// cylinder: size_mm = (diameter, height, unused), axis along its own z;
/// sphere: size_mm = (diameter, unused, unused).
struct HOTRACK_EXPORT ObjectShapeSpec {
  ObjectShape shape = ObjectShape::kNone;
  /// Each used value in (0, kMaxObjectSizeMm] = (0, 10^6] mm; the unused ones are ignored.
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();

  /// How many values size_mm uses: 3 for a box, 2 for a cylinder, 1 for a sphere, 0 for none.
  int sizeCount() const;
  /// ok, or an error naming the size that is not positive and finite or above 10^6 mm.
  Status validate() const;
};

/// The annotated corner points c0, c1, c2 in the object's own frame (origin at its centre), as
/// `sequence-format.md` defines them; an absent one is std::nullopt (a cylinder has no c1, a
/// sphere only c0, no shape none).
HOTRACK_EXPORT std::array<std::optional<Eigen::Vector3d>, 3> objectCornersLocal(
    const ObjectShapeSpec& spec);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
