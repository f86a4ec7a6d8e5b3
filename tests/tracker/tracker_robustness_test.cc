// The tracker on frames it cannot explain: bad frames are errors that name what was wrong and
// change nothing; frames without a hand are "no hand"; a hand that leaves the view and comes
// back is found again; a thousand frames of random depth never crash it.
//
// Depth is 16-bit integers, so "NaN depth" cannot occur in a depth image; the non-finite
// values a frame can carry are its depth_scale_mm and timestamp_s, tested here.
#include <gtest/gtest.h>
#include <hotrack/eval.h>
#include <hotrack/part_classifier.h>
#include <hotrack/render.h>
#include <hotrack/sequence.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sim/distractors.h"
#include "support/generated_sequence.h"
#include "support/test_support.h"

using namespace hotrack;

namespace {

// The sequence's temporary directory starts "robust-" (support/generated_sequence.h).
struct GeneratedSequence : hotrack_test::GeneratedSequence {
  GeneratedSequence(BenchmarkSequence kind, int count, bool distractors = false,
                    std::uint64_t seed = 1)
      : hotrack_test::GeneratedSequence("robust-", kind, count, distractors, seed) {}
};

const GeneratedSequence& rotateSequence() {
  static const GeneratedSequence sequence(BenchmarkSequence::kRotate, 40);
  return sequence;
}

std::unique_ptr<Tracker> trackerFor(const GeneratedSequence& s, bool oracle) {
  std::unique_ptr<Tracker> tracker = s.tracker(TrackerOptions::forSequence(s.info));
  if (tracker == nullptr) return nullptr;
  if (oracle) {
    auto classifier = OracleLabelClassifier::fromSequence(s.dir.path());
    EXPECT_TRUE(classifier.ok());
    if (classifier.ok())
      tracker->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(classifier).value()));
  }
  return tracker;
}

double fingertipError(const GeneratedSequence& s, int i, const TrackResult& r) {
  return s.fingertipError(i, r);
}

// A frame of the sequence's size with the same depth everywhere and black colour.
RgbdFrame uniformFrame(const CameraIntrinsics& camera, std::uint16_t depth, std::int64_t index) {
  RgbdFrame f;
  f.resize(camera.width, camera.height, true);
  std::fill(f.depthData(), f.depthData() + camera.width * camera.height, depth);
  std::fill(f.colorData(), f.colorData() + camera.width * camera.height * 3, std::uint8_t(0));
  f.index = index;
  return f;
}

bool tracking(TrackStatus s) {
  return s == TrackStatus::kTracked || s == TrackStatus::kInitialized;
}

// ---- Bad frames: an error naming what was wrong, and nothing changed ----

