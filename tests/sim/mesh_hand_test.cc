// The glTF hand mesh loader: the shipped WebXR hands load whole (counts, skin, every part
// label, consistent bind frames), and every kind of bad file is an error naming the path.
#include "sim/mesh_hand.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "hotrack/mesh_hand.h"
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

// The LibHand hand (models/meshes/libhand/right.glb, converted by scripts/convert-libhand.py
// from LibHand's OGRE mesh, CC-BY 3.0): the held-out hand geometry. It loads through the same
// loader as the WebXR hands: 25 WebXR joints, WebXR's joint frames, a right hand of an adult's
// size without its forearm.
TEST(MeshHand, LoadsTheLibHandHand) {
  const std::string path =
      std::string(HOTRACK_TEST_SOURCE_DIR) + "/models/meshes/libhand/right.glb";
  Expected<MeshHandData> mesh = internal::loadMeshHand(path);
  ASSERT_TRUE(mesh.ok()) << mesh.status().toString();
  // The counts scripts/convert-libhand.py reports (the skin submesh less the forearm).
  EXPECT_EQ(mesh->positions.size(), 32358u);
  EXPECT_EQ(mesh->normals.size(), 32358u);
  EXPECT_EQ(mesh->triangles.size(), 63090u);
  EXPECT_EQ(mesh->triangle_labels.size(), 63090u);
  std::set<int> labels(mesh->triangle_labels.begin(), mesh->triangle_labels.end());
  EXPECT_EQ(labels, (std::set<int>{2, 3, 4, 5, 6, 7}));
  for (const auto& w : mesh->weights) ASSERT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-5);
  // Every one of the 25 joints is in the skin (the loader errs otherwise); the 16 from the
  // wrist out carry skin. Tips have none of their own, and LibHand's palm is one rigid bone:
  // the finger metacarpals carry none either.
  std::set<int> weighted;
  for (std::size_t v = 0; v < mesh->joints.size(); ++v) {
    for (std::size_t c = 0; c < 4; ++c) {
      if (mesh->weights[v][c] > 0) weighted.insert(mesh->joints[v][c]);
    }
  }
  EXPECT_EQ(weighted, (std::set<int>{0, 1, 2, 3, 6, 7, 8, 11, 12, 13, 16, 17, 18, 21, 22, 23}));
  const auto joint = [&](int j) { return mesh->bind_from_joint[std::size_t(j)].translation; };
  // An adult's hand in millimetres: wrist to middle MCP about 98 mm, the middle finger's joints
  // and tip 195 mm from the wrist along its bones (our default hand: 84 and 185 mm), the MCPs
  // of the index and little fingers 58 mm apart.
  double along_middle = 0;
  for (int j : {11, 12, 13, 14}) along_middle += (joint(j) - joint(j == 11 ? 0 : j - 1)).norm();
  EXPECT_GT(along_middle, 170);
  EXPECT_LT(along_middle, 220);
  EXPECT_NEAR((joint(11) - joint(internal::kMeshWrist)).norm(), 98, 5);
  EXPECT_NEAR((joint(6) - joint(21)).norm(), 58, 5);
  // The forearm is gone: no skin farther than the 10 mm kept proximal of the wrist.
  const Eigen::Vector3d distal = (joint(11) - joint(internal::kMeshWrist)).normalized();
  double farthest_back = 0;
  for (const Eigen::Vector3d& p : mesh->positions)
    farthest_back = std::max(farthest_back, -(p - joint(internal::kMeshWrist)).dot(distal));
  EXPECT_GT(farthest_back, 5);
  EXPECT_LT(farthest_back, 15);
  // WebXR's frames: −z along each bone toward the next joint, +y out of the back of the hand
  // (the wrist's +y against the fingers' flexion: a flexed finger curls toward −y).
  for (int j = 1; j < internal::kMeshHandNumJoints; ++j) {
    if (std::string(internal::meshJointName(j)).find("-tip") != std::string::npos) continue;
    const Eigen::Vector3d along = (joint(j + 1) - joint(j)).normalized();
    EXPECT_GT(-mesh->bind_from_joint[std::size_t(j)].rotation.col(2).dot(along), 0.99)
        << internal::meshJointName(j);
  }
  const Eigen::Vector3d back = mesh->bind_from_joint[internal::kMeshWrist].rotation.col(1);
  EXPECT_LT((joint(14) - joint(11)).dot(back), 0);  // the bind pose's fingers are bent a little
  EXPECT_EQ(mesh->parents[5], internal::kMeshWrist);
  Expected<MeshHand> hand = MeshHand::load(path);
  ASSERT_TRUE(hand.ok()) << hand.status().toString();
  EXPECT_EQ(hand->side(), HandSide::kRight);
  EXPECT_EQ(hand->mirrored().side(), HandSide::kLeft);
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
