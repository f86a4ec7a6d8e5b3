// The training samples of the forests: the foreground crop and the sampled pixels of each image
// (see forest_training.h), from a training set on disk or from the generator.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "core/option_check.h"
#include "forest/forest_training.h"
#include "forest/training_rng.h"
#include "hotrack/sequence.h"
#include "segmentation/depth_cut.h"

namespace hotrack::internal {

namespace {

// Layer one's class of a foreground label: 0 background, 1 arm, 2 hand (palm … little).
std::uint8_t handArmClass(std::uint8_t label) {
  return label >= static_cast<std::uint8_t>(PartLabel::kPalm) ? 2 : label;
}

// Draws min(k, candidates.size()) of `candidates` uniformly without replacement (a partial
// Fisher–Yates shuffle), appends them in row-major order (the trainer's probes then walk the
// crop in order) to `out` with their classes.
void drawPixels(std::vector<std::int32_t>& candidates, std::size_t k, int width,
                const std::vector<std::uint8_t>& classes, TrainingRng& rng,
                std::vector<SamplePixel>* out) {
  const std::size_t n = candidates.size();
  k = std::min(k, n);
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.below(n - i));
    std::swap(candidates[i], candidates[j]);
  }
  std::sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(k));
  for (std::size_t i = 0; i < k; ++i) {
    const std::int32_t p = candidates[i];
    SamplePixel s;
    s.x = static_cast<std::int16_t>(p % width);
    s.y = static_cast<std::int16_t>(p / width);
    s.cls = classes[std::size_t(p)];
    out->push_back(s);
  }
}

// Runs body(i, worker) for i in 0 … n−1 on `threads` threads (worker 0 is the caller, which
// also reports progress); stops handing out work after a failure and returns the failure of
// the lowest index (so the error does not depend on timing).
Status parallelImages(std::int64_t n, int threads,
                      const std::function<Status(std::int64_t, int)>& body,
                      const TrainingProgress& progress) {
  std::atomic<std::int64_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::int64_t failed_index = n;
  Status failure;
  auto work = [&](int worker) {
    for (;;) {
      const std::int64_t i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      Status s = body(i, worker);
      if (!s.ok()) {
        std::lock_guard<std::mutex> lock(mutex);
        if (i < failed_index) {
          failed_index = i;
          failure = s;
        }
        failed = true;
      }
      const std::int64_t finished = done.fetch_add(1) + 1;
      if (worker == 0 && progress) progress(double(finished) / double(n));
    }
  };
  const int workers = static_cast<int>(std::min<std::int64_t>(std::max(threads, 1), n));
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
  if (failed) return failure;
  if (progress) progress(1.0);
  return Status();
}

}  // namespace

std::int64_t TrainingSamples::bytes() const {
  std::int64_t b = 0;
  for (const SampleImage& im : images) {
    b += static_cast<std::int64_t>(
        im.raw.capacity() * sizeof(std::uint16_t) +
        (im.hand_arm.capacity() + im.parts.capacity()) * sizeof(SamplePixel) + sizeof(SampleImage));
  }
  return b;
}

Status SampleOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(checkIntRange("pixels_per_image", pixels_per_image, 1, 1000000));
  if (!(non_hand_fraction >= 0 && non_hand_fraction <= 1))
    return fieldError("non_hand_fraction", non_hand_fraction, "must be 0 to 1");
  HOTRACK_RETURN_IF_ERROR(depth.validate());
  HOTRACK_RETURN_IF_ERROR(checkIntRange("threads", threads, 1, 64));
  return Status();
}

