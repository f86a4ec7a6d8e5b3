// The Tracker facade's API: create() rejects each bad option with its name, reset(), the hand
// and object models, setPose(), the part classifier, and a short accuracy smoke test on a
// generated sequence (automatic initialisation, and tracking from the true first pose).
#include <gtest/gtest.h>
#include <hotrack/eval.h>
#include <hotrack/forest_classifier.h>
#include <hotrack/part_classifier.h>
#include <hotrack/sequence.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "support/generated_sequence.h"
#include "support/test_support.h"

using namespace hotrack;

namespace {

// ---- A generated sequence, written once per process ----

// The sequence's temporary directory starts "tracker-" (support/generated_sequence.h).
struct GeneratedSequence : hotrack_test::GeneratedSequence {
  GeneratedSequence(BenchmarkSequence kind, int count)
      : hotrack_test::GeneratedSequence("tracker-", kind, count) {}
};

const GeneratedSequence& rotateSequence() {
  static const GeneratedSequence sequence(BenchmarkSequence::kRotate, 30);
  return sequence;
}

// A tracker for the sequence as `hotrack track` makes it: its camera, hand, object colours and
// object model.
std::unique_ptr<Tracker> trackerFor(const GeneratedSequence& s, TrackerOptions options) {
  return s.tracker(options);
}

struct Errors {
  double fingertips = 0, corners = 0, combined = 0;
  int fingertip_frames = 0, corner_frames = 0, combined_frames = 0;
  void add(const FrameError& e) {
    if (e.fingertips_mm) fingertips += *e.fingertips_mm, ++fingertip_frames;
    if (e.corners_mm) corners += *e.corners_mm, ++corner_frames;
    if (e.combined_mm) combined += *e.combined_mm, ++combined_frames;
  }
  double meanFingertips() const { return fingertip_frames ? fingertips / fingertip_frames : 1e9; }
  double meanCorners() const { return corner_frames ? corners / corner_frames : 1e9; }
  double meanCombined() const { return combined_frames ? combined / combined_frames : 1e9; }
};

// The frame's error as the evaluation scores it (a frame without a tracked pose: no row).
Expected<FrameError> frameError(const GeneratedSequence& s, int i, const TrackResult& r) {
  AnnotatedPoints estimate;
  estimate.frame = s.truth.rows[std::size_t(i)].frame;
  for (int f = 0; f < kNumFingertips; ++f)
    estimate.fingertips[std::size_t(f)] = r.fingertips[std::size_t(f)];
  estimate.corners = r.corners;
  return evaluateFrame(estimate, s.truth.rows[std::size_t(i)], s.info.object);
}

TrackerOptions goodOptions() {
  TrackerOptions o;
  o.camera = defaultSynthCamera();
  return o;
}

// ---- create() ----

TEST(TrackerCreate, GoodOptionsGiveATracker) {
  auto tracker = Tracker::create(goodOptions());
  ASSERT_TRUE(tracker.ok()) << tracker.status().toString();
  EXPECT_NE(tracker->get(), nullptr);
  EXPECT_EQ((*tracker)->options().camera.width, 320);
  EXPECT_EQ((*tracker)->handModel().side(), HandSide::kRight);
  EXPECT_TRUE((*tracker)->objectModel().empty());
  TrackerOptions one_thread = goodOptions();
  one_thread.two_threads = false;
  one_thread.proposals = ProposalMode::kLabelOnly;
  EXPECT_TRUE(Tracker::create(one_thread).ok());
}

TEST(TrackerCreate, TheDefaultCameraIsRejected) {
  // TrackerOptions has no usable default camera: the user must give one.
  auto tracker = Tracker::create(TrackerOptions());
  ASSERT_FALSE(tracker.ok());
  EXPECT_EQ(tracker.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(tracker.status().message().find("camera"), std::string::npos)
      << tracker.status().message();
}

TEST(TrackerCreate, EachBadOptionIsAnErrorNamingIt) {
  struct Case {
    const char* name;  // must appear in the message
    std::function<void(TrackerOptions&)> spoil;
  };
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {"camera.width", [](TrackerOptions& o) { o.camera.width = 0; }},
      {"camera.fx", [&](TrackerOptions& o) { o.camera.fx = nan; }},
      {"camera.cy", [](TrackerOptions& o) { o.camera.cy = -3; }},
      {"tracker.hand_scale", [](TrackerOptions& o) { o.hand_scale = 0.1; }},
      {"tracker.hand_scale", [&](TrackerOptions& o) { o.hand_scale = nan; }},
      {"tracker.hand_side", [](TrackerOptions& o) { o.hand_side = static_cast<HandSide>(7); }},
      {"tracker.label_preference", [](TrackerOptions& o) { o.label_preference = 0; }},
      {"tracker.label_preference", [](TrackerOptions& o) { o.label_preference = 2.5; }},
      {"tracker.lost_confidence", [](TrackerOptions& o) { o.lost_confidence = 1.5; }},
      {"tracker.lost_confidence", [&](TrackerOptions& o) { o.lost_confidence = nan; }},
      {"tracker.object_turn_margin", [](TrackerOptions& o) { o.object_turn_margin = -0.1; }},
      {"tracker.object_turn_margin", [&](TrackerOptions& o) { o.object_turn_margin = nan; }},
      {"tracker.lost_frames", [](TrackerOptions& o) { o.lost_frames = 0; }},
      {"tracker.recheck_every", [](TrackerOptions& o) { o.recheck_every = -1; }},
      {"tracker.recheck_margin", [](TrackerOptions& o) { o.recheck_margin = 11; }},
      {"tracker.proposals", [](TrackerOptions& o) { o.proposals = static_cast<ProposalMode>(9); }},
      {"optimizer.iterations", [](TrackerOptions& o) { o.optimizer.iterations = 0; }},
      {"init.hypotheses", [](TrackerOptions& o) { o.init.hypotheses = 0; }},
      {"init.hypotheses", [](TrackerOptions& o) { o.init.hypotheses = 65; }},
      {"init.iterations", [](TrackerOptions& o) { o.init.iterations = 0; }},
      {"init.refine_iterations", [](TrackerOptions& o) { o.init.refine_iterations = -1; }},
      {"init.min_hand_gaussians", [](TrackerOptions& o) { o.init.min_hand_gaussians = 0; }},
      {"weights.semantic", [](TrackerOptions& o) { o.weights.semantic = -1; }},
      {"weights.occlusion", [&](TrackerOptions& o) { o.weights.occlusion = nan; }},
      {"energy.self_overlap_weight", [](TrackerOptions& o) { o.energy.self_overlap_weight = 2; }},
      {"energy.semantic_cutoff_mm", [](TrackerOptions& o) { o.energy.semantic_cutoff_mm = 0; }},
      {"touch.release_factor", [](TrackerOptions& o) { o.touch.release_factor = 1; }},
      {"visibility.resolution_scale", [](TrackerOptions& o) { o.visibility.resolution_scale = 0; }},
      {"depth.far_mm", [](TrackerOptions& o) { o.input.depth.far_mm = 10; }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TrackerOptions options = goodOptions();
    c.spoil(options);
    const Status v = options.validate();
    EXPECT_FALSE(v.ok());
    auto tracker = Tracker::create(options);
    ASSERT_FALSE(tracker.ok());
    EXPECT_EQ(tracker.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(tracker.status().message().find(c.name), std::string::npos)
        << tracker.status().message();
  }
}

TEST(TrackerCreate, StatusNames) {
  EXPECT_STREQ(trackStatusName(TrackStatus::kTracked), "tracked");
  EXPECT_STREQ(trackStatusName(TrackStatus::kInitialized), "initialised");
  EXPECT_STREQ(trackStatusName(TrackStatus::kNoHand), "no_hand");
  EXPECT_STREQ(trackStatusName(TrackStatus::kLost), "lost");
}

TEST(TrackerCreate, ForSequenceTakesTheCameraHandAndObjectColour) {
  const GeneratedSequence& s = rotateSequence();
  const TrackerOptions o = TrackerOptions::forSequence(s.info);
  EXPECT_EQ(o.camera.width, s.info.camera.width);
  EXPECT_EQ(o.camera.fx, s.info.camera.fx);
  EXPECT_EQ(o.hand_side, s.info.hand_side);
  EXPECT_EQ(o.hand_scale, s.info.hand_scale);
  ASSERT_TRUE(s.info.has_hsv);
  ASSERT_EQ(o.input.object.colors.size(), 1u);
  EXPECT_EQ(o.input.object.colors[0].h_low, s.info.hsv_low[0]);
  EXPECT_TRUE(o.validate().ok());
}

// The README's program: forSequence + create, nothing else, tracks the sequence's object (it
// once gave has_object = false and a zero object pose on every frame).
TEST(TrackerCreate, ForSequenceAloneTracksTheObject) {
  const GeneratedSequence& s = rotateSequence();
  ASSERT_NE(s.info.object.shape, ObjectShape::kNone);
  TrackerOptions o = TrackerOptions::forSequence(s.info);
  EXPECT_EQ(o.object.shape, s.info.object.shape);
  o.part_classifier = PartClassifierChoice::kNone;
  auto tracker = Tracker::create(o);
  ASSERT_TRUE(tracker.ok()) << tracker.status().toString();
  EXPECT_FALSE((*tracker)->objectModel().empty());
  TrackResult r;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE((*tracker)->track(s.frames[i].view(), &r).ok());
  EXPECT_TRUE(r.has_object);
  EXPECT_GT(r.object.translation.norm(), 100.0);  // in front of the camera, not a zero pose

  o.object.size_mm[0] = -1.0;
  auto bad = Tracker::create(o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("tracker.object"), std::string::npos)
      << bad.status().message();
}

// ---- The models, the pose, reset, the classifier ----

TEST(TrackerModels, SetHandModelChangesSideAndScale) {
  auto tracker = Tracker::create(goodOptions());
  ASSERT_TRUE(tracker.ok());
  auto left = HandModel::defaultModel(HandSide::kLeft, 1.2);
  ASSERT_TRUE(left.ok());
  ASSERT_TRUE((*tracker)->setHandModel(*left).ok());
  EXPECT_EQ((*tracker)->handModel().side(), HandSide::kLeft);
  EXPECT_DOUBLE_EQ((*tracker)->handModel().scale(), 1.2);
  TrackerOptions o = goodOptions();
  o.hand_side = HandSide::kLeft;
  o.hand_scale = 0.8;
  auto small_left = Tracker::create(o);
  ASSERT_TRUE(small_left.ok());
  EXPECT_EQ((*small_left)->handModel().side(), HandSide::kLeft);
  EXPECT_DOUBLE_EQ((*small_left)->handModel().scale(), 0.8);
}

// The tracker's own forests follow the hand's side; when they cannot be re-read, the model and
// the tracker stay as they were.
TEST(TrackerModels, SetHandModelRereadsTheForestsForTheSide) {
  hotrack_test::TempDir dir("tracker_forest_side");
  std::filesystem::copy(defaultForestDirectory(), dir.path());
  TrackerOptions o = goodOptions();
  o.forest.model_dir = dir.path();
  auto tracker = Tracker::create(o);
  ASSERT_TRUE(tracker.ok()) << tracker.status().toString();
  auto left = HandModel::defaultModel(HandSide::kLeft, 1.0);
  ASSERT_TRUE(left.ok());
  ASSERT_TRUE((*tracker)->setHandModel(*left).ok());
  EXPECT_EQ((*tracker)->handModel().side(), HandSide::kLeft);
  std::filesystem::remove(dir.path() + "/hand_arm.htf");
  auto right = HandModel::defaultModel(HandSide::kRight, 1.0);
  ASSERT_TRUE(right.ok());
  const Status gone = (*tracker)->setHandModel(*right);
  EXPECT_FALSE(gone.ok());
  EXPECT_NE(gone.message().find("hand_arm.htf"), std::string::npos) << gone.message();
  EXPECT_EQ((*tracker)->handModel().side(), HandSide::kLeft);
  const GeneratedSequence& s = rotateSequence();
  TrackResult r;
  EXPECT_TRUE((*tracker)->track(s.frames[0].view(), &r).ok());
}

TEST(TrackerModels, TheHandModelMovesTheReportedKeypoints) {
  // The same pose (set from the truth) reported through a hand twice as large: fingertips lie
  // farther from the wrist.
  const GeneratedSequence& s = rotateSequence();
  TrackerOptions options = TrackerOptions::forSequence(s.info);
  options.optimizer.iterations = 1;
  std::unique_ptr<Tracker> tracker = trackerFor(s, options);
  ASSERT_NE(tracker, nullptr);
  auto spread = [&](double scale) {
    auto model = HandModel::defaultModel(s.info.hand_side, scale);
    EXPECT_TRUE(model.ok());
    EXPECT_TRUE(tracker->setHandModel(*model).ok());
    EXPECT_TRUE(tracker->setPose(s.truePose(0)).ok());
    TrackResult r;
    EXPECT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
    EXPECT_EQ(r.status, TrackStatus::kTracked);
    return (r.fingertips[2] - r.keypoints[0]).norm();
  };
  const double normal = spread(1.0), large = spread(2.0);
  std::printf("wrist to middle tip: scale 1 %.1f mm, scale 2 %.1f mm\n", normal, large);
  EXPECT_GT(large, 1.5 * normal);
}

// A box started a quarter turn off (about each of its axes in turn, the hand at its true pose)
// is turned back by the quarter-turn check and settled by the next frame; without it, it stays
// on the wrong face.
TEST(TrackerObject, AQuarterTurnedBoxIsTurnedBack) {
  static const GeneratedSequence s(BenchmarkSequence::kRigid, 2);
  for (bool turns : {true, false}) {
    TrackerOptions options = TrackerOptions::forSequence(s.info);
    options.part_classifier = PartClassifierChoice::kNone;
    options.object_turns = turns;
    std::unique_ptr<Tracker> tracker = trackerFor(s, options);
    ASSERT_NE(tracker, nullptr);
    for (int axis = 0; axis < 3; ++axis) {
      ScenePose start = s.truePose(0);
      start.object.rotation = start.object.rotation *
                              Eigen::AngleAxisd(1.5707963, Eigen::Vector3d::Unit(axis)).matrix();
      ASSERT_TRUE(tracker->setPose(start).ok());
      TrackResult r;
      ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
      auto e = frameError(s, 0, r);
      ASSERT_TRUE(e.ok() && e->corners_mm);
      std::printf("turns %d, a quarter turn about axis %d: corners %.1f mm, turned %d\n", turns,
                  axis, *e->corners_mm, r.object_turned);
      EXPECT_EQ(r.object_turned, turns) << axis;
      // The next frame settles it (with its touches and visibility made anew). In the frame
      // of the turn it lands 2–12 mm off, depending on details of the data as small as the
      // length of forearm kept (hand finding's ball from 150 to 250 mm moves one axis between
      // 3 and 12 mm): a single frame's settle is not what is claimed.
      ASSERT_TRUE(tracker->track(s.frames[1].view(), &r).ok());
      auto next = frameError(s, 1, r);
      ASSERT_TRUE(next.ok() && next->corners_mm);
      std::printf("  the next frame: corners %.1f mm\n", *next->corners_mm);
      if (turns) {
        EXPECT_LT(*next->corners_mm, 10.0) << axis;
      } else {
        EXPECT_GT(*e->corners_mm, 40.0) << axis;
        EXPECT_GT(*next->corners_mm, 30.0) << axis;
      }
    }
  }
}

TEST(TrackerModels, AnEmptyObjectModelTracksTheHandOnly) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  EXPECT_FALSE(tracker->objectModel().empty());
  TrackResult r;
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
  EXPECT_TRUE(r.has_object);
  EXPECT_TRUE(r.corners[0].has_value());

  tracker->setObjectModel(ObjectModel());
  EXPECT_TRUE(tracker->objectModel().empty());
  ASSERT_TRUE(tracker->track(s.frames[1].view(), &r).ok());
  // setObjectModel resets: the frame initialises again, without an object.
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
  EXPECT_FALSE(r.has_object);
  for (const auto& c : r.corners) EXPECT_FALSE(c.has_value());
  EXPECT_EQ(r.touches, 0);
}

TEST(TrackerModels, SetPoseRejectsANonFinitePoseAndTracksFromAGoodOne) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  ScenePose bad = s.truePose(0);
  bad.hand.translation.x() = std::nan("");
  Status st = tracker->setPose(bad);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("pose"), std::string::npos) << st.message();
  bad = s.truePose(0);
  bad.object.translation.z() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(tracker->setPose(bad).ok());
  bad = s.truePose(0);
  bad.hand.angles[3] = std::nan("");
  EXPECT_FALSE(tracker->setPose(bad).ok());

