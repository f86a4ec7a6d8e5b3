// bench_recorded — times the energy terms (hotrack/energy.h) on the frames of a recorded
// sequence of your own, so that you see what they cost on your camera's data rather than on the
// library's benchmark scenes (benchmarks/energy_bench.cc).
//
//   bench_recorded SEQUENCE_DIR [--frames N] [--first F] [--min-time SECONDS]
//
// For each of N frames (default 5, from frame F = 0) it builds the data mixtures M_dh and M_do
// the way the tracker does (InputPipeline with the sequence's options: depth cut, the object's
// colour range, the quadtree), places the model — at the ground-truth pose when groundtruth.csv
// has the synthetic sequences' pose columns, otherwise the default hand at the centre of the
// hand data and the object at the centre of the object data — and evaluates every term, value
// only and value with gradient, in a timed loop of at least --min-time seconds (default 0.2).
// It prints nanoseconds per evaluation, per frame and as the median over the frames.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <hotrack/hotrack.h>

namespace {

int fail(const hotrack::Status& status) {
  std::fprintf(stderr, "bench_recorded: %s\n", status.toString().c_str());
  return 1;
}

struct Term {
  std::string name;
  std::unique_ptr<hotrack::EnergyTerm> energy;
  std::vector<double> value_ns, gradient_ns;  // one per frame
};

// A built-in term with the tracker's energy options; null only if those were invalid.
std::unique_ptr<hotrack::EnergyTerm> term(hotrack::EnergyTermKind kind,
                                          const hotrack::EnergyOptions& options) {
  auto made = hotrack::makeEnergyTerm(kind, options);
  return made ? std::move(made).value() : nullptr;
}

// The centre of a mixture's Gaussians (the mixture is not empty).
Eigen::Vector3d centre(const hotrack::DataMixture& m) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < m.size(); ++i) sum += Eigen::Vector3d(m.x()[i], m.y()[i], m.z()[i]);
  return sum / m.size();
}

// The scene pose from the synthetic sequences' extra ground-truth columns (hotrack/synth.h).
bool poseFromTruth(const hotrack::PointTable& table, std::int64_t frame, hotrack::ScenePose* pose) {
  if (table.extra_columns != hotrack::benchmarkExtraColumns()) return false;
  const hotrack::AnnotatedPoints* row = table.find(frame);
  if (row == nullptr) return false;
  for (const auto& v : row->extra)
    if (!v) return false;
  std::array<double, hotrack::kHandNumDofs> hand{};
  for (int i = 0; i < hotrack::kHandNumDofs; ++i) hand[std::size_t(i)] = *row->extra[std::size_t(i)];
  pose->hand = hotrack::HandPose::fromVector(hand);
  const auto& e = row->extra;
  pose->object = hotrack::RigidPose::fromQuaternion(Eigen::Quaterniond(*e[26], *e[27], *e[28], *e[29]),
                                                    Eigen::Vector3d(*e[30], *e[31], *e[32]));
  return true;
}

