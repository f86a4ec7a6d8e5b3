// Tracker::track() per frame on generated sequences (synth.h), with the time of each stage and
// the accuracy beside it, so gradient descent and L-BFGS compare on accuracy per millisecond.
// Goal (the issue): median at most 6 ms per frame with two threads (the paper: 25–30 Hz with a
// GPU).
//
// Data. The first kFrames frames of Rotate and Grasp1 (box, colour, sensor noise) are written
// once into a temporary directory with writeBenchmarkSequence (the oracle classifier reads its
// labels/ from there) and read back into memory; the directory is removed at exit.
//
// BM_Track/<sequence>/<threads 1|2>/<optimizer gd|lbfgs>: one track() per iteration, cycling
// through the frames, started with setPose at the ground truth of frame 0 (the extra columns
// hand_* / object_*) and set there again, outside the timing, whenever the cycle wraps: no
// initialisation in the steady state. Wall time (the two proposals run on two threads); the CPU
// column is the whole process's, both threads. Counters:
//   segment_ms … total_ms   median over the timed iterations of TrackResult::ms
//   data_gaussians          median N_d = N_dh + N_do, the data mixtures' size (§5)
//   caller_cpu_ms           median CPU time of the calling thread in track(): with two threads
//                           the label proposal's share moves to the worker
//   roi_kpixels             median size of the segmentation's region of interest, 1000 pixels
//                           (the quadtree of the mixtures scans it)
//   evaluations             median energy evaluations of both proposals together
//   untracked               share of the timed frames whose status was not kTracked
//   fingertip_mm, object_mm mean fingertip and object-corner error (evaluateFrame against
//                           groundtruth.csv, visible points only, best box symmetry) over one
//                           untimed pass through all the frames from the truth of frame 0, made
//                           once per configuration: the accuracy does not depend on how many
//                           iterations the timing ran.
// BM_Track/Rotate@640/2/lbfgs[/full], BM_Track/Rotate[@640]+clutter/2/lbfgs: the same Rotate
// motion drawn at 640×480 (tracked at the working resolution, the default, and in full with
// working_width 0), and with a person behind the hand and things on the table (issue 20).
// BM_TrackInit/<sequence>: a frame with automatic initialisation (reset() before each frame,
// outside the timing), two threads, L-BFGS; counters initialise_ms, total_ms (medians)
// and the errors of the initialised frames (those the timing ran over).
//
// After the run the binary prints `track-median-ms: X`, X = total_ms of BM_Track/Rotate/2/lbfgs
// (the tracker's defaults), and `track-640-ratio: R`, the 640×480 median over the 320×240 one of
// the same run (goal ≤ 1.3), `track-640-full-ratio` the same in full, `track-640-clutter-ms`
// (goal ≤ 10 ms), and `track-init-ms: I`, the slowest BM_TrackInit median (goal ≤ 40 ms).
#include <benchmark/benchmark.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "hotrack/eval.h"
#include "hotrack/object_model.h"
#include "hotrack/part_classifier.h"
#include "hotrack/sequence.h"
#include "hotrack/synth.h"
#include "hotrack/tracker.h"

