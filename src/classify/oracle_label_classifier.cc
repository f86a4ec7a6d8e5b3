// The oracle classifier: the sequence's own label images as per-pixel part histograms,
// optionally softened and corrupted for ablations of classifier quality.
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

#include "hotrack/part_classifier.h"
#include "core/splitmix64.h"
#include "core/number_text.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using internal::numberText;

constexpr int kFirstHandPart = static_cast<int>(PartLabel::kPalm);
constexpr int kNumHandParts = static_cast<int>(PartLabel::kLittle) - kFirstHandPart + 1;  // 6

// A frame's seed from (seed, frame) without correlation between frames.
std::uint64_t mix(std::uint64_t x) { return internal::splitMix64(x); }

// Uniform in [0, 1) from the top 53 bits: the same on every standard library (unlike
// std::uniform_real_distribution).
double uniform(std::mt19937_64& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

// A hand part other than `label`, uniformly: one of the 5 others for a hand part, one of the 6
// for background, arm or object.
int wrongHandPart(int label, std::mt19937_64& engine) {
  const bool is_part = label >= kFirstHandPart && label < kFirstHandPart + kNumHandParts;
  const int choices = is_part ? kNumHandParts - 1 : kNumHandParts;
  int part = kFirstHandPart + static_cast<int>(uniform(engine) * choices);
  if (is_part && part >= label) ++part;
  return part;
}

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

Status OracleLabelOptions::validate() const {
  if (!(confidence > 1.0 / kNumPartLabels && confidence <= 1.0))
    return invalidArgument("oracle.confidence = " + numberText(confidence) +
                           ": must be in (1/9, 1] (above 1/9 the label stays the argmax)");
  if (!(flip_fraction >= 0.0 && flip_fraction <= 1.0))
    return invalidArgument("oracle.flip_fraction = " + numberText(flip_fraction) +
                           ": must be in [0, 1]");
  return Status();
}

Expected<std::unique_ptr<OracleLabelClassifier>> OracleLabelClassifier::fromSequence(
    const std::string& dir, const OracleLabelOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  auto source = ImageSequenceSource::open(dir);
  if (!source) return source.status().withContext("oracle classifier");
  if (!(*source)->hasLabels())
    return notFound(dir + "/labels/: folder not found (the oracle classifier reads the labels)");
  return std::unique_ptr<OracleLabelClassifier>(
      new OracleLabelClassifier(std::move(source).value(), options));
}

OracleLabelClassifier::OracleLabelClassifier(std::unique_ptr<ImageSequenceSource> source,
                                             const OracleLabelOptions& options)
    : source_(std::move(source)), options_(options) {}

OracleLabelClassifier::~OracleLabelClassifier() = default;

Status OracleLabelClassifier::classify(const PartClassifierInput& input, PartHistograms* out) {
  if (out == nullptr) return invalidArgument("oracle classifier: out is null");
  Status valid = input.validate();
  if (!valid.ok()) {
    out->reset(0, 0);
    return valid.withContext("oracle classifier");
  }
  const int width = input.camera.width, height = input.camera.height;
  out->reset(width, height);
  const CameraIntrinsics& sequence_camera = source_->info().camera;
  // A tracker at a working resolution (TrackerOptions::working_width) reduces the sequence's
  // frames by a whole factor k: its pixel (x, y) is the sequence's (k·x, k·y).
  const int k = std::max(1, sequence_camera.width / std::max(width, 1));
  if (sequence_camera.width / k != width || sequence_camera.height / k != height)
    return invalidArgument("oracle classifier: the frame is " + sizeText(width, height) +
                           " but the sequence " + source_->directory() + " is " +
                           sizeText(sequence_camera.width, sequence_camera.height));
  const std::int64_t index = input.index();
  if (index < 0 || index >= source_->frameCount())
    return invalidArgument("oracle classifier: frame " + std::to_string(index) +
                           " is not in the sequence " + source_->directory() + " (" +
                           std::to_string(source_->frameCount()) + " frames)");
  HOTRACK_RETURN_IF_ERROR(source_->readLabels(index, &labels_));
  if (input.roi.empty()) return Status();

  const float on = static_cast<float>(options_.confidence);
  const float off = static_cast<float>((1.0 - options_.confidence) / (kNumPartLabels - 1));
  const bool flip = options_.flip_fraction > 0.0;
  std::mt19937_64 engine(mix(options_.seed ^ mix(static_cast<std::uint64_t>(index))));
  float* bins = out->writable(input.roi);
  const PixelRect& roi = input.roi;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      if (!(input.hand_depth.data[i] > 0.0f)) continue;
      const std::size_t seq_w = static_cast<std::size_t>(sequence_camera.width);
      int label = labels_[static_cast<std::size_t>(k * y) * seq_w + std::size_t(k * x)];
      // The reduced pixel may be another of its k×k block (the first with depth): the block's
      // first labelled pixel then.
      for (int b = 0; b < k * k && label == int(PartLabel::kBackground); ++b)
        label = labels_[static_cast<std::size_t>(k * y + b / k) * seq_w +
                        std::size_t(k * x + b % k)];
      if (flip && uniform(engine) < options_.flip_fraction) label = wrongHandPart(label, engine);
      float* pixel = bins + i * kNumPartLabels;
      if (off > 0.0f)
        for (int k = 0; k < kNumPartLabels; ++k) pixel[k] = off;
      pixel[label] = on;
    }
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