  // The rejected poses left the tracker as it was: the first frame initialises by itself.
  TrackResult r;
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);

  ASSERT_TRUE(tracker->setPose(s.truePose(1)).ok());
  ASSERT_TRUE(tracker->track(s.frames[1].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kTracked);
  EXPECT_EQ(r.frame_index, s.frames[1].index);
  auto e = frameError(s, 1, r);
  ASSERT_TRUE(e.ok());
  ASSERT_TRUE(e->combined_mm.has_value());
  std::printf("one frame tracked from the true pose: combined %.2f mm\n", *e->combined_mm);
  EXPECT_LT(*e->combined_mm, 15.0);
}

// A zero rotation or a translation of 10^300 mm was accepted once, after which every track()
// failed until reset(). Each is refused, naming what is wrong, and the tracker keeps tracking.
TEST(TrackerModels, SetPoseRejectsBadRotationsAndPlacements) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  struct Case {
    const char* name;
    std::function<void(ScenePose*)> spoil;
    const char* says;
  };
  const std::vector<Case> cases = {
      {"zero hand rotation", [](ScenePose* p) { p->hand.rotation.setZero(); }, "hand's rotation"},
      {"scaled hand rotation", [](ScenePose* p) { p->hand.rotation *= 2.0; }, "hand's rotation"},
      {"a reflection", [](ScenePose* p) { p->hand.rotation.col(0) *= -1.0; }, "hand's rotation"},
      {"zero object rotation", [](ScenePose* p) { p->object.rotation.setZero(); },
       "object's rotation"},
      {"hand 1e300 mm away", [](ScenePose* p) { p->hand.translation.z() = 1e300; },
       "hand's translation"},
      {"hand behind the camera", [](ScenePose* p) { p->hand.translation.z() = -400; },
       "hand's translation"},
      {"object 10 m away", [](ScenePose* p) { p->object.translation.z() = 10000; },
       "object's translation"},
  };
  TrackResult r;
  for (const Case& c : cases) {
    ScenePose bad = s.truePose(0);
    c.spoil(&bad);
    const Status st = tracker->setPose(bad);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << c.name;
    EXPECT_NE(st.message().find(c.says), std::string::npos) << c.name << ": " << st.message();
  }
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);  // none of them was taken
  ASSERT_TRUE(tracker->track(s.frames[1].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kTracked);
}

