// sequence.yaml: reading with validation that names the key, and writing.
#include <cmath>
#include <filesystem>
#include <sstream>

#include <opencv2/core.hpp>

#include "hotrack/sequence.h"
#include "io/checked_yaml.h"
#include "io/file_check.h"
#include "core/number_text.h"

namespace fs = std::filesystem;

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using internal::numberText;

using internal::YamlReader;

Status readInfo(const cv::FileStorage& storage, const YamlReader& yaml, SequenceInfo* info) {
  const cv::FileNode root = storage.root();
  if (!root.isMap()) return yaml.error("(root)", "must be a map of keys");
  cv::FileNode n;

  HOTRACK_RETURN_IF_ERROR(yaml.child(root, "format_version", "format_version", true, &n));
  HOTRACK_RETURN_IF_ERROR(yaml.integer(n, "format_version", &info->format_version));
  if (info->format_version != 1)
    return yaml.error("format_version",
                      "is " + std::to_string(info->format_version) +
                          ": this library reads format_version 1 only");

  HOTRACK_RETURN_IF_ERROR(yaml.child(root, "fps", "fps", true, &n));
  HOTRACK_RETURN_IF_ERROR(yaml.real(n, "fps", &info->fps));
  HOTRACK_RETURN_IF_ERROR(yaml.child(root, "depth_scale_mm", "depth_scale_mm", true, &n));
  HOTRACK_RETURN_IF_ERROR(yaml.real(n, "depth_scale_mm", &info->depth_scale_mm));

  cv::FileNode camera;
  HOTRACK_RETURN_IF_ERROR(yaml.child(root, "camera", "camera", true, &camera));
  if (!camera.isMap()) return yaml.error("camera", "must be a map");
  struct IntKey {
    const char* name;
    int* value;
  } int_keys[] = {{"width", &info->camera.width}, {"height", &info->camera.height}};
  for (const IntKey& k : int_keys) {
    const std::string key = std::string("camera.") + k.name;
    HOTRACK_RETURN_IF_ERROR(yaml.child(camera, k.name, key, true, &n));
    HOTRACK_RETURN_IF_ERROR(yaml.integer(n, key, k.value));
  }
  struct RealKey {
    const char* name;
    double* value;
  } real_keys[] = {{"fx", &info->camera.fx},
                   {"fy", &info->camera.fy},
                   {"cx", &info->camera.cx},
                   {"cy", &info->camera.cy}};
  for (const RealKey& k : real_keys) {
    const std::string key = std::string("camera.") + k.name;
    HOTRACK_RETURN_IF_ERROR(yaml.child(camera, k.name, key, true, &n));
    HOTRACK_RETURN_IF_ERROR(yaml.real(n, key, k.value));
  }

  cv::FileNode hand;
  HOTRACK_RETURN_IF_ERROR(yaml.child(root, "hand", "hand", true, &hand));
  if (!hand.isMap()) return yaml.error("hand", "must be a map");
  std::string text;
  HOTRACK_RETURN_IF_ERROR(yaml.child(hand, "side", "hand.side", true, &n));
  HOTRACK_RETURN_IF_ERROR(yaml.string(n, "hand.side", &text));
  auto side = parseHandSide(text);
  if (!side) return yaml.error("hand.side", "is '" + text + "': must be 'left' or 'right'");
  info->hand_side = *side;
  HOTRACK_RETURN_IF_ERROR(yaml.child(hand, "scale", "hand.scale", false, &n));
  if (!n.isNone()) HOTRACK_RETURN_IF_ERROR(yaml.real(n, "hand.scale", &info->hand_scale));
  info->has_hand_scale = !n.isNone();

  cv::FileNode object;
  HOTRACK_RETURN_IF_ERROR(yaml.child(root, "object", "object", false, &object));
  if (!object.isNone()) {
    if (!object.isMap()) return yaml.error("object", "must be a map");
    HOTRACK_RETURN_IF_ERROR(yaml.child(object, "shape", "object.shape", false, &n));
    if (!n.isNone()) {
      HOTRACK_RETURN_IF_ERROR(yaml.string(n, "object.shape", &text));
      auto shape = parseObjectShape(text);
      if (!shape)
        return yaml.error("object.shape", "is '" + text + "': must be box, cylinder or sphere");
      info->object.shape = *shape;
      if (info->object.sizeCount() > 0) {
        HOTRACK_RETURN_IF_ERROR(yaml.child(object, "size_mm", "object.size_mm", true, &n));
        HOTRACK_RETURN_IF_ERROR(
            yaml.reals(n, "object.size_mm", info->object.sizeCount(), info->object.size_mm.data()));
      }
    }
    cv::FileNode low, high;
    HOTRACK_RETURN_IF_ERROR(yaml.child(object, "hsv_low", "object.hsv_low", false, &low));
    HOTRACK_RETURN_IF_ERROR(yaml.child(object, "hsv_high", "object.hsv_high", false, &high));
    if (low.isNone() != high.isNone())
      return yaml.error(low.isNone() ? "object.hsv_low" : "object.hsv_high",
                        "is missing: give both hsv_low and hsv_high or neither");
    if (!low.isNone()) {
      info->has_hsv = true;
      for (auto [node, key, values] : {std::make_tuple(low, "object.hsv_low", &info->hsv_low),
                                       std::make_tuple(high, "object.hsv_high", &info->hsv_high)}) {
        double v[3];
        HOTRACK_RETURN_IF_ERROR(yaml.reals(node, key, 3, v));
        for (int i = 0; i < 3; ++i) {
          if (v[i] != std::floor(v[i]))
            return yaml.error(std::string(key) + "[" + std::to_string(i) + "]",
                              "must be an integer");
          (*values)[i] = static_cast<int>(v[i]);
        }
      }
    }
  }

  HOTRACK_RETURN_IF_ERROR(yaml.child(root, "frames", "frames", true, &n));
  HOTRACK_RETURN_IF_ERROR(yaml.integer(n, "frames", &info->frames));
  if (info->frames < 0 || info->frames > kMaxSequenceFrames)
    return yaml.error("frames", "is " + std::to_string(info->frames) +
                                    ": must be 0 to 100000000 (10^8)");
  return Status();
}

}  // namespace

