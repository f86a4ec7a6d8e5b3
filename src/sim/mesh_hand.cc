// Reads the skinned hand mesh from a .glb with tinygltf and checks everything it indexes, so a
// corrupt file is an error here and never an out-of-range read later.
#include "sim/mesh_hand.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cstring>
#include <fstream>
#include <map>
#include <utility>

#include "hotrack/scene.h"
#include "sim/tinygltf_config.h"

namespace hotrack::internal {

namespace {

constexpr std::array<const char*, kMeshHandNumJoints> kJointNames = {{
    "wrist",
    "thumb-metacarpal",
    "thumb-phalanx-proximal",
    "thumb-phalanx-distal",
    "thumb-tip",
    "index-finger-metacarpal",
    "index-finger-phalanx-proximal",
    "index-finger-phalanx-intermediate",
    "index-finger-phalanx-distal",
    "index-finger-tip",
    "middle-finger-metacarpal",
    "middle-finger-phalanx-proximal",
    "middle-finger-phalanx-intermediate",
    "middle-finger-phalanx-distal",
    "middle-finger-tip",
    "ring-finger-metacarpal",
    "ring-finger-phalanx-proximal",
    "ring-finger-phalanx-intermediate",
    "ring-finger-phalanx-distal",
    "ring-finger-tip",
    "pinky-finger-metacarpal",
    "pinky-finger-phalanx-proximal",
    "pinky-finger-phalanx-intermediate",
    "pinky-finger-phalanx-distal",
    "pinky-finger-tip",
}};

int fingerOfJoint(int joint) {
  if (joint <= 0) return -1;
  return joint < 5 ? 0 : joint / 5;
}

// The label of the skin joint that dominates a triangle. The wrist and the metacarpals of the
// index to pinky fingers lie inside the palm: palm. The thumb's metacarpal (and so the thenar
// eminence it carries) is thumb, because our HandModel's thumb starts at the CMC joint: its
// metacarpal is a thumb bone (label kThumb) there too.
PartLabel jointLabel(int joint) {
  const int finger = fingerOfJoint(joint);
  if (finger < 0) return PartLabel::kPalm;
  if (finger > 0 && joint == firstMeshJoint(finger)) return PartLabel::kPalm;
  return static_cast<PartLabel>(static_cast<int>(PartLabel::kThumb) + finger);
}

Status fileError(const std::string& path, const std::string& what) {
  return parseError(path + ": " + what);
}

// One component at p (unaligned) as a double; false for a type the mesh never needs.
bool componentValue(const unsigned char* p, int type, bool normalized, double* value) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, sizeof f);
      *value = f;
      return true;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      *value = *p / (normalized ? 255.0 : 1.0);
      return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t s;
      std::memcpy(&s, p, sizeof s);
      *value = s / (normalized ? 65535.0 : 1.0);
      return true;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t u;
      std::memcpy(&u, p, sizeof u);
      *value = u;
      return true;
    }
    default: return false;
  }
}