TEST(TrackerBadInput, EachBadFrameIsAnErrorAndTheNextGoodFrameIsStillTracked) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, false);
  ASSERT_NE(tracker, nullptr);
  TrackResult r;
  ASSERT_TRUE(tracker->track(s.frames[0].view(), &r).ok());
  ASSERT_EQ(r.status, TrackStatus::kInitialized);

  const RgbdFrameView good = s.frames[1].view();
  RgbdFrame small;
  small.resize(160, 120, true);
  std::fill(small.depthData(), small.depthData() + 160 * 120, std::uint16_t(500));
  struct Case {
    const char* name;
    RgbdFrameView frame;
    const char* expected;  // in the message
  };
  std::vector<Case> cases;
  cases.push_back({"wrong size", small.view(), "160x120, expected 320x240"});
  RgbdFrameView v = good;
  v.depth.data = nullptr;
  cases.push_back({"null depth", v, "depth image is null"});
  v = good;
  v.depth.width = 0;
  v.color = ColorImageView();
  cases.push_back({"empty depth", v, "empty"});
  v = good;
  v.depth_scale_mm = std::nan("");
  cases.push_back({"NaN depth scale", v, "depth_scale_mm"});
  v = good;
  v.depth_scale_mm = 0;
  cases.push_back({"zero depth scale", v, "depth_scale_mm"});
  v = good;
  v.timestamp_s = std::nan("");
  cases.push_back({"NaN timestamp", v, "timestamp_s"});
  v = good;
  v.depth.stride_bytes = 10;
  cases.push_back({"short stride", v, "stride"});
  v = good;
  v.color.width = 100;
  cases.push_back({"colour of another size", v, "colour image is 100x240"});

  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    r.status = TrackStatus::kTracked;
    const Status st = tracker->track(c.frame, &r);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(st.message().find(c.expected), std::string::npos) << st.message();
    EXPECT_NE(st.message().find("frame"), std::string::npos) << st.message();
    EXPECT_EQ(r.status, TrackStatus::kNoHand);
  }
  EXPECT_EQ(tracker->track(good, nullptr).code(), StatusCode::kInvalidArgument);
  EXPECT_NE(tracker->track(good, nullptr).message().find("result"), std::string::npos);

  // None of them touched the history: frame 1 is tracked from frame 0, not re-initialised.
  ASSERT_TRUE(tracker->track(good, &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kTracked) << trackStatusName(r.status);
  EXPECT_EQ(r.frame_index, 1);
  const double e = fingertipError(s, 1, r);
  std::printf("frame 1 after the bad frames: tracked, fingertip error %.1f mm\n", e);
}

