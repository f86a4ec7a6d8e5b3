// custom_term — a term of one's own in the tracker: nothing goes through the table.
//
// Defines AboveTable, a hotrack::PoseTerm (docs/api.md, "Terms of your own") for a scene on a
// table whose plane is known (calibrated once, say):
//   E = Σ_g max(0, σ_g − h(μ_g))²  +  Σ_v max(0, −h(v))²                              [mm²]
// over the 30 hand Gaussians (centre μ_g at least its radius σ_g above the table) and the object's
// points v (a box's 8 vertices; for another shape its Gaussians' centres) that must not be below
// it; h(x) = n·x − d is the height above the table. It checks the term's gradient with
// hotrack::checkGradient, adds it to a tracker with Tracker::addEnergyTerm, tracks a sequence
// twice, without and with it, and prints what it changed: how far the tracked hand and object went
// into the table, and the errors where the sequence has ground truth.
//
//   custom_term [FRAMES]                  generates the first FRAMES (default 120) frames of the
//                                         Grasp1 benchmark (a hand reaching for a box standing on a
//                                         table) into a temporary directory (removed afterwards)
//                                         and uses its table and its true part labels (labels/) as
//                                         the part classifier
//   custom_term SEQUENCE_DIR NX NY NZ D   your recording (the sequence format) and your table:
//                                         the points x with n·x = D mm in the camera frame, n the
//                                         unit normal pointing up, out of the table
#include <CLI/CLI.hpp>
#include <hotrack/hotrack.h>
#include <unistd.h>  // getpid

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

namespace {

// A plane n·x = d, n the unit normal pointing up (toward the hand). Camera frame, mm.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d(0, -1, 0);
  double offset = 0;
  double height(const Eigen::Vector3d& p) const { return normal.dot(p) - offset; }
};

// The points of the object that must stay above the table, in its own frame: a box's vertices.
// Empty for other shapes (the term then keeps the object's Gaussian centres above it).
std::vector<Eigen::Vector3d> boxVertices(const hotrack::ObjectShapeSpec& shape) {
  std::vector<Eigen::Vector3d> v;
  if (shape.shape != hotrack::ObjectShape::kBox) return v;
  const Eigen::Vector3d h = shape.size_mm / 2;
  for (int i = 0; i < 8; ++i)
    v.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  return v;
}

// The term. A squared hinge: zero while everything is clear of the table (so it changes nothing
// then), smooth where it starts to act. Cheap and allocation-free, as the tracker wants.
class AboveTable final : public hotrack::PoseTerm {
 public:
  AboveTable(const Plane& table, const hotrack::ObjectShapeSpec& object)
      : table_(table), vertices_(boxVertices(object)) {}
  const char* name() const override { return "above_table"; }

  // The adds' statuses are dropped ((void)): a failed add (an index out of range, a non-finite
  // derivative) is recorded and makes the evaluation fail by itself, naming it.
  double energy(const hotrack::PoseTermView& scene, hotrack::PoseTermGradient* gradient) override {
    const Eigen::Vector3d& n = table_.normal;
    double e = 0;
    // The hand: ∂E/∂μ = −2·depth·n, chained to the 26 hand parameters by the library.
    for (int g = 0; g < hotrack::kHandNumGaussians; ++g) {
      const hotrack::IsotropicGaussian& gaussian = scene.hand().gaussians[std::size_t(g)];
      const double depth = gaussian.sigma - table_.height(gaussian.mean);
      if (depth <= 0) continue;
      e += depth * depth;
      if (gradient) (void)gradient->addHandGaussian(g, -2.0 * depth * n);
    }
    if (!scene.hasObject()) return e;
    // The object: points fixed to it, chained to its 6 parameters by the library.
    if (!vertices_.empty()) {
      for (const Eigen::Vector3d& local : vertices_) {
        const Eigen::Vector3d p = scene.pose().object * local;
        const double depth = -table_.height(p);
        if (depth <= 0) continue;
        e += depth * depth;
        if (gradient) (void)gradient->addObjectPoint(p, -2.0 * depth * n);
      }
    } else {
      for (std::size_t l = 0; l < scene.objectMeans().size(); ++l) {
        const double depth = -table_.height(scene.objectMeans()[l]);
        if (depth <= 0) continue;
        e += depth * depth;
        if (gradient) (void)gradient->addObjectGaussian(int(l), -2.0 * depth * n);
      }
    }
    return e;
  }

 private:
  Plane table_;
  std::vector<Eigen::Vector3d> vertices_;
};

