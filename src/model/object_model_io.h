// model/object_model_io.h — the object model file's parser (private), apart from the file
// reading so that it can be exercised on text in memory (the fuzz tests do).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hotrack/object_model.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {
namespace object_io {

/// What a model file holds (the format is in hotrack/object_model.h).
struct ModelContent {
  ObjectShapeSpec shape;
  ObjectFitOptions options;
  std::vector<IsotropicGaussian> gaussians;
  std::array<std::optional<Eigen::Vector3d>, 3> corners;
};

/// Parses the text of a model file. Every error is kParseError with a message starting with
/// `name` (the file's path) and naming the key. Never throws, whatever the text.
Expected<ModelContent> parseModelText(const std::string& text, const std::string& name);

}  // namespace object_io
}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