TEST(TrackerBadInput, AFrameWithoutAHandIsNoHandNotAnError) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, false);
  ASSERT_NE(tracker, nullptr);
  TrackResult r;
  struct Case {
    const char* name;
    std::uint16_t depth;
  };
  for (const Case& c : {Case{"no reading anywhere", 0}, Case{"only a far wall (2000 mm)", 2000},
                        Case{"saturated (65535)", 65535}, Case{"nearer than near_mm (50)", 50}}) {
    SCOPED_TRACE(c.name);
    const RgbdFrame f = uniformFrame(s.info.camera, c.depth, 3);
    const Status st = tracker->track(f.view(), &r);
    ASSERT_TRUE(st.ok()) << st.toString();
    EXPECT_EQ(r.status, TrackStatus::kNoHand);
    EXPECT_EQ(r.hand_data_gaussians, 0);
    EXPECT_EQ(r.confidence, 0.0);
    EXPECT_EQ(r.frame_index, 3);
    for (const auto& p : r.keypoints) EXPECT_TRUE(p.allFinite());
  }
  // The hand is found on the next real frame.
  ASSERT_TRUE(tracker->track(s.frames[5].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
}

TEST(TrackerBadInput, DepthWithoutColourNeedsATrackerWithoutObjectColours) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, false);
  ASSERT_NE(tracker, nullptr);
  RgbdFrame f = uniformFrame(s.info.camera, 0, 4);
  f.resize(s.info.camera.width, s.info.camera.height, false);
  TrackResult r;
  ASSERT_TRUE(tracker->track(s.frames[4].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
  // The sequence's object colour cannot be found without colour: an error naming it, and
  // the next frame is tracked from frame 4 as if the bad one had not come.
  Status st = tracker->track(f.view(), &r);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("no colour image"), std::string::npos) << st.message();
  EXPECT_EQ(r.status, TrackStatus::kNoHand);
  ASSERT_TRUE(tracker->track(s.frames[5].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kTracked);

  // A depth-only tracker takes it: no hand there.
  TrackerOptions depth_only = TrackerOptions::forSequence(s.info);
  depth_only.input.object.colors.clear();
  auto plain = Tracker::create(depth_only);
  ASSERT_TRUE(plain.ok());
  st = (*plain)->track(f.view(), &r);
  ASSERT_TRUE(st.ok()) << st.toString();
  EXPECT_EQ(r.status, TrackStatus::kNoHand);
}

// ---- The hand leaves the view and comes back ----

// Frames 0–9 tracked, five frames without any depth, then frames 25–34 (the hand has moved
// on meanwhile). `bound_mm`: the fingertip error that counts as found. The last pose before
// the gap (what a tracker that never re-detects would report) is printed as a baseline.
void leaveAndReenter(bool oracle, double bound_mm) {
  const GeneratedSequence& s = rotateSequence();
  std::unique_ptr<Tracker> tracker = trackerFor(s, oracle);
  ASSERT_NE(tracker, nullptr);
  TrackResult r;
  std::vector<double> before, after, stale, object_after;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(tracker->track(s.frames[std::size_t(i)].view(), &r).ok());
    before.push_back(fingertipError(s, i, r));
  }
  EXPECT_NE(r.status, TrackStatus::kNoHand);
  const TrackResult last = r;
  // Five frames without a hand (no depth at all); their index stays in the sequence so that
  // the oracle finds a label image.
  for (int i = 10; i < 15; ++i) {
    const RgbdFrame empty = uniformFrame(s.info.camera, 0, i);
    ASSERT_TRUE(tracker->track(empty.view(), &r).ok());
    EXPECT_EQ(r.status, TrackStatus::kNoHand) << "frame " << i;
  }
  int found_after = -1;
  std::string statuses;
  for (int i = 25; i < 35; ++i) {
    ASSERT_TRUE(tracker->track(s.frames[std::size_t(i)].view(), &r).ok());
    const double e = fingertipError(s, i, r);
    after.push_back(e);
    stale.push_back(fingertipError(s, i, last));
    AnnotatedPoints estimate;
    estimate.frame = i;
    estimate.corners = r.corners;
    auto object = evaluateFrame(estimate, s.truth.rows[std::size_t(i)], s.info.object);
    object_after.push_back(object.ok() && object->corners_mm ? *object->corners_mm : -1);
    statuses += std::string(trackStatusName(r.status)) + " ";
    if (found_after < 0 && tracking(r.status) && e < bound_mm) found_after = i - 25;
  }
  auto print = [](const char* what, const std::vector<double>& v) {
    std::printf("  %-32s", what);
    for (double e : v) std::printf(" %3.0f", e);
    std::printf(" mm\n");
  };
  std::printf("hand leaves and re-enters (%s):\n", oracle ? "oracle labels" : "no labels");
  print("fingertips, frames 0-9:", before);
  print("fingertips, frames 25-34:", after);
  print("  the pose before the gap:", stale);
  print("object corners, frames 25-34:", object_after);
  std::printf("  statuses after return: %s\n  within %.0f mm after %d frame(s)\n", statuses.c_str(),
              bound_mm, found_after + 1);
  EXPECT_EQ(statuses.find("initialised"), 0u) << "the first frame back re-initialises";
  EXPECT_GE(found_after, 0) << "the hand was not found within 10 frames of its return";
}

// Without labels the tracker is poor (about 60 mm on these frames even before the gap), so
// the bound is loose; with the oracle it is tight.
TEST(TrackerRecovery, TheHandLeavingAndReenteringIsPickedUpAgain) { leaveAndReenter(false, 80); }

TEST(TrackerRecovery, TheHandLeavingAndReenteringIsPickedUpAgainWithLabels) {
  leaveAndReenter(true, 40);
}

// Rendered, without labels: the scene of the Rotate script at frame 20 slides 400 mm to the
// right (out of the 71° field of view at 450 mm) and comes back from the left, so that the
// last pose before it left is 480 mm from where it reappears.
struct SlidingRun {
  std::vector<double> shifts = {0,    0,   0, 0, 0, 60, 140, 240, 400, 400, -400, -400, -240,
                                -140, -60, 0, 0, 0, 0,  0,   0,   0,   0,   0,    0};
  std::vector<TrackStatus> statuses;
  std::vector<double> fingertips_mm, object_mm;
  int back_at = -1;      // the first frame in view again
  bool clutter = false;  // a person behind the hand and things on a table (issue 19 §2)

