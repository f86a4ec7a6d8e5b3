// The six scripted benchmark sequences: plausible motion (speeds, distances, smooth loops),
// contacts without interpenetration, ground truth that agrees with the rendered depth, the
// files they write, and determinism under a seed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "hotrack/synth.h"
#include "sim/render_hand.h"
#include "sim/scripted_geometry.h"
#include "sim/scripted_grasp.h"
#include "sim/synth_random.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace hotrack;

namespace {

constexpr double kFps = 30.0;

BenchmarkScript script(BenchmarkSequence kind) {
  auto s = BenchmarkScript::create(kind);
  EXPECT_TRUE(s.ok()) << s.status().toString();
  return *s;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Every regular file below `dir`, relative.
std::set<std::string> filesBelow(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

// The hand's rendered primitives (forearm included) for a scene.
std::vector<internal::RenderPrimitive> handPrimitives(const RenderScene& scene) {
  HandKinematics kin;
  std::vector<internal::RenderPrimitive> prims;
  EXPECT_TRUE(internal::handSurface(*scene.hand_model, scene.hand_pose, scene, &kin, &prims).ok());
  return prims;
}

// The signed distance from a plane (points x with n·x = offset, n toward the camera) to the
// nearest point of a hand primitive (a flattened cone taken unflattened: conservative).
double planeDistance(const RenderPlane& plane, const internal::RenderPrimitive& p) {
  auto height = [&](const Eigen::Vector3d& x) { return plane.normal.dot(x) - plane.offset_mm; };
  switch (p.kind) {
    case internal::PrimitiveKind::kSphere: return height(p.a) - p.ra;
    case internal::PrimitiveKind::kRoundCone: {
      const Eigen::Matrix3d back =
          p.has_linear ? Eigen::Matrix3d(p.rotation.inverse()) : Eigen::Matrix3d::Identity();
      return std::min(height(back * p.a) - p.ra, height(back * p.b) - p.rb);
    }
    case internal::PrimitiveKind::kSlab: {
      double best = 1e9;
      for (int k = 0; k < p.num_edges; ++k) {
        const Eigen::Vector3d c =
            p.a + p.corners[k].x() * p.rotation.col(0) + p.corners[k].y() * p.rotation.col(1);
        best = std::min(best, height(c) - p.ra * std::abs(plane.normal.dot(p.rotation.col(2))));
      }
      return best;
    }
    default: return 1e9;
  }
}

class EverySequence : public ::testing::TestWithParam<BenchmarkSequence> {};

std::string sequenceName(const ::testing::TestParamInfo<BenchmarkSequence>& info) {
  return benchmarkSequenceName(info.param);
}

}  // namespace

TEST(BenchmarkNames, RoundTripAndRejectUnknown) {
  for (BenchmarkSequence kind : allBenchmarkSequences()) {
    auto parsed = parseBenchmarkSequence(benchmarkSequenceName(kind));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, kind);
  }
  EXPECT_TRUE(parseBenchmarkSequence("grasp1").ok());
  auto bad = parseBenchmarkSequence("Spin");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("Spin"), std::string::npos);
}

TEST(BenchmarkOptions, ValidateNamesTheField) {
  BenchmarkOptions o;
  EXPECT_TRUE(o.validate().ok());
  o.frames = -1;
  EXPECT_NE(o.validate().message().find("frames"), std::string::npos);
  o = BenchmarkOptions();
  o.fps = 0;
  EXPECT_NE(o.validate().message().find("fps"), std::string::npos);
  o = BenchmarkOptions();
  o.noise_options.random_dropout = 2;
  EXPECT_FALSE(o.validate().ok());
  o.noise = false;  // unused noise options are not checked
  EXPECT_TRUE(o.validate().ok());
}

