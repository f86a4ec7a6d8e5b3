// The energy terms of §6–7 (energy.h), value only and value plus gradient, against a floor: the
// plain vectorised exp (internal::expSum) over exactly as many lanes as E_a evaluates exps.
// Goal: E_a with its gradient at 94 model and 600 data Gaussians within 3× the floor.
//
// Sizes. A model of M Gaussians is the hand's 30 plus M − 30 object Gaussians (a box fitted
// with n_gaussians = 12 or 64). A data size N is N_d = N_dh + N_do of the paper (§5), split
// between the hand and the object in the models' proportion (N_dh = round(30 N / M)), each
// data Gaussian near a model Gaussian of its kind. The pairs of a term are those its kernels
// compute: E_a pairs the hand model with itself and with the hand data, and the object model
// with itself and with the object data, 30 (30 + N_dh) + N_o (N_o + N_do) pairs; E_s the
// data–model part only; E_d (coverage) the hand data against the 30 hand Gaussians, N_dh · 30
// (most data lie inside some Gaussian's σ and stop after the distances; the benchmark's data,
// ±15 mm around their Gaussians, are farther out than a tracked frame's). "pairs_per_second"
// counts them; the floor reports E_a's pair count, so its pairs/s compare directly with E_a's.
//
// After the run the binary prints `energy-floor-ratio 94x600: R`, R = CPU time per iteration of
// alignment/gradient/94x600 over exp_floor/94x600 (scripts read this line). Every E_a benchmark
// also carries a "floor_ratio" counter, timed inside the benchmark against the floor in
// alternating rounds, so the ratio is in the JSON output too.
//
// E_d has its own floor, coverage_exp_floor: expSum over N_dh · 30 lanes, N_dh rounded up to
// DataMixture::kPadding (16, the widest target's vector; the kernel runs over whole vectors of
// data, one exp per model Gaussian). That is what E_d would evaluate without its early-out for
// data inside some Gaussian's σ; those skip the exps, so "data_outside" counts the data that do
// not (by a double-precision test here) and "floor_ratio_evaluated" is the floor ratio over
// only the exps of those. The binary also prints `coverage-floor-ratio 94x600: R` for
// coverage/gradient/94x600 over coverage_exp_floor/94x600, and every coverage benchmark
// carries "floor_ratio" (against N_dh · 30) like E_a's. At 94x600 (191 hand data) posing the
// scene with its Jacobians and chaining the gradient (breakdown/scene_prepare/gradient,
// kinematics/gradient_chain) cost about 1.8 floors by themselves; breakdown/coverage_kernel
// times E_d's kernel alone, with the same counters. The kernel target that ran is the
// context entry "kernel_target"; HOTRACK_KERNEL_TARGET=AVX2 (or SSE4, …) forces another.
#include <benchmark/benchmark.h>
#include <strings.h>
#include <time.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "energy/coverage_kernel.h"
#include "energy/pair_kernels.h"
#include "energy/posed_scene.h"
#include "energy/terms.h"
#include "hotrack/energy.h"

