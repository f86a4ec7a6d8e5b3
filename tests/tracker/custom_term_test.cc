// Tracker::addEnergyTerm: a term of one's own (a PoseTerm) in the tracker's energies. The term is
// called, on both proposals' threads, from objects of its own per energy; a term pulling the
// wrist toward a point moves the tracked wrist toward it; the placement decides which reported
// energies include it; bad arguments and a failing term are errors that name the problem and
// leave the tracker usable; with a term that does not allocate, track() still does not in its
// steady state. Public API only; frames rendered in memory from the Rotate script.
#include <gtest/gtest.h>
#include <hotrack/energy.h>
#include <hotrack/render.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "support/allocation_counter.h"  // replaces operator new: this file only

using namespace hotrack;

namespace {

// A few rendered frames of the Rotate script with their true poses.
struct Frames {
  SequenceInfo info;
  ObjectModel object;
  std::vector<RgbdFrame> frames;
  std::vector<ScenePose> truth;
  std::string error;

  explicit Frames(int count) {
    const Status s = load(count);
    if (!s.ok()) error = s.toString();
  }
  Status load(int count) {
    auto script = BenchmarkScript::create(BenchmarkSequence::kRotate);
    if (!script.ok()) return script.status();
    info = script->sequenceInfo(BenchmarkOptions{});
    auto model = ObjectModel::fromShape(script->object());
    if (!model.ok()) return model.status();
    object = *model;
    auto renderer = Renderer::create(info.camera);
    if (!renderer.ok()) return renderer.status();
    frames.resize(std::size_t(count));
    for (int i = 0; i < count; ++i) {
      const double t = i / 30.0;
      auto scene = script->sceneAt(t);
      auto state = script->stateAt(t);
      if (!scene.ok()) return scene.status();
      if (!state.ok()) return state.status();
      std::vector<std::uint8_t> labels;
      RgbdFrame& f = frames[std::size_t(i)];
      HOTRACK_RETURN_IF_ERROR(renderer->render(*scene, &f, &labels));
      HOTRACK_RETURN_IF_ERROR(applySensorNoise(SensorNoiseOptions{}, std::uint64_t(i + 1), &f));
      f.index = i;
      ScenePose pose;
      pose.hand = state->hand_pose;
      pose.object = state->cam_from_object;
      truth.push_back(pose);
    }
    return Status();
  }
};

const Frames& frames() {
  static const Frames f(8);
  return f;
}

std::unique_ptr<Tracker> makeTracker(bool two_threads = true, bool morphology = true) {
  TrackerOptions options = TrackerOptions::forSequence(frames().info);
  options.two_threads = two_threads;
  if (!morphology) options.input.object.open_radius_px = options.input.object.close_radius_px = 0;
  // No part classifier: what is tested is the added term, and this needs no forest files.
  options.part_classifier = PartClassifierChoice::kNone;
  auto tracker = Tracker::create(options);
  EXPECT_TRUE(tracker.ok()) << tracker.status().toString();
  if (!tracker.ok()) return nullptr;
  (*tracker)->setObjectModel(frames().object);
  return std::move(tracker).value();
}

// What the term objects of one addEnergyTerm share: thread-safe, as the factory's contract asks.
struct Shared {
  std::atomic<int> made{0};
  std::atomic<int> calls{0};
  std::atomic<bool> fail{false};
  std::mutex mutex;
  std::set<std::thread::id> threads;
};

// E = |p_wrist − target|² (mm²).
class WristPull final : public PoseTerm {
 public:
  WristPull(std::shared_ptr<Shared> shared, const Eigen::Vector3d& target)
      : shared_(std::move(shared)), target_(target) {}
  const char* name() const override { return "wrist_pull"; }
  double energy(const PoseTermView& scene, PoseTermGradient* gradient) override {
    ++shared_->calls;
    {
      std::lock_guard<std::mutex> lock(shared_->mutex);
      shared_->threads.insert(std::this_thread::get_id());
    }
    if (shared_->fail) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::Vector3d r = scene.keypoint(HandKeypoint::kWrist) - target_;
    // (void): a failed add is recorded and fails the evaluation by itself (PoseTermGradient).
    if (gradient) (void)gradient->addKeypoint(HandKeypoint::kWrist, 2.0 * r);
    return r.squaredNorm();
  }

 private:
  std::shared_ptr<Shared> shared_;
  Eigen::Vector3d target_;
};

// E = c, no gradient: shifts the energies it joins by weight · c and changes nothing else.
class Constant final : public PoseTerm {
 public:
  explicit Constant(double c) : c_(c) {}
  const char* name() const override { return "constant"; }
  double energy(const PoseTermView&, PoseTermGradient*) override { return c_; }