TEST(BenchmarkScripts, LengthsSidesAndPerturbedHands) {
  std::set<HandSide> sides;
  std::set<double> scales;
  const HandModelSpec defaults = HandModelSpec::defaults();
  for (BenchmarkSequence kind : allBenchmarkSequences()) {
    SCOPED_TRACE(benchmarkSequenceName(kind));
    const BenchmarkScript s = script(kind);
    EXPECT_GE(s.naturalFrameCount(), 300);
    EXPECT_LE(s.naturalFrameCount(), 500);
    sides.insert(s.handModel().side());
    scales.insert(s.handModel().scale());
    EXPECT_NE(s.handModel().scale(), 1.0);
    // Bone lengths differ from the default hand's beyond the uniform scale.
    const HandModelSpec& spec = s.handModel().spec();
    double largest = 0;
    for (int b = 0; b < kHandNumBones; ++b) {
      const double ratio = spec.bones[b].length_mm / defaults.bones[b].length_mm;
      largest = std::max(largest, std::abs(ratio - 1));
    }
    EXPECT_GT(largest, 0.01);
    EXPECT_LT(largest, 0.10);
    EXPECT_EQ(s.object().shape, ObjectShape::kBox);
  }
  EXPECT_EQ(sides.size(), 2u);
  EXPECT_EQ(script(BenchmarkSequence::kGrasp2).handModel().side(), HandSide::kLeft);
  EXPECT_EQ(script(BenchmarkSequence::kPinch).handModel().side(), HandSide::kLeft);
  EXPECT_GE(scales.size(), 5u);
}

TEST(BenchmarkScripts, StateIsPeriodicAndRejectsBadTimes) {
  const BenchmarkScript s = script(BenchmarkSequence::kRigid);
  EXPECT_FALSE(s.stateAt(-1).ok());
  auto a = s.stateAt(1.234), b = s.stateAt(1.234 + s.duration());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT((a->hand_pose.translation - b->hand_pose.translation).norm(), 1e-6);
  // The end meets the start (a loop without a jump).
  auto start = s.stateAt(0), end = s.stateAt(s.duration() - 1e-9);
  EXPECT_LT((start->cam_from_object.translation - end->cam_from_object.translation).norm(), 0.01);
}

TEST_P(EverySequence, MotionIsSmoothAtTheSpeedsOfRealManipulation) {
  const BenchmarkScript s = script(GetParam());
  const HandModel& model = s.handModel();
  const auto corners = objectCornersLocal(s.object());
  HandKinematics kin, previous;
  RigidPose previous_object, previous_palm;
  double max_speed = 0, max_rotation = 0, min_z = 1e9, max_z = 0;
  for (int i = 0; i <= s.naturalFrameCount(); ++i) {
    auto state = s.stateAt(i / kFps);
    ASSERT_TRUE(state.ok());
    ASSERT_TRUE(model.evaluate(state->hand_pose, &kin, false).ok());
    const RigidPose palm = kin.cam_from_bone[0];
    const Eigen::Vector3d palm_centre = palm * Eigen::Vector3d(0, 40, 0);
    min_z = std::min({min_z, palm_centre.z(), palm.translation.z()});
    max_z = std::max({max_z, palm_centre.z(), palm.translation.z()});
    if (i > 0) {
      for (int k = 0; k < kHandNumKeypoints; ++k)
        max_speed = std::max(max_speed, (kin.keypoints[k] - previous.keypoints[k]).norm() * kFps);
      for (const auto& c : corners) {
        if (!c) continue;
        max_speed =
            std::max(max_speed, (state->cam_from_object * *c - previous_object * *c).norm() * kFps);
      }
      max_rotation =
          std::max({max_rotation, rotationDistance(state->cam_from_object, previous_object) * kFps,
                    rotationDistance(palm, previous_palm) * kFps});
    }
    previous = kin;
    previous_object = state->cam_from_object;
    previous_palm = palm;
  }
  EXPECT_LT(max_speed, 500.0) << "mm/s";
  EXPECT_LT(max_rotation, 3.0) << "rad/s";
  EXPECT_GT(max_speed, 50.0) << "the scene should move";
  EXPECT_GE(min_z, 300.0);
  EXPECT_LE(max_z, 700.0);
}