namespace {

using hotrack::EnergyTerm;

constexpr int kModelSizes[] = {42, 94};
constexpr int kDataSizes[] = {256, 600, 1024};
// The size of the goal, and of the benchmarks that do not depend on the sizes.
constexpr int kGoalModel = 94;
constexpr int kGoalData = 600;

int padded(int n) {
  const int p = hotrack::DataMixture::kPadding;
  return (n + p - 1) / p * p;
}

// One scene per size, built once: models, data, poses and the prior terms' inputs.
struct Scene {
  int model_count = 0;
  int data_count = 0;
  hotrack::HandModel hand_model;
  hotrack::ObjectModel object_model;
  hotrack::DataMixture hand_data;
  hotrack::DataMixture object_data;
  std::array<float, hotrack::kHandNumGaussians> occlusion{};
  std::vector<hotrack::TouchConstraint> touches;
  hotrack::EnergyInputs inputs;
  hotrack::ScenePose pose;
  std::int64_t alignment_pairs = 0;  // E_a's Gaussian pairs (see the top of the file)
  std::int64_t alignment_lanes = 0;  // E_a's exp evaluations, padding included: the floor's n
  std::int64_t semantic_pairs = 0;   // E_s's: data–model only
  std::int64_t coverage_lanes = 0;   // E_d's exp lanes without its early-out: the floor's n
  int coverage_outside = 0;          // hand data inside no hand Gaussian's σ (these reach exp)
};

hotrack::ScenePose makePose(const hotrack::HandModel& model) {
  hotrack::ScenePose pose;
  pose.hand.translation = Eigen::Vector3d(10, -20, 500);
  pose.hand.rotation =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  // A half-curled hand, within its limits.
  for (int i = 0; i < hotrack::kHandNumAngles; ++i) {
    const hotrack::HandAngleLimit& l = model.limit(i);
    pose.hand.angles[std::size_t(i)] = l.lower + 0.4 * (l.upper - l.lower);
  }
  // The object in front of the palm, about 60 mm from it.
  pose.object = hotrack::RigidPose::fromAxisAngle(
      Eigen::Vector3d(0.2, 0.5, -0.1),
      pose.hand.translation + pose.hand.rotation * Eigen::Vector3d(0, 70, 55));
  return pose;
}

// `count` data Gaussians, each near (±15 mm) a random one of `centres`, sigma 2–8 mm.
void fillData(const std::vector<Eigen::Vector3d>& centres, const std::vector<std::uint8_t>& parts,
              int count, bool hand, std::mt19937_64* rng, hotrack::DataMixture* out) {
  std::uniform_int_distribution<std::size_t> pick(0, centres.size() - 1);
  std::uniform_real_distribution<float> jitter(-15.0f, 15.0f), sigma(2.0f, 8.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  out->clear();
  out->reserve(count);
  for (int i = 0; i < count; ++i) {
    const std::size_t c = pick(*rng);
    const Eigen::Vector3d& m = centres[c];
    std::uint8_t label = static_cast<std::uint8_t>(hotrack::PartLabel::kObject);
    float probability = 1.0f;
    if (hand) {
      // Mostly classified parts, some unclassified hand data (the wildcard of E_s).
      label = unit(*rng) < 0.8f ? parts[c] : hotrack::kDataLabelHand;
      probability = 0.5f + 0.5f * unit(*rng);
    }
    out->push(float(m.x()) + jitter(*rng), float(m.y()) + jitter(*rng), float(m.z()) + jitter(*rng),
              sigma(*rng), label, probability, 0.0f, 0.0f, 1, 1);
  }
  out->finish();
}

std::unique_ptr<Scene> buildScene(int model_count, int data_count) {
  auto s = std::make_unique<Scene>();
  s->model_count = model_count;
  s->data_count = data_count;
  hotrack::ObjectShapeSpec box;
  box.shape = hotrack::ObjectShape::kBox;
  box.size_mm = Eigen::Vector3d(60, 40, 100);
  hotrack::ObjectFitOptions fit;
  fit.n_gaussians = model_count - hotrack::kHandNumGaussians;
  auto object = hotrack::ObjectModel::fromShape(box, fit);
  if (!object.ok()) {
    std::fprintf(stderr, "energy_bench: %s\n", object.status().toString().c_str());
    std::exit(1);
  }
  s->object_model = std::move(object).value();
  s->pose = makePose(s->hand_model);

  hotrack::HandKinematics kinematics;
  if (!s->hand_model.evaluate(s->pose.hand, &kinematics, false).ok()) std::exit(1);
  std::vector<Eigen::Vector3d> hand_centres, object_centres;
  std::vector<std::uint8_t> hand_parts;
  for (int g = 0; g < hotrack::kHandNumGaussians; ++g) {
    hand_centres.push_back(kinematics.gaussians[std::size_t(g)].mean);
    hand_parts.push_back(static_cast<std::uint8_t>(s->hand_model.gaussian(g).part));
  }
  for (const hotrack::IsotropicGaussian& g : s->object_model.gaussiansInCamera(s->pose.object)) {
    object_centres.push_back(g.mean);
  }
  const int object_count = s->object_model.gaussianCount();
  const int hand_data = static_cast<int>(
      (std::int64_t(data_count) * hotrack::kHandNumGaussians + model_count / 2) / model_count);
  std::mt19937_64 rng(std::uint64_t(model_count) * 10007u + std::uint64_t(data_count));
  fillData(hand_centres, hand_parts, hand_data, true, &rng, &s->hand_data);
  fillData(object_centres, {}, data_count - hand_data, false, &rng, &s->object_data);

  // E_o: every third hand Gaussian mostly occluded. E_c: two touches per fingertip.
  for (int g = 0; g < hotrack::kHandNumGaussians; ++g)
    s->occlusion[std::size_t(g)] = g % 3 ? 1 : 0.2f;
  const std::vector<hotrack::IsotropicGaussian> object_local = s->object_model.localGaussians();
  for (int f = 0; f < hotrack::kHandNumFingers; ++f) {
    const int k = s->hand_model.fingertipGaussian(static_cast<hotrack::HandFinger>(f));
    for (const int l : {f, f + hotrack::kHandNumFingers}) {
      const double target = s->hand_model.gaussian(k).sigma_mm + object_local[std::size_t(l)].sigma;
      s->touches.push_back({k, l, target});
    }
  }

  hotrack::EnergyInputs& in = s->inputs;
  in.hand_model = &s->hand_model;
  in.object_model = &s->object_model;
  in.hand_data = &s->hand_data;
  in.object_data = &s->object_data;
  in.occlusion_weights = s->occlusion.data();
  in.touches = s->touches.data();
  in.touch_count = static_cast<int>(s->touches.size());
  // Last frames: a steady motion, so E_t has a residual.
  in.previous = s->pose;
  in.previous.hand.translation += Eigen::Vector3d(-2, 1, 0);
  for (double& a : in.previous.hand.angles) a -= 0.02;
  in.previous.object.translation += Eigen::Vector3d(1, 0, -1);
  in.before_previous = in.previous;
  in.before_previous.hand.translation += Eigen::Vector3d(-1, 1, 1);
  for (double& a : in.before_previous.hand.angles) a -= 0.03;

  const int h = hotrack::kHandNumGaussians, nh = s->hand_data.size(), no = s->object_data.size();
  s->alignment_pairs =
      std::int64_t(h) * (h + nh) + std::int64_t(object_count) * (object_count + no);
  s->alignment_lanes = std::int64_t(h) * (padded(h) + padded(nh)) +
                       std::int64_t(object_count) * (padded(object_count) + padded(no));
  s->semantic_pairs = std::int64_t(h) * nh + std::int64_t(object_count) * no;
  s->coverage_lanes = std::int64_t(padded(nh)) * h;
  for (int j = 0; j < nh; ++j) {
    const Eigen::Vector3d d(s->hand_data.x()[j], s->hand_data.y()[j], s->hand_data.z()[j]);
    bool inside = false;
    for (const hotrack::IsotropicGaussian& g : kinematics.gaussians)
      inside = inside || (d - g.mean).squaredNorm() <= g.sigma * g.sigma;
    s->coverage_outside += !inside;
  }
  return s;
}

const Scene& sceneFor(int model_count, int data_count) {
  static std::map<std::pair<int, int>, std::unique_ptr<Scene>> cache;
  std::unique_ptr<Scene>& s = cache[{model_count, data_count}];
  if (!s) s = buildScene(model_count, data_count);
  return *s;
}

// The floor's input: exponents like E_a's, −d²/2s for pairs within a few sigma and far apart.
const std::vector<float>& floorInput(std::int64_t n) {
  static std::map<std::int64_t, std::vector<float>> cache;
  std::vector<float>& v = cache[n];
  if (v.empty()) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(n));
    std::uniform_real_distribution<float> exponent(-80.0f, 0.0f);
    v.resize(std::size_t(n));
    for (float& x : v) x = exponent(rng);
  }
  return v;
}