// Accessor `index` as `components` doubles per element, converted from its component type
// (normalised integers to [0, 1], as glTF defines them). Checks every index and byte range.
Status readAccessor(const tinygltf::Model& model, int index, int components,
                    const std::string& what, const std::string& path, std::vector<double>* out) {
  if (index < 0 || index >= int(model.accessors.size()))
    return fileError(path, what + ": accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
  if (a.sparse.isSparse) return fileError(path, what + ": sparse accessors are not supported");
  if (tinygltf::GetNumComponentsInType(std::uint32_t(a.type)) != components)
    return fileError(path,
                     what + ": " + std::to_string(components) + " components expected per element");
  const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
  if (a.bufferView < 0 || a.bufferView >= int(model.bufferViews.size()) || size <= 0)
    return fileError(path, what + ": no buffer view or an unknown component type");
  const tinygltf::BufferView& view = model.bufferViews[std::size_t(a.bufferView)];
  if (view.buffer < 0 || view.buffer >= int(model.buffers.size()))
    return fileError(path, what + ": buffer view without a buffer");
  const std::vector<unsigned char>& data = model.buffers[std::size_t(view.buffer)].data;
  const int stride = a.ByteStride(view);
  const std::size_t element = std::size_t(size) * std::size_t(components);
  const std::size_t begin = view.byteOffset + a.byteOffset;
  // count is bounded by the buffer first, so the products below cannot overflow.
  if (stride <= 0 || a.count == 0 || a.count > data.size() ||
      begin + std::size_t(stride) * (a.count - 1) + element > view.byteOffset + view.byteLength ||
      view.byteOffset + view.byteLength > data.size())
    return fileError(path, what + ": accessor runs past its buffer");
  out->resize(a.count * std::size_t(components));
  for (std::size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = data.data() + begin + i * std::size_t(stride);
    for (int c = 0; c < components; ++c, p += size) {
      double v = 0;
      if (!componentValue(p, a.componentType, a.normalized, &v))
        return fileError(path, what + ": unsupported component type");
      (*out)[i * std::size_t(components) + std::size_t(c)] = v;
    }
  }
  return Status();
}

// The first triangle primitive of a skinned node's mesh, and that node's skin.
Status findSkinnedPrimitive(const tinygltf::Model& model, const std::string& path,
                            const tinygltf::Primitive** primitive, const tinygltf::Skin** skin) {
  if (model.skins.empty()) return fileError(path, "the mesh has no skin");
  int mesh = -1, skin_index = -1;
  for (const tinygltf::Node& node : model.nodes) {
    if (node.mesh >= 0 && node.skin >= 0) {
      mesh = node.mesh;
      skin_index = node.skin;
      break;
    }
  }
  if (mesh < 0 || mesh >= int(model.meshes.size()))
    return fileError(path, "no node has a mesh with a skin");
  if (skin_index >= int(model.skins.size()))
    return fileError(path, "skin " + std::to_string(skin_index) + " does not exist");
  for (const tinygltf::Primitive& p : model.meshes[std::size_t(mesh)].primitives) {
    if (p.mode == TINYGLTF_MODE_TRIANGLES && p.indices >= 0) {
      *primitive = &p;
      *skin = &model.skins[std::size_t(skin_index)];
      return Status();
    }
  }
  return fileError(path, "the skinned mesh has no indexed triangles");
}

// Our joint index for each of the skin's joints (by name), and the bind frames.
Status readSkin(const tinygltf::Model& model, const tinygltf::Skin& skin, const std::string& path,
                std::vector<int>* ours, MeshHandData* out) {
  std::map<std::string, int> by_name;
  for (int j = 0; j < kMeshHandNumJoints; ++j) by_name[kJointNames[std::size_t(j)]] = j;
  std::vector<double> ibm;
  HOTRACK_RETURN_IF_ERROR(
      readAccessor(model, skin.inverseBindMatrices, 16, "inverse bind matrices", path, &ibm));
  if (ibm.size() != 16 * skin.joints.size())
    return fileError(path, "one inverse bind matrix per skin joint expected");
  std::array<bool, kMeshHandNumJoints> seen{};
  ours->assign(skin.joints.size(), -1);
  for (std::size_t k = 0; k < skin.joints.size(); ++k) {
    const int node = skin.joints[k];
    if (node < 0 || node >= int(model.nodes.size()))
      return fileError(path, "skin joint " + std::to_string(k) + " is not a node");
    const std::string& name = model.nodes[std::size_t(node)].name;
    const auto it = by_name.find(name);
    if (it == by_name.end())
      return fileError(path, "skin joint \"" + name + "\" is not a WebXR hand joint name");
    if (seen[std::size_t(it->second)])
      return fileError(path, "skin joint \"" + name + "\" appears twice");
    seen[std::size_t(it->second)] = true;
    (*ours)[k] = it->second;
    const Eigen::Matrix4d inverse_bind = Eigen::Map<const Eigen::Matrix4d>(&ibm[16 * k]);
    const Eigen::Matrix4d bind = inverse_bind.inverse();
    if (!bind.allFinite()) return fileError(path, "inverse bind matrix of \"" + name + "\"");
    // Exporters leave scales of 1 ± 1e-7 in these matrices: keep the nearest rotation.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(bind.topLeftCorner<3, 3>(),
                                          Eigen::ComputeFullU | Eigen::ComputeFullV);
    RigidPose& pose = out->bind_from_joint[std::size_t(it->second)];
    pose.rotation = svd.matrixU() * svd.matrixV().transpose();
    pose.translation = 1000.0 * bind.topRightCorner<3, 1>();
  }
  for (int j = 0; j < kMeshHandNumJoints; ++j) {
    if (!seen[std::size_t(j)])
      return fileError(
          path, std::string("the skin has no joint \"") + kJointNames[std::size_t(j)] + "\"");
  }
  return Status();
}