namespace {

using namespace hotrack;

constexpr int kFrames = 60;
constexpr BenchmarkSequence kSequences[] = {BenchmarkSequence::kRotate, BenchmarkSequence::kGrasp1};
constexpr const char* kGoalName = "BM_Track/Rotate/2/lbfgs";
constexpr double kInitGoalMs = 40.0;  // issue 19: one initialisation at 320×240, two cores

// ---- The frames, generated once ----

// The temporary directory of the written sequences, removed at exit.
struct TempRoot {
  std::string path;
  TempRoot() {
    std::error_code ec;
    std::string pattern = (std::filesystem::temp_directory_path(ec) / "hotrack_track_bench_XXXXXX");
    if (ec) pattern = "/tmp/hotrack_track_bench_XXXXXX";
    if (mkdtemp(pattern.data()) != nullptr) path = pattern;
  }
  ~TempRoot() {
    std::error_code ec;
    if (!path.empty()) std::filesystem::remove_all(path, ec);
  }
};

TempRoot& tempRoot() {
  static TempRoot root;
  return root;
}

// How a sequence is drawn: the paper's 320×240, or 640×480 (a Kinect v1 / RealSense-sized
// sensor), with or without a person behind the hand and things on the table.
struct Scene {
  BenchmarkSequence kind = BenchmarkSequence::kRotate;
  bool vga = false;
  bool clutter = false;
  bool operator<(const Scene& o) const {
    return std::tie(kind, vga, clutter) < std::tie(o.kind, o.vga, o.clutter);
  }
  std::string name() const {
    return std::string(benchmarkSequenceName(kind)) + (vga ? "@640" : "") + (clutter ? "+clutter" : "");
  }
};

struct SequenceData {
  Status status;  // not ok: the benchmarks of this sequence skip with its message
  std::string name;
  std::string dir;
  SequenceInfo info;
  std::vector<RgbdFrame> frames;
  std::vector<AnnotatedPoints> truth;  // groundtruth.csv, one row per frame
  ScenePose start;                     // the truth pose of frame 0
};

// The pose of a ground-truth row from its extra columns (synth.h).
Status poseOfRow(const AnnotatedPoints& row, ScenePose* pose) {
  if (row.extra.size() != benchmarkExtraColumns().size())
    return invalidArgument("groundtruth.csv has no hand_* / object_* pose columns");
  for (const auto& v : row.extra)
    if (!v) return invalidArgument("frame " + std::to_string(row.frame) + ": empty pose cell");
  std::array<double, kHandNumDofs> hand{};
  for (int i = 0; i < kHandNumDofs; ++i) hand[std::size_t(i)] = *row.extra[std::size_t(i)];
  pose->hand = HandPose::fromVector(hand);
  const Eigen::Quaterniond q(*row.extra[26], *row.extra[27], *row.extra[28], *row.extra[29]);
  pose->object =
      RigidPose::fromQuaternion(q, Eigen::Vector3d(*row.extra[30], *row.extra[31], *row.extra[32]));
  return Status();
}

Status loadSequence(const Scene& scene, SequenceData* data) {
  data->name = scene.name();
  if (tempRoot().path.empty()) return ioError("cannot create a temporary directory");
  data->dir = tempRoot().path + "/" + data->name;
  BenchmarkOptions options;
  options.frames = kFrames;
  if (scene.vga) options.camera = defaultSynthCamera().scaled(2.0);
  options.distractor_person = options.distractor_table = scene.clutter;
  HOTRACK_RETURN_IF_ERROR(writeBenchmarkSequence(scene.kind, data->dir, options));
  auto source = ImageSequenceSource::open(data->dir);
  if (!source) return source.status();
  data->info = (*source)->info();
  data->frames.resize(std::size_t((*source)->frameCount()));
  for (std::size_t i = 0; i < data->frames.size(); ++i)
    HOTRACK_RETURN_IF_ERROR((*source)->read(std::int64_t(i), &data->frames[i]));
  auto truth = (*source)->readGroundTruth();
  if (!truth) return truth.status();
  if (truth->rows.size() != data->frames.size())
    return Status(StatusCode::kInternal, data->dir + ": groundtruth.csv has " +
                                             std::to_string(truth->rows.size()) + " rows for " +
                                             std::to_string(data->frames.size()) + " frames");
  data->truth = std::move(truth->rows);
  return poseOfRow(data->truth.front(), &data->start);
}

const SequenceData& sequence(const Scene& scene) {
  static std::map<Scene, SequenceData> cache;
  auto it = cache.find(scene);
  if (it == cache.end()) {
    SequenceData data;
    data.status = loadSequence(scene, &data);
    if (!data.status.ok())
      std::fprintf(stderr, "track_bench: %s\n", data.status.toString().c_str());
    it = cache.emplace(scene, std::move(data)).first;
  }
  return it->second;
}

// ---- The tracker and its accuracy ----

struct Config {
  BenchmarkSequence kind = BenchmarkSequence::kRotate;
  bool two_threads = true;
  OptimizerKind optimizer = OptimizerKind::kLbfgs;  // the tracker's default
  bool oracle = false;  // the sequence's labels instead of the shipped forests
  bool object_turns = true;  // TrackerOptions::object_turns
  bool vga = false;          // 640×480
  bool clutter = false;      // a person behind, things on the table
  int working_width = -1;    // TrackerOptions::working_width; < 0 the default
};

// A tracker as `hotrack track` builds one for the sequence: its options, the box model and the
// shipped forests (or the oracle part labels).
Expected<std::unique_ptr<Tracker>> makeTracker(const SequenceData& data, const Config& config) {
  TrackerOptions options = TrackerOptions::forSequence(data.info);
  options.two_threads = config.two_threads;
  options.optimizer.kind = config.optimizer;
  if (config.oracle) options.part_classifier = PartClassifierChoice::kNone;
  options.object_turns = config.object_turns;
  if (config.working_width >= 0) options.working_width = config.working_width;
  auto tracker = Tracker::create(options);
  if (!tracker) return tracker.status();
  auto object = ObjectModel::fromShape(data.info.object);
  if (!object) return object.status().withContext("object model");
  (*tracker)->setObjectModel(*object);
  if (config.oracle) {
    auto oracle = OracleLabelClassifier::fromSequence(data.dir);
    if (!oracle) return oracle.status();
    (*tracker)->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(*oracle)));
  }
  return tracker;
}