TEST_P(EverySequence, HandAndObjectNeverInterpenetrate) {
  // Every second frame: the whole rendered hand (forearm included) against the box, and points
  // on the rendered fingertips' surfaces against the box's true signed distance.
  const BenchmarkScript s = script(GetParam());
  internal::SynthRng rng(7);
  double worst_solid = 1e9, worst_tip_point = 1e9, worst_plane = 1e9;
  int frames_with_contact = 0, frames = 0;
  for (int i = 0; i < s.naturalFrameCount(); i += 2, ++frames) {
    auto scene = s.sceneAt(i / kFps);
    ASSERT_TRUE(scene.ok());
    const auto prims = handPrimitives(*scene);
    const double d = internal::handShapeDistance(prims, scene->object, scene->cam_from_object);
    worst_solid = std::min(worst_solid, d);
    // Neither the hand nor the box goes through the table or the wall.
    for (const RenderPlane& plane : scene->planes) {
      for (const auto& prim : prims)
        worst_plane = std::min(worst_plane, planeDistance(plane, prim));
      const Eigen::Vector3d half = scene->object.size_mm / 2;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                     (c & 4 ? 1 : -1) * half.z());
        worst_plane = std::min(worst_plane,
                               plane.normal.dot(scene->cam_from_object * corner) - plane.offset_mm);
      }
    }
    if (d < 1.0) ++frames_with_contact;
    HandKinematics kin;
    ASSERT_TRUE(s.handModel().evaluate(scene->hand_pose, &kin, false).ok());
    const RigidPose object_from_cam = scene->cam_from_object.inverse();
    for (int f = 0; f < kHandNumFingers; ++f) {
      Eigen::Vector3d centre;
      double radius = 0;
      internal::fingertipSphere(s.handModel(), kin, static_cast<HandFinger>(f), &centre, &radius);
      for (int k = 0; k < 64; ++k) {
        Eigen::Vector3d u(rng.normal(), rng.normal(), rng.normal());
        if (u.norm() < 1e-3) continue;
        const Eigen::Vector3d p = centre + radius * u.normalized();
        worst_tip_point = std::min(
            worst_tip_point, internal::shapeSignedDistance(scene->object, object_from_cam * p));
      }
    }
  }
  EXPECT_GE(worst_solid, -1.0) << "mm of penetration";
  EXPECT_GE(worst_tip_point, -1.0) << "mm of penetration";
  EXPECT_GE(worst_plane, -0.5) << "mm below the table or behind the wall";
  // The hand holds the object most of the time (the Grasp sequences also reach and release).
  EXPECT_GT(frames_with_contact, frames / 2);
}

TEST_P(EverySequence, HeldObjectsTouchTheFingertips) {
  // Wherever the object is held (moving with the hand), the thumb's distal phalanx and at least
  // one other touch it within 1 mm.
  const BenchmarkScript s = script(GetParam());
  int held = 0;
  for (int i = 0; i < s.naturalFrameCount(); i += 10) {
    auto a = s.stateAt(i / kFps), b = s.stateAt((i + 1) / kFps);
    ASSERT_TRUE(a.ok() && b.ok());
    const RigidPose hand_a{a->hand_pose.rotation, a->hand_pose.translation};
    const RigidPose hand_b{b->hand_pose.rotation, b->hand_pose.translation};
    const RigidPose rel_a = hand_a.inverse() * a->cam_from_object;
    const RigidPose rel_b = hand_b.inverse() * b->cam_from_object;
    const bool moving =
        (a->cam_from_object.translation - b->cam_from_object.translation).norm() > 1e-6;
    const bool rigidly_held = (rel_a.translation - rel_b.translation).norm() < 1e-6;
    if (!moving && GetParam() != BenchmarkSequence::kRotate) continue;
    if (!rigidly_held && GetParam() != BenchmarkSequence::kRotate) continue;
    ++held;
    double thumb = 1e9, other = 1e9;
    for (int f = 0; f < kHandNumFingers; ++f) {
      const double d = internal::distalObjectDistance(
          s.handModel(), a->hand_pose.angles, static_cast<HandFinger>(f), s.object(), rel_a);
      if (f == 0) {
        thumb = d;
      } else {
        other = std::min(other, d);
      }
    }
    EXPECT_LT(thumb, 1.0) << "frame " << i;
    EXPECT_LT(other, 1.0) << "frame " << i;
  }
  EXPECT_GT(held, 10);
}