SampleImage sampleImage(const std::uint16_t* depth, const std::uint8_t* labels, int width,
                        int height, double depth_scale_mm, int viewpoint, std::int64_t index,
                        const SampleOptions& options) {
  SampleImage out;
  out.viewpoint = viewpoint;
  // The segmentation's depth cut, on raw values (SegmentedFrame::compute).
  const internal::RawDepthCut cut = internal::rawDepthCut(options.depth, depth_scale_mm);
  if (cut.empty()) return out;
  auto foreground = [&](std::size_t p) {
    return cut.keeps(depth[p]) && labels[p] < static_cast<std::uint8_t>(PartLabel::kObject);
  };

  int x_min = width, x_max = -1, y_min = height, y_max = -1;
  std::vector<std::int32_t> all, hand, non_hand;  // positions, full image
  std::vector<std::uint8_t> layer_one(std::size_t(width) * height, 0);
  std::vector<std::uint8_t> layer_two(std::size_t(width) * height, 0);
  ForearmCentroids centroids;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * width + x;
      if (!foreground(p)) continue;
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
      y_min = std::min(y_min, y);
      y_max = y;
      const auto pos = static_cast<std::int32_t>(p);
      all.push_back(pos);
      layer_one[p] = handArmClass(labels[p]);
      if (layer_one[p] == 1) centroids.addArm(x, y, 1.0);
      if (layer_one[p] == 2) centroids.addHand(x, y, 1.0);
      if (layer_one[p] == 2) {
        hand.push_back(pos);
        layer_two[p] = static_cast<std::uint8_t>(labels[p] - 1);  // palm 2 → 1 … little 7 → 6
      } else {
        non_hand.push_back(pos);
      }
    }
  }
  if (x_max < 0) return out;
  if (const auto frame = centroids.frame()) out.forearm = *frame, out.has_forearm = true;

  out.x0 = x_min;
  out.y0 = y_min;
  out.width = x_max - x_min + 1;
  out.height = y_max - y_min + 1;
  out.raw.assign(std::size_t(out.width) * out.height, 0);
  for (int y = y_min; y <= y_max; ++y) {
    for (int x = x_min; x <= x_max; ++x) {
      const std::size_t p = std::size_t(y) * width + x;
      if (foreground(p))
        out.raw[std::size_t(y - y_min) * out.width + std::size_t(x - x_min)] = depth[p];
    }
  }

  TrainingRng rng(streamSeed(options.seed, static_cast<std::uint64_t>(index)));
  const auto k = static_cast<std::size_t>(options.pixels_per_image);
  out.hand_arm.reserve(std::min(k, all.size()));
  drawPixels(all, k, width, layer_one, rng, &out.hand_arm);
  const auto k_non = static_cast<std::size_t>(std::lround(options.non_hand_fraction * double(k)));
  const std::size_t k_hand = k - k_non;
  out.parts.reserve(std::min(k_hand, hand.size()) + std::min(k_non, non_hand.size()));
  drawPixels(hand, k_hand, width, layer_two, rng, &out.parts);
  drawPixels(non_hand, k_non, width, layer_two, rng, &out.parts);
  // Row-major order over both draws (locality of the probes).
  std::sort(out.parts.begin(), out.parts.end(), [](const SamplePixel& a, const SamplePixel& b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
  });
  out.hand_arm.shrink_to_fit();
  out.parts.shrink_to_fit();
  return out;
}