AnnotatedPoints estimateRow(const TrackResult& result, std::int64_t frame) {
  AnnotatedPoints row;
  row.frame = frame;
  for (int f = 0; f < kNumFingertips; ++f) row.fingertips[f] = result.fingertips[std::size_t(f)];
  if (result.has_object) row.corners = result.corners;
  return row;
}

// Mean errors of estimate rows against the truth rows of the same frames, mm.
struct Accuracy {
  Status status;
  double fingertip_mm = 0;
  double object_mm = 0;
};

Accuracy score(const std::vector<AnnotatedPoints>& estimates, const SequenceData& data) {
  Accuracy a;
  double tips = 0, corners = 0;
  int tip_n = 0, corner_n = 0;
  for (const AnnotatedPoints& e : estimates) {
    auto error = evaluateFrame(e, data.truth[std::size_t(e.frame)], data.info.object);
    if (!error) {
      a.status = error.status();
      return a;
    }
    if (error->fingertips_mm) tips += *error->fingertips_mm, ++tip_n;
    if (error->corners_mm) corners += *error->corners_mm, ++corner_n;
  }
  a.fingertip_mm = tip_n > 0 ? tips / tip_n : 0;
  a.object_mm = corner_n > 0 ? corners / corner_n : 0;
  return a;
}

// One untimed pass through every frame from the truth of frame 0, once per configuration.
const Accuracy& passAccuracy(const std::string& key, const SequenceData& data, Tracker* tracker) {
  static std::map<std::string, Accuracy> cache;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Accuracy a;
  std::vector<AnnotatedPoints> estimates;
  TrackResult result;
  a.status = tracker->setPose(data.start);
  for (std::size_t i = 0; a.status.ok() && i < data.frames.size(); ++i) {
    a.status = tracker->track(data.frames[i].view(), &result);
    estimates.push_back(estimateRow(result, std::int64_t(i)));
  }
  if (a.status.ok()) a = score(estimates, data);
  return cache.emplace(key, a).first->second;
}

// The calling thread's CPU time, ms.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void setStageCounters(benchmark::State& state, const std::vector<StageTimes>& times) {
  const std::pair<const char*, double StageTimes::*> stages[] = {
      {"segment_ms", &StageTimes::segment},   {"classify_ms", &StageTimes::classify},
      {"mixture_ms", &StageTimes::mixture},   {"visibility_ms", &StageTimes::visibility},
      {"optimise_ms", &StageTimes::optimize}, {"total_ms", &StageTimes::total}};
  for (const auto& [name, member] : stages) {
    std::vector<double> v;
    v.reserve(times.size());
    for (const StageTimes& t : times) v.push_back(t.*member);
    state.counters[name] = median(std::move(v));
  }
}

Scene sceneOf(const Config& c) { return Scene{c.kind, c.vga, c.clutter}; }

std::string configKey(const Config& c) {
  return sceneOf(c).name() + "/" + (c.two_threads ? "2" : "1") + "/" +
         (c.optimizer == OptimizerKind::kLbfgs ? "lbfgs" : "gd") + (c.oracle ? "/oracle" : "") +
         (c.object_turns ? "" : "/no_turns") + (c.working_width == 0 ? "/full" : "");
}