TEST_P(EverySequence, VisibleGroundTruthLiesOnTheRenderedSurface) {
  // Every 10th frame of the whole script, rendered without noise.
  const BenchmarkScript s = script(GetParam());
  const CameraIntrinsics camera = defaultSynthCamera();
  auto renderer = Renderer::create(camera);
  ASSERT_TRUE(renderer.ok());
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  int visible = 0, hidden = 0, corners_visible = 0;
  for (int i = 0; i < s.naturalFrameCount(); i += 10) {
    auto scene = s.sceneAt(i / kFps);
    ASSERT_TRUE(scene.ok());
    ASSERT_TRUE(renderer->render(*scene, &frame, &labels).ok());
    BenchmarkFrameState state{scene->hand_pose, scene->cam_from_object};
    auto row =
        benchmarkGroundTruthRow(s.handModel(), state, s.object(), camera, frame.depthData(), i);
    ASSERT_TRUE(row.ok());
    for (const auto& tip : row->fingertips) {
      if (!tip) {
        ++hidden;
        continue;
      }
      ++visible;
      EXPECT_LE(internal::distanceToRenderedSurface(camera, frame.depthData(), *tip), 15.0)
          << "frame " << i;
    }
    for (const auto& c : row->corners) {
      if (!c) continue;
      ++corners_visible;
      EXPECT_LE(internal::distanceToRenderedSurface(camera, frame.depthData(), *c), 15.0)
          << "frame " << i;
    }
  }
  EXPECT_GT(visible, hidden / 3) << "most fingertips should be annotated";
  EXPECT_GT(corners_visible, 0);
}

INSTANTIATE_TEST_SUITE_P(Scripts, EverySequence, ::testing::ValuesIn(allBenchmarkSequences()),
                         sequenceName);