Expected<TrainingSamples> loadTrainingSamples(const std::string& dir, const SampleOptions& options,
                                              std::int64_t max_images,
                                              const TrainingProgress& progress) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  auto opened = ImageSequenceSource::open(dir);
  if (!opened) return opened.status();
  const ImageSequenceSource& source = **opened;
  if (!source.hasLabels())
    return notFound(dir +
                    ": the training set has no labels/ (write it with hotrack synth training)");
  Expected<PointTable> table = source.readGroundTruth();
  if (!table) return table.status();
  const auto column =
      std::find(table->extra_columns.begin(), table->extra_columns.end(), std::string("viewpoint"));
  if (column == table->extra_columns.end())
    return parseError(dir + "/groundtruth.csv: no viewpoint column (not a training set?)");
  const auto vp_col = static_cast<std::size_t>(column - table->extra_columns.begin());

  std::int64_t n = source.frameCount();
  if (max_images > 0) n = std::min(n, max_images);
  const CameraIntrinsics& camera = source.info().camera;
  if (camera.width > 32767 || camera.height > 32767)
    return invalidArgument(dir + ": images of " + std::to_string(camera.width) + " × " +
                           std::to_string(camera.height) + " px: at most 32767 per side");
  if (n == 0) return invalidArgument(dir + ": the training set has no images");

  TrainingSamples samples;
  samples.fx = static_cast<float>(camera.fx);
  samples.fy = static_cast<float>(camera.fy);
  samples.depth_scale_mm = static_cast<float>(source.info().depth_scale_mm);
  samples.image_width = camera.width;
  samples.image_height = camera.height;
  samples.images.resize(static_cast<std::size_t>(n));

  // The viewpoints first (cheap), so that a missing or odd value fails before any image is read.
  std::vector<int> viewpoints(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const AnnotatedPoints* row = table->find(i);
    if (row == nullptr || vp_col >= row->extra.size() || !row->extra[vp_col])
      return parseError(dir + "/groundtruth.csv: frame " + std::to_string(i) + " has no viewpoint");
    const double v = *row->extra[vp_col];
    if (!(v == 0 || v == 1 || v == 2 || v == 3))
      return parseError(dir + "/groundtruth.csv: frame " + std::to_string(i) + " has viewpoint " +
                        numberText(v) + ", expected 0 to 3");
    viewpoints[std::size_t(i)] = static_cast<int>(v);
  }

  const double scale = source.info().depth_scale_mm;
  Status status = parallelImages(
      n, options.threads,
      [&](std::int64_t i, int) -> Status {
        RgbdFrame frame;
        std::vector<std::uint8_t> labels;
        HOTRACK_RETURN_IF_ERROR(source.read(i, &frame));
        HOTRACK_RETURN_IF_ERROR(source.readLabels(i, &labels));
        samples.images[std::size_t(i)] =
            sampleImage(frame.depthData(), labels.data(), frame.width(), frame.height(), scale,
                        viewpoints[std::size_t(i)], i, options);
        return Status();
      },
      progress);
  if (!status.ok()) return status;
  return samples;
}

Expected<TrainingSamples> generateTrainingSamples(const TrainingSetOptions& set_options,
                                                  std::int64_t first, std::int64_t count,
                                                  const SampleOptions& options,
                                                  const TrainingProgress& progress) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (first < 0) return invalidArgument("first = " + std::to_string(first) + ": must be >= 0");
  if (count < 1) return invalidArgument("count = " + std::to_string(count) + ": must be >= 1");
  if (set_options.camera.width > 32767 || set_options.camera.height > 32767)
    return invalidArgument("camera: at most 32767 px per side");
  TrainingSetOptions quiet = set_options;
  quiet.progress = nullptr;
  // One generator per thread (a generator is not shared between threads).
  const int threads = static_cast<int>(std::min<std::int64_t>(options.threads, count));
  std::vector<std::unique_ptr<TrainingImageGenerator>> generators;
  for (int t = 0; t < threads; ++t) {
    auto g = TrainingImageGenerator::create(quiet);
    if (!g) return g.status();
    generators.push_back(std::make_unique<TrainingImageGenerator>(std::move(*g)));
  }
  TrainingSamples samples;
  samples.fx = static_cast<float>(quiet.camera.fx);
  samples.fy = static_cast<float>(quiet.camera.fy);
  samples.image_width = quiet.camera.width;
  samples.image_height = quiet.camera.height;
  samples.images.resize(static_cast<std::size_t>(count));
  float scale_seen = 0;
  Status status = parallelImages(
      count, threads,
      [&](std::int64_t i, int worker) -> Status {
        TrainingImageGenerator& generator = *generators[std::size_t(worker)];
        TrainingImage image;
        HOTRACK_RETURN_IF_ERROR(generator.generate(first + i, &image));
        samples.images[std::size_t(i)] = sampleImage(
            image.frame.depthData(), image.labels.data(), image.frame.width(), image.frame.height(),
            image.frame.depth_scale_mm, static_cast<int>(image.viewpoint), first + i, options);
        if (i == 0) scale_seen = static_cast<float>(image.frame.depth_scale_mm);
        return Status();
      },
      progress);
  if (!status.ok()) return status;
  samples.depth_scale_mm = scale_seen;
  return samples;
}

}  // namespace hotrack::internal