  void run() {
    Expected<BenchmarkScript> script = BenchmarkScript::create(BenchmarkSequence::kRotate);
    ASSERT_TRUE(script.ok());
    Expected<Renderer> renderer = Renderer::create(defaultSynthCamera());
    ASSERT_TRUE(renderer.ok());
    const SequenceInfo info = script->sequenceInfo(BenchmarkOptions());
    auto tracker = Tracker::create(TrackerOptions::forSequence(info));
    ASSERT_TRUE(tracker.ok());
    auto object = ObjectModel::fromShape(info.object);
    ASSERT_TRUE(object.ok());
    (*tracker)->setObjectModel(*object);
    Expected<RenderScene> scene0 = script->sceneAt(20.0 / 30.0);
    ASSERT_TRUE(scene0.ok());
    HandKinematics truth;
    ASSERT_TRUE(script->handModel().evaluate(scene0->hand_pose, &truth, false).ok());
    if (clutter) {
      // Placed clear of the hand where it is still; what stays in view while the hand is
      // away is the clutter alone.
      std::vector<internal::KeepOut> keep_out;
      internal::appendKeepOut(*scene0, truth, &keep_out);
      internal::SynthRng rng(20261225);
      internal::addPerson(keep_out, false, PartLabel::kBackground, &rng, &scene0->clutter);
      internal::addTableObjects(keep_out, defaultSynthCamera(), script->objectBgr(), false, &rng,
                                &scene0->planes, &scene0->clutter);
    }
    RgbdFrame frame;
    TrackResult r, last_before_leaving;
    bool left_view = false;
    for (std::size_t i = 0; i < shifts.size(); ++i) {
      RenderScene scene = *scene0;
      const Eigen::Vector3d shift(shifts[i], 0, 0);
      scene.hand_pose.translation += shift;
      scene.cam_from_object.translation += shift;
      ASSERT_TRUE(renderer->render(scene, &frame, nullptr).ok());
      ASSERT_TRUE(applySensorNoise(SensorNoiseOptions(), i, &frame).ok());
      frame.index = std::int64_t(i);
      ASSERT_TRUE((*tracker)->track(frame.view(), &r).ok());
      AnnotatedPoints expected, estimate;
      expected.frame = estimate.frame = std::int64_t(i);
      for (int f = 0; f < kHandNumFingers; ++f) {
        expected.fingertips[std::size_t(f)] = truth.fingertip(static_cast<HandFinger>(f)) + shift;
        estimate.fingertips[std::size_t(f)] = r.fingertips[std::size_t(f)];
      }
      expected.corners = object->cornersInCamera(scene.cam_from_object);
      estimate.corners = r.corners;
      auto error = evaluateFrame(estimate, expected, info.object);
      ASSERT_TRUE(error.ok());
      for (int f = 0; f < kHandNumFingers; ++f)
        estimate.fingertips[std::size_t(f)] = last_before_leaving.fingertips[std::size_t(f)];
      auto stale = evaluateFrame(estimate, expected, info.object);
      ASSERT_TRUE(stale.ok());
      if (std::abs(shifts[i]) >= 400) {
        left_view = true;
      } else if (!left_view) {
        last_before_leaving = r;
      }
      if (left_view && std::abs(shifts[i]) < 400 && back_at < 0) back_at = int(i);
      statuses.push_back(r.status);
      fingertips_mm.push_back(error->fingertips_mm.value_or(1e9));
      object_mm.push_back(error->corners_mm.value_or(1e9));
      std::printf(  // -1: not reported
          "  frame %2zu shift %4.0f mm: %-11s fingertips %3.0f mm (the pose before "
          "leaving: %3.0f), object %3.0f mm\n",
          i, shifts[i], trackStatusName(r.status), fingertips_mm.back(),
          stale->fingertips_mm.value_or(-1), error->corners_mm.value_or(-1));
    }
  }

