// hotrack/sequence.h — the on-disk RGB-D sequence format (docs/sequence-format.md): its
// description (sequence.yaml), a FrameSource that reads it, and a writer.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/frame_source.h"
#include "hotrack/groundtruth.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// The most frames a sequence may have: 10^8 (38 days at 30 Hz). Beyond it a frame count is
/// taken for a mistake (e.g. 2147483647) rather than checked file by file.
inline constexpr int kMaxSequenceFrames = 100000000;

/// The content of sequence.yaml. Unknown keys are ignored on reading.
struct HOTRACK_EXPORT SequenceInfo {
  int format_version = 1;       ///< the only version this library reads and writes is 1
  double fps = 30.0;            ///< nominal frame rate in Hz; > 0
  double depth_scale_mm = 1.0;  ///< millimetres per depth unit; > 0
  CameraIntrinsics camera;      ///< depth (and registered colour) intrinsics
  HandSide hand_side = HandSide::kRight;
  double hand_scale = 1.0;      ///< hand size relative to the default model; > 0, optional key
  /// Whether sequence.yaml gives hand.scale (read), or is to (write: also when hand_scale is
  /// not 1). Without it the tracker estimates the scale (TrackerOptions::estimate_hand_scale).
  bool has_hand_scale = false;
  ObjectShapeSpec object;       ///< shape none when the sequence names no object; (0, 10^6] mm
  bool has_hsv = false;         ///< whether object.hsv_low / hsv_high were given
  std::array<int, 3> hsv_low{{0, 0, 0}};     ///< OpenCV HSV: H 0–179, S and V 0–255
  std::array<int, 3> hsv_high{{179, 255, 255}};
  int frames = 0;               ///< number of frames; 0 to kMaxSequenceFrames (10^8)

  /// ok, or an error naming the key (as its dotted name, e.g. "camera.fx") that is wrong.
  Status validate() const;
};

/// Reads and validates `<dir>/sequence.yaml` (or sequence.json). Errors name the file and the
/// key: a missing file, a missing or mistyped required key, a wrong format_version, a value
/// out of range.
HOTRACK_EXPORT Expected<SequenceInfo> readSequenceInfo(const std::string& dir);

/// Writes `<dir>/sequence.yaml`. The info is validated first.
HOTRACK_EXPORT Status writeSequenceInfo(const std::string& dir, const SequenceInfo& info);

/// A FrameSource over a sequence directory. Opening reads sequence.yaml and checks that every
/// depth file 000000 … frames−1 exists (a gap is an error naming the first missing file) and
/// which optional folders (color/, labels/) and files (groundtruth.csv) are present; one that
/// is there but unusable (a directory where a file belongs or the reverse, a FIFO, a symbolic
/// link loop, no read permission) is an error naming it. Each next() reads one frame and checks
/// its size, type and channel count against sequence.yaml — from the PNG header first, so that
/// a file claiming a larger image is refused before anything is decoded or allocated for it.
class HOTRACK_EXPORT ImageSequenceSource final : public FrameSource {
 public:
  static Expected<std::unique_ptr<ImageSequenceSource>> open(const std::string& dir);
  ~ImageSequenceSource() override;

  Status next(RgbdFrame* frame) override;
  CameraIntrinsics intrinsics() const override;

  /// Reads frame `index` (0 … frameCount()−1) without moving the cursor.
  Status read(std::int64_t index, RgbdFrame* frame) const;
  /// Reads the per-pixel class labels of frame `index` (row-major, width × height values of
  /// docs/sequence-format.md). Error kNotFound when the sequence has no labels/.
  Status readLabels(std::int64_t index, std::vector<std::uint8_t>* labels) const;
  /// Moves the cursor so that the next next() returns frame `index`.
  Status seek(std::int64_t index);

  const SequenceInfo& info() const;
  const std::string& directory() const;
  std::int64_t frameCount() const;
  bool hasColor() const;
  bool hasLabels() const;
  bool hasGroundTruth() const;
  /// Reads `<dir>/groundtruth.csv`. Error kNotFound when the sequence has none.
  Expected<PointTable> readGroundTruth() const;

 private:
  struct Impl;
  explicit ImageSequenceSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Writes a sequence frame by frame: PNG depth (and colour and labels when given), then
/// sequence.yaml (with the frame count) and groundtruth.csv (if any rows were given) on finish().
class HOTRACK_EXPORT SequenceWriter {
 public:
  /// Creates `dir` (and depth/, color/, labels/ as needed). `info.frames` is ignored: finish()
  /// writes the number of frames written.
  static Expected<std::unique_ptr<SequenceWriter>> create(const std::string& dir,
                                                          const SequenceInfo& info);
  ~SequenceWriter();

  /// Appends one frame. The depth size must match info.camera; colour is optional but, once
  /// the first frame had it (or not), every frame must; labels (width × height values, or
  /// nullptr) likewise.
  Status write(const RgbdFrameView& frame, const std::uint8_t* labels = nullptr);
  /// Sets the ground truth written on finish(); rows are matched to frames by their number.
  void setGroundTruth(PointTable table);
  /// Writes sequence.yaml and groundtruth.csv. Nothing can be written after it.
  Status finish();
  std::int64_t framesWritten() const;

 private:
  struct Impl;
  explicit SequenceWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The path of frame `index` in `folder` ("depth", "color" or "labels"), e.g.
/// "<dir>/depth/000042.png".
HOTRACK_EXPORT std::string sequenceFramePath(const std::string& dir, const std::string& folder,
                                             std::int64_t index);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
