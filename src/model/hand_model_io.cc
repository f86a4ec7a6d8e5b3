// Hand model files: YAML (or JSON) through cv::FileStorage. Reading checks every key's
// presence and type and names it in the error; HandModelSpec::validate then checks the values.
//
// Layout (all geometry for a right hand at scale 1; a left hand is built as its mirror):
//   format_version: 1
//   side: right | left
//   scale: 1.
//   bones:      16 maps { name, parent, length_mm, width_mm [, origin_mm: [x, y, z],
//                         rest_rotation: [rx, ry, rz]] }   (the last two: bones on the palm)
//   limits:     a map from joint-angle name (handDofName 6–25) to [lower, upper], rad
//   gaussians:  30 maps { bone, offset_mm: [x, y, z], sigma_mm, part, fingertip: 0 | 1 }
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "hotrack/hand_model.h"
#include "io/checked_yaml.h"

namespace fs = std::filesystem;

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

constexpr int kFormatVersion = 1;

using Reader = internal::YamlReader;

Status readBones(const cv::FileNode& root, const Reader& in, std::vector<HandBoneSpec>* bones) {
  cv::FileNode seq;
  HOTRACK_RETURN_IF_ERROR(in.child(root, "bones", "bones", true, &seq));
  if (!seq.isSeq()) return in.error("bones", "must be a sequence of 16 bones");
  if (seq.size() != std::size_t(kHandNumBones))
    return in.error("bones", "has " + std::to_string(seq.size()) + " bones, expected 16");
  for (int i = 0; i < kHandNumBones; ++i) {
    const cv::FileNode node = seq[i];
    const std::string prefix = "bones[" + std::to_string(i) + "].";
    if (!node.isMap()) return in.error(prefix.substr(0, prefix.size() - 1), "must be a map");
    HandBoneSpec bone;
    HOTRACK_RETURN_IF_ERROR(in.field(node, "name", prefix, &bone.name, &Reader::string));
    HOTRACK_RETURN_IF_ERROR(in.field(node, "parent", prefix, &bone.parent, &Reader::string));
    HOTRACK_RETURN_IF_ERROR(in.field(node, "length_mm", prefix, &bone.length_mm, &Reader::real));
    HOTRACK_RETURN_IF_ERROR(in.field(node, "width_mm", prefix, &bone.width_mm, &Reader::real));
    // Only bones attached to the palm have an origin and a rest rotation; on any other bone the
    // keys may be given as zeros, which validate() checks.
    const bool on_palm = bone.parent == "palm";
    cv::FileNode n;
    HOTRACK_RETURN_IF_ERROR(in.child(node, "origin_mm", prefix + "origin_mm", on_palm, &n));
    if (!n.isNone()) HOTRACK_RETURN_IF_ERROR(in.vector3(n, prefix + "origin_mm", &bone.origin_mm));
    HOTRACK_RETURN_IF_ERROR(in.child(node, "rest_rotation", prefix + "rest_rotation", on_palm, &n));
    if (!n.isNone())
      HOTRACK_RETURN_IF_ERROR(in.vector3(n, prefix + "rest_rotation", &bone.rest_rotation));
    bones->push_back(bone);
  }
  return Status();
}

Status readLimits(const cv::FileNode& root, const Reader& in,
                  std::array<HandAngleLimit, kHandNumAngles>* limits) {
  cv::FileNode map;
  HOTRACK_RETURN_IF_ERROR(in.child(root, "limits", "limits", true, &map));
  if (!map.isMap())
    return in.error("limits", "must be a map from joint-angle name to [lower, upper]");
  for (int i = 0; i < kHandNumAngles; ++i) {
    const std::string name = handDofName(kHandNumGlobalDofs + i);
    const std::string key = "limits." + name;
    cv::FileNode n;
    HOTRACK_RETURN_IF_ERROR(in.child(map, name.c_str(), key, true, &n));
    double v[2];
    HOTRACK_RETURN_IF_ERROR(in.reals(n, key, 2, v));
    (*limits)[i] = {v[0], v[1]};
  }
  for (cv::FileNodeIterator it = map.begin(); it != map.end(); ++it) {
    const std::string name = (*it).name();
    bool known = false;
    for (int d = kHandNumGlobalDofs; d < kHandNumDofs; ++d) known = known || name == handDofName(d);
    if (!known) return in.error("limits." + name, "is not a joint angle (see handDofName)");
  }
  return Status();
}

Status readPart(const cv::FileNode& n, const std::string& key, const Reader& in, PartLabel* out) {
  std::string text;
  HOTRACK_RETURN_IF_ERROR(in.string(n, key, &text));
  for (int l = 0; l < kNumPartLabels; ++l) {
    if (text == partLabelName(static_cast<PartLabel>(l))) {
      *out = static_cast<PartLabel>(l);
      return Status();
    }
  }
  return in.error(key, "is '" + text +
                           "': not a part label (palm, thumb, index, middle, ring, "
                           "little)");
}