TEST(TrackerModels, ResetMakesTheNextFrameInitialise) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  TrackResult r;
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
  ASSERT_TRUE(tracker->track(s.frames[1].view(), &r).ok());
  EXPECT_TRUE(r.status == TrackStatus::kTracked || r.status == TrackStatus::kLost)
      << trackStatusName(r.status);
  EXPECT_EQ(r.ms.initialize, 0.0);
  tracker->reset();
  ASSERT_TRUE(tracker->track(s.frames[2].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
  EXPECT_GT(r.ms.initialize, 0.0);

  // reset() after setPose() forgets the pose too.
  ASSERT_TRUE(tracker->setPose(s.truePose(3)).ok());
  tracker->reset();
  ASSERT_TRUE(tracker->track(s.frames[3].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
}

TEST(TrackerModels, TheShippedForestIsTheDefaultClassifier) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  EXPECT_TRUE(tracker->setPose(s.truePose(4)).ok());
  TrackResult r;
  EXPECT_TRUE(tracker->track(s.frames[4].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kTracked);
  EXPECT_GT(r.ms.classify, 0.0);
  EXPECT_NE(r.proposals[1].semantic, 0.0);
}

TEST(TrackerModels, AMissingForestIsAnErrorOfCreate) {
  const GeneratedSequence& s = rotateSequence();
  TrackerOptions options = TrackerOptions::forSequence(s.info);
  options.forest.model_dir = s.dir.path() + "/no_forests_here";
  auto tracker = Tracker::create(options);
  ASSERT_FALSE(tracker.ok());
  EXPECT_NE(tracker.status().message().find("no_forests_here"), std::string::npos);
  EXPECT_NE(tracker.status().toString().find("tracker.forest"), std::string::npos);
}

TEST(TrackerModels, TheOracleClassifierFeedsTheSemanticTerm) {
  const GeneratedSequence& s = rotateSequence();
  TrackerOptions options = TrackerOptions::forSequence(s.info);
  options.part_classifier = PartClassifierChoice::kNone;  // start without labels
  std::unique_ptr<Tracker> tracker = trackerFor(s, options);
  ASSERT_NE(tracker, nullptr);
  auto run = [&] {
    EXPECT_TRUE(tracker->setPose(s.truePose(4)).ok());
    TrackResult r;
    EXPECT_TRUE(tracker->track(s.frames[4].view(), &r).ok());
    EXPECT_EQ(r.status, TrackStatus::kTracked);
    return r;
  };
  const TrackResult without = run();
  auto oracle = OracleLabelClassifier::fromSequence(s.dir.path());
  ASSERT_TRUE(oracle.ok()) << oracle.status().toString();
  tracker->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(oracle).value()));
  const TrackResult with = run();
  std::printf("E_s of proposal 1: without labels %.4g, with the oracle %.4g; classify %.2f ms\n",
              without.proposals[1].semantic, with.proposals[1].semantic, with.ms.classify);
  EXPECT_EQ(without.ms.classify, 0.0);
  EXPECT_GT(with.ms.classify, 0.0);
  EXPECT_NE(with.proposals[1].semantic, 0.0);
  EXPECT_NE(with.proposals[1].semantic, without.proposals[1].semantic);
  // Arm and background pixels are dropped by the labels: fewer hand Gaussians.
  EXPECT_LE(with.hand_data_gaussians, without.hand_data_gaussians);

  tracker->setPartClassifier(nullptr);
  const TrackResult again = run();
  EXPECT_EQ(again.ms.classify, 0.0);
  EXPECT_DOUBLE_EQ(again.proposals[1].semantic, without.proposals[1].semantic);
}

TEST(TrackerModels, AClassifierErrorIsReportedAndTheTrackerStaysUsable) {
  // The oracle of a 30-frame sequence has no labels for frame 1000.
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  auto oracle = OracleLabelClassifier::fromSequence(s.dir.path());
  ASSERT_TRUE(oracle.ok());
  tracker->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(oracle).value()));
  RgbdFrameView view = s.frames[0].view();
  view.index = 1000;
  TrackResult r;
  const Status st = tracker->track(view, &r);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("classifier"), std::string::npos) << st.message();
  EXPECT_EQ(r.status, TrackStatus::kNoHand);
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
}