// How far a pose goes into the table: the hand as σ_g − h(μ_g), the object as −h(v), max over
// g and v (> 0: into the table, or into the hand's margin above it).
struct Depths {
  double hand = -1e9, object = -1e9;
};

Depths depthsOf(const hotrack::HandModel& model, const hotrack::ScenePose& pose,
                const std::vector<Eigen::Vector3d>& vertices, const Plane& table) {
  Depths d;
  hotrack::HandKinematics kin;
  if (model.evaluate(pose.hand, &kin, false).ok()) {
    for (const hotrack::IsotropicGaussian& g : kin.gaussians)
      d.hand = std::max(d.hand, g.sigma - table.height(g.mean));
  }
  for (const Eigen::Vector3d& v : vertices)
    d.object = std::max(d.object, -table.height(pose.object * v));
  return d;
}

struct RunStats {
  int frames = 0, tracked = 0, hand_into = 0, object_into = 0;
  double hand_deepest = -1e9, object_deepest = -1e9;
  double object_depth_sum = 0;  // Σ over frames of max(0, object depth)
  double fingertip_sum = 0, corner_sum = 0;
  int fingertip_frames = 0, corner_frames = 0;
};

// Tracks the sequence at `dir`, with the term when weight > 0. `oracle`: the part labels come
// from the sequence's labels/ (generated sequences have them) instead of the shipped forests.
hotrack::Expected<RunStats> track(const std::string& dir,
                                  const hotrack::ImageSequenceSource& source,
                                  const hotrack::PointTable* truth, const Plane& table,
                                  double weight, bool oracle) {
  const hotrack::SequenceInfo& info = source.info();
  hotrack::TrackerOptions options = hotrack::TrackerOptions::forSequence(info);
  if (oracle) options.part_classifier = hotrack::PartClassifierChoice::kNone;
  auto tracker = hotrack::Tracker::create(options);
  if (!tracker.ok() && tracker.status().code() == hotrack::StatusCode::kNotFound) {
    // The part-classifier forests are not installed: track without part labels.
    std::printf("(%s: tracking without the part classifier)\n", tracker.status().message().c_str());
    options.part_classifier = hotrack::PartClassifierChoice::kNone;
    tracker = hotrack::Tracker::create(options);
  }
  if (!tracker.ok()) return tracker.status();
  if (oracle) {
    auto labels = hotrack::OracleLabelClassifier::fromSequence(dir);
    if (!labels.ok()) return labels.status();
    (*tracker)->setPartClassifier(std::shared_ptr<hotrack::PartClassifier>(std::move(*labels)));
  }
  if (info.object.shape != hotrack::ObjectShape::kNone) {
    auto object = hotrack::ObjectModel::fromShape(info.object);
    if (!object.ok()) return object.status();
    (*tracker)->setObjectModel(*object);
  }
  if (weight > 0) {
    // The two proposals run on two threads: the tracker makes each of its energies a term
    // object of its own with the factory, here, inside addEnergyTerm.
    const hotrack::ObjectShapeSpec shape = info.object;
    const hotrack::Status added = (*tracker)->addEnergyTerm(
        [table, shape] { return std::make_unique<AboveTable>(table, shape); }, weight);
    if (!added.ok()) return added;
  }
  const std::vector<Eigen::Vector3d> vertices = boxVertices(info.object);
  RunStats stats;
  hotrack::RgbdFrame frame;
  hotrack::TrackResult result;
  for (std::int64_t i = 0; i < source.frameCount(); ++i) {
    hotrack::Status s = source.read(i, &frame);
    if (s.ok()) s = (*tracker)->track(frame.view(), &result);
    if (!s.ok()) return s.withContext("frame " + std::to_string(i));
    ++stats.frames;
    if (result.status == hotrack::TrackStatus::kNoHand) continue;
    stats.tracked += result.status == hotrack::TrackStatus::kTracked;
    hotrack::ScenePose pose;
    pose.hand = result.hand;
    pose.object = result.object;
    const Depths d = depthsOf((*tracker)->handModel(), pose, vertices, table);
    stats.hand_deepest = std::max(stats.hand_deepest, d.hand);
    stats.hand_into += d.hand > 0;
    if (result.has_object && !vertices.empty()) {
      stats.object_deepest = std::max(stats.object_deepest, d.object);
      stats.object_into += d.object > 0;
      stats.object_depth_sum += std::max(0.0, d.object);
    }
    if (truth != nullptr && std::size_t(i) < truth->rows.size()) {
      hotrack::AnnotatedPoints estimate;
      estimate.frame = truth->rows[std::size_t(i)].frame;
      for (int f = 0; f < hotrack::kNumFingertips; ++f)
        estimate.fingertips[std::size_t(f)] = result.fingertips[std::size_t(f)];
      estimate.corners = result.corners;
      auto e = hotrack::evaluateFrame(estimate, truth->rows[std::size_t(i)], info.object);
      if (e.ok() && e->fingertips_mm)
        stats.fingertip_sum += *e->fingertips_mm, ++stats.fingertip_frames;
      if (e.ok() && e->corners_mm) stats.corner_sum += *e->corners_mm, ++stats.corner_frames;
    }
  }
  return stats;
}

