// The renderer with the mesh hand: its silhouette against the capsule hand's at the same pose,
// its labels and depths, the forearm still a primitive, the scene errors; and a picture of it
// (/tmp/hotrack_mesh_hand.png) to look at.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "hotrack/hand_model.h"
#include "hotrack/mesh_hand.h"
#include "hotrack/render.h"

namespace hotrack {
namespace {

CameraIntrinsics testCamera() {
  CameraIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = 224.5;
  c.fy = 230.5;
  c.cx = 159.5;
  c.cy = 119.5;
  return c;
}

MeshHand loadMesh(HandSide side) {
  const std::string path = std::string(HOTRACK_TEST_SOURCE_DIR) +
                           "/models/meshes/webxr-generic-hand/" +
                           (side == HandSide::kLeft ? "left.glb" : "right.glb");
  Expected<MeshHand> mesh = MeshHand::load(path);
  EXPECT_TRUE(mesh.ok()) << mesh.status().toString();
  return *mesh;
}

// The LibHand hand (models/meshes/libhand, CC-BY 3.0): a right hand only; the left is its
// reflection.
MeshHand loadLibHand(HandSide side) {
  const std::string path =
      std::string(HOTRACK_TEST_SOURCE_DIR) + "/models/meshes/libhand/right.glb";
  Expected<MeshHand> mesh = MeshHand::load(path);
  EXPECT_TRUE(mesh.ok()) << mesh.status().toString();
  return side == HandSide::kLeft ? mesh->mirrored() : *mesh;
}

struct Image {
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
};

Image render(Renderer* renderer, const RenderScene& scene) {
  Image image;
  const Status s = renderer->render(scene, &image.frame, &image.labels);
  EXPECT_TRUE(s.ok()) << s.toString();
  return image;
}

HandPose frontalPose() {
  HandPose pose;
  // Palm toward the camera, fingers up (image −y): hand x → camera x, y → −y, z → −z.
  pose.rotation << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  pose.translation = Eigen::Vector3d(0, 60, 450);
  return pose;
}

// The frontal pose turned by up to ±0.6 rad about each axis, with random angles within the
// limits: the hand stays in view, seen from many sides.
HandPose randomPose(const HandModel& model, std::mt19937* rng) {
  HandPose pose = frontalPose();
  std::uniform_real_distribution<double> turn(-0.6, 0.6);
  const Eigen::Vector3d axis_angle(turn(*rng), turn(*rng), turn(*rng));
  pose.rotation = Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix() *
                  pose.rotation;
  for (int i = 0; i < kHandNumAngles; ++i) {
    std::uniform_real_distribution<double> angle(model.limit(i).lower, model.limit(i).upper);
    pose.angles[i] = angle(*rng);
  }
  return pose;
}

double iou(const Image& a, const Image& b) {
  int both = 0, either = 0;
  const std::size_t n = a.labels.size();
  for (std::size_t i = 0; i < n; ++i) {
    const bool in_a = a.frame.depthData()[i] != 0, in_b = b.frame.depthData()[i] != 0;
    both += in_a && in_b;
    either += in_a || in_b;
  }
  return either > 0 ? double(both) / either : 0.0;
}

cv::Mat colourImage(Image& image, const CameraIntrinsics& camera) {
  return cv::Mat(camera.height, camera.width, CV_8UC3, image.frame.colorData()).clone();
}

// Labels as colours, for looking at.
cv::Mat labelImage(const Image& image, int width, int height) {
  static const cv::Vec3b kColours[] = {{0, 0, 0},     {90, 90, 90},  {200, 200, 200},
                                       {0, 0, 255},   {0, 200, 255}, {0, 255, 0},
                                       {255, 200, 0}, {255, 0, 200}, {255, 0, 0}};
  cv::Mat out(height, width, CV_8UC3);
  for (int i = 0; i < width * height; ++i)
    out.at<cv::Vec3b>(i / width, i % width) = kColours[image.labels[i] % 9];
  return out;
}

// Silhouette IoU of a mesh hand against the capsule hand: min and mean per side (right, left).
struct SilhouetteIou {
  double worst[2] = {1, 1};
  double mean[2] = {0, 0};
};

// The mesh hand of each side, posed like the capsule hand, against it: silhouette IoU over
// an open frontal pose and seven random ones, every label seen in the frontal one, labels
// agreeing with depth, depths within the keypoints' range; writes two pictures to look at.

SilhouetteIou silhouetteAgainstTheCapsuleHand(MeshHand (*load)(HandSide), const char* name,
                                              const std::string& path,
                                              const std::string& posed_path) {
  SilhouetteIou result;
  const CameraIntrinsics camera = testCamera();
  Renderer renderer = Renderer::create(camera).value();
  std::mt19937 rng(5);
  std::vector<cv::Mat> rows, posed;
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    SCOPED_TRACE(handSideName(side));
    const HandModel model = *HandModel::defaultModel(side);
    const MeshHand mesh = load(side);
    EXPECT_EQ(mesh.side(), side);
    double worst_iou = 1, sum_iou = 0;
    const int num_poses = 8;
    for (int trial = 0; trial < num_poses; ++trial) {
      RenderScene scene;
      scene.hand_model = &model;
      scene.hand_pose = trial == 0 ? frontalPose() : randomPose(model, &rng);
      scene.draw_forearm = false;  // the hands alone
      Image capsule = render(&renderer, scene);
      scene.hand_mesh = &mesh;
      Image meshed = render(&renderer, scene);
      const double overlap = iou(capsule, meshed);
      worst_iou = std::min(worst_iou, overlap);
      sum_iou += overlap;

      // Depths where the hand is: within its keypoints' depth range ± 30 mm.
      HandKinematics kin;
      EXPECT_TRUE(model.evaluate(scene.hand_pose, &kin, false).ok());
      double z_min = 1e9, z_max = -1e9;
      for (const Eigen::Vector3d& k : kin.keypoints) {
        z_min = std::min(z_min, k.z());
        z_max = std::max(z_max, k.z());
      }
      std::set<int> labels;
      int disagreeing = 0, out_of_range = 0;
      for (std::size_t i = 0; i < meshed.labels.size(); ++i) {
        const int depth = meshed.frame.depthData()[i];
        disagreeing += (depth == 0) != (meshed.labels[i] == 0);  // labels agree with depth
        if (depth == 0) continue;
        labels.insert(meshed.labels[i]);
        out_of_range += !(depth > z_min - 30 && depth < z_max + 30);
      }
      EXPECT_EQ(disagreeing, 0) << "pixels where labels and depth disagree, pose " << trial;
      EXPECT_EQ(out_of_range, 0) << "pixels outside the hand's depth range, pose " << trial;
      if (trial == 0) {
        // The open hand, palm to the camera: every part is seen.
        EXPECT_EQ(labels, (std::set<int>{2, 3, 4, 5, 6, 7}));
        cv::Mat row;
        cv::hconcat(std::vector<cv::Mat>{colourImage(capsule, camera), colourImage(meshed, camera),
                                         labelImage(meshed, camera.width, camera.height)},
                    row);
        rows.push_back(row);
      } else {
        EXPECT_GE(labels.size(), 3u);  // some parts may hide behind others
        if (trial <= 3) {
          cv::Mat pair;
          cv::hconcat(
              std::vector<cv::Mat>{colourImage(capsule, camera), colourImage(meshed, camera),
                                   labelImage(meshed, camera.width, camera.height)},
              pair);
          posed.push_back(pair);
        }
      }
    }
    const int s = side == HandSide::kRight ? 0 : 1;
    result.worst[s] = worst_iou;
    result.mean[s] = sum_iou / num_poses;
    std::printf(
        "[ measured ] %s %s: mesh/capsule silhouette IoU min %.3f, mean %.3f over %d poses\n", name,
        handSideName(side), worst_iou, sum_iou / num_poses, num_poses);
  }
  cv::Mat picture;
  cv::vconcat(rows, picture);
  EXPECT_TRUE(cv::imwrite(path, picture));
  cv::vconcat(posed, picture);
  EXPECT_TRUE(cv::imwrite(posed_path, picture));
  std::printf(
      "[ picture  ] %s (open hands), %s (random poses): capsule hand, %s mesh hand, mesh "
      "labels; right then left\n",
      path.c_str(), posed_path.c_str(), name);
  return result;
}

TEST(MeshRender, SilhouetteLabelsAndDepthAgainstTheCapsuleHand) {
  const SilhouetteIou iou = silhouetteAgainstTheCapsuleHand(
      loadMesh, "WebXR", "/tmp/hotrack_mesh_hand.png", "/tmp/hotrack_mesh_hand_poses.png");
  for (int s = 0; s < 2; ++s) {
    SCOPED_TRACE(s == 0 ? "right" : "left");
    // Measured: min 0.830 / 0.844, mean 0.881 / 0.884 (right / left). The two surfaces differ
    // by design (a real hand's webs, thenar and knuckles against capsules and a slab).
    EXPECT_GT(iou.worst[s], 0.75);
    EXPECT_GT(iou.mean[s], 0.8);
  }
}

// The held-out hand geometry: the LibHand mesh (right.glb, and its reflection for the left
// hand) overlaps the capsule hand about as well as the WebXR hand does.
TEST(MeshRender, LibHandSilhouetteLabelsAndDepthAgainstTheCapsuleHand) {
  const SilhouetteIou iou = silhouetteAgainstTheCapsuleHand(
      loadLibHand, "LibHand", "/tmp/hotrack_libhand.png", "/tmp/hotrack_libhand_poses.png");
  for (int s = 0; s < 2; ++s) {
    SCOPED_TRACE(s == 0 ? "right" : "left");
    // Measured: min 0.808 / 0.796, mean 0.836 / 0.828 (right / left), against WebXR's 0.830 /
    // 0.844 and 0.881 / 0.884: LibHand's hand is fleshier (palm skin 1.47 times its MCP breadth
    // at the knuckles, WebXR's 1.35–1.43, the capsule hand's 1.33; fuller thumb–index web).
    EXPECT_GT(iou.worst[s], 0.74);
    EXPECT_GT(iou.mean[s], 0.78);
  }
}

TEST(MeshRender, ForearmStaysAPrimitiveAndNearerSurfacesWin) {
  const HandModel model;
  const MeshHand mesh = loadMesh(HandSide::kRight);
  Renderer renderer = Renderer::create(testCamera()).value();
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_mesh = &mesh;
  scene.hand_pose = frontalPose();
  scene.planes.push_back(RenderPlane());  // a wall at 900 mm, behind the hand
  // A sphere in front of the palm covers part of the hand.
  scene.object.shape = ObjectShape::kSphere;
  scene.object.size_mm = Eigen::Vector3d(40, 0, 0);
  scene.cam_from_object.translation = Eigen::Vector3d(0, 0, 380);
  const Image image = render(&renderer, scene);
  std::set<int> labels(image.labels.begin(), image.labels.end());
  for (int label : {0, 1, 2, 8}) EXPECT_TRUE(labels.count(label)) << label;
  const std::size_t centre = 120 * 320 + 160;
  EXPECT_EQ(image.labels[centre], 8);  // the sphere, not the palm behind it
  EXPECT_NEAR(image.frame.depthData()[centre], 360, 1);
}

TEST(MeshRender, SceneErrors) {
  const HandModel right;
  const MeshHand left_mesh = loadMesh(HandSide::kLeft);
  EXPECT_EQ(left_mesh.side(), HandSide::kLeft);
  EXPECT_EQ(left_mesh.vertexCount(), 1360);
  EXPECT_EQ(left_mesh.triangleCount(), 2314);
  RenderScene scene;
  scene.hand_mesh = &left_mesh;
  Status s = scene.validate();
  EXPECT_NE(s.message().find("scene.hand_mesh"), std::string::npos) << s.toString();
  scene.hand_model = &right;
  s = scene.validate();
  EXPECT_NE(s.message().find("left hand"), std::string::npos) << s.toString();
  EXPECT_FALSE(MeshHand::load("/nonexistent.glb").ok());
}

}  // namespace
}  // namespace hotrack