// ---- Results ----

TEST(TrackerResult, IsFilledConsistently) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  TrackResult r;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(tracker->track(s.frames[std::size_t(i)].view(), &r).ok());
    EXPECT_EQ(r.frame_index, i);
    const auto params = r.hand.toVector();
    for (int k = 0; k < kHandNumDofs; ++k)
      EXPECT_DOUBLE_EQ(r.hand_params[std::size_t(k)], params[std::size_t(k)]);
    for (const auto& p : r.keypoints) EXPECT_TRUE(p.allFinite());
    for (const auto& p : r.fingertips) EXPECT_TRUE(p.allFinite());
    EXPECT_GE(r.confidence, 0.0);
    EXPECT_LE(r.confidence, 1.0);
    EXPECT_GT(r.hand_data_gaussians, 0);
    EXPECT_GT(r.object_data_gaussians, 0);
    EXPECT_TRUE(r.chosen_proposal == 0 || r.chosen_proposal == 1);
    EXPECT_GT(r.proposals[0].evaluations, 0);
    EXPECT_GT(r.proposals[1].evaluations, 0);
    EXPECT_GT(r.ms.total, 0.0);
    EXPECT_GE(r.ms.total, r.ms.optimize);
    // Eq. (2) with λ: the label proposal wins exactly when E_val(X1) < λ E_val(X0).
    const bool label_wins =
        r.proposals[1].val < tracker->options().label_preference * r.proposals[0].val;
    EXPECT_EQ(r.chosen_proposal, label_wins ? 1 : 0);
  }
  TrackerOptions align_only = TrackerOptions::forSequence(s.info);
  align_only.proposals = ProposalMode::kAlignOnly;
  tracker = trackerFor(s, align_only);
  ASSERT_NE(tracker, nullptr);
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  EXPECT_EQ(r.chosen_proposal, 0);
  EXPECT_EQ(r.proposals[1].evaluations, 0);
  TrackerOptions label_only = TrackerOptions::forSequence(s.info);
  label_only.proposals = ProposalMode::kLabelOnly;
  tracker = trackerFor(s, label_only);
  ASSERT_NE(tracker, nullptr);
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  EXPECT_EQ(r.chosen_proposal, 1);
  EXPECT_EQ(r.proposals[0].evaluations, 0);
}

