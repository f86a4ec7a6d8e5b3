// `hotrack train-forest <training-set-dir> --out DIR`: trains the forests of §3 on a training
// set written by `hotrack synth training` and writes them in the shipped layout:
//   hand_arm.htf                       layer one (hand, arm, background), all viewpoints
//   parts_front.htf … parts_little.htf layer two, one per viewpoint
//   parts_any.htf                      layer two on all viewpoints (the "without viewpoint
//                                      selection" ablation)
// Prints per forest its size, the training time and its accuracy on its own training pixels.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "forest/forest_io.h"
#include "forest/forest_training.h"

namespace hotrack_cli {

namespace {

namespace hi = hotrack::internal;

struct TrainForestOptions {
  std::string training_set;
  std::string out;
  std::uint64_t seed = 1;
  int trees = 3;
  int threads = 2;
  int pixels = 2000;
  int offsets = 100;
  int thresholds = 40;
  std::int64_t max_images = 0;
  std::string layers = "hand-arm,parts";
  double max_offset_mm = hi::ForestTrainingOptions().max_offset_mm;
  int min_samples = hi::ForestTrainingOptions().min_samples;
  double min_gain = hi::ForestTrainingOptions().min_gain;
  double unary_fraction = hi::ForestTrainingOptions().unary_fraction;
  bool balance = hi::ForestTrainingOptions().balance_classes;
  bool image_axes = !hi::ForestTrainingOptions().forearm_frame;
  int max_depth = 0;
  int any_images = 0;
};

int fail(const hotrack::Status& status) {
  std::cerr << "hotrack train-forest: " << status.toString() << "\n";
  return 1;
}

struct Job {
  hi::ForestLayer layer;
  int viewpoint;
  const char* file;
};

// What the forests' provenance records: the training set (its training.yaml's count and seed
// when it has one) and this command's options.
std::string describeTraining(const TrainForestOptions& o, std::int64_t images) {
  std::ostringstream text;
  text << "hotrack train-forest " << std::filesystem::path(o.training_set).filename().string()
       << " --seed " << o.seed << " --trees " << o.trees << " --pixels " << o.pixels
       << " --offsets " << o.offsets << " --thresholds " << o.thresholds << " --max-images "
       << o.max_images << " --max-offset-mm " << o.max_offset_mm << " --min-samples "
       << o.min_samples << " --min-gain " << o.min_gain << " --unary " << o.unary_fraction
       << " --any-images " << o.any_images << (o.balance ? " --balance" : "")
       << (o.image_axes ? " --image-axes" : "") << " (" << images
       << " images)";
  std::ifstream yaml(o.training_set + "/training.yaml");
  std::string line, count, seed;
  while (std::getline(yaml, line)) {
    auto value = [&line](std::size_t from) {
      std::string v = line.substr(from);
      v.erase(std::remove_if(v.begin(), v.end(), [](char c) { return c == '"' || c == ' '; }),
              v.end());
      return v;
    };
    if (line.rfind("count:", 0) == 0) count = value(6);
    if (line.rfind("seed:", 0) == 0) seed = value(5);
  }
  if (!count.empty() || !seed.empty())
    text << "; the set's training.yaml: count " << count << ", seed " << seed;
  return text.str();
}

int run(const TrainForestOptions& o) {
  bool hand_arm = false, parts = false;
  {
    std::stringstream list(o.layers);
    std::string item;
    while (std::getline(list, item, ',')) {
      if (item == "hand-arm") {
        hand_arm = true;
      } else if (item == "parts") {
        parts = true;
      } else {
        return fail(hotrack::invalidArgument("--layers: unknown layer \"" + item +
                                             "\" (give hand-arm, parts or both)"));
      }
    }
  }
  if (!hand_arm && !parts) return fail(hotrack::invalidArgument("--layers: no layer given"));

  hi::SampleOptions sample_options;
  sample_options.pixels_per_image = o.pixels;
  sample_options.seed = o.seed;
  sample_options.threads = o.threads;
  hi::ForestTrainingOptions training;
  training.trees = o.trees;
  training.candidates = o.offsets;
  training.thresholds = o.thresholds;
  training.threads = o.threads;
  training.seed = o.seed;
  training.max_offset_mm = o.max_offset_mm;
  training.min_samples = o.min_samples;
  training.min_gain = o.min_gain;
  training.unary_fraction = o.unary_fraction;
  training.balance_classes = o.balance;
  training.forearm_frame = !o.image_axes;
  training.max_depth = o.max_depth;
  hotrack::Status valid = sample_options.validate();
  if (!valid.ok()) return fail(valid);
  valid = training.validate();
  if (!valid.ok()) return fail(valid);
  std::error_code error;
  std::filesystem::create_directories(o.out, error);
  if (error)
    return fail(hotrack::ioError(o.out + ": cannot create the directory: " + error.message()));

  std::vector<Job> jobs;
  if (hand_arm) jobs.push_back({hi::ForestLayer::kHandArm, hi::kAnyViewpoint, "hand_arm.htf"});
  if (parts) {
    jobs.push_back({hi::ForestLayer::kParts, 0, "parts_front.htf"});
    jobs.push_back({hi::ForestLayer::kParts, 1, "parts_back.htf"});
    jobs.push_back({hi::ForestLayer::kParts, 2, "parts_thumb.htf"});
    jobs.push_back({hi::ForestLayer::kParts, 3, "parts_little.htf"});
    jobs.push_back({hi::ForestLayer::kParts, hi::kAnyViewpoint, "parts_any.htf"});
  }

  // One bar: reading the images counts as much as one forest (per mille units).
  constexpr std::int64_t kUnits = 1000;
  Progress progress("hotrack train-forest", kUnits * std::int64_t(jobs.size() + 1));
  const auto start = std::chrono::steady_clock::now();
  hotrack::Expected<hi::TrainingSamples> samples = hi::loadTrainingSamples(
      o.training_set, sample_options, o.max_images,
      [&](double f) { progress.update("reading", std::int64_t(f * kUnits), kUnits); });
  if (!samples) {
    progress.finish();
    return fail(samples.status());
  }
  progress.finishStage(kUnits);
  const double read_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto images = static_cast<std::int64_t>(samples->images.size());
  const std::string provenance = describeTraining(o, images);
  // parts_any learns from as many images as the mean viewpoint forest (unless told otherwise),
  // so that the ablation changes the viewpoint mix only, not the amount of data or the size.
  int any_images = o.any_images;
  if (any_images == 0) {
    std::int64_t with_parts = 0;
    for (const hi::SampleImage& image : samples->images) with_parts += image.parts.empty() ? 0 : 1;
    any_images = static_cast<int>(std::max<std::int64_t>(o.trees, (with_parts + 3) / 4));
  }
  if (any_images < 0) any_images = 0;  // all

  std::vector<std::string> report;
  for (const Job& job : jobs) {
    const auto t0 = std::chrono::steady_clock::now();
    hi::ForestTrainingOptions these = training;
    if (job.layer == hi::ForestLayer::kParts && job.viewpoint == hi::kAnyViewpoint)
      these.max_images = any_images;
    std::vector<std::uint32_t> used;
    hotrack::Expected<hi::Forest> forest = hi::trainForest(
        *samples, job.layer, job.viewpoint, these,
        [&](double f) { progress.update(job.file, std::int64_t(f * kUnits), kUnits); }, &used);
    if (!forest) {
      progress.finish();
      return fail(forest.status().withContext(job.file));
    }
    progress.finishStage(kUnits);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    forest->provenance.training_set = provenance;
    const std::string path = (std::filesystem::path(o.out) / job.file).string();
    hotrack::Status saved = hi::saveForest(*forest, path);
    if (!saved.ok()) {
      progress.finish();
      return fail(saved);
    }
    const hi::ForestStats stats = hi::forestStats(*forest);
    const hi::SampleAccuracy accuracy = hi::evaluateOnSamples(*forest, *samples, o.threads, &used);
    const auto bytes = std::filesystem::file_size(path, error);
    char line[512];
    std::snprintf(line, sizeof line,
                  "%-17s %d trees  %8lld nodes  %8lld leaves  depth %2d  %7.1f s  "
                  "training accuracy %5.1f %% (%lld px)  %6.2f MB",
                  job.file, stats.trees, static_cast<long long>(stats.nodes),
                  static_cast<long long>(stats.leaves), stats.depth, seconds,
                  100.0 * accuracy.accuracy(), static_cast<long long>(accuracy.pixels),
                  error ? 0.0 : double(bytes) / 1e6);
    report.emplace_back(line);
  }
  progress.finish();
  std::printf("read %lld images (%.1f MB of samples) in %.1f s\n", static_cast<long long>(images),
              double(samples->bytes()) / 1e6, read_seconds);
  for (const std::string& line : report) std::printf("%s\n", line.c_str());
  std::printf("wrote %zu forest(s) to %s\n", jobs.size(), o.out.c_str());
  return 0;
}

}  // namespace

Command addTrainForestCommand(CLI::App& app) {
  auto options = std::make_shared<TrainForestOptions>();
  CLI::App* sub = app.add_subcommand(
      "train-forest",
      "Train the hand-arm and hand-part forests on a training set (hotrack synth training) and "
      "write them to DIR as hand_arm.htf, parts_{front,back,thumb,little,any}.htf");
  sub->add_option("training-set", options->training_set, "Training set directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", options->out, "Output directory (created)")->required();
  sub->add_option("--seed", options->seed, "Seed of the pixel draws and the trees (default 1)");
  sub->add_option("--trees", options->trees, "Trees per forest, 1 to 64 (default 3)")
      ->check(CLI::Range(1, 64));
  sub->add_option("--threads", options->threads, "Worker threads, 1 to 64 (default 2)")
      ->check(CLI::Range(1, 64));
  sub->add_option("--pixels", options->pixels, "Pixels per image and layer (default 2000)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--offsets", options->offsets, "Candidate offset pairs per node (default 100)")
      ->check(CLI::Range(1, 10000));
  sub->add_option("--thresholds", options->thresholds, "Thresholds per candidate (default 40)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--max-images", options->max_images,
                  "Use the first N images only; 0 (default): all");
  sub->add_option("--layers", options->layers,
                  "Comma-separated: hand-arm, parts (default hand-arm,parts)");
  sub->add_option("--max-offset-mm", options->max_offset_mm,
                  "Radius of the offset disc, mm (default 120)");
  sub->add_option("--min-samples", options->min_samples,
                  "Nodes with fewer samples are leaves (default 100)");
  sub->add_option("--min-gain", options->min_gain, "Least information gain to split, bits");
  sub->add_option("--unary", options->unary_fraction,
                  "Share of unary candidates, 0 to 1 (default 0.5)");
  sub->add_option("--max-depth", options->max_depth,
                  "Deepest split level; 0 (default): 21 hand-arm, 19 parts");
  sub->add_option("--any-images", options->any_images,
                  "Images for parts_any.htf: 0 (default) as many as the mean viewpoint forest, "
                  "-1 all");
  sub->add_flag("--balance", options->balance, "Weigh classes inversely to their frequency");
  sub->add_flag("--image-axes", options->image_axes,
                "Part forests in the image's axes, not the forearm's frame (the ablation)");
  return [options] { return run(*options); };
}

}  // namespace hotrack_cli
