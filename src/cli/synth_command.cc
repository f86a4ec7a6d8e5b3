// `hotrack synth benchmark|training`: writes the six scripted benchmark sequences or a training
// set for the hand-part forests, with a progress bar on stderr.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "hotrack/synth.h"

namespace hotrack_cli {

namespace {

struct SynthOptions {
  std::string out;
  std::uint64_t seed = 1;
  int frames = 0;
  std::string noise = "on";
  int count = 0;
  std::vector<std::string> distractors;  // benchmark: person, table
  double person = 0, table_objects = 0;  // training: shares of images
  double hand_mesh_share = 1.0;
  double benchmark_hand_scale = 0.0;      // benchmark: 0 = each script's own           // training: share of images drawn with --hand-mesh
  std::vector<double> hand_scale;         // training: min, max (empty: the library's default)
  std::string hand_mesh;  // a .glb, empty for the capsule hand
  std::string resolution = "320x240";  // benchmark: 320x240 or 640x480
};

int fail(const hotrack::Status& status) {
  std::cerr << "hotrack synth: " << status.toString() << "\n";
  return 1;
}

// Loads --hand-mesh into `out` when one was given.
hotrack::Status loadHandMesh(const SynthOptions& o, std::optional<hotrack::MeshHand>* out) {
  if (o.hand_mesh.empty()) return hotrack::Status();
  auto mesh = hotrack::MeshHand::load(o.hand_mesh);
  if (!mesh) return mesh.status();
  *out = *mesh;
  return hotrack::Status();
}

int runBenchmark(const SynthOptions& o) {
  hotrack::BenchmarkOptions options;
  hotrack::Status loaded = loadHandMesh(o, &options.hand_mesh);
  if (!loaded.ok()) return fail(loaded);
  options.frames = o.frames;
  options.seed = o.seed;
  options.noise = o.noise == "on";
  options.hand_scale = o.benchmark_hand_scale;
  for (const std::string& d : o.distractors) {
    if (d == "person") options.distractor_person = true;
    if (d == "table") options.distractor_table = true;
    if (d == "lookalike") options.distractor_table = options.distractor_lookalike = true;
  }
  if (o.resolution == "640x480") {  // the same field of view, twice the pixels each way
    hotrack::CameraIntrinsics& c = options.camera;
    c.width *= 2, c.height *= 2;
    c.fx *= 2, c.fy *= 2, c.cx *= 2, c.cy *= 2;
  }
  hotrack::Status valid = options.validate();
  if (!valid.ok()) return fail(valid);

  // The frame count of each sequence, for one bar over all six.
  std::int64_t total = 0;
  std::vector<int> counts;
  for (hotrack::BenchmarkSequence kind : hotrack::allBenchmarkSequences()) {
    auto script = hotrack::BenchmarkScript::create(kind);
    if (!script) return fail(script.status());
    counts.push_back(script->sequenceInfo(options).frames);
    total += counts.back();
  }
  Progress progress("hotrack synth", total);
  options.progress = [&progress](const hotrack::SynthProgress& p) {
    progress.update(p.stage, p.done, p.total);
    return true;
  };
  const auto start = std::chrono::steady_clock::now();
  int k = 0;
  for (hotrack::BenchmarkSequence kind : hotrack::allBenchmarkSequences()) {
    const std::string dir = o.out + "/" + hotrack::benchmarkSequenceName(kind);
    hotrack::Status status = hotrack::writeBenchmarkSequence(kind, dir, options);
    if (!status.ok()) {
      progress.finish();
      return fail(status);
    }
    progress.finishStage(counts[k++]);
  }
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %d sequences (%lld frames) to %s in %.1f s\n", hotrack::kNumBenchmarkSequences,
              static_cast<long long>(total), o.out.c_str(), seconds);
  return 0;
}

int runTraining(const SynthOptions& o) {
  hotrack::TrainingSetOptions options;
  hotrack::Status loaded = loadHandMesh(o, &options.hand_mesh);
  if (!loaded.ok()) return fail(loaded);
  options.count = o.count;
  options.seed = o.seed;
  options.person_probability = o.person;
  options.table_objects_probability = o.table_objects;
  options.hand_mesh_probability = o.hand_mesh_share;
  if (o.hand_scale.size() == 2) {
    options.hand_scale_min = o.hand_scale[0];
    options.hand_scale_max = o.hand_scale[1];
  }
  hotrack::Status valid = options.validate();
  if (!valid.ok()) return fail(valid);
  Progress progress("hotrack synth", options.count);
  options.progress = [&progress](const hotrack::SynthProgress& p) {
    progress.update(p.stage, p.done, p.total);
    return true;
  };
  const auto start = std::chrono::steady_clock::now();
  hotrack::Status status = hotrack::writeTrainingSet(o.out, options);
  progress.finish();
  if (!status.ok()) return fail(status);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %d training images to %s in %.1f s\n", options.count, o.out.c_str(), seconds);
  return 0;
}

}  // namespace

