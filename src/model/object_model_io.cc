// The object model file (format in hotrack/object_model.h), read and written with
// cv::FileStorage. cv::FileStorage throws cv::Exception on malformed content (and on a
// subscript of a node that is not a map): every call into it stays inside a try block here, and
// every node's type is checked before its value is used. Its parsers also recurse without limit
// (a deeply nested file overflows the stack), so the text first passes the project's shared
// guard, io/checked_yaml.h. Together, no content can crash a load.
#include "model/object_model_io.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hotrack/object_model.h"
#include "io/checked_yaml.h"
#include "io/file_check.h"
#include "model/object_fit.h"
#include "core/number_text.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using internal::numberText;

constexpr int kFormatVersion = 1;
constexpr const char* kWhat = "hotrack object model file";  // "not a …", "too large for a …"

// Reads typed values out of cv::FileNodes; every error names the file and the key.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  Status error(const std::string& key, const std::string& what) const {
    return parseError(path_ + ": " + key + ": " + what);
  }
  Status missing(const std::string& key) const {
    return parseError(path_ + ": missing key '" + key + "'");
  }

  Status readInt(const cv::FileNode& node, const std::string& key, int* out) const {
    if (node.isNone()) return missing(key);
    if (!node.isInt()) return error(key, "must be an integer");
    *out = static_cast<int>(node);
    return Status();
  }

  Status readReal(const cv::FileNode& node, const std::string& key, double* out) const {
    if (node.isNone()) return missing(key);
    if (!node.isInt() && !node.isReal()) return error(key, "must be a number");
    *out = static_cast<double>(node);
    if (!std::isfinite(*out)) return error(key, "must be finite");
    return Status();
  }

  Status readString(const cv::FileNode& node, const std::string& key, std::string* out) const {
    if (node.isNone()) return missing(key);
    if (!node.isString()) return error(key, "must be a string");
    *out = static_cast<std::string>(node);
    return Status();
  }

  // A sequence of numbers whose length is one of [min_len, max_len].
  // A lone number stands for a sequence of one (a sphere's "size_mm: 80." reads naturally).
  Status readReals(const cv::FileNode& node, const std::string& key, std::size_t min_len,
                   std::size_t max_len, std::vector<double>* out) const {
    if (node.isNone()) return missing(key);
    if ((node.isInt() || node.isReal()) && min_len <= 1 && max_len >= 1) {
      out->assign(1, 0.0);
      return readReal(node, key + "[0]", &(*out)[0]);
    }
    if ((node.isInt() || node.isReal()) && min_len > 1)
      return error(key, "has 1 value, must have " + std::to_string(min_len));
    if (!node.isSeq()) return error(key, "must be a sequence of numbers");
    const std::size_t n = node.size();
    if (n < min_len || n > max_len) {
      const std::string want = min_len == max_len
                                   ? std::to_string(min_len)
                                   : std::to_string(min_len) + " or " + std::to_string(max_len);
      return error(key, "has " + std::to_string(n) + " values, must have " + want);
    }
    out->assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      HOTRACK_RETURN_IF_ERROR(
          readReal(node[static_cast<int>(i)], key + "[" + std::to_string(i) + "]", &(*out)[i]));
    return Status();
  }

  Status readPoint(const cv::FileNode& node, const std::string& key, bool allow_empty,
                   std::optional<Eigen::Vector3d>* out) const {
    // An absent corner is written [] (an empty node may read as none or as "").
    if (allow_empty && (node.isNone() || (node.isString() && node.string().empty()))) {
      out->reset();
      return Status();
    }
    std::vector<double> v;
    HOTRACK_RETURN_IF_ERROR(readReals(node, key, allow_empty ? 0 : 3, 3, &v));
    if (v.empty()) {
      out->reset();
      return Status();
    }
    if (v.size() != 3)
      return error(key, "has " + std::to_string(v.size()) + " values, must have 3");
    for (std::size_t i = 0; i < 3; ++i)
      if (std::abs(v[i]) > object_fit::kMaxCoordinateMm)
        return error(key + "[" + std::to_string(i) + "]", "beyond 1e6 mm from the origin");
    *out = Eigen::Vector3d(v[0], v[1], v[2]);
    return Status();
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool endsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == suffix;
}

}  // namespace

