// Object turns and near-symmetric boxes (issue 19 §3): the quarter-turn check is tried only
// about axes whose exchanged edges the data can tell apart, so a box with two near-equal edges
// is not spun onto its twin face, while a box that was started a quarter turn off about an axis
// with well-different edges is still turned back.
#include <gtest/gtest.h>
#include <hotrack/render.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tracker/initialise.h"

using namespace hotrack;

namespace {

ObjectShapeSpec box(double a, double b, double c) {
  ObjectShapeSpec s;
  s.shape = ObjectShape::kBox;
  s.size_mm = Eigen::Vector3d(a, b, c);
  return s;
}

TEST(ObjectTurns, TriedOnlyBetweenEdgesThatDifferEnough) {
  // Edges x = 40 and y = 40 / (1 − d): the turn about z exchanges them.
  for (double d : {0.0, 0.05, 0.10, 0.15, 0.19}) {
    const auto axes = internal::turnAxes(box(40, 40 / (1 - d), 90), 0.2);
    EXPECT_FALSE(axes[2]) << d;
    EXPECT_TRUE(axes[0] && axes[1]) << d;
  }
  for (double d : {0.2, 0.25, 0.5}) EXPECT_TRUE(internal::turnAxes(box(40, 40 / (1 - d), 90), 0.2)[2]);
  // 0 tries every turn but the symmetries (equal edges).
  EXPECT_TRUE(internal::turnAxes(box(40, 41, 90), 0.0)[2]);
  EXPECT_FALSE(internal::turnAxes(box(40, 40, 90), 0.0)[2]);
  // The issue's box: 63 × 75 × 48 turns about x and y, not about its short axis z.
  const auto issue = internal::turnAxes(box(63, 75, 48), 0.2);
  EXPECT_TRUE(issue[0] && issue[1]);
  EXPECT_FALSE(issue[2]);
  // A cylinder (diameter, height) never turns about its own axis; a sphere never turns.
  ObjectShapeSpec cylinder;
  cylinder.shape = ObjectShape::kCylinder;
  cylinder.size_mm = Eigen::Vector3d(60, 120, 0);
  const auto c = internal::turnAxes(cylinder, 0.2);
  EXPECT_TRUE(c[0] && c[1]);
  EXPECT_FALSE(c[2]);
  ObjectShapeSpec sphere;
  sphere.shape = ObjectShape::kSphere;
  sphere.size_mm = Eigen::Vector3d(60, 0, 0);
  const auto sp = internal::turnAxes(sphere, 0.0);
  EXPECT_FALSE(sp[0] || sp[1] || sp[2]);
}

// The Rigid script (a hand holding a 40 × 60 × 90 box and turning it) with its box's y edge set
// to 40 / (1 − d), rendered with sensor noise.
struct BoxScene {
  BenchmarkScript script;
  SequenceInfo info;
  ObjectShapeSpec object;
  std::vector<RgbdFrame> frames;
  std::vector<BenchmarkFrameState> states;
};

BoxScene renderBoxScene(double d, int count) {
  auto script = BenchmarkScript::create(BenchmarkSequence::kRigid);
  EXPECT_TRUE(script.ok());
  BoxScene out{*script, {}, {}, {}, {}};
  BenchmarkOptions options;
  options.frames = count;
  out.info = out.script.sequenceInfo(options);
  out.object = out.script.object();
  EXPECT_EQ(out.object.shape, ObjectShape::kBox);
  out.object.size_mm.y() = out.object.size_mm.x() / (1 - d);
  out.info.object = out.object;
  auto renderer = Renderer::create(out.info.camera);
  EXPECT_TRUE(renderer.ok());
  for (int i = 0; i < count; ++i) {
    const double t = i / 30.0;
    auto scene = out.script.sceneAt(t);
    auto state = out.script.stateAt(t);
    EXPECT_TRUE(scene.ok() && state.ok());
    scene->object = out.object;
    RgbdFrame frame;
    EXPECT_TRUE(renderer->render(*scene, &frame, nullptr).ok());
    EXPECT_TRUE(applySensorNoise(SensorNoiseOptions(), 100 + std::uint64_t(i), &frame).ok());
    frame.index = i;
    frame.timestamp_s = t;
    out.frames.push_back(std::move(frame));
    out.states.push_back(*state);
  }
  return out;
}

// The rotation error up to the box's own symmetries (half turns about each axis: a box of one
// colour looks the same after them, so no tracker can tell).
double rotationErrorDeg(const RigidPose& a, const RigidPose& b) {
  double best = 1e9;
  for (int k = -1; k < 3; ++k) {
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    if (k >= 0) flip = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(k)).matrix();
    best = std::min(best, Eigen::AngleAxisd(a.rotation.transpose() * b.rotation * flip).angle());
  }
  return best * 180.0 / M_PI;
}

