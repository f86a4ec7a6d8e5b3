// The training-image generator (§3): labels with hand parts and the object, the four viewpoint
// classes in equal shares, objects between the thumb and a finger without intersections,
// determinism, and the written set.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <cstring>
#include <set>

#include "hotrack/mesh_hand.h"
#include "hotrack/synth.h"
#include "sim/scripted_geometry.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace hotrack;

namespace {

TrainingSetOptions smallOptions() {
  TrainingSetOptions o;
  o.count = 24;
  o.seed = 5;
  return o;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The distance from p to the segment a–b.
double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

TEST(TrainingOptions, ValidateNamesTheField) {
  TrainingSetOptions o;
  EXPECT_TRUE(o.validate().ok());
  o.count = 0;
  EXPECT_NE(o.validate().message().find("count"), std::string::npos);
  o = TrainingSetOptions();
  o.hand_scale_min = 1.2;
  o.hand_scale_max = 1.1;
  EXPECT_NE(o.validate().message().find("hand_scale_min"), std::string::npos);
  o = TrainingSetOptions();
  o.scripted_fraction = 1.5;
  EXPECT_NE(o.validate().message().find("scripted_fraction"), std::string::npos);
  o = TrainingSetOptions();
  o.max_distance_mm = 100;
  EXPECT_NE(o.validate().message().find("max_distance_mm"), std::string::npos);
  EXPECT_FALSE(TrainingImageGenerator::create(o).ok());
}

TEST(HandViewpoints, ClassifiesTheSideFacingTheCamera) {
  const HandModel right;
  auto left = HandModel::defaultModel(HandSide::kLeft);
  ASSERT_TRUE(left.ok());
  HandPose pose;
  pose.translation = Eigen::Vector3d(0, 0, 500);
  // Palm normal (+z) toward the camera (−z of the camera): front.
  pose.rotation = internal::handAxes(Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(classifyHandViewpoint(right, pose), HandViewpoint::kFront);
  pose.rotation = internal::handAxes(Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(classifyHandViewpoint(right, pose), HandViewpoint::kBack);
  // x = y × z toward the camera: the thumb side of a right hand, the little side of a left.
  pose.rotation = internal::handAxes(Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(-1, 0, 0));
  ASSERT_LT(pose.rotation.col(0).z(), -0.99);
  EXPECT_EQ(classifyHandViewpoint(right, pose), HandViewpoint::kThumbSide);
  EXPECT_EQ(classifyHandViewpoint(*left, pose), HandViewpoint::kLittleSide);
  EXPECT_STREQ(handViewpointName(HandViewpoint::kLittleSide), "little");
}

TEST(TrainingGenerator, ImagesHaveHandPartsObjectsAndAllFourViewpoints) {
  const TrainingSetOptions options = smallOptions();
  auto generator = TrainingImageGenerator::create(options);
  ASSERT_TRUE(generator.ok()) << generator.status().toString();
  const CameraIntrinsics& cam = options.camera;
  std::array<int, kNumHandViewpoints> per_view{};
  int with_object = 0, object_visible = 0, scripted = 0, many_parts = 0;
  TrainingImage image;
  for (int i = 0; i < options.count; ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(generator->generate(i, &image).ok());
    ASSERT_EQ(image.frame.width(), cam.width);
    ASSERT_EQ(image.labels.size(), std::size_t(cam.width) * cam.height);
    EXPECT_EQ(static_cast<int>(image.viewpoint), i % kNumHandViewpoints);
    ++per_view[static_cast<int>(image.viewpoint)];
    scripted += image.from_script ? 1 : 0;
    std::array<int, kNumPartLabels> count{};
    for (std::uint8_t l : image.labels) {
      ASSERT_LT(l, kNumPartLabels);
      ++count[l];
    }
    int hand_parts = 0;
    for (int l = static_cast<int>(PartLabel::kPalm); l <= static_cast<int>(PartLabel::kLittle); ++l)
      hand_parts += count[l] > 0 ? 1 : 0;
    many_parts += hand_parts >= 4 ? 1 : 0;
    EXPECT_GE(hand_parts, 2);
    EXPECT_GT(count[static_cast<int>(PartLabel::kArm)] + count[static_cast<int>(PartLabel::kPalm)],
              0);
    if (image.object.shape == ObjectShape::kNone) continue;
    ++with_object;
    object_visible += count[static_cast<int>(PartLabel::kObject)] > 0 ? 1 : 0;

    // No intersection, and between the thumb and another finger.
    HandKinematics kin;
    ASSERT_TRUE(image.hand_model.evaluate(image.hand_pose, &kin, false).ok());
    double nearest = 1e9;
    for (int f = 1; f < kHandNumFingers; ++f)
      nearest = std::min(nearest, segmentDistance(image.cam_from_object.translation,
                                                  kin.fingertip(HandFinger::kThumb),
                                                  kin.fingertip(static_cast<HandFinger>(f))));
    EXPECT_LT(nearest, 25.0) << "object centre far from every thumb–finger segment";
  }
  for (int v = 0; v < kNumHandViewpoints; ++v) EXPECT_EQ(per_view[v], options.count / 4);
  EXPECT_GT(with_object, options.count / 2);
  EXPECT_GT(object_visible, with_object / 2);
  EXPECT_GT(scripted, 0);
  EXPECT_LT(scripted, options.count);
  EXPECT_GT(many_parts, options.count / 2);
}

TEST(TrainingGenerator, ObjectsNeverIntersectTheRenderedHand) {
  TrainingSetOptions options = smallOptions();
  options.object_probability = 1.0;
  options.noise = false;
  auto generator = TrainingImageGenerator::create(options);
  ASSERT_TRUE(generator.ok());
  TrainingImage image;
  int checked = 0;
  for (int i = 0; i < 16; ++i) {
    ASSERT_TRUE(generator->generate(i, &image).ok());
    if (image.object.shape == ObjectShape::kNone) continue;
    RenderScene scene;
    scene.hand_model = &image.hand_model;
    scene.hand_pose = image.hand_pose;
    scene.forearm_length_mm = 450;
    scene.forearm_width_mm = 58.0 * image.hand_scale;
    HandKinematics kin;
    std::vector<internal::RenderPrimitive> prims;
    ASSERT_TRUE(internal::handSurface(image.hand_model, image.hand_pose, scene, &kin, &prims).ok());
    EXPECT_GE(internal::handShapeDistance(prims, image.object, image.cam_from_object), 0.0)
        << "image " << i;
    EXPECT_EQ(image.hand_model.side(), options.hand_side);
    ++checked;
  }
  EXPECT_GT(checked, 8);
}

// A table adds background pixels inside the tracker's depth cut (150 to 1000 mm) and never
// hides or cuts the hand: every hand-part pixel of the image without the table is still there.
TEST(TrainingGenerator, TablesLieUnderTheHandInsideTheDepthCut) {
  TrainingSetOptions with = smallOptions(), without = smallOptions();
  with.noise = without.noise = false;
  with.table_probability = 1.0;
  without.table_probability = 0.0;
  auto a = TrainingImageGenerator::create(with);
  auto b = TrainingImageGenerator::create(without);
  ASSERT_TRUE(a.ok() && b.ok());
  TrainingImage table, bare;
  int more_background = 0;
  for (int i = 0; i < 16; ++i) {
    ASSERT_TRUE(a->generate(i, &table).ok());
    ASSERT_TRUE(b->generate(i, &bare).ok());
    ASSERT_TRUE(table.hand_pose.translation.isApprox(bare.hand_pose.translation)) << i;
    const std::uint16_t* dt = table.frame.depthData();
    const std::uint16_t* db = bare.frame.depthData();
    int near_background_table = 0, near_background_bare = 0;
    for (std::size_t p = 0; p < table.labels.size(); ++p) {
      const bool hand_part = bare.labels[p] >= std::uint8_t(PartLabel::kPalm) &&
                             bare.labels[p] <= std::uint8_t(PartLabel::kLittle);
      if (hand_part) {
        ASSERT_EQ(table.labels[p], bare.labels[p]) << "image " << i << " pixel " << p;
        ASSERT_EQ(dt[p], db[p]) << "image " << i << " pixel " << p;
      }
      auto near = [](std::uint16_t d) { return d >= 150 && d <= 1000; };
      if (table.labels[p] == std::uint8_t(PartLabel::kBackground) && near(dt[p]))
        ++near_background_table;
      if (bare.labels[p] == std::uint8_t(PartLabel::kBackground) && near(db[p]))
        ++near_background_bare;
    }
    if (near_background_table > near_background_bare + 1000) ++more_background;
  }
  EXPECT_GE(more_background, 12);
  with.table_probability = 1.5;
  EXPECT_NE(with.validate().message().find("table_probability"), std::string::npos);
}

// A person behind the hand and things on the table: more background in the depth cut, the
// hand's own pixels untouched (nothing is placed in front of or into it), the other arm "arm".
TEST(TrainingGenerator, DistractorsAddBackgroundAndLeaveTheHandAlone) {
  TrainingSetOptions with = smallOptions(), without = smallOptions();
  with.noise = without.noise = false;
  with.table_probability = without.table_probability = 1.0;
  with.person_probability = 1.0;
  with.table_objects_probability = 1.0;
  auto a = TrainingImageGenerator::create(with);
  auto b = TrainingImageGenerator::create(without);
  ASSERT_TRUE(a.ok() && b.ok());
  TrainingImage busy, bare;
  int more_background = 0, hand_changed = 0, hand_total = 0;
  for (int i = 0; i < 16; ++i) {
    ASSERT_TRUE(a->generate(i, &busy).ok());
    ASSERT_TRUE(b->generate(i, &bare).ok());
    const std::uint16_t* dt = busy.frame.depthData();
    const std::uint16_t* db = bare.frame.depthData();
    int near_busy = 0;
    for (std::size_t p = 0; p < busy.labels.size(); ++p) {
      const bool hand_part = bare.labels[p] >= std::uint8_t(PartLabel::kPalm) &&
                             bare.labels[p] <= std::uint8_t(PartLabel::kLittle);
      if (hand_part) {
        ++hand_total;
        hand_changed += busy.labels[p] != bare.labels[p] || dt[p] != db[p];
      }
      // Distractor pixels: background or arm nearer than what the bare image has there.
      const bool rest = busy.labels[p] == std::uint8_t(PartLabel::kBackground) ||
                        busy.labels[p] == std::uint8_t(PartLabel::kArm);
      near_busy += rest && dt[p] > 0 && (db[p] == 0 || dt[p] + 20 < db[p]);
    }
    if (near_busy > 500) ++more_background;
  }
  EXPECT_GE(more_background, 12);
  EXPECT_LT(hand_changed, hand_total / 200) << "distractors hid or replaced hand pixels";
  with.person_probability = -0.1;
  EXPECT_NE(with.validate().message().find("person_probability"), std::string::npos);
  with.person_probability = 0;
  with.table_objects_probability = 2;
  EXPECT_NE(with.validate().message().find("table_objects_probability"), std::string::npos);
}

// --hand-mesh-share: about that share of the images get the mesh; the others are, byte for byte,
// the capsule images of the same index (the choice has a random stream of its own).
TEST(TrainingGenerator, AShareOfTheImagesGetTheMeshHand) {
  TrainingSetOptions mixed = smallOptions(), capsules = smallOptions();
  auto mesh = MeshHand::load(std::string(HOTRACK_TEST_SOURCE_DIR) +
                             "/models/meshes/webxr-generic-hand/right.glb");
  ASSERT_TRUE(mesh.ok()) << mesh.status().toString();
  mixed.hand_mesh = *mesh;
  mixed.hand_mesh_probability = 0.5;
  auto a = TrainingImageGenerator::create(mixed);
  auto b = TrainingImageGenerator::create(capsules);
  ASSERT_TRUE(a.ok() && b.ok());
  TrainingImage with, plain;
  int meshes = 0;
  for (int i = 0; i < 24; ++i) {
    ASSERT_TRUE(a->generate(i, &with).ok());
    ASSERT_TRUE(b->generate(i, &plain).ok());
    EXPECT_FALSE(plain.mesh_hand);
    const std::size_t bytes = plain.labels.size() * sizeof(std::uint16_t);
    const bool same = with.labels == plain.labels &&
                      std::memcmp(with.frame.depthData(), plain.frame.depthData(), bytes) == 0;
    if (with.mesh_hand) {
      ++meshes;
      EXPECT_FALSE(same) << "image " << i << " says mesh but is the capsule image";
    } else {
      EXPECT_TRUE(same) << "image " << i << " is not the capsule image of its index";
    }
  }
  EXPECT_GE(meshes, 6);
  EXPECT_LE(meshes, 18);
  mixed.hand_mesh_probability = 1.5;
  EXPECT_NE(mixed.validate().message().find("hand_mesh_probability"), std::string::npos);
}

// The forearm may come toward the camera (as in Grasp1, where it does at up to 29°), but never
// more than about 37° (z > −0.6), where it would hide the hand.
TEST(TrainingGenerator, ForearmsComeTowardTheCameraWithinALimit) {
  TrainingSetOptions options = smallOptions();
  options.noise = false;
  auto generator = TrainingImageGenerator::create(options);
  ASSERT_TRUE(generator.ok());
  TrainingImage image;
  int toward = 0;
  for (int i = 0; i < 80; ++i) {
    ASSERT_TRUE(generator->generate(i, &image).ok());
    const double z = -image.hand_pose.rotation.col(1).z();
    EXPECT_GT(z, -0.6) << "image " << i;
    toward += z < -0.3 ? 1 : 0;
  }
  EXPECT_GE(toward, 4);
}

TEST(TrainingGenerator, SameOptionsSameImages) {
  TrainingSetOptions options = smallOptions();
  auto a = TrainingImageGenerator::create(options);
  auto b = TrainingImageGenerator::create(options);
  ASSERT_TRUE(a.ok() && b.ok());
  TrainingImage x, y;
  for (int i : {3, 0, 7}) {
    ASSERT_TRUE(a->generate(i, &x).ok());
    ASSERT_TRUE(b->generate(i, &y).ok());
    const std::size_t n = std::size_t(x.frame.width()) * x.frame.height();
    EXPECT_TRUE(std::equal(x.frame.depthData(), x.frame.depthData() + n, y.frame.depthData()));
    EXPECT_TRUE(std::equal(x.frame.colorData(), x.frame.colorData() + 3 * n, y.frame.colorData()));
    EXPECT_EQ(x.labels, y.labels);
  }
  // Order does not matter: image 3 again after others.
  ASSERT_TRUE(a->generate(3, &y).ok());
  ASSERT_TRUE(b->generate(3, &x).ok());
  EXPECT_EQ(x.labels, y.labels);
}

TEST(TrainingSet, WritesASequenceWithViewpointsAndIsDeterministic) {
  hotrack_test::TempDir a("train-a"), b("train-b");
  TrainingSetOptions options = smallOptions();
  options.count = 8;
  int calls = 0;
  options.progress = [&](const SynthProgress& p) {
    EXPECT_EQ(p.stage, "training");
    ++calls;
    return true;
  };
  ASSERT_TRUE(writeTrainingSet(a.path(), options).ok());
  ASSERT_TRUE(writeTrainingSet(b.path(), options).ok());
  EXPECT_EQ(calls, 16);
  for (const char* f : {"sequence.yaml", "groundtruth.csv", "training.yaml", "depth/000005.png",
                        "color/000005.png", "labels/000005.png"}) {
    const std::string bytes = readBytes(a.file(f));
    EXPECT_FALSE(bytes.empty()) << f;
    EXPECT_EQ(bytes, readBytes(b.file(f))) << f;
  }
  auto source = ImageSequenceSource::open(a.path());
  ASSERT_TRUE(source.ok()) << source.status().toString();
  EXPECT_EQ((*source)->frameCount(), 8);
  EXPECT_TRUE((*source)->hasLabels());
  auto table = (*source)->readGroundTruth();
  ASSERT_TRUE(table.ok()) << table.status().toString();
  EXPECT_EQ(table->extra_columns, trainingExtraColumns());
  ASSERT_EQ(table->rows.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(table->rows[i].extra[0].value(), i % 4);

  cv::FileStorage yaml(a.file("training.yaml"), cv::FileStorage::READ);
  ASSERT_TRUE(yaml.isOpened());
  EXPECT_EQ(static_cast<int>(yaml["count"]), 8);
  for (const char* name : {"front", "back", "thumb", "little"})
    EXPECT_EQ(static_cast<int>(yaml["viewpoint_counts"][name]), 2) << name;
  EXPECT_EQ(yaml["viewpoints"].size(), 8u);
}

TEST(TrainingSet, ScriptedFractionControlsTheSource) {
  TrainingSetOptions options = smallOptions();
  options.scripted_fraction = 0.0;
  auto none = TrainingImageGenerator::create(options);
  options.scripted_fraction = 1.0;
  auto all = TrainingImageGenerator::create(options);
  ASSERT_TRUE(none.ok() && all.ok());
  TrainingImage image;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(none->generate(i, &image).ok());
    EXPECT_FALSE(image.from_script);
    ASSERT_TRUE(all->generate(i, &image).ok());
    EXPECT_TRUE(image.from_script);
  }
}