namespace object_io {

Expected<ModelContent> parseModelText(const std::string& text, const std::string& name) {
  // Size (1 MiB; a 256-Gaussian model takes about 25 kB), emptiness, XML and nesting depth.
  HOTRACK_RETURN_IF_ERROR(internal::checkYamlText(name, text, kWhat));
  const Reader r(name);
  try {
    // From memory: the bytes checked are the bytes parsed; the format is told by the content.
    cv::FileStorage storage(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!storage.isOpened()) return parseError(name + ": not a YAML or JSON file");
    const cv::FileNode root = storage.root();
    if (!root.isMap())
      return parseError(name + ": the top level is not a map of keys (an empty file, or a " +
                        "YAML file without its '%YAML:1.0' header?)");

    int version = 0;
    HOTRACK_RETURN_IF_ERROR(r.readInt(root["format_version"], "format_version", &version));
    if (version != kFormatVersion)
      return r.error("format_version", std::to_string(version) + " is not supported (only " +
                                           std::to_string(kFormatVersion) + ")");

    std::string shape_text;
    HOTRACK_RETURN_IF_ERROR(r.readString(root["shape"], "shape", &shape_text));
    Expected<ObjectShape> shape = parseObjectShape(shape_text);
    if (!shape.ok())
      return r.error("shape", "'" + shape_text + "' is not one of box, cylinder, sphere, none");
    ObjectShapeSpec spec;
    spec.shape = *shape;

    std::array<std::optional<Eigen::Vector3d>, 3> corners;
    if (spec.shape != ObjectShape::kNone) {
      const auto count = static_cast<std::size_t>(spec.sizeCount());
      const cv::FileNode node = root["size_mm"];
      if (node.isSeq() && node.size() != count)
        return r.error("size_mm", "has " + std::to_string(node.size()) + " values, a " +
                                      shape_text + " needs " + std::to_string(count));
      std::vector<double> sizes;
      HOTRACK_RETURN_IF_ERROR(r.readReals(node, "size_mm", count, count, &sizes));
      for (std::size_t i = 0; i < count; ++i) {
        if (!(sizes[i] > 0) || sizes[i] > object_fit::kMaxCoordinateMm)
          return r.error("size_mm[" + std::to_string(i) + "]",
                         numberText(sizes[i], 17) + " must be a positive length in mm, at most 1e6");
        spec.size_mm[static_cast<Eigen::Index>(i)] = sizes[i];
      }
      corners = objectCornersLocal(spec);
    } else {
      const cv::FileNode node = root["corners"];
      if (node.isNone()) return r.missing("corners");
      if (!node.isSeq() || node.size() != 3)
        return r.error("corners", "must be a sequence of 3 points ([x, y, z] or [] if absent)");
      for (int i = 0; i < 3; ++i)
        HOTRACK_RETURN_IF_ERROR(r.readPoint(node[i], "corners[" + std::to_string(i) + "]",
                                            /*allow_empty=*/true, &corners[std::size_t(i)]));
    }

    ObjectFitOptions options;
    HOTRACK_RETURN_IF_ERROR(r.readInt(root["n_gaussians"], "n_gaussians", &options.n_gaussians));
    HOTRACK_RETURN_IF_ERROR(r.readInt(root["seed"], "seed", &options.seed));
    {
      const Status s = options.validate();  // only n_gaussians and seed are set yet
      if (!s.ok()) return parseError(name + ": " + s.message());
    }
    const cv::FileNode fit = root["fit"];
    if (!fit.isNone()) {
      if (!fit.isMap()) return r.error("fit", "must be a map");
      if (!fit["samples_per_gaussian"].isNone())
        HOTRACK_RETURN_IF_ERROR(r.readInt(fit["samples_per_gaussian"], "fit.samples_per_gaussian",
                                          &options.samples_per_gaussian));
      if (!fit["coverage_quantile"].isNone())
        HOTRACK_RETURN_IF_ERROR(r.readReal(fit["coverage_quantile"], "fit.coverage_quantile",
                                           &options.coverage_quantile));
      if (!fit["voxel_mm"].isNone())
        HOTRACK_RETURN_IF_ERROR(r.readReal(fit["voxel_mm"], "fit.voxel_mm", &options.voxel_mm));
      const Status s = options.validate();  // n_gaussians and seed passed: a fit.* field failed
      if (!s.ok()) return parseError(name + ": fit." + s.message());
    }

    const cv::FileNode list = root["gaussians"];
    if (list.isNone()) return r.missing("gaussians");
    if (!list.isSeq()) return r.error("gaussians", "must be a sequence of { mean, sigma } maps");
    if (static_cast<int>(list.size()) != options.n_gaussians)
      return r.error("gaussians", "has " + std::to_string(list.size()) + " entries but " +
                                      "n_gaussians is " + std::to_string(options.n_gaussians));
    std::vector<IsotropicGaussian> gaussians(list.size());
    for (std::size_t i = 0; i < gaussians.size(); ++i) {
      const std::string key = "gaussians[" + std::to_string(i) + "]";
      const cv::FileNode g = list[static_cast<int>(i)];
      if (!g.isMap()) return r.error(key, "must be a map { mean: [x, y, z], sigma: s }");
      std::optional<Eigen::Vector3d> mean;
      HOTRACK_RETURN_IF_ERROR(r.readPoint(g["mean"], key + ".mean", /*allow_empty=*/false, &mean));
      double sigma = 0;
      HOTRACK_RETURN_IF_ERROR(r.readReal(g["sigma"], key + ".sigma", &sigma));
      if (!(sigma > 0) || sigma > object_fit::kMaxCoordinateMm)
        return r.error(key + ".sigma", numberText(sigma, 17) + " must be > 0 mm, at most 1e6");
      gaussians[i].mean = *mean;
      gaussians[i].sigma = sigma;
      gaussians[i].weight = 1.0;
    }
    return ModelContent{spec, options, std::move(gaussians), corners};
  } catch (const cv::Exception& e) {
    return parseError(name + ": malformed YAML/JSON (" + internal::describeParserError(e) + ")");
  } catch (const std::exception& e) {  // e.g. std::bad_alloc
    return parseError(name + ": cannot be read (" + std::string(e.what()) + ")");
  }
}

}  // namespace object_io