// Checks the term's gradient as docs/api.md advises, at a pose that puts the hand and the
// object partly into the table (a wrong gradient would make the tracker fight the term).
bool checkTerm(const Plane& table, const hotrack::SequenceInfo& info) {
  auto model = hotrack::HandModel::defaultModel(info.hand_side, info.hand_scale);
  if (!model.ok()) return false;
  auto object = info.object.shape == hotrack::ObjectShape::kNone
                    ? hotrack::Expected<hotrack::ObjectModel>(hotrack::ObjectModel())
                    : hotrack::ObjectModel::fromShape(info.object);
  if (!object.ok()) return false;
  const Eigen::Vector3d ahead(0, 0, 600);  // a point in front of the camera, moved onto the table
  const Eigen::Vector3d on_table = ahead - table.height(ahead) * table.normal;
  hotrack::ScenePose pose;
  pose.hand.translation = on_table + 5.0 * table.normal;  // the wrist 5 mm above the table
  pose.hand.angles[4] = 0.6;                              // index MCP flexion
  pose.object = hotrack::RigidPose::fromAxisAngle(Eigen::Vector3d(0.3, 0.4, 0.1),
                                                  on_table + Eigen::Vector3d(80, 0, 0));
  hotrack::EnergyInputs inputs;
  inputs.hand_model = &*model;
  inputs.object_model = &*object;
  inputs.previous = inputs.before_previous = pose;
  AboveTable term(table, info.object);
  double value = 0;
  hotrack::Status s = term.evaluate(inputs, pose, &value, nullptr);
  auto report = hotrack::checkGradient(term, inputs, pose);
  if (s.ok()) s = report.status();
  if (!s.ok()) {
    std::fprintf(stderr, "gradient check: %s\n", s.toString().c_str());
    return false;
  }
  std::printf(
      "gradient check (E = %.0f mm² at a pose partly in the table): %s, largest relative "
      "error %.1e\n",
      value, report->passed ? "passed" : "FAILED", report->max_relative_error);
  if (!report->passed) std::fprintf(stderr, "%s", report->summary().c_str());
  return report->passed;
}