Status readVertices(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                    const std::vector<int>& ours, const std::string& path, MeshHandData* out) {
  const char* names[] = {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"};
  const int components[] = {3, 3, 4, 4};
  std::array<std::vector<double>, 4> values;
  for (int k = 0; k < 4; ++k) {
    const auto it = primitive.attributes.find(names[k]);
    if (it == primitive.attributes.end())
      return fileError(path, std::string("the mesh has no ") + names[k]);
    HOTRACK_RETURN_IF_ERROR(
        readAccessor(model, it->second, components[k], names[k], path, &values[std::size_t(k)]));
  }
  const std::size_t n = values[0].size() / 3;
  for (int k = 1; k < 4; ++k) {
    if (values[std::size_t(k)].size() / std::size_t(components[k]) != n)
      return fileError(path, std::string(names[k]) + " does not have one value per vertex");
  }
  out->positions.resize(n);
  out->normals.resize(n);
  out->joints.resize(n);
  out->weights.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out->positions[i] = 1000.0 * Eigen::Vector3d(&values[0][3 * i]);
    out->normals[i] = Eigen::Vector3d(&values[1][3 * i]).normalized();
    double sum = 0;
    for (std::size_t c = 0; c < 4; ++c) {
      const double joint = values[2][4 * i + c];
      const double weight = values[3][4 * i + c];
      if (!(joint >= 0 && joint < double(ours.size())) || !(weight >= 0))
        return fileError(path, "vertex " + std::to_string(i) + " has a bad joint or weight");
      out->joints[i][c] = std::uint8_t(ours[std::size_t(joint)]);
      out->weights[i][c] = float(weight);
      sum += weight;
    }
    if (!(sum > 1e-6)) return fileError(path, "vertex " + std::to_string(i) + " has no weight");
    for (float& w : out->weights[i]) w = float(w / sum);
  }
  std::vector<double> indices;
  HOTRACK_RETURN_IF_ERROR(readAccessor(model, primitive.indices, 1, "indices", path, &indices));
  if (indices.size() % 3 != 0) return fileError(path, "indices are not whole triangles");
  out->triangles.resize(indices.size() / 3);
  for (std::size_t t = 0; t < out->triangles.size(); ++t) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double v = indices[3 * t + c];
      if (!(v >= 0 && v < double(n)))
        return fileError(path, "triangle " + std::to_string(t) + " indexes past the vertices");
      out->triangles[t][c] = int(v);
    }
  }
  return Status();
}

void labelTriangles(MeshHandData* mesh) {
  mesh->triangle_labels.resize(mesh->triangles.size());
  for (std::size_t t = 0; t < mesh->triangles.size(); ++t) {
    std::array<float, kMeshHandNumJoints> sum{};
    for (int v : mesh->triangles[t]) {
      for (std::size_t c = 0; c < 4; ++c)
        sum[mesh->joints[std::size_t(v)][c]] += mesh->weights[std::size_t(v)][c];
    }
    int best = 0;
    for (int j = 1; j < kMeshHandNumJoints; ++j) {
      if (sum[std::size_t(j)] > sum[std::size_t(best)]) best = j;
    }
    mesh->triangle_labels[t] = static_cast<std::uint8_t>(jointLabel(best));
  }
}

}  // namespace

const char* meshJointName(int joint) {
  return joint >= 0 && joint < kMeshHandNumJoints ? kJointNames[std::size_t(joint)] : "unknown";
}

void mirrorMeshHand(MeshHandData* mesh) {
  const Eigen::Matrix3d m = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (Eigen::Vector3d& p : mesh->positions) p.x() = -p.x();
  for (Eigen::Vector3d& n : mesh->normals) n.x() = -n.x();
  for (std::array<int, 3>& t : mesh->triangles) std::swap(t[1], t[2]);
  for (RigidPose& pose : mesh->bind_from_joint) {
    pose.rotation = m * pose.rotation * m;
    pose.translation.x() = -pose.translation.x();
  }
}

Expected<MeshHandData> loadMeshHand(const std::string& path) {
  if (!std::ifstream(path, std::ios::binary).good())
    return notFound(path + ": cannot open the hand mesh file");
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  bool loaded = false;
  try {
    loaded = loader.LoadBinaryFromFile(&model, &error, &warning, path);
  } catch (const std::exception& e) {  // its JSON parser may throw on malformed text
    error = e.what();
  }
  if (!loaded) return fileError(path, "not a readable glTF binary: " + error);
  const tinygltf::Primitive* primitive = nullptr;
  const tinygltf::Skin* skin = nullptr;
  HOTRACK_RETURN_IF_ERROR(findSkinnedPrimitive(model, path, &primitive, &skin));
  MeshHandData mesh;
  std::vector<int> ours;
  HOTRACK_RETURN_IF_ERROR(readSkin(model, *skin, path, &ours, &mesh));
  HOTRACK_RETURN_IF_ERROR(readVertices(model, *primitive, ours, path, &mesh));
  for (int j = 0; j < kMeshHandNumJoints; ++j) {
    const int finger = fingerOfJoint(j);
    mesh.parents[std::size_t(j)] =
        finger < 0 ? -1 : (j == firstMeshJoint(finger) ? kMeshWrist : j - 1);
  }
  labelTriangles(&mesh);
  return mesh;
}

}  // namespace hotrack::internal