enum class Term {
  kAlignment,
  kSemantic,
  kJointLimits,
  kTemporal,
  kContact,
  kOcclusion,
  kCoverage,
  kAlign,
  kLabel,
  kVal
};

std::unique_ptr<EnergyTerm> makeTerm(Term term) {
  switch (term) {
    case Term::kAlignment: return std::make_unique<hotrack::AlignmentTerm>();
    case Term::kSemantic: return std::make_unique<hotrack::SemanticTerm>();
    case Term::kJointLimits: return std::make_unique<hotrack::JointLimitTerm>();
    case Term::kTemporal: return std::make_unique<hotrack::TemporalTerm>();
    case Term::kContact: return std::make_unique<hotrack::ContactTerm>();
    case Term::kOcclusion: return std::make_unique<hotrack::OcclusionTerm>();
    case Term::kCoverage: return std::make_unique<hotrack::DataCoverageTerm>();
    default: break;
  }
  const hotrack::EnergyKind kind = term == Term::kAlign   ? hotrack::EnergyKind::kAlign
                                   : term == Term::kLabel ? hotrack::EnergyKind::kLabel
                                                          : hotrack::EnergyKind::kVal;
  auto combined = hotrack::CombinedEnergy::create(kind);
  if (!combined.ok()) return nullptr;
  return std::move(combined).value();
}

