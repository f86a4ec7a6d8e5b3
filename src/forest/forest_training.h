// forest_training.h — training the per-pixel forests of §3 (Sridhar et al., ECCV 2016) after
// Shotton et al. 2011 (the paper's [26]): the training samples kept per image, and the trainer.
//
// Samples. Training needs, per image, only the foreground depth (what the forest reads at
// inference: readings within the depth cut that are not object pixels) and the sampled pixels
// with their classes. The foreground is kept cropped to its bounding box: a probe outside the
// box reads kBackgroundMm, exactly what ForestDepth::read gives there on the full image, so the
// crop answers every probe like the full image does (tested). Depth is kept in the sensor's
// raw 16-bit units and turned into mm as the segmentation does (float(raw) · float(scale)), so
// the values are bit-identical to SegmentedFrame::handDepthMm(). Measured on `synth training`
// sets (320×240): 77 KB per image with both layers' 2000 pixels, so 10k images take ~0.8 GB.
//
// Trainer. One tree at a time, breadth-first, level by level; each node's samples are a range
// of the tree's sample array, partitioned in place (stably, so that they stay ordered by image
// and the probes of neighbouring samples hit the same crop). Per node: `candidates` random
// offset pairs, each with `thresholds` thresholds drawn from its feature's values on random
// samples of the node, scored by Shannon information gain over integer class counts. Threads
// share the nodes of a level (a big node's candidates are split between them); every random
// draw comes from a generator seeded by (seed, tree, node index) and nodes are numbered in
// breadth-first order, so the forest is the same whatever the thread count. A tree holds 16
// bytes per sample twice (its samples and a partition buffer) and a copy of its images' crops.
// Time: about 25 ns per sample, candidate and level on one core.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "forest/forest.h"
#include "forest/forest_frame.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"
#include "hotrack/synth.h"

namespace hotrack::internal {

// ---- Samples ----

/// One sampled pixel: its position in the full image and its class in the layer.
struct SamplePixel {
  std::int16_t x = 0;
  std::int16_t y = 0;
  std::uint8_t cls = 0;
};

/// What training keeps of one image: the foreground depth in its bounding box and the pixels
/// sampled for each layer.
struct SampleImage {
  int viewpoint = 0;                  ///< HandViewpoint: 0 front, 1 back, 2 thumb, 3 little
  int x0 = 0, y0 = 0;                 ///< the crop's top-left corner in the full image, px
  int width = 0, height = 0;          ///< the crop's size, px (0 × 0: no foreground)
  /// The forearm's frame from the true labels (forest_frame.h); has_forearm false when the
  /// arm or the hand shows too little (such images do not train forearm-frame forests).
  ProbeFrame forearm;
  bool has_forearm = false;
  std::vector<std::uint16_t> raw;     ///< crop depth, sensor units; 0 = not foreground
  std::vector<SamplePixel> hand_arm;  ///< layer one: classes 0 background, 1 arm, 2 hand
  std::vector<SamplePixel> parts;     ///< layer two: 0 not hand, 1…6 palm…little

  const std::vector<SamplePixel>& pixels(ForestLayer layer) const {
    return layer == ForestLayer::kHandArm ? hand_arm : parts;
  }
};

/// The samples of a training set.
struct TrainingSamples {
  float fx = 0, fy = 0;                   ///< px, the camera's focal lengths
  float depth_scale_mm = 1.0f;            ///< mm per raw depth unit
  int image_width = 0, image_height = 0;  ///< the full images' size, px
  std::vector<SampleImage> images;