 private:
  double c_;
};

EnergyTermFactory wristPull(const std::shared_ptr<Shared>& shared, const Eigen::Vector3d& target) {
  return [shared, target]() -> std::unique_ptr<EnergyTerm> {
    ++shared->made;
    return std::make_unique<WristPull>(shared, target);
  };
}

// Tracks every frame from the true first pose; the wrist of the last result.
Eigen::Vector3d trackAll(Tracker& tracker, std::vector<TrackResult>* results = nullptr,
                         bool expect_tracked = true) {
  EXPECT_TRUE(tracker.setPose(frames().truth[0]).ok());
  TrackResult r;
  for (const RgbdFrame& f : frames().frames) {
    const Status s = tracker.track(f.view(), &r);
    EXPECT_TRUE(s.ok()) << s.toString();
    if (expect_tracked) {
      EXPECT_EQ(r.status, TrackStatus::kTracked);
    }
    if (results) results->push_back(r);
  }
  return r.keypoints[std::size_t(HandKeypoint::kWrist)];
}

// The true wrist of frame i.
Eigen::Vector3d trueWrist(int i) { return frames().truth[std::size_t(i)].hand.translation; }

TEST(CustomTerm, IsCalledOnBothProposalsThreadsFromItsOwnObjects) {
  ASSERT_TRUE(frames().error.empty()) << frames().error;
  std::unique_ptr<Tracker> tracker = makeTracker();
  ASSERT_NE(tracker, nullptr);
  auto shared = std::make_shared<Shared>();
  ASSERT_TRUE(tracker->addEnergyTerm(wristPull(shared, trueWrist(0)), 1e-4).ok());
  // E_align and E_label objectives, and one object per proposal for the reported energies.
  EXPECT_EQ(shared->made, 4);
  EXPECT_EQ(shared->calls, 0);
  trackAll(*tracker);
  EXPECT_GT(shared->calls, 8 * 2 * 5);  // several evaluations per proposal and frame
  EXPECT_EQ(shared->threads.size(), 2u) << "the calling thread and the worker";
  EXPECT_EQ(shared->made, 4);  // the factory is never called again

  // With the initialisation too: six objects.
  auto shared6 = std::make_shared<Shared>();
  EnergyTermPlacement everywhere;
  everywhere.initialize = true;
  ASSERT_TRUE(tracker->addEnergyTerm(wristPull(shared6, trueWrist(0)), 1e-4, everywhere).ok());
  EXPECT_EQ(shared6->made, 6);
  tracker->reset();  // the next frame initialises: the init energies call it
  TrackResult r;
  ASSERT_TRUE(tracker->track(frames().frames[0].view(), &r).ok());
  EXPECT_EQ(r.status, TrackStatus::kInitialized);
  EXPECT_GT(shared6->calls, 100);
}

TEST(CustomTerm, APullOnTheWristMovesTheTrackedWristTowardIt) {
  ASSERT_TRUE(frames().error.empty()) << frames().error;
  // A point 40 mm above (camera −y) the true wrist of the first frame. The data hold the hand
  // firmly (E_a is normalised, about 1 when nothing overlaps), so a weak pull (1600 mm² · 5e-4 =
  // 0.8 at the start) moves the wrist a few mm and the frames stay tracked; a strong one (2e-3)
  // drags it toward the target, away from the data, until the tracker counts it lost.
  const Eigen::Vector3d target = trueWrist(0) + Eigen::Vector3d(0, -40, 0);
  const int last = int(frames().frames.size()) - 1;
  for (bool two_threads : {true, false}) {
    SCOPED_TRACE(two_threads ? "two threads" : "one thread");
    std::unique_ptr<Tracker> plain = makeTracker(two_threads);
    std::unique_ptr<Tracker> weak = makeTracker(two_threads);
    std::unique_ptr<Tracker> strong = makeTracker(two_threads);
    ASSERT_TRUE(plain && weak && strong);
    auto shared = std::make_shared<Shared>();
    ASSERT_TRUE(weak->addEnergyTerm(wristPull(shared, target), 5e-4).ok());
    ASSERT_TRUE(strong->addEnergyTerm(wristPull(shared, target), 2e-3).ok());
    std::vector<TrackResult> plain_results;
    const Eigen::Vector3d w0 = trackAll(*plain, &plain_results);
    const Eigen::Vector3d w0_first = plain_results[0].keypoints[std::size_t(HandKeypoint::kWrist)];
    const Eigen::Vector3d w1 = trackAll(*weak);
    std::vector<TrackResult> dragged;
    trackAll(*strong, &dragged, /*expect_tracked=*/false);  // it may lose the hand, as it should
    ASSERT_FALSE(dragged.empty());
    const Eigen::Vector3d w2 = dragged[0].keypoints[std::size_t(HandKeypoint::kWrist)];
    std::printf(
        "[custom_term] wrist to the target (%s): without the term %.1f mm after %d frames, with "
        "weight 5e-4 %.1f mm (to the truth %.1f / %.1f mm); after one frame %.1f mm without, "
        "%.1f mm with 2e-3\n",
        two_threads ? "two threads" : "one thread", (w0 - target).norm(), last + 1,
        (w1 - target).norm(), (w0 - trueWrist(last)).norm(), (w1 - trueWrist(last)).norm(),
        (w0_first - target).norm(), (w2 - target).norm());
    EXPECT_LT((w1 - target).norm(), (w0 - target).norm() - 1.0);
    EXPECT_LT(w1.y(), w0.y() - 1.0);  // toward the target: up
    EXPECT_LT((w2 - target).norm(), (w0_first - target).norm() - 10.0);
  }
}

TEST(CustomTerm, ThePlacementDecidesWhichEnergiesIncludeIt) {
  ASSERT_TRUE(frames().error.empty()) << frames().error;
  std::unique_ptr<Tracker> plain = makeTracker(false);
  std::unique_ptr<Tracker> shifted = makeTracker(false);
  ASSERT_TRUE(plain && shifted);
  const double w = 0.5, c = 3.0;
  EnergyTermPlacement where;
  where.label = false;  // in E_align and E_val, not E_label
  ASSERT_TRUE(shifted->addEnergyTerm([c] { return std::make_unique<Constant>(c); }, w, where).ok());
  std::vector<TrackResult> a, b;
  trackAll(*plain, &a);
  trackAll(*shifted, &b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // A constant moves nothing (up to the optimiser's arithmetic on shifted values).
    EXPECT_NEAR(a[i].hand.translation.x(), b[i].hand.translation.x(), 1e-6) << i;
    EXPECT_EQ(a[i].chosen_proposal, b[i].chosen_proposal) << i;
    for (int k = 0; k < 2; ++k) {
      const ProposalEnergies& pa = a[i].proposals[std::size_t(k)];
      const ProposalEnergies& pb = b[i].proposals[std::size_t(k)];
      EXPECT_NEAR(pb.align, pa.align + w * c, 1e-6) << i << " proposal " << k;
      EXPECT_NEAR(pb.label, pa.label, 1e-6) << i << " proposal " << k;
      EXPECT_NEAR(pb.val, pa.val + w * c, 1e-6) << i << " proposal " << k;
    }
  }
}

TEST(CustomTerm, BadArgumentsAreErrorsAndTheTrackerStaysUsable) {
  ASSERT_TRUE(frames().error.empty()) << frames().error;
  std::unique_ptr<Tracker> tracker = makeTracker();
  ASSERT_NE(tracker, nullptr);
  auto shared = std::make_shared<Shared>();
  const EnergyTermFactory good = wristPull(shared, trueWrist(0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* name;
    Status status;
    const char* message;
  };
  EnergyTermPlacement nowhere;
  nowhere.align = nowhere.label = nowhere.val = false;
  int calls = 0;
  const EnergyTermFactory null_on_third = [&]() -> std::unique_ptr<EnergyTerm> {
    if (++calls == 3) return nullptr;
    return std::make_unique<Constant>(1.0);
  };
  const std::vector<Case> cases = {
      {"empty factory", tracker->addEnergyTerm(EnergyTermFactory(), 1.0), "factory is empty"},
      {"null term", tracker->addEnergyTerm([] { return std::unique_ptr<EnergyTerm>(); }, 1.0),
       "factory returned null"},
      {"null on the third object", tracker->addEnergyTerm(null_on_third, 1.0),
       "factory returned null"},
      {"negative weight", tracker->addEnergyTerm(good, -1.0), "weight = -1"},
      {"nan weight", tracker->addEnergyTerm(good, nan), "weight = nan"},
      {"infinite weight", tracker->addEnergyTerm(good, std::numeric_limits<double>::infinity()),
       "must be finite and >= 0"},
      {"weight 1e300", tracker->addEnergyTerm(good, 1e300), "at most 1e6"},
      {"nowhere", tracker->addEnergyTerm(good, 1.0, nowhere), "selects no energy"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(c.status.code(), StatusCode::kInvalidArgument) << c.name;
    EXPECT_NE(c.status.message().find("addEnergyTerm"), std::string::npos) << c.status.message();
    EXPECT_NE(c.status.message().find(c.message), std::string::npos)
        << c.name << ": " << c.status.message();
  }
  EXPECT_EQ(shared->made, 0);
  // Weight 0 adds nothing (the factory is not called).
  EXPECT_TRUE(tracker->addEnergyTerm(good, 0.0).ok());
  EXPECT_EQ(shared->made, 0);
  // None of it changed the tracker: it tracks as one that never saw them.
  std::unique_ptr<Tracker> fresh = makeTracker();
  ASSERT_NE(fresh, nullptr);
  const Eigen::Vector3d w_used = trackAll(*tracker);
  const Eigen::Vector3d w_fresh = trackAll(*fresh);
  EXPECT_EQ(w_used, w_fresh);
}

TEST(CustomTerm, AFailingTermIsATrackErrorNamingItAndTheTrackerRecovers) {
  ASSERT_TRUE(frames().error.empty()) << frames().error;
  for (bool two_threads : {true, false}) {
    SCOPED_TRACE(two_threads ? "two threads" : "one thread");
    std::unique_ptr<Tracker> tracker = makeTracker(two_threads);
    ASSERT_NE(tracker, nullptr);
    auto shared = std::make_shared<Shared>();
    ASSERT_TRUE(tracker->addEnergyTerm(wristPull(shared, trueWrist(0)), 1e-4).ok());
    ASSERT_TRUE(tracker->setPose(frames().truth[0]).ok());
    TrackResult r;
    ASSERT_TRUE(tracker->track(frames().frames[0].view(), &r).ok());
    const Eigen::Vector3d before = r.keypoints[0];
    shared->fail = true;
    const Status s = tracker->track(frames().frames[1].view(), &r);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("pose term 'wrist_pull'"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("not finite"), std::string::npos) << s.message();
    EXPECT_EQ(r.status, TrackStatus::kNoHand);
    // The failed frame changed nothing: the same frame tracks as it would have.
    shared->fail = false;
    ASSERT_TRUE(tracker->track(frames().frames[1].view(), &r).ok());
    EXPECT_EQ(r.status, TrackStatus::kTracked);
    EXPECT_LT((r.keypoints[0] - before).norm(), 30.0);
  }
}

// E = |p_indexTip − target|²: no shared state, no allocation.
class TipPull final : public PoseTerm {
 public:
  explicit TipPull(const Eigen::Vector3d& target) : target_(target) {}
  const char* name() const override { return "tip_pull"; }
  double energy(const PoseTermView& scene, PoseTermGradient* gradient) override {
    const Eigen::Vector3d r = scene.keypoint(HandKeypoint::kIndexTip) - target_;
    if (gradient) (void)gradient->addKeypoint(HandKeypoint::kIndexTip, 2.0 * r);  // as above
    return r.squaredNorm();
  }

 private:
  Eigen::Vector3d target_;
};

TEST(CustomTerm, TrackingWithATermDoesNotAllocateInTheSteadyState) {
  ASSERT_TRUE(frames().error.empty()) << frames().error;
  const int count = int(frames().frames.size());
  for (bool two_threads : {true, false}) {
    SCOPED_TRACE(two_threads ? "two threads" : "one thread");
    // Without the colour mask's opening and closing, which allocate (cv::getStructuringElement;
    // tracker_steady_state_test.cc measures the tracker with them).
    std::unique_ptr<Tracker> tracker = makeTracker(two_threads, /*morphology=*/false);
    ASSERT_NE(tracker, nullptr);
    const Eigen::Vector3d target = trueWrist(0) + Eigen::Vector3d(0, -100, 0);
    EnergyTermPlacement everywhere;
    everywhere.initialize = true;
    const Status added = tracker->addEnergyTerm(
        [target] { return std::make_unique<TipPull>(target); }, 1e-5, everywhere);
    ASSERT_TRUE(added.ok()) << added.toString();
    // Two passes grow every buffer to these frames' size; the third counts.
    TrackResult r;
    long n = 0;
    for (int pass = 0; pass < 3; ++pass) {
      ASSERT_TRUE(tracker->setPose(frames().truth[0]).ok());
      for (int i = 0; i < count; ++i) {
        const long before = hotrack_test::allocationCount();
        ASSERT_TRUE(tracker->track(frames().frames[std::size_t(i)].view(), &r).ok());
        if (pass == 2 && i >= 2) n += hotrack_test::allocationCount() - before;
      }
    }
    EXPECT_EQ(n, 0) << "allocations in frames 2–" << count - 1 << " of the third pass";
  }
}

}  // namespace