Status readGaussians(const cv::FileNode& root, const Reader& in,
                     std::vector<HandGaussianSpec>* gaussians) {
  cv::FileNode seq;
  HOTRACK_RETURN_IF_ERROR(in.child(root, "gaussians", "gaussians", true, &seq));
  if (!seq.isSeq()) return in.error("gaussians", "must be a sequence of 30 Gaussians");
  if (seq.size() != std::size_t(kHandNumGaussians))
    return in.error("gaussians", "has " + std::to_string(seq.size()) +
                                     " Gaussians, expected 30 (N_h = 30, paper §5)");
  for (int i = 0; i < kHandNumGaussians; ++i) {
    const cv::FileNode node = seq[i];
    const std::string prefix = "gaussians[" + std::to_string(i) + "].";
    if (!node.isMap()) return in.error(prefix.substr(0, prefix.size() - 1), "must be a map");
    HandGaussianSpec g;
    HOTRACK_RETURN_IF_ERROR(in.field(node, "bone", prefix, &g.bone, &Reader::string));
    HOTRACK_RETURN_IF_ERROR(in.field(node, "offset_mm", prefix, &g.offset_mm, &Reader::vector3));
    HOTRACK_RETURN_IF_ERROR(in.field(node, "sigma_mm", prefix, &g.sigma_mm, &Reader::real));
    cv::FileNode n;
    HOTRACK_RETURN_IF_ERROR(in.child(node, "part", prefix + "part", true, &n));
    HOTRACK_RETURN_IF_ERROR(readPart(n, prefix + "part", in, &g.part));
    int tip = 0;
    HOTRACK_RETURN_IF_ERROR(in.field(node, "fingertip", prefix, &tip, &Reader::integer));
    if (tip != 0 && tip != 1) return in.error(prefix + "fingertip", "must be 0 or 1");
    g.fingertip = tip == 1;
    gaussians->push_back(g);
  }
  return Status();
}

Status readSpec(const cv::FileStorage& storage, const Reader& in, HandModelSpec* spec) {
  const cv::FileNode root = storage.root();
  if (!root.isMap()) return in.error("(root)", "must be a map of keys");

  int version = 0;
  HOTRACK_RETURN_IF_ERROR(in.field(root, "format_version", "", &version, &Reader::integer));
  if (version != kFormatVersion)
    return in.error("format_version",
                    "is " + std::to_string(version) + ": this library reads format_version 1 only");
  std::string side;
  HOTRACK_RETURN_IF_ERROR(in.field(root, "side", "", &side, &Reader::string));
  Expected<HandSide> parsed = parseHandSide(side);
  if (!parsed) return in.error("side", "is '" + side + "': must be 'left' or 'right'");
  spec->side = *parsed;
  HOTRACK_RETURN_IF_ERROR(in.field(root, "scale", "", &spec->scale, &Reader::real));
  HOTRACK_RETURN_IF_ERROR(readBones(root, in, &spec->bones));
  HOTRACK_RETURN_IF_ERROR(readLimits(root, in, &spec->limits));
  return readGaussians(root, in, &spec->gaussians);
}

void writeVector(cv::FileStorage& out, const char* key, const Eigen::Vector3d& v) {
  out << key << "[:" << v.x() << v.y() << v.z() << "]";
}

}  // namespace

Expected<HandModel> HandModel::load(const std::string& path) {
  HandModelSpec spec;
  spec.bones.reserve(kHandNumBones);
  spec.gaussians.reserve(kHandNumGaussians);
  try {
    cv::FileStorage storage;
    HOTRACK_RETURN_IF_ERROR(internal::openCheckedYaml(path, "hand model file", &storage));
    HOTRACK_RETURN_IF_ERROR(readSpec(storage, Reader(path), &spec));
  } catch (const cv::Exception& e) {
    return parseError(path + ": malformed YAML/JSON (" + internal::describeParserError(e) + ")");
  } catch (const std::exception& e) {  // e.g. std::bad_alloc
    return parseError(path + ": cannot be read (" + e.what() + ")");
  }
  Expected<HandModel> model = create(spec);
  if (!model) return parseError(path + ": " + model.status().message());
  return model;
}

Status HandModel::save(const std::string& path) const {
  const HandModelSpec& s = spec();
  try {
    // The format by name, never by OpenCV's guess from the extension: "X.xml" was written as
    // XML, which load() does not read (issue 21 defect 8).
    const bool json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
    cv::FileStorage out(path, cv::FileStorage::WRITE | (json ? cv::FileStorage::FORMAT_JSON
                                                             : cv::FileStorage::FORMAT_YAML));
    if (!out.isOpened()) return ioError(path + ": cannot open for writing");
    out.writeComment(
        "hotrack hand model: right-hand geometry in mm at scale 1 (a left hand is its mirror "
        "across the hand-local x = 0 plane), angles in rad; see hotrack/hand_model.h");
    out << "format_version" << kFormatVersion;
    out << "side" << handSideName(s.side);
    out << "scale" << s.scale;
    out << "bones"
        << "[";
    for (const HandBoneSpec& bone : s.bones) {
      out << "{";
      out << "name" << bone.name << "parent" << bone.parent;
      out << "length_mm" << bone.length_mm << "width_mm" << bone.width_mm;
      if (bone.parent == "palm") {
        writeVector(out, "origin_mm", bone.origin_mm);
        writeVector(out, "rest_rotation", bone.rest_rotation);
      }
      out << "}";
    }
    out << "]";
    out << "limits"
        << "{";
    for (int i = 0; i < kHandNumAngles; ++i) {
      out << handDofName(kHandNumGlobalDofs + i) << "[:" << s.limits[i].lower << s.limits[i].upper
          << "]";
    }
    out << "}";
    out << "gaussians"
        << "[";
    for (const HandGaussianSpec& g : s.gaussians) {
      out << "{:";
      out << "bone" << g.bone;
      writeVector(out, "offset_mm", g.offset_mm);
      out << "sigma_mm" << g.sigma_mm << "part" << partLabelName(g.part) << "fingertip"
          << (g.fingertip ? 1 : 0);
      out << "}";
    }
    out << "]";
    out.release();
  } catch (const cv::Exception& e) {
    return ioError(path + ": cannot write (" + e.msg + ")");
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