  /// Foreground depth (mm) at full-image pixel (x, y): exactly ForestDepth::read on the full
  /// foreground image (kBackgroundMm outside the crop or where raw is 0).
  float read(const SampleImage& image, int x, int y) const {
    const unsigned cx = static_cast<unsigned>(x - image.x0);
    const unsigned cy = static_cast<unsigned>(y - image.y0);
    if (cx >= static_cast<unsigned>(image.width) || cy >= static_cast<unsigned>(image.height))
      return kBackgroundMm;
    const std::uint16_t r = image.raw[std::size_t(cy) * std::size_t(image.width) + cx];
    return r != 0 ? static_cast<float>(r) * depth_scale_mm : kBackgroundMm;
  }
  /// Bytes held (crops and pixel lists), for reporting.
  std::int64_t bytes() const;
};

/// Which pixels are sampled. validate() names the field out of range.
struct SampleOptions {
  /// Pixels sampled per image and layer; 1 to 1000000, default 2000 (the paper's). An image
  /// with fewer eligible pixels gives all of them (a large value takes every pixel: evaluation).
  int pixels_per_image = 2000;
  /// Layer two: share of its pixels drawn from the non-hand foreground (labels 0, 1) as class 0,
  /// so that the part forests learn to say "not hand" where layer one let a pixel through;
  /// 0 to 1, default 0.1. The rest are hand pixels (labels 2–7).
  double non_hand_fraction = 0.1;
  /// Seed of the pixel draws; image i's draws depend only on (seed, i). Any value, default 1.
  std::uint64_t seed = 1;
  /// The depth cut that defines the foreground (near_mm, far_mm; roi_margin_px is unused);
  /// default the tracker's (150 to 1000 mm).
  DepthRangeOptions depth;
  /// Images read in parallel; 1 to 64, default 2.
  int threads = 2;

  Status validate() const;
};

/// Called with the fraction done, 0 to 1, from the calling thread.
using TrainingProgress = std::function<void(double fraction)>;

/// Samples of one image: `depth` raw values (width × height, `depth_scale_mm` mm per unit),
/// `labels` PartLabel values. `index` is the image's number (seeds its draws).
SampleImage sampleImage(const std::uint16_t* depth, const std::uint8_t* labels,
                                       int width, int height, double depth_scale_mm, int viewpoint,
                                       std::int64_t index, const SampleOptions& options);

/// Samples of a training set written by `hotrack synth training` (a sequence with labels/ and
/// groundtruth.csv's `viewpoint` column): images 0 … min(frames, max_images)−1 (max_images
/// <= 0: all).
Expected<TrainingSamples> loadTrainingSamples(const std::string& dir,
                                                             const SampleOptions& options,
                                                             std::int64_t max_images = 0,
                                                             const TrainingProgress& progress = {});

/// Samples of images first … first+count−1 made by a TrainingImageGenerator (one per thread).
Expected<TrainingSamples> generateTrainingSamples(
    const TrainingSetOptions& set_options, std::int64_t first, std::int64_t count,
    const SampleOptions& options, const TrainingProgress& progress = {});

// ---- Training ----

/// How a forest is trained. validate() names the field out of range.
struct ForestTrainingOptions {
  /// Trees, each trained on its own disjoint random share of the images; 1 to 64, default 3.
  int trees = 3;
  /// Candidate offset pairs per node; 1 to 10000, default 100 (the paper's).
  int candidates = 100;
  /// Thresholds per candidate, drawn from its feature's values on random samples of the node;
  /// 1 to 1000, default 40 (the paper's).
  int thresholds = 40;
  /// Offsets are drawn uniformly in a disc of this radius; mm at the pixel's depth, (0, 1000],
  /// default 120. A hand is ~190 mm long and ~90 mm wide: 120 mm reaches from a fingertip to
  /// the palm's centre or from the palm to the wrist and sleeve (what tells hand from arm and
  /// one finger from the next), and at 300–700 mm it is 40–90 px on the 320×240 camera, mostly
  /// still inside the foreground box (farther probes mostly read background and carry less).
  /// Measured (held-out parts accuracy, front forest): with 225 images 80 mm 51.5 %, 120 mm
  /// 49.9 %, 160 mm 49.4 %; with 2000 images 80 and 120 mm both 66.2 %.
  double max_offset_mm = 120.0;
  /// Share of candidates that are unary (second offset v = 0: f = D(x + u/d) − d); 0 to 1,
  /// default 0.5 (the paper's "uniform mix"; 0.25 and 0.75 measured no better).
  double unary_fraction = 0.5;
  /// Deepest split level (the root is depth 0); 0 (default): by layer, 21 for hand–arm, 19 for
  /// the parts (the paper's); else 1 to 40.
  int max_depth = 0;
  /// A node is split only if its best split gains at least this much; bits, 0 to 10, default
  /// 0.0001 (the paper's "while the information gain is sufficient": only splits that gain next
  /// to nothing are refused).
  double min_gain = 1e-4;
  /// A node with fewer samples is a leaf; 2 to 1e9, default 100. Measured on the front part
  /// forest of 2000 images (held-out parts accuracy, forest size): 20 → 66.2 %, 7.3 MB; 60 →
  /// 67.2 %, 4.3 MB; 150 → 67.2 %, 2.3 MB; 400 → 66.5 %, 1.1 MB: small leaves only fit noise.
  int min_samples = 100;
  /// Weigh the classes inversely to their frequency in the forest's samples, in the gain and
  /// the leaf histograms. Default off: it lowers per-pixel accuracy (held-out parts, 225
  /// images: 47.9 % balanced against 49.9 %).
  bool balance_classes = false;
  /// The forest learns from at most this many of its images (a random choice under the seed);
  /// 0 (default): all, else trees to 16777215. E.g. the all-viewpoint part forest of the ablation
  /// gets as many images as one viewpoint's forest, so that it differs from those only in the
  /// viewpoint mix.
  int max_images = 0;
  /// Part forests take their offsets in the forearm's frame (forest_frame.h), so that they
  /// need not learn every roll of the hand in the image; default on. The hand–arm forest is
  /// always in the image's axes (its output gives the frame).
  bool forearm_frame = true;
  /// Worker threads; 1 to 64, default 2. The forest does not depend on it.
  int threads = 2;
  /// Seed of the image split and of every node's draws; any value, default 1.
  std::uint64_t seed = 1;