  // Frames after back_at until `errors` is under `bound_mm` on a tracked frame; -1: never.
  int framesUntilFound(const std::vector<double>& errors, double bound_mm) const {
    for (std::size_t i = std::size_t(std::max(back_at, 0)); i < errors.size(); ++i)
      if (tracking(statuses[i]) && errors[i] < bound_mm) return int(i) - back_at;
    return -1;
  }
};

// Before a person and a table, the tracker latches onto the clutter for a few frames once the
// hand is gone, and must give it up (lost or no hand) while the hand is away.
TEST(TrackerRecovery, TheHandSlidingOutBeforeAPersonAndATableIsGivenUpWhileAway) {
  SlidingRun run;
  run.clutter = true;
  run.run();
  if (HasFatalFailure()) return;
  int away_tracked = 0, away_given_up = 0;
  for (std::size_t i = 0; i < run.shifts.size(); ++i) {
    if (std::abs(run.shifts[i]) < 400) continue;
    away_tracked += tracking(run.statuses[i]);
    away_given_up +=
        run.statuses[i] == TrackStatus::kLost || run.statuses[i] == TrackStatus::kNoHand;
  }
  std::printf("with clutter: %d of the 4 frames away tracked (on the clutter), %d given up\n",
              away_tracked, away_given_up);
  EXPECT_GE(away_given_up, 1);
}

// Issue 19 §2's goal, not met yet: after that, the hand picked up within 10 frames of its
// return. Whether it is depends on float rounding (2026-12-25: found on the first frame back in
// one build, never in another, where the re-initialisation ran while the hand was still away
// and took the clutter, whose hint it then followed). Run with
// --gtest_also_run_disabled_tests.
TEST(TrackerRecovery, DISABLED_TheHandSlidingBackBeforeAPersonAndATableIsPickedUpWithin10Frames) {
  SlidingRun run;
  run.clutter = true;
  run.run();
  if (HasFatalFailure()) return;
  ASSERT_GE(run.back_at, 0);
  const int found = run.framesUntilFound(run.fingertips_mm, 100.0);
  std::printf("with clutter: the hand within 100 mm %d frame(s) after it is back\n", found);
  EXPECT_GE(found, 0);
  EXPECT_LT(found, 10);
}

TEST(TrackerRecovery, TheHandSlidingOutOfTheImageAndBackFromTheOtherSide) {
  SlidingRun run;
  run.run();
  if (HasFatalFailure()) return;
  for (std::size_t i = 0; i < run.shifts.size(); ++i) {
    if (std::abs(run.shifts[i]) >= 400) {
      EXPECT_EQ(run.statuses[i], TrackStatus::kNoHand) << "frame " << i;
    }
  }
  ASSERT_GE(run.back_at, 0);
  // Without labels the tracker is about 30 mm off on these frames before they move, and a
  // start from this frame alone lands 85–100 mm off (with or without hand finding; issue 19):
  // the bound says the hand is found again, not how well it is started (the stale pose is
  // 250 mm off).
  const int found = run.framesUntilFound(run.fingertips_mm, 100.0);
  std::printf("sliding out and back: the hand within 100 mm %d frame(s) after it is back\n", found);
  EXPECT_GE(found, 0);
  EXPECT_LT(found, 10);
}

// The object is searched for again when the hand comes back: a "no hand" frame and a loss
// clear the object's initialisation too (once they did not, and the object stayed 230–320 mm
// off where it was last seen).
TEST(TrackerRecovery, TheObjectIsFoundAgainAfterItLeftTheView) {
  SlidingRun run;
  run.run();
  if (HasFatalFailure()) return;
  ASSERT_GE(run.back_at, 0);
  const int found = run.framesUntilFound(run.object_mm, 60.0);
  std::printf("sliding out and back: the object within 60 mm %d frame(s) after it is back\n",
              found);
  EXPECT_GE(found, 0);
  EXPECT_LT(found, 10);
}