void BM_Track(benchmark::State& state, Config config) {
  const SequenceData& data = sequence(sceneOf(config));
  if (!data.status.ok()) return state.SkipWithError(data.status.toString().c_str());
  auto tracker = makeTracker(data, config);
  if (!tracker) return state.SkipWithError(tracker.status().toString().c_str());
  const Accuracy& accuracy = passAccuracy(configKey(config), data, tracker->get());
  if (!accuracy.status.ok()) return state.SkipWithError(accuracy.status.toString().c_str());

  std::vector<StageTimes> times;
  times.reserve(std::size_t(std::min<benchmark::IterationCount>(state.max_iterations, 1 << 20)));
  TrackResult result;
  std::vector<double> data_gaussians, evaluations, caller_cpu, roi_kpixels;
  roi_kpixels.reserve(times.capacity());
  caller_cpu.reserve(times.capacity());
  data_gaussians.reserve(times.capacity());
  evaluations.reserve(times.capacity());
  int untracked = 0;
  Status status = (*tracker)->setPose(data.start);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == data.frames.size()) {
      state.PauseTiming();
      status = (*tracker)->setPose(data.start);
      i = 0;
      state.ResumeTiming();
    }
    const double cpu_start = threadCpuMs();
    if (status.ok()) status = (*tracker)->track(data.frames[i].view(), &result);
    caller_cpu.push_back(threadCpuMs() - cpu_start);
    if (!status.ok()) break;
    times.push_back(result.ms);
    data_gaussians.push_back(result.hand_data_gaussians + result.object_data_gaussians);
    evaluations.push_back(result.proposals[0].evaluations + result.proposals[1].evaluations);
    const PixelRect& roi = (*tracker)->lastInput().segmented().roi();
    roi_kpixels.push_back(1e-3 * double(roi.width) * double(roi.height));
    if (result.status != TrackStatus::kTracked) ++untracked;
    ++i;
  }
  if (!status.ok()) return state.SkipWithError(status.toString().c_str());
  setStageCounters(state, times);
  state.counters["data_gaussians"] = median(std::move(data_gaussians));
  state.counters["caller_cpu_ms"] = median(std::move(caller_cpu));
  state.counters["roi_kpixels"] = median(std::move(roi_kpixels));
  state.counters["evaluations"] = median(std::move(evaluations));
  state.counters["untracked"] = times.empty() ? 0.0 : double(untracked) / double(times.size());
  state.counters["fingertip_mm"] = accuracy.fingertip_mm;
  state.counters["object_mm"] = accuracy.object_mm;
  state.SetItemsProcessed(state.iterations());
}

void BM_TrackInit(benchmark::State& state, BenchmarkSequence kind) {
  const SequenceData& data = sequence(Scene{kind});
  if (!data.status.ok()) return state.SkipWithError(data.status.toString().c_str());
  auto tracker = makeTracker(data, Config{kind, true, OptimizerKind::kLbfgs});
  if (!tracker) return state.SkipWithError(tracker.status().toString().c_str());

  std::vector<double> init_ms, total_ms;
  std::vector<AnnotatedPoints> estimates;
  TrackResult result;
  Status status;
  int initialised = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    (*tracker)->reset();
    if (i == data.frames.size()) i = 0;
    state.ResumeTiming();
    status = (*tracker)->track(data.frames[i].view(), &result);
    if (!status.ok()) break;
    init_ms.push_back(result.ms.initialize);
    total_ms.push_back(result.ms.total);
    if (result.status == TrackStatus::kInitialized) {
      ++initialised;
      estimates.push_back(estimateRow(result, std::int64_t(i)));
    }
    ++i;
  }
  if (!status.ok()) return state.SkipWithError(status.toString().c_str());
  const Accuracy accuracy = score(estimates, data);
  if (!accuracy.status.ok()) return state.SkipWithError(accuracy.status.toString().c_str());
  state.counters["initialise_ms"] = median(std::move(init_ms));
  state.counters["total_ms"] = median(std::move(total_ms));
  state.counters["initialised"] =
      double(initialised) / double(std::max<std::int64_t>(1, state.iterations()));
  state.counters["fingertip_mm"] = accuracy.fingertip_mm;
  state.counters["object_mm"] = accuracy.object_mm;
  state.SetItemsProcessed(state.iterations());
}

// Frames of depth noise in 150–1000 mm over the whole image, random colour: per pixel (every
// pixel its own depth), or in blocks of 12×12 pixels each at one depth ± 3 mm (surfaces the
// hand finder can take for a hand); with the hand finder, or without it (every pixel of the
// depth cut a leaf: the worst case of the input stage and of the initialiser, which runs on
// every frame that seems to show a hand). Issue 21 defect 6: no input costs more than 50 ms at
// 320×240. Counters: total_ms (median), max_ms, data_gaussians (median).
struct NoiseCase {
  bool vga = false;
  bool blocks = false;
  bool finder = true;
};