// The pair-loop pairs a term computes (0 for the priors, which have none).
std::int64_t pairsOf(Term term, const Scene& s) {
  switch (term) {
    case Term::kAlignment:
    case Term::kAlign:
    case Term::kVal: return s.alignment_pairs;
    case Term::kSemantic: return s.semantic_pairs;
    case Term::kLabel: return s.alignment_pairs + s.semantic_pairs;
    case Term::kCoverage: return std::int64_t(s.hand_data.size()) * hotrack::kHandNumGaussians;
    default: return 0;
  }
}

void setPairCounters(benchmark::State& state, std::int64_t pairs) {
  if (pairs == 0) return;
  state.counters["pairs"] = double(pairs);
  state.counters["pairs_per_second"] =
      benchmark::Counter(double(pairs), benchmark::Counter::kIsIterationInvariantRate);
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The time of run() over the floor's at `lanes` exps, measured directly: alternating rounds of
// each, about 1 ms apiece, the fastest round of each (least disturbed by other processes).
template <typename Run>
double directFloorRatio(Run&& run, std::int64_t lanes) {
  const std::vector<float>& x = floorInput(lanes);
  const int n = static_cast<int>(x.size());
  double t0 = threadCpuSeconds();
  run();
  const double once = std::max(threadCpuSeconds() - t0, 1e-7);
  const int reps = std::max(1, static_cast<int>(1e-3 / once));
  double best_term = 1e30, best_floor = 1e30;
  for (int round = 0; round < 5; ++round) {
    t0 = threadCpuSeconds();
    for (int r = 0; r < reps; ++r) run();
    best_term = std::min(best_term, threadCpuSeconds() - t0);
    t0 = threadCpuSeconds();
    for (int r = 0; r < reps; ++r) benchmark::DoNotOptimize(hotrack::internal::expSum(x.data(), n));
    best_floor = std::min(best_floor, threadCpuSeconds() - t0);
  }
  return best_term / std::max(best_floor, 1e-12);
}

// E_d's floor ratios (see the top of the file) and its count of data outside the model.
template <typename Run>
void setCoverageFloorCounters(benchmark::State& state, const Scene& s, Run&& run) {
  state.counters["floor_ratio"] = directFloorRatio(run, s.coverage_lanes);
  // The exps the early-out leaves: whole vectors of outside data (16 lanes, as above).
  const std::int64_t evaluated =
      std::int64_t(padded(s.coverage_outside)) * hotrack::kHandNumGaussians;
  if (evaluated > 0) state.counters["floor_ratio_evaluated"] = directFloorRatio(run, evaluated);
  state.counters["data_outside"] = double(s.coverage_outside);
}

void BM_Term(benchmark::State& state, Term kind, bool with_gradient, int model, int data) {
  const Scene& s = sceneFor(model, data);
  std::unique_ptr<EnergyTerm> term = makeTerm(kind);
  if (!term) {
    state.SkipWithError("CombinedEnergy::create failed");
    return;
  }
  std::array<double, hotrack::kSceneNumParams> gradient{};
  double* g = with_gradient ? gradient.data() : nullptr;
  double value = 0;
  const hotrack::Status status = term->evaluate(s.inputs, s.pose, &value, g);
  if (!status.ok()) {
    state.SkipWithError(status.toString().c_str());
    return;
  }
  auto evaluate = [&] {
    (void)term->evaluate(s.inputs, s.pose, &value, g);
    benchmark::DoNotOptimize(value);
  };
  if (kind == Term::kAlignment) {
    state.counters["floor_ratio"] = directFloorRatio(evaluate, s.alignment_lanes);
  }
  if (kind == Term::kCoverage) setCoverageFloorCounters(state, s, evaluate);
  for (auto _ : state) {
    benchmark::DoNotOptimize(term->evaluate(s.inputs, s.pose, &value, g));
    benchmark::DoNotOptimize(value);
    benchmark::DoNotOptimize(gradient.data());
    benchmark::ClobberMemory();
  }
  setPairCounters(state, pairsOf(kind, s));
}

// The floor of E_a (coverage false) or of E_d (true): expSum over the term's exp lanes.
void BM_ExpFloor(benchmark::State& state, int model, int data, bool coverage) {
  const Scene& s = sceneFor(model, data);
  const std::vector<float>& x = floorInput(coverage ? s.coverage_lanes : s.alignment_lanes);
  const int n = static_cast<int>(x.size());
  for (auto _ : state) benchmark::DoNotOptimize(hotrack::internal::expSum(x.data(), n));
  state.counters["exps"] = double(n);
  setPairCounters(state, coverage ? pairsOf(Term::kCoverage, s) : s.alignment_pairs);
}

// Where E_a's time goes: its kernel calls alone on an already posed scene (all four, or the two
// model–model ones), the posing (validation, hand kinematics, object placement) alone.
void BM_AlignmentKernels(benchmark::State& state, bool with_gradient, bool model_model_only) {
  const Scene& s = sceneFor(kGoalModel, kGoalData);
  hotrack::internal::PosedScene scene;
  if (!scene.prepare(s.inputs, s.pose, false).ok()) {
    state.SkipWithError("prepare failed");
    return;
  }
  const hotrack::internal::GaussianArrays models[2] = {scene.handArrays().arrays(),
                                                       scene.objectArrays().arrays()};
  const hotrack::internal::GaussianArrays data[2] = {scene.handData(), scene.objectData()};
  std::vector<double> value(static_cast<std::size_t>(kGoalModel));
  std::vector<double> grad(static_cast<std::size_t>(3 * kGoalModel));
  double* g = with_gradient ? grad.data() : nullptr;
  std::int64_t pairs = 0;
  for (int k = 0; k < 2; ++k) {
    pairs +=
        std::int64_t(models[k].count) * (models[k].count + (model_model_only ? 0 : data[k].count));
  }
  for (auto _ : state) {
    for (int k = 0; k < 2; ++k) {
      hotrack::internal::overlapRows(models[k], models[k], value.data(), g);
      if (!model_model_only) hotrack::internal::overlapRows(models[k], data[k], value.data(), g);
    }
    benchmark::DoNotOptimize(value.data());
    benchmark::DoNotOptimize(grad.data());
    benchmark::ClobberMemory();
  }
  setPairCounters(state, pairs);
}

// E_d's kernel alone on an already posed scene: the term's time less posing and chaining.
void BM_CoverageKernel(benchmark::State& state, bool with_gradient) {
  const Scene& s = sceneFor(kGoalModel, kGoalData);
  hotrack::internal::PosedScene scene;
  if (!scene.prepare(s.inputs, s.pose, false).ok()) {
    state.SkipWithError("prepare failed");
    return;
  }
  const hotrack::internal::GaussianArrays data = scene.handData();
  const hotrack::EnergyOptions options;
  const double c = options.coverage_outlier_mm;
  hotrack::internal::CoverageSums sums;
  auto run = [&] {
    hotrack::internal::coverageSums(data, scene.hand().gaussians.data(),
                                    options.coverage_softness_mm, c * c, with_gradient, &sums);
    benchmark::DoNotOptimize(sums);
  };
  setCoverageFloorCounters(state, s, run);
  for (auto _ : state) {
    run();
    benchmark::ClobberMemory();
  }
  setPairCounters(state, pairsOf(Term::kCoverage, s));
}

void BM_ScenePrepare(benchmark::State& state, bool with_jacobians) {
  const Scene& s = sceneFor(kGoalModel, kGoalData);
  hotrack::internal::PosedScene scene;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene.prepare(s.inputs, s.pose, with_jacobians));
    benchmark::ClobberMemory();
  }
}

