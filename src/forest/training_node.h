// training_node.h — the data of one tree in training (training_tree.cc): its samples, its
// images' crops in one block, the open nodes and their splits; and the feature as the trainer
// evaluates it (bit for bit splitFeature on the full image).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "forest/forest.h"
#include "forest/forest_training.h"
#include "forest/training_tree.h"

namespace hotrack::internal {

// One training pixel of a tree: 24 bytes.
struct Sample {
  std::uint32_t image_cls;  // the tree's image index | class << 24
  std::int16_t x, y;        // full-image pixel
  ProbeScales k;            // px per mm, the image's frame folded in (as splitFeature has them)

  std::uint32_t image() const { return image_cls & kImageMask; }
  int cls() const { return static_cast<int>(image_cls >> kImageBits); }
};

struct Offsets {
  float ux = 0, uy = 0, vx = 0, vy = 0;
};

using Counts = std::array<std::int64_t, kMaxClasses>;

// A node waiting to be split or made a leaf: its samples are samples[begin, end).
struct OpenNode {
  int node = 0;
  int depth = 0;
  std::size_t begin = 0, end = 0;
  Counts counts{};
};

struct Split {
  double gain = -1;
  int candidate = -1;  // -1: none found
  Offsets offsets;
  float threshold = 0;
};

// The crops of one tree's images in one block of memory, on huge pages where the system gives
// them: deep nodes probe a different image with every sample, and with 4 KB pages nearly every
// probe would also miss the TLB.
class CropArena {
 public:
  explicit CropArena(std::size_t values);
  ~CropArena();
  CropArena(const CropArena&) = delete;
  CropArena& operator=(const CropArena&) = delete;
  std::uint16_t* data() { return data_; }
  const std::uint16_t* data() const { return data_; }

 private:
  std::size_t size_;
  std::size_t bytes_ = 0;
  std::uint16_t* data_ = nullptr;
  std::vector<std::uint16_t> fallback_;
};

// Where one image's crop is in the arena.
struct Crop {
  std::size_t offset = 0;  // first value in the arena
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

// A tree's samples (ordered by image, then as drawn) and what their features read.
class TreeSamples {
 public:
  // forearm_frame: each sample's probes turn by its image's forearm frame (else image axes).
  TreeSamples(const TrainingSamples& set, ForestLayer layer,
              const std::vector<std::uint32_t>& images, bool forearm_frame);

  std::vector<Sample>& samples() { return samples_; }
  const std::vector<Sample>& samples() const { return samples_; }

  // splitFeature's value at the sample (the crop reads like the full image).
  float feature(const Sample& s, const Offsets& o) const {
    const Crop& crop = crops_[s.image()];
    const float a = read(crop, probeX(s.x, s.k, o.ux, o.uy), probeY(s.y, s.k, o.ux, o.uy));
    const float b = read(crop, probeX(s.x, s.k, o.vx, o.vy), probeY(s.y, s.k, o.vx, o.vy));
    return a - b;
  }

 private:
  // TrainingSamples::read on the arena, without branches: whether a probe leaves the crop or
  // the foreground depends on the data, and mispredicted branches would cost more than the
  // reads themselves.
  float read(const Crop& crop, int x, int y) const {
    const unsigned cx = static_cast<unsigned>(x - crop.x0);
    const unsigned cy = static_cast<unsigned>(y - crop.y0);
    const bool inside =
        (cx < static_cast<unsigned>(crop.width)) & (cy < static_cast<unsigned>(crop.height));
    const std::size_t at =
        inside ? crop.offset + std::size_t(cy) * std::size_t(crop.width) + cx : 0;
    const std::uint16_t r = inside ? arena_.data()[at] : std::uint16_t(0);
    const float mm = static_cast<float>(r) * scale_;
    return r != 0 ? mm : kBackgroundMm;
  }

  float scale_;
  CropArena arena_;
  std::vector<Crop> crops_;
  std::vector<Sample> samples_;
};

}  // namespace hotrack::internal
