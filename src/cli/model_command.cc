// `hotrack model hand|object FILE`: loads a hand or object model file through the library and
// describes it, or prints the loader's error (naming the key) and exits non-zero.
// `--write-default` writes the default model to FILE instead, as a starting point to edit.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "hotrack/hotrack.h"

namespace hotrack_cli {

namespace {

struct ModelOptions {
  std::string kind;
  std::string file;
  bool write_default = false;
};

int fail(const hotrack::Status& status) {
  std::cerr << "hotrack model: " << status.toString() << "\n";
  return 1;
}

int describeHand(const ModelOptions& options) {
  if (options.write_default) {
    auto model = hotrack::HandModel::defaultModel();
    if (!model) return fail(model.status());
    hotrack::Status saved = model->save(options.file);
    if (!saved.ok()) return fail(saved);
    std::printf("wrote the default right hand model to %s\n", options.file.c_str());
    return 0;
  }
  auto model = hotrack::HandModel::load(options.file);
  if (!model) return fail(model.status());
  hotrack::HandKinematics kinematics;
  hotrack::HandPose rest;
  hotrack::Status status = model->evaluate(rest, &kinematics, false);
  if (!status.ok()) return fail(status);
  const double length = (kinematics.fingertip(hotrack::HandFinger::kMiddle) -
                         kinematics.keypoints[0])
                            .norm();
  std::printf("hand model   %s\n", options.file.c_str());
  std::printf("side         %s, scale %.3g\n", hotrack::handSideName(model->side()),
              model->scale());
  std::printf("skeleton     %d bones, %d DOF, %d Gaussians\n", hotrack::kHandNumBones,
              hotrack::kHandNumDofs, hotrack::kHandNumGaussians);
  std::printf("rest pose    wrist to middle fingertip %.1f mm\n", length);
  return 0;
}

int describeObject(const ModelOptions& options) {
  if (options.write_default) {
    hotrack::ObjectShapeSpec box;
    box.shape = hotrack::ObjectShape::kBox;
    box.size_mm = Eigen::Vector3d(60, 40, 100);
    auto model = hotrack::ObjectModel::fromShape(box, hotrack::ObjectFitOptions());
    if (!model) return fail(model.status());
    hotrack::Status saved = model->save(options.file);
    if (!saved.ok()) return fail(saved);
    std::printf("wrote a 60x40x100 mm box model to %s\n", options.file.c_str());
    return 0;
  }
  auto model = hotrack::ObjectModel::load(options.file);
  if (!model) return fail(model.status());
  double smallest = 1e300, largest = 0;
  for (const hotrack::IsotropicGaussian& g : model->localGaussians()) {
    smallest = std::min(smallest, g.sigma);
    largest = std::max(largest, g.sigma);
  }
  std::printf("object model %s\n", options.file.c_str());
  std::printf("shape        %s\n", hotrack::objectShapeName(model->shape().shape));
  std::printf("gaussians    %d, sigma %.1f to %.1f mm\n", model->gaussianCount(), smallest,
              largest);
  return 0;
}

}  // namespace

Command addModelCommand(CLI::App& app) {
  auto options = std::make_shared<ModelOptions>();
  CLI::App* sub = app.add_subcommand(
      "model", "Load a hand or object model file and describe it; non-zero exit if malformed");
  sub->add_option("kind", options->kind, "hand or object")
      ->required()
      ->check(CLI::IsMember({"hand", "object"}));
  sub->add_option("file", options->file, "Model file (YAML or JSON)")->required();
  sub->add_flag("--write-default", options->write_default,
                "Write the default model to FILE instead of reading it");
  return [options] {
    return options->kind == "hand" ? describeHand(*options) : describeObject(*options);
  };
}

}  // namespace hotrack_cli