  Status validate() const;
  /// max_depth, or the layer's default when it is 0.
  int depthFor(ForestLayer layer) const;
  /// Whether the forest of `layer` is trained in the forearm's frame.
  bool forearmFrameFor(ForestLayer layer) const {
    return forearm_frame && layer == ForestLayer::kParts;
  }
};

/// Trains the forest of `layer` on the images of `viewpoint` (kAnyViewpoint: all images; the
/// hand–arm forest takes all images whatever the viewpoint asked). Errors: invalid options,
/// fewer images with samples than trees. `progress` gets the fraction done; `images_used`
/// (optional) the indices of the images the trees learnt from, ascending.
Expected<Forest> trainForest(const TrainingSamples& samples, ForestLayer layer,
                                            int viewpoint, const ForestTrainingOptions& options,
                                            const TrainingProgress& progress = {},
                                            std::vector<std::uint32_t>* images_used = nullptr);

// ---- Evaluation on samples ----

/// Size of a forest.
struct ForestStats {
  int trees = 0;
  std::int64_t nodes = 0;
  std::int64_t leaves = 0;
  int depth = 0;  ///< the deepest tree's depth
};
ForestStats forestStats(const Forest& forest);

/// Per-pixel accuracy of a forest on samples (the arg-max of its distribution against the
/// sampled class).
struct SampleAccuracy {
  std::int64_t pixels = 0;
  std::int64_t correct = 0;
  std::vector<std::int64_t> confusion;  ///< classes × classes, row = true class, column = output
  double accuracy() const { return pixels > 0 ? double(correct) / double(pixels) : 0.0; }
};

/// Classifies the `forest.layer` samples of the images of `forest.viewpoint` (any: all images),
/// or of `images` only (indices) when given, and compares them with their classes. Same
/// traversal as classifyPixel on the full image.
SampleAccuracy evaluateOnSamples(const Forest& forest,
                                                const TrainingSamples& samples, int threads = 2,
                                                const std::vector<std::uint32_t>* images = nullptr);

}  // namespace hotrack::internal
