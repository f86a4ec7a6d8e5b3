// The tracker on real frames (tests/data/sr305): each of the 19 SR305 frames given alone to a new
// tracker with its defaults (the shipped forests, automatic initialisation, no ground truth);
// the projected fingertips against the hand-made annotations.
#include <gtest/gtest.h>
#include <hotrack/tracker.h>

#include <cmath>
#include <cstdio>

#include "support/sr305.h"

namespace {

// The mean pixel distance of the named, annotated fingertips over the 19 frames, and its bound.
// Issue 18's goal is 10 px; the tracker does not reach it yet on these frames (docs/accuracy.md,
// "Real frames"): the bound below is today's figure with a margin, so that the test catches a
// regression of the input stage and is tightened as the tracker gets there.
constexpr double kGoalPx = 10.0;

// The frames are 640×480. With the defaults the tracker tracks at 320×240 (working_width) but
// initialises from the frame at its full resolution (full_resolution_init): from the reduced
// frame alone the same frames gave 36.4 px (4 of 19 within the goal) against 14.0 px (10 of
// 19) in full on 2026-12-25, a loss of the part labels at 320×240 that other ways of sampling
// the reduced pixels (22–36 px) and 6–12 hypotheses did not remove (docs/accuracy.md).
void initialiseEachFrame(int working_width, double bound_px) {
  const auto frames =
      hotrack_test::loadSr305(std::string(HOTRACK_TEST_SOURCE_DIR) + "/tests/data/sr305");
  ASSERT_EQ(frames.size(), 19u);
  double sum = 0, sum_unnamed = 0;
  int count = 0, within_goal = 0;
  for (const auto& f : frames) {
    hotrack::TrackerOptions options = hotrack::TrackerOptions::forSequence(f.info);
    if (working_width >= 0) options.working_width = working_width;
    auto tracker = hotrack::Tracker::create(options);
    ASSERT_TRUE(tracker.ok()) << tracker.status().toString();
    hotrack::TrackResult result;
    const hotrack::Status s = (*tracker)->track(f.view(), &result);
    ASSERT_TRUE(s.ok()) << s.toString();
    ASSERT_EQ(result.status, hotrack::TrackStatus::kInitialized) << f.source;
    double frame_sum = 0, frame_unnamed = 0;
    int frame_count = 0;
    std::array<Eigen::Vector2d, 5> px;
    for (int k = 0; k < 5; ++k)
      px[std::size_t(k)] = f.info.camera.project(result.fingertips[std::size_t(k)]);
    for (int k = 0; k < 5; ++k) {
      const auto& t = f.tips[std::size_t(k)];
      if (!t) continue;
      const Eigen::Vector2d a(t->x, t->y);
      frame_sum += (px[std::size_t(k)] - a).norm();
      double nearest = 1e9;  // whichever tracked fingertip is nearest: the names aside
      for (const auto& p : px) nearest = std::min(nearest, (p - a).norm());
      frame_unnamed += nearest;
      ++frame_count;
    }
    ASSERT_GT(frame_count, 0);
    const double mean = frame_sum / frame_count;
    std::printf("sr305 %-30s fingertips %5.1f px (nearest tracked tip %5.1f px)\n",
                f.source.c_str(), mean, frame_unnamed / frame_count);
    sum += mean;
    sum_unnamed += frame_unnamed / frame_count;
    within_goal += mean <= kGoalPx ? 1 : 0;
    ++count;
  }
  const double mean = sum / count;
  std::printf(
      "sr305, working width %s: fingertips %.1f px on average over %d frames (nearest "
      "tracked tip %.1f px); "
      "%d frame(s) within the %.0f px goal\n",
      working_width < 0 ? "default" : std::to_string(working_width).c_str(), mean, count,
      sum_unnamed / count, within_goal, kGoalPx);
  EXPECT_LE(mean, bound_px);
}

TEST(TrackerOnRealFrames, Sr305InitialisationFromEachFrameAloneAtFullResolution) {
  initialiseEachFrame(
      0, 30.0);  // 14.0 px on 2026-12-25 (20.1 px on 12-24, 80.4 px without hand finding)
}

TEST(TrackerOnRealFrames, Sr305InitialisationFromEachFrameAloneWithTheDefaults) {
  initialiseEachFrame(-1, 30.0);  // 14.0 px (36.4 px before full_resolution_init)
}

}  // namespace
