// The glTF hand mesh loader: the shipped WebXR hands load whole (counts, skin, every part
// label, consistent bind frames), and every kind of bad file is an error naming the path.
#include "sim/mesh_hand.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "hotrack/scene.h"
#include "support/test_support.h"

namespace hotrack {
namespace {

using internal::MeshHandData;

std::string meshPath(const std::string& file) {
  return std::string(HOTRACK_TEST_SOURCE_DIR) + "/models/meshes/webxr-generic-hand/" + file;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// The shipped file with one string replaced by another of the same length, so the chunk
// lengths in the binary header stay right.
std::string patchedCopy(const hotrack_test::TempDir& dir, const std::string& from,
                        const std::string& to) {
  std::string bytes = readBytes(meshPath("right.glb"));
  const std::size_t at = bytes.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(from.size(), to.size());
  if (at != std::string::npos) bytes.replace(at, from.size(), to);
  const std::string path = dir.file("patched.glb");
  writeBytes(path, bytes);
  return path;
}

TEST(MeshHand, LoadsBothWebXrHands) {
  for (const char* file : {"right.glb", "left.glb"}) {
    SCOPED_TRACE(file);
    Expected<MeshHandData> mesh = internal::loadMeshHand(meshPath(file));
    ASSERT_TRUE(mesh.ok()) << mesh.status().toString();
    EXPECT_EQ(mesh->positions.size(), 1360u);
    EXPECT_EQ(mesh->normals.size(), 1360u);
    EXPECT_EQ(mesh->triangles.size(), 2314u);
    EXPECT_EQ(mesh->triangle_labels.size(), 2314u);
    // Every part of the hand but the arm, and nothing else.
    std::set<int> labels(mesh->triangle_labels.begin(), mesh->triangle_labels.end());
    EXPECT_EQ(labels, (std::set<int>{2, 3, 4, 5, 6, 7}));
    for (const auto& w : mesh->weights) ASSERT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-5);
    // Metres became millimetres: the hand is 15–25 cm long (wrist to middle tip).
    const double length = (mesh->bind_from_joint[14].translation -
                           mesh->bind_from_joint[internal::kMeshWrist].translation)
                              .norm();
    EXPECT_GT(length, 150);
    EXPECT_LT(length, 250);
    EXPECT_EQ(mesh->parents[internal::kMeshWrist], -1);
    EXPECT_EQ(mesh->parents[5], internal::kMeshWrist);  // index metacarpal
    EXPECT_EQ(mesh->parents[8], 7);
    // WebXR's convention: each joint's −z points along its bone, toward the next joint.
    for (int j = 1; j < internal::kMeshHandNumJoints; ++j) {
      if (std::string(internal::meshJointName(j)).find("-tip") != std::string::npos) continue;
      const Eigen::Vector3d along =
          (mesh->bind_from_joint[j + 1].translation - mesh->bind_from_joint[j].translation)
              .normalized();
      EXPECT_GT(-mesh->bind_from_joint[j].rotation.col(2).dot(along), 0.9)
          << internal::meshJointName(j);
    }
  }
}

TEST(MeshHand, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/hand.glb";
  Expected<MeshHandData> mesh = internal::loadMeshHand(path);
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), StatusCode::kNotFound);
  EXPECT_NE(mesh.status().message().find(path), std::string::npos) << mesh.status().toString();
}

TEST(MeshHand, TruncatedAndForeignFilesAreErrors) {
  hotrack_test::TempDir dir("mesh_hand_bad");
  const std::string bytes = readBytes(meshPath("right.glb"));
  ASSERT_GT(bytes.size(), 50000u);
  struct Case {
    std::string name;
    std::string content;
  };
  const Case cases[] = {
      {"truncated_header.glb", bytes.substr(0, 10)},
      {"truncated_json.glb", bytes.substr(0, 600)},
      {"truncated_binary.glb", bytes.substr(0, bytes.size() / 2)},
      {"text.glb", "solid hand\nfacet normal 0 0 1\nendsolid\n"},
      {"empty.glb", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.file(c.name);
    writeBytes(path, c.content);
    Expected<MeshHandData> mesh = internal::loadMeshHand(path);
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.status().message().find(path), std::string::npos) << mesh.status().toString();
  }
}

TEST(MeshHand, NoSkinAndUnknownJointAreErrors) {
  hotrack_test::TempDir dir("mesh_hand_patch");
  {
    // tinygltf ignores an unknown key: the model then has no skin.
    const std::string path = patchedCopy(dir, "\"skins\"", "\"skinz\"");
    Expected<MeshHandData> mesh = internal::loadMeshHand(path);
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.status().message().find("no skin"), std::string::npos)
        << mesh.status().toString();
    EXPECT_NE(mesh.status().message().find(path), std::string::npos);
  }
  {
    const std::string path = patchedCopy(dir, "\"pinky-finger-tip\"", "\"pinky-finger-toe\"");
    Expected<MeshHandData> mesh = internal::loadMeshHand(path);
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.status().message().find("pinky-finger-toe"), std::string::npos)
        << mesh.status().toString();
  }
}

}  // namespace
}  // namespace hotrack