// The kinematic chaining: forward kinematics alone and with the 51 Jacobians, and the chain
// Σ_g J_gᵀ ∂E/∂μ_g (hand) plus the object's 6 from filled mean gradients.
void BM_HandKinematics(benchmark::State& state, bool with_jacobians) {
  const Scene& s = sceneFor(kGoalModel, kGoalData);
  hotrack::HandKinematics out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.hand_model.evaluate(s.pose.hand, &out, with_jacobians));
    benchmark::DoNotOptimize(out.keypoints.data());
    benchmark::ClobberMemory();
  }
}

void BM_GradientChain(benchmark::State& state, int model) {
  const Scene& s = sceneFor(model, kGoalData);
  hotrack::internal::PosedScene scene;
  if (!scene.prepare(s.inputs, s.pose, true).ok()) {
    state.SkipWithError("prepare failed");
    return;
  }
  hotrack::internal::SceneGradient gradient;
  gradient.reset(scene.objectCount());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int g = 0; g < hotrack::kHandNumGaussians; ++g) {
    for (int c = 0; c < 3; ++c) gradient.handMean(g)[c] = unit(rng);
  }
  for (int g = 0; g < scene.objectCount(); ++g) {
    for (int c = 0; c < 3; ++c) gradient.objectMean(g)[c] = unit(rng);
  }
  std::array<double, hotrack::kSceneNumParams> out{};
  for (auto _ : state) {
    gradient.chain(scene, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

std::string sizeName(int model, int data) {
  return std::to_string(model) + "x" + std::to_string(data);
}

void registerAll() {
  using benchmark::RegisterBenchmark;
  struct Named {
    const char* name;
    Term term;
  };
  const Named pair_terms[] = {{"alignment", Term::kAlignment},
                              {"semantic", Term::kSemantic},
                              {"coverage", Term::kCoverage},
                              {"align", Term::kAlign},
                              {"label", Term::kLabel},
                              {"val", Term::kVal}};
  // Grouped by term (each group has one set of counters, so one table header): E_a and its
  // floor first, then the other pair terms and the combined energies.
  auto each_size = [](auto&& add) {
    for (const int m : kModelSizes) {
      for (const int n : kDataSizes) add(m, n, sizeName(m, n));
    }
  };
  for (const Named& t : pair_terms) {
    for (const bool grad : {false, true}) {
      each_size([&](int m, int n, const std::string& size) {
        const std::string name = std::string(t.name) + (grad ? "/gradient/" : "/value/") + size;
        RegisterBenchmark(name.c_str(), BM_Term, t.term, grad, m, n)->Unit(benchmark::kMicrosecond);
      });
    }
    if (t.term == Term::kAlignment || t.term == Term::kCoverage) {
      const bool coverage = t.term == Term::kCoverage;
      each_size([coverage](int m, int n, const std::string& size) {
        const std::string name = (coverage ? "coverage_exp_floor/" : "exp_floor/") + size;
        RegisterBenchmark(name.c_str(), BM_ExpFloor, m, n, coverage)->Unit(benchmark::kMicrosecond);
      });
    }
  }
  // The priors cost the same at every size (plus posing the scene): one size.
  const Named priors[] = {{"joint_limits", Term::kJointLimits},
                          {"temporal", Term::kTemporal},
                          {"contact", Term::kContact},
                          {"occlusion", Term::kOcclusion}};
  const std::string goal = sizeName(kGoalModel, kGoalData);
  for (const Named& t : priors) {
    for (const bool grad : {false, true}) {
      const std::string name = std::string(t.name) + (grad ? "/gradient/" : "/value/") + goal;
      RegisterBenchmark(name.c_str(), BM_Term, t.term, grad, kGoalModel, kGoalData)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  RegisterBenchmark(("breakdown/alignment_kernels/value/" + goal).c_str(), BM_AlignmentKernels,
                    false, false)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("breakdown/alignment_kernels/gradient/" + goal).c_str(), BM_AlignmentKernels,
                    true, false)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("breakdown/alignment_model_model/gradient/" + goal).c_str(),
                    BM_AlignmentKernels, true, true)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("breakdown/coverage_kernel/value/" + goal).c_str(), BM_CoverageKernel, false)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("breakdown/coverage_kernel/gradient/" + goal).c_str(), BM_CoverageKernel, true)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("breakdown/scene_prepare/value/" + goal).c_str(), BM_ScenePrepare, false)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("breakdown/scene_prepare/gradient/" + goal).c_str(), BM_ScenePrepare, true)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("kinematics/forward", BM_HandKinematics, false)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("kinematics/forward_jacobians", BM_HandKinematics, true)
      ->Unit(benchmark::kMicrosecond);
  for (const int m : kModelSizes) {
    RegisterBenchmark(("kinematics/gradient_chain/" + std::to_string(m)).c_str(), BM_GradientChain,
                      m)
        ->Unit(benchmark::kMicrosecond);
  }
}

