// hotrack/part_classifier.h — per-pixel hand-part probabilities (Sridhar et al., ECCV 2016, §3):
// the interface the tracker calls between segmentation and the data mixtures, and an oracle
// that reads them from a sequence's label images (for synthetic data, for testing the tracker
// without a trained classifier, and for ablations of classifier quality).
//
// The §3 classifier is a random forest chosen by the hand's viewpoint in the previous frame;
// that is why the input carries the previous hand rotation.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/data_mixture.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/scene.h"
#include "hotrack/segmentation.h"
#include "hotrack/sequence.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// What a classifier sees of one frame. Views only: everything is owned by the caller and must
/// outlive the classify() call.
struct HOTRACK_EXPORT PartClassifierInput {
  /// The whole RGB-D frame. It carries no labels: a classifier that needs them (the oracle)
  /// finds them by frame index.
  RgbdFrameView frame;
  /// The hand's depth in mm after the depth cut and the object's removal
  /// (SegmentedFrame::handDepthMm()), frame size. The hand pixels are the pixels > 0 in roi.
  DepthMmView hand_depth;
  /// The region of interest (SegmentedFrame::roi()); only pixels inside it are classified.
  PixelRect roi;
  /// 255 at the object's pixels, 0 elsewhere (SegmentedFrame::objectMask()), frame size; null
  /// (default) when there is no object. Classifiers label these pixels "object".
  const std::uint8_t* object_mask = nullptr;
  CameraIntrinsics camera;  ///< of the frame; its size must be the frame's
  /// The frame's number in its sequence; -1 (default): frame.index.
  std::int64_t frame_index = -1;
  /// cam_from_hand rotation of the previous frame's estimate (viewpoint selection, §3);
  /// nullopt on the first frame or after the hand was lost.
  std::optional<Eigen::Matrix3d> previous_hand_rotation;

  /// frame_index, or frame.index when it is -1.
  std::int64_t index() const { return frame_index >= 0 ? frame_index : frame.index; }
  /// ok, or an error naming what is wrong: an invalid frame or camera, a frame or hand depth
  /// of another size than the camera, a null hand depth, a roi outside the image.
  Status validate() const;
};

/// The classifier's output: kNumPartLabels floats per pixel in PartLabel order (the layout of
/// PartHistogramView). Reuse one from frame to frame: it allocates only when the frame grows.
/// After reset() every bin is 0 ("no evidence"); a classifier writes the pixels it classifies.
class HOTRACK_EXPORT PartHistograms {
 public:
  /// Sets the size and makes every bin 0. Only what was written since the last reset is
  /// cleared (the rest is still 0), so a small hand in a large image costs little. Sizes < 0
  /// are taken as 0.
  void reset(int width, int height);
  /// The bins of the rows and columns of `region` (clipped to the image) may be written through
  /// the returned pointer (the start of the whole buffer, pixel (x, y) at
  /// (y · width + x) · kNumPartLabels); writing outside the region breaks reset()'s clearing.
  float* writable(const PixelRect& region);

  int width() const { return width_; }
  int height() const { return height_; }
  /// The whole buffer (null before the first reset to a non-empty size).
  const float* data() const { return bins_.empty() ? nullptr : bins_.data(); }
  /// The kNumPartLabels bins of pixel (x, y). Precondition: inside.
  const float* pixel(int x, int y) const {
    return bins_.data() + (static_cast<std::size_t>(y) * width_ + x) * kNumPartLabels;
  }
  /// The label with the largest bin at (x, y) (the lowest label on ties; kBackground when all
  /// are 0). Precondition: inside.
  PartLabel argmax(int x, int y) const;
  /// A view for buildDataMixture, valid until the next reset to a larger size.
  PartHistogramView view() const { return PartHistogramView{data(), width_, height_}; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<float> bins_;
  PixelRect dirty_;  // written since the last reset; all zero outside it
};

/// A per-pixel hand-part classifier (§3). Implementations keep their scratch memory between
/// calls, so one classifier serves one stream (not thread-safe).
class HOTRACK_EXPORT PartClassifier {
 public:
  virtual ~PartClassifier();

  /// Classifies the hand pixels of `input` into `out` (reset to the frame's size first; bins
  /// of pixels that are not hand pixels stay 0). Errors name what was wrong (the input, the
  /// frame, a file); `out` is then all zero or of size 0.
  virtual Status classify(const PartClassifierInput& input, PartHistograms* out) = 0;
  /// A short name for logs and reports, e.g. "oracle".
  virtual const char* name() const = 0;
};

/// How the oracle degrades the true labels.
struct HOTRACK_EXPORT OracleLabelOptions {
  /// The probability put on the (possibly flipped) label; the rest is spread evenly over the
  /// other 8 labels. (1/9, 1], default 1 (one-hot). Above 1/9 so that the label stays the
  /// argmax.
  double confidence = 1.0;
  /// The fraction of hand pixels whose label is replaced, before the confidence is applied,
  /// by a wrong hand part (palm … little, other than the true one), drawn at random; [0, 1],
  /// default 0. Each pixel is flipped independently with this probability.
  double flip_fraction = 0.0;
  /// Seed of the flips; any value, default 1. The flips of a frame depend only on the seed and
  /// the frame index, not on which frames were classified before.
  std::uint64_t seed = 1;

  /// ok, or an error naming the field, e.g. "oracle.confidence = 0.1: must be in (1/9, 1]".
  Status validate() const;
};

/// The oracle: for each hand pixel, the histogram of its label in labels/NNNNNN.png of the
/// sequence (0 background, 1 arm, 2 palm … 7 little, 8 object), degraded as the options say.
/// Pixels that the segmentation gave to the hand keep whatever label the image has there
/// (background, arm or object too): the oracle reports the truth, not what the tracker wishes.
class HOTRACK_EXPORT OracleLabelClassifier final : public PartClassifier {
 public:
  /// Opens the sequence at `dir` (ImageSequenceSource::open). Errors: what open reports, a
  /// sequence without labels/ (kNotFound), invalid options.
  static Expected<std::unique_ptr<OracleLabelClassifier>> fromSequence(
      const std::string& dir, const OracleLabelOptions& options = {});
  ~OracleLabelClassifier() override;

  /// Reads the label image of input.index(). Errors (out all zero): an invalid input, a frame
  /// index outside the sequence, a frame size other than the sequence's, a label image that is
  /// missing, corrupt, of the wrong size or type, or holding a value above 8 (naming the file).
  Status classify(const PartClassifierInput& input, PartHistograms* out) override;
  const char* name() const override { return "oracle"; }

  const OracleLabelOptions& options() const { return options_; }

 private:
  OracleLabelClassifier(std::unique_ptr<ImageSequenceSource> source,
                        const OracleLabelOptions& options);

  std::unique_ptr<ImageSequenceSource> source_;
  OracleLabelOptions options_;
  std::vector<std::uint8_t> labels_;  // reused per frame
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