TEST(BenchmarkWriter, SequencesReadBackWithTheirGroundTruth) {
  hotrack_test::TempDir dir("synth-bench");
  BenchmarkOptions options;
  options.frames = 30;
  options.noise = false;
  ASSERT_TRUE(writeBenchmark(dir.path(), options).ok());
  std::set<int> all_labels;
  for (BenchmarkSequence kind : allBenchmarkSequences()) {
    const std::string name = benchmarkSequenceName(kind);
    SCOPED_TRACE(name);
    auto source = ImageSequenceSource::open(dir.file(name));
    ASSERT_TRUE(source.ok()) << source.status().toString();
    ImageSequenceSource& seq = **source;
    EXPECT_EQ(seq.frameCount(), 30);
    EXPECT_TRUE(seq.hasColor());
    EXPECT_TRUE(seq.hasLabels());
    ASSERT_TRUE(seq.hasGroundTruth());
    const SequenceInfo& info = seq.info();
    const BenchmarkScript s = script(kind);
    EXPECT_EQ(info.hand_side, s.handModel().side());
    EXPECT_DOUBLE_EQ(info.hand_scale, s.handModel().scale());
    EXPECT_EQ(info.object.shape, ObjectShape::kBox);
    EXPECT_TRUE(info.has_hsv);
    EXPECT_EQ(info.camera, defaultSynthCamera());
    auto table = seq.readGroundTruth();
    ASSERT_TRUE(table.ok()) << table.status().toString();
    EXPECT_EQ(table->extra_columns, benchmarkExtraColumns());
    ASSERT_EQ(table->rows.size(), 30u);
    auto model = HandModel::load(dir.file(name + "/hand_model.yaml"));
    ASSERT_TRUE(model.ok()) << model.status().toString();

    RgbdFrame frame;
    std::vector<std::uint8_t> labels;
    std::set<int> seen_labels;
    int object_pixels = 0, object_in_hsv = 0;
    std::array<int, 3> low = info.hsv_low, high = info.hsv_high;
    for (int i = 0; i < 30; i += 3) {
      ASSERT_TRUE(seq.read(i, &frame).ok());
      ASSERT_TRUE(seq.readLabels(i, &labels).ok());
      const AnnotatedPoints& row = table->rows[i];
      ASSERT_EQ(row.extra.size(), 33u);
      // The pose columns reproduce the annotated points.
      std::array<double, kHandNumDofs> v{};
      for (int k = 0; k < kHandNumDofs; ++k) v[k] = row.extra[k].value();
      HandKinematics kin;
      ASSERT_TRUE(model->evaluate(HandPose::fromVector(v), &kin, false).ok());
      const Eigen::Quaterniond q(row.extra[26].value(), row.extra[27].value(),
                                 row.extra[28].value(), row.extra[29].value());
      const RigidPose object = RigidPose::fromQuaternion(
          q, Eigen::Vector3d(row.extra[30].value(), row.extra[31].value(), row.extra[32].value()));
      const auto corners = objectCornersLocal(info.object);
      const CameraIntrinsics& cam = info.camera;
      for (int f = 0; f < kNumFingertips; ++f) {
        if (!row.fingertips[f]) continue;
        EXPECT_LT((*row.fingertips[f] - kin.fingertip(static_cast<HandFinger>(f))).norm(), 0.05);
        // On the written (noise-free) depth: within 15 mm of the back-projected surface.
        EXPECT_LE(internal::distanceToRenderedSurface(cam, frame.depthData(), *row.fingertips[f]),
                  15.0)
            << "frame " << i << " finger " << f;
      }
      for (int c = 0; c < kNumCorners; ++c) {
        if (!row.corners[c]) continue;
        EXPECT_LT((*row.corners[c] - object * *corners[c]).norm(), 0.1);
      }
      for (int p = 0; p < cam.width * cam.height; ++p) {
        seen_labels.insert(labels[p]);
        if (labels[p] != static_cast<int>(PartLabel::kObject)) continue;
        const std::uint8_t* bgr = frame.colorData() + 3 * p;
        const auto hsv = internal::bgrToHsv({{bgr[0], bgr[1], bgr[2]}});
        ++object_pixels;
        bool inside = true;
        for (int k = 0; k < 3; ++k) inside = inside && hsv[k] >= low[k] && hsv[k] <= high[k];
        object_in_hsv += inside ? 1 : 0;
      }
    }
    EXPECT_TRUE(seen_labels.count(static_cast<int>(PartLabel::kPalm)) ||
                seen_labels.count(static_cast<int>(PartLabel::kThumb)));
    all_labels.insert(seen_labels.begin(), seen_labels.end());
    EXPECT_TRUE(seen_labels.count(static_cast<int>(PartLabel::kIndex)));
    ASSERT_GT(object_pixels, 0);
    EXPECT_GT(object_in_hsv, 0.95 * object_pixels) << "the hsv range misses the object";
  }
  for (int l = 0; l < kNumPartLabels; ++l) EXPECT_TRUE(all_labels.count(l)) << "label " << l;
}

