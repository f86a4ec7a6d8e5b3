// hotrack/tracked_table.h — the tracker's output CSV (tracked.csv, docs/sequence-format.md "What
// the tracker writes"): the 25 columns of groundtruth.csv, so that readPointTable and the
// evaluation read it as they read ground truth, followed by the tracker's own columns.
//
// Columns, in order:
//   frame, thumb_x … little_z, c0_x … c2_z     exactly pointTableColumns(); camera mm
//   status                                      a word: "tracked", "no_hand", …
//   proposal                                    the index of the chosen proposal
//   confidence                                  the tracker's confidence in the frame
//   energy_<name> …                             the energy terms, in the layout's order
//   ms_<name> …                                 the stages' wall times in ms, layout order
//   hand_tx, hand_ty, hand_tz                   the wrist, camera mm
//   hand_rx, hand_ry, hand_rz                   cam_from_hand axis-angle, rad
//   hand_<handDofName(6…25)>                    the 20 joint angles, rad
//   object_tx, object_ty, object_tz             cam_from_object translation, mm
//   object_rx, object_ry, object_rz             cam_from_object axis-angle, rad
// The hand and object columns are named as in the generated ground truth (hotrack/synth.h),
// so the two files can be compared column by column. An absent value is an empty cell: a frame
// the tracker did not track has empty point cells, which the evaluation counts as missing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hotrack/export.h"
#include "hotrack/groundtruth.h"
#include "hotrack/hand_model.h"
#include "hotrack/pose.h"
#include "hotrack/status.h"
#include "hotrack/tracker.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// One row of tracked.csv. Default: a frame with nothing tracked (every optional value empty).
struct HOTRACK_EXPORT TrackedRow {
  std::int64_t frame = 0;  ///< >= 0, increasing from row to row
  /// What happened to the frame: letters, digits, '_' and '-', e.g. "tracked", "no_hand".
  std::string status = "tracked";
  int proposal = -1;  ///< the chosen proposal's index; -1: none (written empty)
  /// Camera mm, thumb to little; nullopt: empty cells (not tracked).
  std::array<std::optional<Eigen::Vector3d>, kNumFingertips> fingertips;
  /// The object's corners c0, c1, c2 (docs/sequence-format.md), camera mm; nullopt for the
  /// corners a shape does not use (a cylinder's c1, a sphere's c1 and c2) and without object.
  std::array<std::optional<Eigen::Vector3d>, kNumCorners> corners;
  std::optional<double> confidence;
  /// (name, value) of each energy term, e.g. ("total", 12.5); names as in the layout. A name
  /// of the layout that is missing here, or a value that is not finite, is written empty.
  std::vector<std::pair<std::string, double>> energies;
  /// (name, milliseconds) of each stage, e.g. ("segment", 0.8); as energies.
  std::vector<std::pair<std::string, double>> stage_ms;
  /// The 26 hand parameters in HandPose::toVector() order; nullopt: empty cells.
  std::optional<std::array<double, kHandNumDofs>> hand_params;
  /// The object's pose; nullopt: empty cells (no object, or not tracked).
  std::optional<RigidPose> cam_from_object;

  /// Sets hand_params from `pose` and the fingertips from `kinematics` (its evaluation).
  void setHand(const HandPose& pose, const HandKinematics& kinematics);
  /// Sets cam_from_object and the corners: `local_corners` (ObjectModel::localCorners() or
  /// objectCornersLocal()) placed by the pose; absent ones stay nullopt.
  void setObject(const RigidPose& pose,
                 const std::array<std::optional<Eigen::Vector3d>, kNumCorners>& local_corners);

  /// The row `hotrack track` writes for `result` as frame `frame`: its status; with a pose
  /// (hasPose) the proposal, confidence, fingertips, hand parameters, the object's pose and
  /// corners, and both proposals' energies ("p0_align", …, TrackedTableLayout::forTracker);
  /// the stage times always.
  static TrackedRow fromResult(const TrackResult& result, std::int64_t frame);
};

/// The names of the energy and stage columns (without their "energy_" and "ms_" prefixes),
/// in column order. Each name: letters, digits and '_', non-empty, no name twice in a list.
struct HOTRACK_EXPORT TrackedTableLayout {
  std::vector<std::string> energies;
  std::vector<std::string> stages;

  /// ok, or an error naming the bad name, e.g. "tracked table: energy name 'a,b' …".
  Status validate() const;

  /// The layout `hotrack track` writes: "p0_<name>" for each of kProposalEnergyNames, then
  /// "p1_<name>"; the stages are kStageNames.
  static TrackedTableLayout forTracker();
};

/// The full header of tracked.csv for `layout`, in column order.
HOTRACK_EXPORT std::vector<std::string> trackedTableColumns(const TrackedTableLayout& layout);

/// Writes tracked.csv row by row, flushing after each, so that a run cut short leaves every
/// finished frame on disk. Points are written with 0.001 mm precision (as writePointTable),
/// other numbers with 10 significant digits.
class HOTRACK_EXPORT TrackedTableWriter {
 public:
  /// Creates (truncates) `path`. With a layout, the header is written now; without, the
  /// first row's energy and stage names (in its order) become the layout, and the header is
  /// written with that row (or, if no row comes, by close() with no energy or stage columns).
  /// Errors: the file cannot be created (kIoError, naming it), an invalid layout.
  static Expected<std::unique_ptr<TrackedTableWriter>> open(
      const std::string& path, std::optional<TrackedTableLayout> layout = std::nullopt);
  /// Closes the file (as close(), ignoring its status).
  ~TrackedTableWriter();

  /// Appends one row. Errors (nothing written): a frame number that is negative or does not
  /// follow the previous row's, a status that is empty or holds other than letters, digits,
  /// '_' and '-', an energy or stage name that is not in the layout (or is twice in the row),
  /// a non-finite point, hand parameter or pose; kIoError when the write fails; anything after
  /// close().
  Status write(const TrackedRow& row);
  /// Writes the header if no row did, flushes and closes. Later writes are errors.
  Status close();

  const std::string& path() const;
  /// The layout in use (empty until the first row when none was given at open).
  const TrackedTableLayout& layout() const;
  std::int64_t rowsWritten() const;

 private:
  struct Impl;
  explicit TrackedTableWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