// Nanoseconds per evaluation: evaluates until min_time has passed (at least 3 times).
double timeIt(hotrack::EnergyTerm& term, const hotrack::EnergyInputs& inputs,
              const hotrack::ScenePose& pose, bool gradient, double min_time, double* sink,
              hotrack::Status* status) {
  double value = 0;
  double grad[hotrack::kSceneNumParams];
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::int64_t n = 0;
  double elapsed = 0;
  do {
    *status = term.evaluate(inputs, pose, &value, gradient ? grad : nullptr);
    if (!status->ok()) return 0;
    *sink += value + (gradient ? grad[0] : 0);
    ++n;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < min_time || n < 3);
  return elapsed * 1e9 / double(n);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Times the energy terms on the frames of a recorded sequence: nanoseconds per "
               "evaluation, value only and with gradient, per frame and the median over them."};
  std::string dir;
  int frames = 5;
  std::int64_t first = 0;
  double min_time = 0.2;
  app.add_option("SEQUENCE_DIR", dir, "The recorded sequence (the hotrack sequence format)")
      ->required();
  app.add_option("--frames", frames, "Frames to time, from --first (fewer if the sequence ends "
                                     "before); 1 or more, default 5")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()).description("INT >= 1"));
  app.add_option("--first", first, "The first frame timed (its index); 0 or more, default 0")
      ->check(CLI::Range(std::int64_t{0}, std::numeric_limits<std::int64_t>::max())
                  .description("INT >= 0"));
  // Seconds in (0, 60]: CLI::Range is inclusive, and 0 would time nothing.
  const CLI::Validator seconds(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(v > 0 && v <= 60))
          return "Value " + text + " not in range: more than 0 and at most 60 seconds";
        return {};
      },
      "in (0 - 60]");
  app.add_option("--min-time", min_time, "Least time each term is evaluated for, per frame and "
                                         "per kind (value, value with gradient), s; more than 0 "
                                         "and at most 60, default 0.2")
      ->check(seconds);
  CLI11_PARSE(app, argc, argv);

  auto source = hotrack::ImageSequenceSource::open(dir);
  if (!source) return fail(source.status());
  const hotrack::SequenceInfo& info = (*source)->info();
  const hotrack::TrackerOptions tracker = hotrack::TrackerOptions::forSequence(info);
  auto hand_model = hotrack::HandModel::defaultModel(info.hand_side, info.hand_scale);
  if (!hand_model) return fail(hand_model.status());
  hotrack::ObjectModel object_model;  // empty: hand only
  if (info.object.shape != hotrack::ObjectShape::kNone) {
    auto model = hotrack::ObjectModel::fromShape(info.object);
    if (!model) return fail(model.status());
    object_model = std::move(model).value();
  }
  hotrack::PointTable truth;
  if ((*source)->hasGroundTruth()) {
    auto table = (*source)->readGroundTruth();
    if (!table) return fail(table.status());
    truth = std::move(table).value();
  }

  // The terms, with the tracker's options (normalised E_a, β = 0.3) and the paper's weights.
  std::vector<Term> terms;
  terms.push_back(
      {"E_a alignment", term(hotrack::EnergyTermKind::kAlignment, tracker.energy), {}, {}});
  terms.push_back(
      {"E_s semantic", term(hotrack::EnergyTermKind::kSemantic, tracker.energy), {}, {}});
  terms.push_back(
      {"E_p joint limits", term(hotrack::EnergyTermKind::kJointLimits, tracker.energy), {}, {}});
  terms.push_back(
      {"E_t temporal", term(hotrack::EnergyTermKind::kTemporal, tracker.energy), {}, {}});
  terms.push_back(
      {"E_o occlusion", term(hotrack::EnergyTermKind::kOcclusion, tracker.energy), {}, {}});
  for (const Term& t : terms)
    if (!t.energy) return fail(hotrack::invalidArgument("energy options: " + t.name));
  for (auto [kind, name] : {std::make_pair(hotrack::EnergyKind::kAlign, "E_align (Eq. 3)"),
                            std::make_pair(hotrack::EnergyKind::kLabel, "E_label (Eq. 4)"),
                            std::make_pair(hotrack::EnergyKind::kVal, "E_val")}) {
    auto combined = hotrack::CombinedEnergy::create(kind, tracker.weights, tracker.energy);
    if (!combined) return fail(combined.status());
    terms.push_back({name, std::move(combined).value(), {}, {}});
  }

  hotrack::InputPipeline pipeline;
  hotrack::RgbdFrame frame;
  double sink = 0;
  int used = 0;
  const std::int64_t last = std::min<std::int64_t>((*source)->frameCount(), first + frames);
  for (std::int64_t f = first; f < last; ++f) {
    hotrack::Status status = (*source)->read(f, &frame);
    if (!status.ok()) return fail(status);
    status = pipeline.process(frame.view(), info.camera, tracker.input);
    if (status.code() == hotrack::StatusCode::kNotFound) {
      std::printf("frame %lld: no data in the depth range, skipped\n", (long long)f);
      continue;
    }
    if (!status.ok()) return fail(status.withContext("frame " + std::to_string(f)));
    const hotrack::DataMixture& hand_data = pipeline.handMixture();
    const hotrack::DataMixture& object_data = pipeline.objectMixture();

    hotrack::ScenePose pose;
    const bool from_truth = poseFromTruth(truth, f, &pose);
    if (!from_truth) {
      if (!hand_data.empty()) pose.hand.translation = centre(hand_data);
      pose.object.translation = object_data.empty() ? pose.hand.translation : centre(object_data);
    }
    hotrack::EnergyInputs inputs;
    inputs.hand_model = &*hand_model;
    inputs.object_model = object_model.gaussianCount() > 0 ? &object_model : nullptr;
    inputs.hand_data = &hand_data;
    inputs.object_data = &object_data;
    inputs.previous = pose;  // no history: E_t damps the change from this pose
    inputs.before_previous = pose;
    inputs.data_self_overlap = hotrack::dataSelfOverlap(&hand_data, &object_data);

    std::printf("frame %lld: %d hand and %d object data Gaussians, model at the %s\n",
                (long long)f, hand_data.size(), object_data.size(),
                from_truth ? "ground-truth pose" : "data's centre");
    for (Term& term : terms) {
      const double v = timeIt(*term.energy, inputs, pose, false, min_time, &sink, &status);
      if (!status.ok()) return fail(status.withContext(term.name));
      const double g = timeIt(*term.energy, inputs, pose, true, min_time, &sink, &status);
      if (!status.ok()) return fail(status.withContext(term.name));
      term.value_ns.push_back(v);
      term.gradient_ns.push_back(g);
      std::printf("  %-18s %10.0f ns/evaluation   %10.0f ns with gradient\n", term.name.c_str(), v,
                  g);
    }
    ++used;
  }
  if (used == 0) {
    std::fprintf(stderr, "bench_recorded: no frame of %s had data to benchmark\n", dir.c_str());
    return 1;
  }
  std::printf("median over %d frames of %s:\n", used, dir.c_str());
  for (const Term& term : terms) {
    std::printf("  %-18s %10.0f ns/evaluation   %10.0f ns with gradient\n", term.name.c_str(),
                median(term.value_ns), median(term.gradient_ns));
  }
  std::printf("(checksum %g)\n", sink);
  return 0;
}