// A box on the table in front of the hand is the frame-alone finder's first choice in Grasp2
// with these distractors (seed 11); the oracle labels call it background. The tracker passes
// it over and searches again (kCandidateRetries): once it reported "no hand" on every frame.
TEST(TrackerRecovery, ACandidateWithoutHandPixelsIsPassedOverWithLabels) {
  const GeneratedSequence s(BenchmarkSequence::kGrasp2, 6, true, 11);
  auto tracker = trackerFor(s, true);
  ASSERT_NE(tracker, nullptr);
  int tracked = 0;
  double worst = 0;
  for (int i = 0; i < int(s.frames.size()); ++i) {
    TrackResult r;
    ASSERT_TRUE(tracker->track(s.frames[std::size_t(i)].view(), &r).ok());
    if (!tracking(r.status)) continue;
    ++tracked;
    const double e = fingertipError(s, i, r);
    if (std::isfinite(e)) worst = std::max(worst, e);
  }
  std::printf(
      "Grasp2 with distractors, oracle labels: %d of %zu frames tracked, worst "
      "fingertip error %.1f mm\n",
      tracked, s.frames.size(), worst);
  EXPECT_EQ(tracked, int(s.frames.size()));
  EXPECT_LT(worst, 40.0);
}

// ---- Random depth ----