TEST(BenchmarkWriter, SameSeedSameBytesOtherSeedOtherNoise) {
  hotrack_test::TempDir a("synth-a"), b("synth-b"), c("synth-c");
  BenchmarkOptions options;
  options.frames = 6;
  options.seed = 42;
  ASSERT_TRUE(writeBenchmarkSequence(BenchmarkSequence::kPinch, a.path(), options).ok());
  ASSERT_TRUE(writeBenchmarkSequence(BenchmarkSequence::kPinch, b.path(), options).ok());
  options.seed = 43;
  ASSERT_TRUE(writeBenchmarkSequence(BenchmarkSequence::kPinch, c.path(), options).ok());
  const auto files = filesBelow(a.path());
  EXPECT_EQ(files, filesBelow(b.path()));
  EXPECT_GE(files.size(), 6u * 3u + 3u);
  for (const std::string& f : files)
    EXPECT_EQ(readBytes(a.file(f)), readBytes(b.file(f))) << f << " differs";
  EXPECT_NE(readBytes(a.file("depth/000003.png")), readBytes(c.file("depth/000003.png")));
  EXPECT_EQ(readBytes(a.file("labels/000003.png")), readBytes(c.file("labels/000003.png")));
  EXPECT_EQ(readBytes(a.file("groundtruth.csv")), readBytes(c.file("groundtruth.csv")));
}

TEST(BenchmarkWriter, ProgressIsReportedAndCanStop) {
  hotrack_test::TempDir dir("synth-progress");
  BenchmarkOptions options;
  options.frames = 5;
  options.noise = false;
  std::vector<std::int64_t> done;
  options.progress = [&](const SynthProgress& p) {
    EXPECT_EQ(p.stage, "Rigid");
    EXPECT_EQ(p.total, 5);
    done.push_back(p.done);
    return p.done < 3;
  };
  const Status s = writeBenchmarkSequence(BenchmarkSequence::kRigid, dir.path(), options);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(done, (std::vector<std::int64_t>{1, 2, 3}));
}

TEST(BenchmarkWriter, MoreFramesThanTheScriptRepeatIt) {
  const BenchmarkScript s = script(BenchmarkSequence::kPinch);
  BenchmarkOptions options;
  options.frames = s.naturalFrameCount() + 40;
  EXPECT_EQ(s.sequenceInfo(options).frames, s.naturalFrameCount() + 40);
  auto late = s.stateAt((s.naturalFrameCount() + 7) / kFps), early = s.stateAt(7 / kFps);
  EXPECT_LT((late->cam_from_object.translation - early->cam_from_object.translation).norm(), 1e-6);
}

// ---- The geometry under the checks above ----

TEST(SynthGeometry, ShapeSignedDistancesAreExact) {
  ObjectShapeSpec box;
  box.shape = ObjectShape::kBox;
  box.size_mm = Eigen::Vector3d(40, 60, 90);
  EXPECT_NEAR(internal::shapeSignedDistance(box, Eigen::Vector3d(25, 0, 0)), 5, 1e-12);
  EXPECT_NEAR(internal::shapeSignedDistance(box, Eigen::Vector3d(0, 0, 0)), -20, 1e-12);
  EXPECT_NEAR(internal::shapeSignedDistance(box, Eigen::Vector3d(23, 34, 0)), 5, 1e-12);
  ObjectShapeSpec cylinder;
  cylinder.shape = ObjectShape::kCylinder;
  cylinder.size_mm = Eigen::Vector3d(30, 80, 0);
  EXPECT_NEAR(internal::shapeSignedDistance(cylinder, Eigen::Vector3d(0, 20, 0)), 5, 1e-12);
  EXPECT_NEAR(internal::shapeSignedDistance(cylinder, Eigen::Vector3d(0, 0, 50)), 10, 1e-12);
  ObjectShapeSpec sphere;
  sphere.shape = ObjectShape::kSphere;
  sphere.size_mm = Eigen::Vector3d(20, 0, 0);
  EXPECT_NEAR(internal::shapeSignedDistance(sphere, Eigen::Vector3d(0, 0, 13)), 3, 1e-12);
}