struct TurnRun {
  double worst_deg = 0;
  int turned = 0;
  int frames = 0, within_10_deg = 0;
  double withinShare() const { return frames ? double(within_10_deg) / frames : 0.0; }
};

// Tracks the scene from its true first pose (the object rotated by `start_turn` about its z),
// with forests off and no labels: the object's part is what is measured.
TurnRun track(const BoxScene& s, double min_difference, double start_turn) {
  TrackerOptions options = TrackerOptions::forSequence(s.info);
  options.part_classifier = PartClassifierChoice::kNone;
  options.object_turn_min_difference = min_difference;
  auto tracker = Tracker::create(options);
  EXPECT_TRUE(tracker.ok()) << tracker.status().toString();
  TurnRun run;
  if (!tracker.ok()) return run;
  ScenePose start;
  start.hand = s.states[0].hand_pose;
  start.object = s.states[0].cam_from_object;
  start.object.rotation =
      start.object.rotation * Eigen::AngleAxisd(start_turn, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_TRUE((*tracker)->setPose(start).ok());
  TrackResult r;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    EXPECT_TRUE((*tracker)->track(s.frames[i].view(), &r).ok());
    run.turned += r.object_turned ? 1 : 0;
    if (i >= 2) {  // a start a quarter turn off is allowed two frames to be turned back
      const double e = rotationErrorDeg(r.object, s.states[i].cam_from_object);
      run.worst_deg = std::max(run.worst_deg, e);
      ++run.frames;
      run.within_10_deg += e <= 10.0 ? 1 : 0;
    }
  }
  return run;
}

// Tracked from the truth over 90 frames of the Rigid motion: with every turn tried, the check
// spins boxes whose two edges differ by 5 or 10 % onto the twin face several times; with the
// default rule it never does. The rotation error is printed, not claimed: with forests off and
// no labels the box drifts out of 10° in a third to a half of the frames whatever its edges
// (the script's own 40 × 60 × 90 box, d = 0.33, as much as the near-symmetric ones), which is
// the optimiser's, not the turn check's (issue 19, open).
TEST(ObjectTurns, NearSymmetricBoxesAreNotSpunOntoTheirTwinFace) {
  for (double d : {0.0, 0.05, 0.10, 0.33}) {
    const BoxScene s = renderBoxScene(d, 90);
    const TurnRun now = track(s, 0.2, 0.0);
    const TurnRun every = track(s, 0.0, 0.0);
    std::printf("edges %.0f and %.1f mm (%.0f %%): %d turns, %.0f %% of frames within 10 deg "
                "(worst %.1f); every turn tried: %d turns, %.0f %% (worst %.1f)\n",
                s.object.size_mm.x(), s.object.size_mm.y(), 100 * d, now.turned,
                100 * now.withinShare(), now.worst_deg, every.turned, 100 * every.withinShare(),
                every.worst_deg);
    if (d > 0.2) continue;  // the reference: its turns are allowed
    EXPECT_EQ(now.turned, 0) << d;
    if (d > 0) {
      EXPECT_GT(every.turned, 0) << d << ": the old rule no longer turns these boxes";
    }
  }
}

TEST(ObjectTurns, ABoxWithDifferentEdgesStartedAQuarterTurnOffIsTurnedBack) {
  for (double d : {0.2, 0.33}) {
    const BoxScene s = renderBoxScene(d, 6);
    const TurnRun run = track(s, 0.2, M_PI / 2);
    std::printf("edges %.0f and %.1f mm (%.0f %%), started a quarter turn off: %d turns, worst "
                "rotation error %.1f deg\n",
                s.object.size_mm.x(), s.object.size_mm.y(), 100 * d, run.turned, run.worst_deg);
    EXPECT_GE(run.turned, 1) << d;
    EXPECT_LT(run.worst_deg, 10.0) << d;
  }
}

}  // namespace