TEST(TrackerResult, LostConfidenceAndLostFramesDecideTheLoss) {
  // lost_confidence 1: every frame is poorly explained (the cosine is below 1), so after
  // lost_frames of them the frame is "lost" and the next re-initialises. 0: never lost.
  const GeneratedSequence& s = rotateSequence();
  auto statuses = [&](double confidence, int frames) {
    TrackerOptions options = TrackerOptions::forSequence(s.info);
    options.lost_confidence = confidence;
    options.lost_frames = frames;
    std::unique_ptr<Tracker> tracker = trackerFor(s, options);
    std::string out;
    if (tracker == nullptr) return out;
    TrackResult r;
    for (int i = 0; i < 6; ++i) {
      EXPECT_TRUE(tracker->track(s.frames[std::size_t(i)].view(), &r).ok());
      out += std::string(trackStatusName(r.status)) + " ";
    }
    return out;
  };
  EXPECT_EQ(statuses(1.0, 3), "initialised tracked lost initialised tracked lost ");
  EXPECT_EQ(statuses(0.0, 1), "initialised tracked tracked tracked tracked tracked ");
}

// ---- Accuracy smoke test ----

Errors trackAll(const GeneratedSequence& s, Tracker& tracker, int frames,
                std::vector<TrackStatus>* statuses = nullptr) {
  Errors errors;
  TrackResult r;
  for (int i = 0; i < frames; ++i) {
    EXPECT_TRUE(tracker.track(s.frames[std::size_t(i)].view(), &r).ok());
    if (statuses) statuses->push_back(r.status);
    if (r.status == TrackStatus::kNoHand) continue;
    auto e = frameError(s, i, r);
    EXPECT_TRUE(e.ok());
    if (e.ok()) errors.add(*e);
  }
  return errors;
}

