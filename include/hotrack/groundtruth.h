// hotrack/groundtruth.h — per-frame annotated points (groundtruth.csv and the tracker's own
// output CSV share this schema; see docs/sequence-format.md).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hotrack/export.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// Fingertip order everywhere in the library: thumb, index, middle, ring, little.
inline constexpr int kNumFingertips = 5;
/// Object corner points c0, c1, c2.
inline constexpr int kNumCorners = 3;

/// The points of one frame in camera millimetres; std::nullopt = not annotated (occluded).
struct HOTRACK_EXPORT AnnotatedPoints {
  std::int64_t frame = 0;
  std::array<std::optional<Eigen::Vector3d>, kNumFingertips> fingertips;
  std::array<std::optional<Eigen::Vector3d>, kNumCorners> corners;
  /// The values of the extra columns, in the order of PointTable::extra_columns; nullopt = empty.
  std::vector<std::optional<double>> extra;
};

/// A whole groundtruth.csv (or tracker output CSV): its rows in frame order.
struct HOTRACK_EXPORT PointTable {
  std::vector<std::string> extra_columns;  ///< columns after the known 25, kept in order
  std::vector<AnnotatedPoints> rows;

  /// The row of `frame`, or nullptr if the table has none.
  const AnnotatedPoints* find(std::int64_t frame) const;
};

/// The 25 leading column names: frame, thumb_x … little_z, c0_x … c2_z.
HOTRACK_EXPORT const std::vector<std::string>& pointTableColumns();

/// Reads a CSV of this schema. Validates the header (every known column present, none twice),
/// each row's cell count, every number, a point's x, y, z all filled or all empty, and frame
/// numbers that increase. Errors name the file, the line and the column.
HOTRACK_EXPORT Expected<PointTable> readPointTable(const std::string& path);

/// Writes a CSV of this schema; empty cells for absent points; numbers with 0.001 mm precision.
HOTRACK_EXPORT Status writePointTable(const std::string& path, const PointTable& table);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