TEST(SynthGeometry, PrimitiveToBoxDistancesAreExact) {
  ObjectShapeSpec box;
  box.shape = ObjectShape::kBox;
  box.size_mm = Eigen::Vector3d(40, 60, 90);
  RigidPose pose;
  pose.translation = Eigen::Vector3d(0, 0, 500);
  const Eigen::Vector3d o = pose.translation;
  auto cone =
      internal::makeRoundCone(o + Eigen::Vector3d(30, 0, 0), 5, o + Eigen::Vector3d(50, 0, 0), 5);
  EXPECT_NEAR(internal::primitiveShapeDistance(cone, box, pose), 5, 0.02);
  cone = internal::makeRoundCone(o + Eigen::Vector3d(22, -10, 0), 5, o + Eigen::Vector3d(60, 10, 0),
                                 8);
  EXPECT_NEAR(internal::primitiveShapeDistance(cone, box, pose), -3, 0.02);
  // A cone along the face: its wider end sinks deepest.
  cone = internal::makeRoundCone(o + Eigen::Vector3d(25, -20, 0), 4, o + Eigen::Vector3d(25, 20, 0),
                                 7);
  EXPECT_NEAR(internal::primitiveShapeDistance(cone, box, pose), -2, 0.02);
  const Eigen::Vector2d square[4] = {{-10, -10}, {10, -10}, {10, 10}, {-10, 10}};
  auto slab = internal::makeSlab(o + Eigen::Vector3d(0, 0, 60), Eigen::Vector3d::UnitX(),
                                 Eigen::Vector3d::UnitY(), 4, square, 4);
  EXPECT_NEAR(internal::primitiveShapeDistance(slab, box, pose), 11, 0.02);
  slab = internal::makeSlab(o + Eigen::Vector3d(25, 0, 47), Eigen::Vector3d::UnitX(),
                            Eigen::Vector3d::UnitY(), 4, square, 4);
  EXPECT_NEAR(internal::primitiveShapeDistance(slab, box, pose), -2, 0.02);
  auto sphere = internal::makeSphere(o + Eigen::Vector3d(0, 0, 50), 3);
  EXPECT_NEAR(internal::primitiveShapeDistance(sphere, box, pose), 2, 1e-9);
  // The box turned: a corner toward the sphere.
  RigidPose turned = pose;
  turned.rotation =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d corner = turned * Eigen::Vector3d(20, 30, 45);
  sphere = internal::makeSphere(corner + 10 * (corner - o).normalized(), 4);
  EXPECT_NEAR(internal::primitiveShapeDistance(sphere, box, turned), 6, 1e-9);
}

TEST(SynthGeometry, AHandOverlappingABoxIsCaught) {
  const HandModel model;
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose.translation = Eigen::Vector3d(0, 0, 500);
  HandKinematics kin;
  std::vector<internal::RenderPrimitive> prims;
  ASSERT_TRUE(internal::handSurface(model, scene.hand_pose, scene, &kin, &prims).ok());
  ObjectShapeSpec box;
  box.shape = ObjectShape::kBox;
  box.size_mm = Eigen::Vector3d(40, 40, 40);
  RigidPose pose;
  // The palm is a slab 0.32 × 82 mm ≈ 26 mm thick around z = 0 (render.h): the box's face 5 mm
  // off its surface, then 5 mm into it.
  const double half_thickness = 0.16 * 82;
  pose.translation = Eigen::Vector3d(-5, 45, 500 + half_thickness + 20 + 5);
  EXPECT_NEAR(internal::handShapeDistance(prims, box, pose, PartLabel::kPalm), 5, 0.05);
  pose.translation.z() -= 10;
  EXPECT_NEAR(internal::handShapeDistance(prims, box, pose, PartLabel::kPalm), -5, 0.05);
  EXPECT_LE(internal::handShapeDistance(prims, box, pose), -5 + 0.05);
  EXPECT_GT(internal::handShapeDistance(prims, box, pose, PartLabel::kLittle), 0);
}