Status SequenceInfo::validate() const {
  if (format_version != 1)
    return invalidArgument("format_version = " + std::to_string(format_version) + ": must be 1");
  if (!std::isfinite(fps) || fps <= 0 || fps > 10000)
    return invalidArgument("fps = " + numberText(fps) + ": must be in (0, 10000]");
  if (!std::isfinite(depth_scale_mm) || depth_scale_mm <= 0 || depth_scale_mm > 100)
    return invalidArgument("depth_scale_mm = " + numberText(depth_scale_mm) +
                           ": must be in (0, 100]");
  HOTRACK_RETURN_IF_ERROR(camera.validate());
  if (!std::isfinite(hand_scale) || hand_scale < 0.3 || hand_scale > 3)
    return invalidArgument("hand.scale = " + numberText(hand_scale) + ": must be in [0.3, 3]");
  HOTRACK_RETURN_IF_ERROR(object.validate());
  if (has_hsv) {
    const int max_value[3] = {179, 255, 255};
    const char* channel[3] = {"H", "S", "V"};
    for (int i = 0; i < 3; ++i) {
      for (auto [values, key] : {std::make_pair(&hsv_low, "object.hsv_low"),
                                 std::make_pair(&hsv_high, "object.hsv_high")}) {
        const int v = (*values)[i];
        if (v < 0 || v > max_value[i])
          return invalidArgument(std::string(key) + "[" + std::to_string(i) + "] = " +
                                 std::to_string(v) + ": " + channel[i] + " must be 0 to " +
                                 std::to_string(max_value[i]));
      }
    }
  }
  if (frames < 0 || frames > kMaxSequenceFrames)
    return invalidArgument("frames = " + std::to_string(frames) +
                           ": must be 0 to 100000000 (10^8)");
  return Status();
}

Expected<SequenceInfo> readSequenceInfo(const std::string& dir) {
  std::string path = dir + "/sequence.yaml";
  std::error_code ec;
  // Whatever is at sequence.yaml (or else sequence.json) is the description: a directory, FIFO,
  // link loop or unreadable file there is an error saying so (openCheckedYaml), not "not found".
  if (!internal::pathExists(path)) {
    const std::string json = dir + "/sequence.json";
    if (!internal::pathExists(json)) {
      if (!fs::is_directory(dir, ec)) return notFound(dir + ": no such sequence directory");
      return notFound(path + ": file not found (every sequence needs one)");
    }
    path = json;
  }
  SequenceInfo info;
  try {
    cv::FileStorage storage;
    HOTRACK_RETURN_IF_ERROR(internal::openCheckedYaml(path, "sequence description", &storage));
    YamlReader yaml(path);
    HOTRACK_RETURN_IF_ERROR(readInfo(storage, yaml, &info));
  } catch (const cv::Exception& e) {
    return parseError(path + ": malformed YAML/JSON (" + internal::describeParserError(e) + ")");
  }
  Status valid = info.validate();
  if (!valid.ok()) return parseError(path + ": " + valid.message());
  return info;
}

Status writeSequenceInfo(const std::string& dir, const SequenceInfo& info) {
  HOTRACK_RETURN_IF_ERROR(info.validate());
  const std::string path = dir + "/sequence.yaml";
  try {
    cv::FileStorage out(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!out.isOpened()) return ioError(path + ": cannot open for writing");
    out << "format_version" << info.format_version;
    out << "fps" << info.fps;
    out << "depth_scale_mm" << info.depth_scale_mm;
    out << "camera" << "{";
    out << "width" << info.camera.width << "height" << info.camera.height;
    out << "fx" << info.camera.fx << "fy" << info.camera.fy;
    out << "cx" << info.camera.cx << "cy" << info.camera.cy;
    out << "}";
    out << "hand" << "{" << "side" << handSideName(info.hand_side);
    if (info.has_hand_scale || info.hand_scale != 1.0) out << "scale" << info.hand_scale;
    out << "}";
    if (info.object.shape != ObjectShape::kNone || info.has_hsv) {
      out << "object" << "{";
      if (info.object.shape != ObjectShape::kNone) {
        out << "shape" << objectShapeName(info.object.shape);
        out << "size_mm" << "[";
        for (int i = 0; i < info.object.sizeCount(); ++i) out << info.object.size_mm[i];
        out << "]";
      }
      if (info.has_hsv) {
        out << "hsv_low" << "[" << info.hsv_low[0] << info.hsv_low[1] << info.hsv_low[2] << "]";
        out << "hsv_high" << "[" << info.hsv_high[0] << info.hsv_high[1] << info.hsv_high[2]
            << "]";
      }
      out << "}";
    }
    out << "frames" << info.frames;
    out.release();
  } catch (const cv::Exception& e) {
    return ioError(path + ": cannot write (" + e.msg + ")");
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