TEST(TrackerAccuracy, AutomaticallyInitialisedWithTheOracle) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, TrackerOptions::forSequence(s.info));
  ASSERT_NE(tracker, nullptr);
  auto oracle = OracleLabelClassifier::fromSequence(s.dir.path());
  ASSERT_TRUE(oracle.ok());
  tracker->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(oracle).value()));
  std::vector<TrackStatus> statuses;
  const Errors e = trackAll(s, *tracker, 30, &statuses);
  int initialised = 0;
  for (TrackStatus st : statuses) initialised += st == TrackStatus::kInitialized;
  std::printf(
      "Rotate, 30 frames, automatic initialisation, oracle labels: fingertips %.1f mm, object "
      "%.1f mm, combined %.1f mm (%d frames scored, %d initialisations)\n",
      e.meanFingertips(), e.meanCorners(), e.meanCombined(), e.combined_frames, initialised);
  EXPECT_EQ(statuses.front(), TrackStatus::kInitialized);
  EXPECT_EQ(e.combined_frames, 30);
  // Measured 12.8 mm (at a46c576); the bound leaves room for changes to the initialisation.
  EXPECT_LT(e.meanCombined(), 50.0);
}

TEST(TrackerAccuracy, FromTheTruePoseOfTheFirstFrame) {
  const GeneratedSequence& s = rotateSequence();
  std::vector<double> combined;
  for (bool two_threads : {true, false}) {
    SCOPED_TRACE(two_threads ? "two threads" : "one thread");
    TrackerOptions options = TrackerOptions::forSequence(s.info);
    options.two_threads = two_threads;
    std::unique_ptr<Tracker> tracker = trackerFor(s, options);
    ASSERT_NE(tracker, nullptr);
    auto oracle = OracleLabelClassifier::fromSequence(s.dir.path());
    ASSERT_TRUE(oracle.ok());
    tracker->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(oracle).value()));
    ASSERT_TRUE(tracker->setPose(s.truePose(0)).ok());
    std::vector<TrackStatus> statuses;
    const Errors e = trackAll(s, *tracker, 30, &statuses);
    int tracked = 0;
    for (TrackStatus st : statuses) tracked += st == TrackStatus::kTracked;
    std::printf(
        "Rotate, 30 frames from the true first pose (%s): fingertips %.2f mm, object %.2f mm, "
        "combined %.2f mm; %d of 30 frames 'tracked'\n",
        two_threads ? "two threads" : "one thread", e.meanFingertips(), e.meanCorners(),
        e.meanCombined(), tracked);
    EXPECT_EQ(tracked, 30);
    EXPECT_EQ(e.combined_frames, 30);
    EXPECT_LT(e.meanCombined(), 15.0);
    combined.push_back(e.meanCombined());
  }
  // The worker thread computes exactly what the calling thread would.
  ASSERT_EQ(combined.size(), 2u);
  EXPECT_EQ(combined[0], combined[1]);
}

}  // namespace