TEST(SynthGeometry, VisibilityFollowsTheRenderedDepth) {
  CameraIntrinsics cam = defaultSynthCamera();
  std::vector<std::uint16_t> depth(std::size_t(cam.width) * cam.height, 600);
  const Eigen::Vector3d on = cam.backProject(100, 80, 600);
  EXPECT_TRUE(internal::pointVisible(cam, depth.data(), on));
  EXPECT_TRUE(internal::pointVisible(cam, depth.data(), on * (605.0 / 600)));   // just behind
  EXPECT_FALSE(internal::pointVisible(cam, depth.data(), on * (620.0 / 600)));  // occluded
  EXPECT_FALSE(internal::pointVisible(cam, depth.data(), on * (580.0 / 600)));  // in the air
  // On an outline: its own pixel shows the background, its neighbour the surface.
  depth[std::size_t(80) * cam.width + 100] = 1100;
  EXPECT_TRUE(internal::pointVisible(cam, depth.data(), on));
  EXPECT_FALSE(internal::pointVisible(cam, depth.data(), cam.backProject(-5, 80, 600)));
  EXPECT_LT(internal::distanceToRenderedSurface(cam, depth.data(), on), 3.0);
}

TEST(SynthGeometry, PerturbedHandsAreValidDeterministicAndMirrorable) {
  internal::SynthRng a(3), b(3);
  const HandModelSpec x = internal::perturbedHandSpec(HandSide::kRight, 1.05, 0.03, 0.05, &a);
  const HandModelSpec y = internal::perturbedHandSpec(HandSide::kRight, 1.05, 0.03, 0.05, &b);
  EXPECT_TRUE(x == y);
  EXPECT_TRUE(x.validate().ok()) << x.validate().toString();
  EXPECT_FALSE(x == HandModelSpec::defaults(HandSide::kRight, 1.05));
  // The mirror of a right hand's pose is the left hand's.
  HandModelSpec left_spec = x;
  left_spec.side = HandSide::kLeft;
  auto right = HandModel::create(x), left = HandModel::create(left_spec);
  ASSERT_TRUE(right.ok() && left.ok());
  HandPose pose;
  pose.translation = Eigen::Vector3d(30, -20, 450);
  pose.rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  pose.angles[5] = 0.4;
  HandKinematics kr, kl;
  ASSERT_TRUE(right->evaluate(pose, &kr, false).ok());
  ASSERT_TRUE(left->evaluate(internal::mirrorPose(pose), &kl, false).ok());
  for (int k = 0; k < kHandNumKeypoints; ++k) {
    const Eigen::Vector3d m(-kr.keypoints[k].x(), kr.keypoints[k].y(), kr.keypoints[k].z());
    EXPECT_LT((m - kl.keypoints[k]).norm(), 1e-9);
  }
}

TEST(SynthGeometry, HsvOfColours) {
  EXPECT_EQ(internal::bgrToHsv({{200, 60, 30}}), (std::array<int, 3>{{115, 217, 200}}));
  EXPECT_EQ(internal::bgrToHsv({{0, 0, 255}})[0], 0);
  EXPECT_EQ(internal::bgrToHsv({{0, 255, 0}})[0], 60);
  std::array<int, 3> low{}, high{};
  internal::hsvRangeOfColor({{200, 60, 30}}, &low, &high);
  EXPECT_EQ(low[0], 105);
  EXPECT_EQ(high[0], 125);
}

// synth benchmark --hand-scale: the script's hand at another size, its grasps planned for it; a
// size a script cannot grasp its object with is the caller's error, naming the scale.
TEST(BenchmarkScriptScale, AnotherHandSizeOrAnErrorNamingIt) {
  auto small = hotrack::BenchmarkScript::create(hotrack::BenchmarkSequence::kRigid, 0.9);
  ASSERT_TRUE(small.ok()) << small.status().toString();
  EXPECT_NEAR(small->handModel().scale(), 0.9, 1e-12);
  auto big = hotrack::BenchmarkScript::create(hotrack::BenchmarkSequence::kGrasp2, 1.15);
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().code(), hotrack::StatusCode::kInvalidArgument);
  EXPECT_NE(big.status().message().find("hand_scale"), std::string::npos) << big.status().message();
  EXPECT_FALSE(hotrack::BenchmarkScript::create(hotrack::BenchmarkSequence::kRigid, 3.0).ok());
}