// Forwards to the display reporter and keeps the CPU time per iteration of each benchmark
// (the mean over repetitions), for the ratio printed after the run.
class CapturingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit CapturingReporter(std::unique_ptr<benchmark::BenchmarkReporter> inner)
      : inner_(std::move(inner)) {}
  bool ReportContext(const Context& context) override { return inner_->ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      // With --benchmark_report_aggregates_only only the aggregates come here: use the mean.
      const bool mean = run.run_type == Run::RT_Aggregate && run.aggregate_name == "mean";
      if (run.run_type != Run::RT_Iteration && !mean) continue;
      Sum& sum = (mean ? mean_time_ : cpu_time_)[run.run_name.function_name];
      sum.total += run.GetAdjustedCPUTime();
      sum.count += 1;
    }
    inner_->ReportRuns(runs);
  }
  void Finalize() override { inner_->Finalize(); }

  // CPU time per iteration of a benchmark in its time unit; < 0 when it did not run.
  double cpuTime(const std::string& name) const {
    for (const auto* times : {&cpu_time_, &mean_time_}) {
      const auto it = times->find(name);
      if (it != times->end()) return it->second.total / it->second.count;
    }
    return -1.0;
  }

 private:
  struct Sum {
    double total = 0;
    int count = 0;
  };
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  std::map<std::string, Sum> cpu_time_;   // iteration runs
  std::map<std::string, Sum> mean_time_;  // "mean" aggregates
};