Expected<ObjectModel> ObjectModel::load(const std::string& path) {
  {
    const Status usable = internal::checkReadableFile(path, "object model file");
    if (usable.code() == StatusCode::kNotFound)
      return notFound(path + ": no such object model file");
    HOTRACK_RETURN_IF_ERROR(usable);  // a directory, FIFO, link loop, no permission
  }
  std::error_code ec;
  std::string text;
  {
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (ec) return ioError(path + ": cannot be read (" + ec.message() + ")");
    if (bytes > internal::kYamlFileMaxBytes)  // before reading it all; checkYamlText says why
      return parseError(path + ": " + std::to_string(bytes) + " bytes is too large for a " + kWhat +
                        " (at most 1 MiB)");
    std::ifstream in(path, std::ios::binary);
    if (!in) return ioError(path + ": cannot be opened for reading");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (!in.good() && !in.eof()) return ioError(path + ": read failed");
    text = buffer.str();
  }
  Expected<object_io::ModelContent> content = object_io::parseModelText(text, path);
  if (!content.ok()) return content.status();
  return ObjectModel(content->shape, content->options, std::move(content->gaussians),
                     content->corners);
}

Status ObjectModel::save(const std::string& path) const {
  if (empty())
    return Status(StatusCode::kFailedPrecondition,
                  path + ": cannot save an empty object model (no Gaussians)");
  // XML is not written because it is not read (io/checked_yaml.h cannot vet it).
  if (endsWith(path, ".xml"))
    return invalidArgument(path + ": XML object model files are not supported; use .yaml or .json");
  // The text is made in memory and written here, so that a failed write is detected (and
  // reported with the file name) rather than logged by OpenCV.
  int flags = cv::FileStorage::WRITE | cv::FileStorage::MEMORY;
  std::string name = ".yaml";
  if (endsWith(path, ".json")) {
    flags |= cv::FileStorage::FORMAT_JSON;
    name = ".json";
  } else {
    flags |= cv::FileStorage::FORMAT_YAML;
  }
  std::string text;
  try {
    cv::FileStorage out(name, flags);
    if (!out.isOpened()) return ioError(path + ": cannot start the model text");
    out << "format_version" << kFormatVersion;
    out << "shape" << objectShapeName(shape_.shape);
    if (shape_.shape != ObjectShape::kNone) {
      out << "size_mm"
          << "[:";
      for (int i = 0; i < shape_.sizeCount(); ++i) out << shape_.size_mm[i];
      out << "]";
    } else {
      out << "corners"
          << "[";
      for (const std::optional<Eigen::Vector3d>& c : corners_) {
        out << "[:";
        if (c) out << c->x() << c->y() << c->z();
        out << "]";
      }
      out << "]";
    }
    out << "n_gaussians" << gaussianCount();
    out << "seed" << options_.seed;
    out << "fit"
        << "{:";
    out << "samples_per_gaussian" << options_.samples_per_gaussian;
    out << "coverage_quantile" << options_.coverage_quantile;
    out << "voxel_mm" << options_.voxel_mm;
    out << "}";
    out << "gaussians"
        << "[";
    for (const IsotropicGaussian& g : gaussians_) {
      out << "{:"
          << "mean"
          << "[:" << g.mean.x() << g.mean.y() << g.mean.z() << "]";
      out << "sigma" << g.sigma << "}";
    }
    out << "]";
    text = out.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return ioError(path + ": cannot be written (" + e.err + ")");
  } catch (const std::exception& e) {
    return ioError(path + ": cannot be written (" + std::string(e.what()) + ")");
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return ioError(path + ": cannot be opened for writing");
  file << text;
  file.close();
  if (!file) return ioError(path + ": write failed");
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