Command addSynthCommand(CLI::App& app) {
  auto options = std::make_shared<SynthOptions>();
  CLI::App* sub = app.add_subcommand(
      "synth",
      "Write synthetic data: the six scripted benchmark sequences, or a training set "
      "for the hand-part forests");
  sub->require_subcommand(1);

  CLI::App* benchmark = sub->add_subcommand(
      "benchmark", "Write DIR/Rigid, DIR/Rotate, DIR/Occlusion, DIR/Grasp1, DIR/Grasp2, DIR/Pinch");
  benchmark->add_option("--out", options->out, "Output directory")->required();
  benchmark->add_option("--seed", options->seed, "Seed of the sensor noise (default 1)");
  benchmark
      ->add_option("--frames", options->frames,
                   "Frames per sequence; 0 (default): each script's own length, 300 to 500")
      ->check(CLI::Range(0, 100000));
  benchmark->add_option("--noise", options->noise, "Sensor noise: on (default) or off")
      ->check(CLI::IsMember({"on", "off"}));
  benchmark
      ->add_option("--distractors", options->distractors,
                   "Comma-separated: person (torso, head and the other arm 150-400 mm behind the "
                   "hand), table (things on a table 100-300 mm from the hand), lookalike (table, "
                   "one of the things of the object's colour); default none")
      ->delimiter(',')
      ->check(CLI::IsMember({"person", "table", "lookalike"}));
  const char* mesh_help =
      "Draw the hand as this skinned glTF mesh (.glb with a WebXR hand skin, e.g. "
      "models/meshes/webxr-generic-hand/right.glb) instead of the capsule hand";
  benchmark->add_option("--hand-mesh", options->hand_mesh, mesh_help);
  benchmark
      ->add_option("--hand-scale", options->benchmark_hand_scale,
                   "The hand's scale in every sequence, 0.5 to 2 (default: each script's own, "
                   "0.94-1.08)")
      ->check(CLI::Range(0.5, 2.0));
  benchmark
      ->add_option("--resolution", options->resolution,
                   "320x240 (default) or 640x480: the same field of view at twice the pixels")
      ->check(CLI::IsMember({"320x240", "640x480"}));

  CLI::App* training = sub->add_subcommand(
      "training", "Write a training set (depth, colour, labels in the sequence format) to DIR");
  training->add_option("--out", options->out, "Output directory")->required();
  training->add_option("--count", options->count, "Number of images, 1 to 10000000")
      ->required()
      ->check(CLI::Range(1, 10000000));
  training->add_option("--seed", options->seed, "Seed of everything (default 1)");
  training
      ->add_option("--person", options->person,
                   "Share of images with a person behind the hand, 0 to 1 (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  training
      ->add_option("--table-objects", options->table_objects,
                   "Share of images with a table that get things on it, 0 to 1 (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  training->add_option("--hand-mesh", options->hand_mesh, mesh_help);
  training
      ->add_option("--hand-mesh-share", options->hand_mesh_share,
                   "Share of images drawn with --hand-mesh, the rest with capsules, 0 to 1 "
                   "(default 1)")
      ->check(CLI::Range(0.0, 1.0));
  training
      ->add_option("--hand-scale", options->hand_scale,
                   "MIN,MAX: each image's hand scale drawn in [MIN, MAX], 0.5 to 2 "
                   "(default 0.9,1.1)")
      ->delimiter(',')
      ->expected(2)
      ->check(CLI::Range(0.5, 2.0));

  return [options, benchmark, training] {
    if (benchmark->parsed()) return runBenchmark(*options);
    if (training->parsed()) return runTraining(*options);
    std::cerr << "hotrack synth: give benchmark or training (see --help)\n";
    return 2;
  };
}

}  // namespace hotrack_cli