int fail(const hotrack::Status& s) {
  std::fprintf(stderr, "custom_term: %s\n", s.toString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A term of one's own in the tracker, AboveTable (nothing goes through the table): "
               "checks its gradient, tracks a sequence without and with it, and prints how far "
               "the hand and the object went into the table."};
  app.footer(
      "custom_term [FRAMES]: generates the first FRAMES frames of the Grasp1 benchmark (a hand\n"
      "  reaching for a box on a table) into a temporary directory, removed afterwards, and uses\n"
      "  its table and its true part labels.\n"
      "custom_term SEQUENCE_DIR NX NY NZ D: your recording and your table, the points x with\n"
      "  n.x = D in the camera frame.");
  std::string input;
  double nx = 0, ny = 0, nz = 0, d = 0;
  app.add_option("FRAMES|SEQUENCE_DIR", input,
                 "Alone, FRAMES: frames of Grasp1 to generate and track; 1 to 100000, default "
                 "120. Followed by NX NY NZ D: the recorded sequence's directory");
  CLI::Option* nx_option =
      app.add_option("NX", nx, "The table's normal n, x; camera frame, pointing up out of the "
                               "table; any length but not zero (it is normalised)");
  app.add_option("NY", ny, "The table's normal n, y");
  app.add_option("NZ", nz, "The table's normal n, z");
  CLI::Option* d_option =
      app.add_option("D", d, "The table's offset: its points x have n.x = D, mm (for the n "
                             "given, scaled with it)");
  int frames = 120;
  Plane table;
  try {
    app.parse(argc, argv);
    if (nx_option->count() == 0 && !input.empty()) {
      std::string text = input;
      const std::string bad = CLI::Range(1, 100000)(text);
      if (!bad.empty())
        throw CLI::ValidationError("FRAMES", bad + " (a SEQUENCE_DIR is followed by NX NY NZ D)");
      frames = std::stoi(input);
    } else if (nx_option->count() > 0) {
      if (d_option->count() == 0)
        throw CLI::ValidationError("D", "SEQUENCE_DIR needs all four of NX NY NZ D after it");
      table.normal = Eigen::Vector3d(nx, ny, nz);
      table.offset = d;
      const double n = table.normal.norm();
      if (!(n > 0) || !std::isfinite(n))
        throw CLI::ValidationError("NX NY NZ", "the table's normal must be finite and not zero");
      if (!std::isfinite(table.offset)) throw CLI::ValidationError("D", "must be finite");
      table.normal /= n;
      table.offset /= n;
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  std::string dir;
  std::error_code ignored;  // removing the generated directory is best effort
  const bool generated = nx_option->count() == 0;
  if (generated) {
    auto script = hotrack::BenchmarkScript::create(hotrack::BenchmarkSequence::kGrasp1);
    if (!script.ok()) return fail(script.status());
    // The table: the script's background plane that does not face the camera (the other one is
    // the wall), its normal turned toward the hand.
    const std::vector<hotrack::RenderPlane>& planes = script->planes();
    auto it = std::min_element(planes.begin(), planes.end(), [](const auto& a, const auto& b) {
      return std::abs(a.normal.z()) < std::abs(b.normal.z());
    });
    if (it == planes.end()) return fail(hotrack::notFound("Grasp1 has no table"));
    table.normal = it->normal;
    table.offset = it->offset_mm;
    auto first = script->stateAt(0.0);
    if (!first.ok()) return fail(first.status());
    if (table.height(first->hand_pose.translation) < 0) {
      table.normal = -table.normal;
      table.offset = -table.offset;
    }
    // A fresh directory of this process's own, removed at the end.
    dir = (std::filesystem::temp_directory_path() /
           ("hotrack_custom_term_" + std::to_string(::getpid())))
              .string();
    std::filesystem::remove_all(dir, ignored);
    hotrack::BenchmarkOptions options;
    options.frames = frames;
    std::printf("writing %d frames of Grasp1 to %s\n", frames, dir.c_str());
    const hotrack::Status s =
        hotrack::writeBenchmarkSequence(hotrack::BenchmarkSequence::kGrasp1, dir, options);
    if (!s.ok()) return fail(s);
  } else {
    dir = input;
  }
  std::printf("table: n = (%.3f, %.3f, %.3f), n·x = %.1f mm\n", table.normal.x(), table.normal.y(),
              table.normal.z(), table.offset);

  auto source = hotrack::ImageSequenceSource::open(dir);
  if (!source.ok()) return fail(source.status());
  if (!checkTerm(table, (*source)->info())) return 1;
  auto truth = (*source)->readGroundTruth();
  const hotrack::PointTable* gt = truth.ok() ? &*truth : nullptr;

  // E is in mm² and the tracker's E_a about 0–1 (normalised): 3 mm into the table costs 0.9.
  const double weight = 0.1;
  for (double w : {0.0, weight}) {
    auto stats = track(dir, **source, gt, table, w, generated);
    if (!stats.ok()) {
      if (generated) std::filesystem::remove_all(dir, ignored);
      return fail(stats.status());
    }
    const RunStats& r = *stats;
    std::printf("%s: %d frames, %d tracked\n", w > 0 ? "with above_table (weight 0.1)" : "without",
                r.frames, r.tracked);
    std::printf("  hand:   into its margin above the table in %d frames, deepest %.1f mm\n",
                r.hand_into, r.hand_deepest);
    if (r.object_deepest > -1e9) {
      std::printf("  object: below the table in %d frames, deepest %.1f mm, mean %.2f mm\n",
                  r.object_into, r.object_deepest,
                  r.frames > 0 ? r.object_depth_sum / r.frames : 0.0);
    }
    if (r.fingertip_frames > 0)
      std::printf("  error:  fingertips %.1f mm", r.fingertip_sum / r.fingertip_frames);
    if (r.corner_frames > 0)
      std::printf(", object corners %.1f mm", r.corner_sum / r.corner_frames);
    if (r.fingertip_frames > 0 || r.corner_frames > 0) std::printf("\n");
  }
  if (generated) std::filesystem::remove_all(dir, ignored);
  return 0;
}