namespace {
// A fresh result reads as zeros, not as whatever the memory held (Eigen's vectors do not
// initialise themselves; the fingertips of an unused TrackResult were printed as 1e150).
TEST(TrackResultDefaults, PointsStartAtTheOrigin) {
  for (int k = 0; k < 4; ++k) {
    auto r = std::make_unique<TrackResult>();
    for (const auto& p : r->keypoints) EXPECT_EQ(p, Eigen::Vector3d::Zero());
    for (const auto& p : r->fingertips) EXPECT_EQ(p, Eigen::Vector3d::Zero());
    r->fingertips[0].setConstant(1e150);  // dirty the heap for the next round
  }
}
}  // namespace

// One default per field: the tracker's options hold the parts' own defaults, and paper() the
// paper's method as written (docs/api.md's table).
TEST(TrackerOptionsDefaults, OneDefaultPerFieldAndThePapersPreset) {
  const TrackerOptions defaults;
  EXPECT_EQ(defaults.weights.semantic, EnergyWeights().semantic);
  EXPECT_EQ(defaults.weights.coverage, EnergyWeights().coverage);
  EXPECT_EQ(defaults.energy.self_overlap_weight, EnergyOptions().self_overlap_weight);
  EXPECT_EQ(defaults.energy.normalize_alignment, EnergyOptions().normalize_alignment);
  EXPECT_EQ(defaults.optimizer.kind, OptimizerOptions().kind);
  EXPECT_EQ(defaults.input.plane.enabled, SupportPlaneOptions().enabled);
  EXPECT_EQ(defaults.weights.semantic, 1e-7);
  EXPECT_EQ(defaults.optimizer.kind, OptimizerKind::kLbfgs);

  TrackerOptions paper = TrackerOptions::paper();
  EXPECT_EQ(paper.weights.semantic, 3e-7);
  EXPECT_EQ(paper.weights.coverage, 0.0);
  EXPECT_EQ(paper.weights.silhouette, 0.0);
  EXPECT_EQ(paper.weights.limits, defaults.weights.limits);
  EXPECT_EQ(paper.energy.self_overlap_weight, 1.0);
  EXPECT_EQ(paper.energy.object_self_overlap_weight, -1.0);
  EXPECT_FALSE(paper.energy.normalize_alignment);
  EXPECT_EQ(paper.optimizer.kind, OptimizerKind::kGradientDescent);
  EXPECT_EQ(paper.optimizer.iterations, 10);
  EXPECT_FALSE(paper.object_turns);
  paper.camera = defaults.camera;
  paper.camera.width = 320;
  paper.camera.height = 240;
  paper.camera.fx = paper.camera.fy = 300;
  paper.camera.cx = 160;
  paper.camera.cy = 120;
  EXPECT_TRUE(paper.validate().ok()) << paper.validate().toString();
  auto tracker = Tracker::create(paper);
  EXPECT_TRUE(tracker.ok()) << tracker.status().toString();
}