// The display format the user asked for (--benchmark_format, read before Initialize consumes
// it): console (default) or json.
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
                 "energy_bench: --benchmark_format=%s is not supported here, using "
                 "console (--benchmark_out_format writes csv)\n",
                 format.c_str());
  }
  return std::make_unique<benchmark::ConsoleReporter>(
      color ? benchmark::ConsoleReporter::OO_ColorTabular : benchmark::ConsoleReporter::OO_Tabular);
}

// HOTRACK_KERNEL_TARGET: force a dispatch target by name ("AVX2", "SSE4", …). False when the
// name is not a target this build and processor can run.
bool applyTargetOverride(std::string* available) {
  const std::vector<std::int64_t> targets = hotrack::internal::availableKernelTargets();
  for (const std::int64_t t : targets) {
    if (!available->empty()) *available += ",";
    *available += hotrack::internal::kernelTargetName(t);
  }
  const char* want = std::getenv("HOTRACK_KERNEL_TARGET");
  if (want == nullptr || *want == '\0') return true;
  for (const std::int64_t t : targets) {
    if (strcasecmp(hotrack::internal::kernelTargetName(t), want) == 0) {
      hotrack::internal::forceKernelTarget(t);
      return true;
    }
  }
  std::fprintf(stderr, "energy_bench: HOTRACK_KERNEL_TARGET=%s is not available here (%s)\n", want,
               available->c_str());
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::string available;
  if (!applyTargetOverride(&available)) return 2;
  CapturingReporter reporter(displayReporter(argc, argv));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("kernel_target", hotrack::internal::activeKernelTarget());
  benchmark::AddCustomContext("kernel_targets_available", available);
  registerAll();
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const std::string goal = sizeName(kGoalModel, kGoalData);
  const double term = reporter.cpuTime("alignment/gradient/" + goal);
  const double floor = reporter.cpuTime("exp_floor/" + goal);
  if (term > 0 && floor > 0) {
    std::printf("energy-floor-ratio %s: %.2f\n", goal.c_str(), term / floor);
  } else {
    std::printf("energy-floor-ratio %s: unavailable (filtered)\n", goal.c_str());
  }
  const double coverage = reporter.cpuTime("coverage/gradient/" + goal);
  const double coverage_floor = reporter.cpuTime("coverage_exp_floor/" + goal);
  if (coverage > 0 && coverage_floor > 0) {
    std::printf("coverage-floor-ratio %s: %.2f\n", goal.c_str(), coverage / coverage_floor);
  } else {
    std::printf("coverage-floor-ratio %s: unavailable (filtered)\n", goal.c_str());
  }
  return 0;
}