TEST(TrackerFuzz, AThousandFramesOfRandomDepthNeverCrash) {
  const CameraIntrinsics camera = defaultSynthCamera().scaled(0.5);  // 160x120: fast
  TrackerOptions options;
  options.camera = camera;
  HsvRange blue;
  blue.h_low = 100, blue.h_high = 130, blue.s_low = 80, blue.v_low = 40;
  options.input.object.colors = {blue};
  auto tracker = Tracker::create(options);
  ASSERT_TRUE(tracker.ok()) << tracker.status().toString();
  ObjectShapeSpec box;
  box.shape = ObjectShape::kBox;
  box.size_mm = Eigen::Vector3d(40, 60, 90);
  auto object = ObjectModel::fromShape(box);
  ASSERT_TRUE(object.ok());
  (*tracker)->setObjectModel(*object);

  std::mt19937_64 rng(20160908);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int w = camera.width, h = camera.height;
  const int kConstants[] = {0, 1, 150, 600, 1000, 65535};
  const double kScales[] = {1.0, 1.0, 1.0, 0.125, 2.0};
  RgbdFrame frame;
  TrackResult result;
  int counts[4] = {0, 0, 0, 0};
  int errors = 0, colourless = 0;
  const auto start = std::chrono::steady_clock::now();
  double slowest = 0;
  for (int i = 0; i < 1000; ++i) {
    const int kind = integer(0, 5);
    frame.resize(w, h, integer(0, 7) != 0);  // one in 8 without colour
    std::uint16_t* d = frame.depthData();
    // Uniform noise 0–1200 mm over the whole frame (one frame in 16: such a frame makes about
    // 9000 data Gaussians and costs ~80 ms) or over a random rectangle, else nothing.
    auto noise = [&](bool always) {
      std::fill(d, d + w * h, std::uint16_t(0));
      if (!always && integer(0, 1) == 0) return;
      int x0 = 0, y0 = 0, x1 = w, y1 = h;
      if (integer(0, 15) != 0) {
        x0 = integer(0, w - 1), y0 = integer(0, h - 1);
        x1 = std::min(w, x0 + integer(1, w / 2)), y1 = std::min(h, y0 + integer(1, h / 2));
      }
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) d[y * w + x] = std::uint16_t(integer(0, 1200));
    };
    switch (kind) {
      case 0: noise(true); break;
      case 1:  // constant, possibly extreme
        std::fill(
            d, d + w * h,
            std::uint16_t(kConstants[std::size_t(integer(0, int(std::size(kConstants)) - 1))]));
        break;
      default: {  // blobs of random depth and tilt, over noise or nothing, with holes
        noise(false);
        const int blobs = integer(1, 8);
        for (int b = 0; b < blobs; ++b) {
          const double cx = uniform(0, w), cy = uniform(0, h), rad = uniform(2, 50);
          const double z = uniform(100, 1300), tilt_x = uniform(-5, 5), tilt_y = uniform(-5, 5);
          for (int y = std::max(0, int(cy - rad)); y < std::min(h, int(cy + rad) + 1); ++y)
            for (int x = std::max(0, int(cx - rad)); x < std::min(w, int(cx + rad) + 1); ++x)
              if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= rad * rad)
                d[y * w + x] = std::uint16_t(std::clamp(
                    z + tilt_x * (x - cx) + tilt_y * (y - cy) + uniform(-4, 4), 0.0, 65535.0));
        }
        const int holes = integer(0, 10);
        for (int k = 0; k < holes; ++k) {
          const int x0 = integer(0, w - 1), y0 = integer(0, h - 1);
          const int x1 = std::min(w, x0 + integer(1, 40)), y1 = std::min(h, y0 + integer(1, 40));
          for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) d[y * w + x] = 0;
        }
        break;
      }
    }
    if (frame.hasColor()) {
      std::uint8_t* c = frame.colorData();
      const bool object_coloured = integer(0, 1) == 1;
      for (int p = 0; p < w * h; ++p) {
        if (object_coloured && d[p] > 0 && (p / w) % 20 < 10) {
          c[3 * p] = 200, c[3 * p + 1] = 60, c[3 * p + 2] = 30;  // the object's blue
        } else {
          c[3 * p] = std::uint8_t(integer(0, 255));
          c[3 * p + 1] = std::uint8_t(integer(0, 255));
          c[3 * p + 2] = std::uint8_t(integer(0, 255));
        }
      }
    }
    frame.depth_scale_mm = kScales[std::size_t(integer(0, int(std::size(kScales)) - 1))];
    frame.timestamp_s = i / 30.0;
    frame.index = i;
    const Status st = (*tracker)->track(frame.view(), &result);
    if (!st.ok()) {
      // Depth without colour, with the object's colour to find: the one error expected.
      if (!frame.hasColor() && st.message().find("no colour image") != std::string::npos) {
        ++colourless;
      } else {
        ++errors;
        std::printf("frame %d: %s\n", i, st.toString().c_str());
      }
      EXPECT_EQ(result.status, TrackStatus::kNoHand);
      continue;
    }
    slowest = std::max(slowest, result.ms.total);
    ++counts[int(result.status)];
    bool finite = std::isfinite(result.confidence) && result.object.rotation.allFinite() &&
                  result.object.translation.allFinite() && result.hand.translation.allFinite() &&
                  result.hand.rotation.allFinite();
    for (double v : result.hand_params) finite = finite && std::isfinite(v);
    for (const auto& p : result.keypoints) finite = finite && p.allFinite();
    for (const auto& p : result.fingertips) finite = finite && p.allFinite();
    for (const auto& c : result.corners) finite = finite && (!c || c->allFinite());
    for (const ProposalEnergies& e : result.proposals)
      finite = finite && std::isfinite(e.align) && std::isfinite(e.label) && std::isfinite(e.val);
    EXPECT_TRUE(finite) << "frame " << i << " kind " << kind;
    EXPECT_GE(result.confidence, 0.0);
    EXPECT_LE(result.confidence, 1.0);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "1000 random frames (160x120) in %.2f s (slowest %.1f ms): %d tracked, %d initialised, "
      "%d no hand, %d lost; %d errors for depth without colour, %d other errors\n",
      seconds, slowest, counts[0], counts[1], counts[2], counts[3], colourless, errors);
  EXPECT_EQ(errors, 0);
  EXPECT_GT(counts[int(TrackStatus::kNoHand)], 0);
  EXPECT_GT(counts[int(TrackStatus::kInitialized)], 0);
}

}  // namespace