void BM_TrackNoise(benchmark::State& state, NoiseCase noise) {
  const CameraIntrinsics camera =
      noise.vga ? defaultSynthCamera().scaled(2.0) : defaultSynthCamera();
  TrackerOptions options;
  options.camera = camera;
  options.input.hand_region.enabled = noise.finder;
  auto tracker = Tracker::create(options);
  if (!tracker) return state.SkipWithError(tracker.status().toString().c_str());
  std::vector<RgbdFrame> frames(8);
  std::uint32_t seed = 7;
  auto next = [&] { return seed = seed * 1664525u + 1013904223u; };
  for (RgbdFrame& f : frames) {
    f.resize(camera.width, camera.height, true);
    std::vector<std::uint16_t> block(std::size_t((camera.width / 12 + 1) * (camera.height / 12 + 1)));
    for (auto& b : block) b = std::uint16_t(153 + next() % 845);
    for (int i = 0; i < camera.width * camera.height; ++i) {
      const int x = i % camera.width, y = i / camera.width;
      f.depthData()[i] =
          noise.blocks
              ? std::uint16_t(block[std::size_t((y / 12) * (camera.width / 12 + 1) + x / 12)] +
                              next() % 7 - 3)
              : std::uint16_t(150 + next() % 851);
      for (int c = 0; c < 3; ++c) f.colorData()[3 * i + c] = std::uint8_t(next() >> 24);
    }
  }
  std::vector<double> total, gaussians;
  double slowest = 0;
  TrackResult result;
  std::size_t i = 0;
  for (auto _ : state) {
    const Status s = (*tracker)->track(frames[i++ % frames.size()].view(), &result);
    if (!s.ok()) return state.SkipWithError(s.toString().c_str());
    total.push_back(result.ms.total);
    gaussians.push_back(result.hand_data_gaussians + result.object_data_gaussians);
    slowest = std::max(slowest, result.ms.total);
  }
  state.counters["total_ms"] = median(std::move(total));
  state.counters["max_ms"] = slowest;
  state.counters["data_gaussians"] = median(std::move(gaussians));
}

void registerAll() {
  for (BenchmarkSequence kind : kSequences) {
    for (bool two : {false, true}) {
      for (OptimizerKind opt : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
        const Config config{kind, two, opt};
        benchmark::RegisterBenchmark(("BM_Track/" + configKey(config)).c_str(), BM_Track, config)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MeasureProcessCPUTime();
      }
    }
    // The oracle's labels instead of the forests: what the classifier costs and changes.
    const Config oracle{kind, true, OptimizerKind::kLbfgs, true};
    benchmark::RegisterBenchmark(("BM_Track/" + configKey(oracle)).c_str(), BM_Track, oracle)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime();
    // Without the object's quarter-turn check: what it costs per frame.
    const Config no_turns{kind, true, OptimizerKind::kLbfgs, false, false};
    benchmark::RegisterBenchmark(("BM_Track/" + configKey(no_turns)).c_str(), BM_Track, no_turns)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime();
  }
  // 640×480 (issue 20): the same Rotate motion drawn at twice the resolution, at the working
  // resolution (the default) and in full, and with a person and table things in view.
  for (const Config& c :
       {Config{BenchmarkSequence::kRotate, true, OptimizerKind::kLbfgs, false, true, true},
        Config{BenchmarkSequence::kRotate, true, OptimizerKind::kLbfgs, false, true, true, false, 0},
        Config{BenchmarkSequence::kRotate, true, OptimizerKind::kLbfgs, false, true, true, true},
        Config{BenchmarkSequence::kRotate, true, OptimizerKind::kLbfgs, false, true, false, true}}) {
    benchmark::RegisterBenchmark(("BM_Track/" + configKey(c)).c_str(), BM_Track, c)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime();
  }
  for (const NoiseCase& n : {NoiseCase{false, false, true}, NoiseCase{false, true, true},
                             NoiseCase{false, false, false}, NoiseCase{false, true, false},
                             NoiseCase{true, true, true}, NoiseCase{true, false, false}}) {
    const std::string name = std::string("BM_TrackNoise/") + (n.vga ? "640" : "320") +
                             (n.blocks ? "/blocks" : "/pixels") + (n.finder ? "" : "/no_finder");
    benchmark::RegisterBenchmark(name.c_str(), BM_TrackNoise, n)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime();
  }
  for (BenchmarkSequence kind : kSequences) {
    benchmark::RegisterBenchmark(
        (std::string("BM_TrackInit/") + benchmarkSequenceName(kind)).c_str(), BM_TrackInit, kind)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime();
  }
}

