// support/inference_random_forest.h — forests grown with random splits on sample pixels, for the
// inference tests and benchmark: no training cost, yet paths as long and as varied as a trained
// forest's (a node splits while it holds enough samples and is above the maximum depth), and
// probes that fall on the hand, the arm and off them as a trained forest's do.
#pragma once

#include <cstdint>
#include <vector>

#include "forest/forest.h"
#include "hotrack/synth.h"

namespace hotrack::internal {

/// One sample pixel of a set of images: image index, pixel, class (of the forest's layer).
struct ForestSample {
  int image = 0;
  int x = 0;
  int y = 0;
  int label = 0;
};

struct RandomForestOptions {
  ForestLayer layer = ForestLayer::kHandArm;
  int trees = 3;
  int max_depth = 20;            ///< edges from the root to the deepest leaf
  int min_samples = 2;           ///< a node with fewer samples is a leaf
  float max_offset_mm = 120.0f;  ///< offsets uniform in ±this per axis (world mm)
  float unary_fraction = 0.3f;   ///< share of splits with v = (0, 0)
  std::uint64_t seed = 1;
};

/// The forest: each tree grown on all samples, splits drawn at random (offsets uniform, the
/// threshold the middle one of three random samples' features, redrawn when a split sends
/// every sample one way), leaves the samples' class frequencies with one added per class.
/// Samples must be foreground pixels (depth > 0); those outside their image, of no image or of
/// a class outside the layer's are left out.
Forest growRandomForest(const std::vector<ForestDepth>& images,
                        const std::vector<ForestSample>& samples,
                        const RandomForestOptions& options);

/// A training image's foreground depth (mm, 0 elsewhere) as the forest sees it: readings within
/// the tracker's default depth cut (150 to 1000 mm) that are not object pixels. `mm` is resized
/// to the image; the view points into it and has the camera's focal lengths.
ForestDepth foregroundDepth(const TrainingImage& image, const CameraIntrinsics& camera,
                            std::vector<float>* mm);

/// The class of a PartLabel in a layer (kHandArm: 0 background, 1 arm, 2 hand; kParts:
/// 0 not hand, 1 … 6 palm … little).
int layerClass(ForestLayer layer, std::uint8_t part_label);

}  // namespace hotrack::internal