// ---- Reporting ----

// Passes everything to the display reporter and keeps the total_ms counter of each benchmark.
class CapturingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit CapturingReporter(std::unique_ptr<benchmark::BenchmarkReporter> inner)
      : inner_(std::move(inner)) {}
  bool ReportContext(const Context& context) override { return inner_->ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      // With --benchmark_report_aggregates_only only the aggregates come here: use the median.
      const bool aggregate = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type != Run::RT_Iteration && !aggregate) continue;
      const auto it = run.counters.find("total_ms");
      if (it == run.counters.end()) continue;
      (aggregate ? aggregate_ : iteration_)[run.run_name.function_name].push_back(it->second);
    }
    inner_->ReportRuns(runs);
  }
  void Finalize() override { inner_->Finalize(); }

  // The median over repetitions of a benchmark's total_ms; < 0 when it did not run.
  double totalMs(const std::string& name) const {
    for (const auto* values : {&iteration_, &aggregate_}) {
      const auto it = values->find(name);
      if (it != values->end()) return median(it->second);
    }
    return -1.0;
  }

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  std::map<std::string, std::vector<double>> iteration_;
  std::map<std::string, std::vector<double>> aggregate_;
};

// The display format asked for (--benchmark_format, read before Initialize consumes it).
std::unique_ptr<benchmark::BenchmarkReporter> displayReporter(int argc, char** argv) {
  std::string format = "console";
  bool color = isatty(STDOUT_FILENO) != 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--benchmark_format=", 0) == 0) format = arg.substr(19);
    if (arg == "--benchmark_color=false" || arg == "--benchmark_color=no") color = false;
  }
  if (format == "json") return std::make_unique<benchmark::JSONReporter>();
  if (format != "console") {
    std::fprintf(stderr,
                 "track_bench: --benchmark_format=%s is not supported here, using console "
                 "(--benchmark_out_format writes csv)\n",
                 format.c_str());
  }
  return std::make_unique<benchmark::ConsoleReporter>(
      color ? benchmark::ConsoleReporter::OO_ColorTabular : benchmark::ConsoleReporter::OO_Tabular);
}

}  // namespace

int main(int argc, char** argv) {
  CapturingReporter reporter(displayReporter(argc, argv));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("frames_per_sequence", std::to_string(kFrames));
  registerAll();
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const double ms = reporter.totalMs(kGoalName);
  if (ms >= 0) {
    std::printf("track-median-ms: %.3f\n", ms);
  } else {
    std::printf("track-median-ms: unavailable (filtered)\n");
  }
  // Issue 20's goals: 640×480 at most 1.3 × the same scene at 320×240, in one run; a cluttered
  // 640×480 frame at most 10 ms once the hand is found.
  const double vga = reporter.totalMs("BM_Track/Rotate@640/2/lbfgs");
  const double vga_full = reporter.totalMs("BM_Track/Rotate@640/2/lbfgs/full");
  const double clutter = reporter.totalMs("BM_Track/Rotate@640+clutter/2/lbfgs");
  if (ms > 0 && vga >= 0) {
    std::printf("track-640-ratio: %.2f (640x480 %.3f ms, 320x240 %.3f ms)\n", vga / ms, vga, ms);
  } else {
    std::printf("track-640-ratio: unavailable (filtered)\n");
  }
  if (ms > 0 && vga_full >= 0)
    std::printf("track-640-full-ratio: %.2f (working_width 0: %.3f ms)\n", vga_full / ms, vga_full);
  if (clutter >= 0) std::printf("track-640-clutter-ms: %.3f\n", clutter);
  // Issue 19's goal: an initialisation at 320×240 on two cores within 40 ms (the slowest of
  // the sequences' medians).
  double init = -1;
  for (BenchmarkSequence kind : kSequences)
    init = std::max(init,
                    reporter.totalMs(std::string("BM_TrackInit/") + benchmarkSequenceName(kind)));
  if (init >= 0) {
    std::printf("track-init-ms: %.3f (goal <= %.0f ms: %s)\n", init, kInitGoalMs,
                init <= kInitGoalMs ? "met" : "NOT met");
  }
  return 0;
}
