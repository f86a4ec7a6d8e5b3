// The tracker's frame-alone check (TrackerOptions::recheck_every, issue 19 §2): started on a
// ball, the only thing in view, the tracker follows the ball by its hint; when a hand with its
// forearm comes in from the image's edge, nearer than the ball, the frame-alone candidates
// score the hand above the ball on every check, and after three checks the tracker switches
// to the hand and re-initialises there. With the check off it stays on the ball.
#include <gtest/gtest.h>
#include <hotrack/tracker.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

using hotrack::RgbdFrame;
using hotrack::TrackResult;
using hotrack::TrackStatus;

constexpr int kW = 320, kH = 240;
constexpr double kF = 280.0;
constexpr int kHandFrom = 5;  // the hand comes into view on this frame
constexpr int kFrames = 30;

hotrack::CameraIntrinsics camera() {
  hotrack::CameraIntrinsics c;
  c.width = kW, c.height = kH;
  c.fx = c.fy = kF;
  c.cx = 0.5 * kW, c.cy = 0.5 * kH;
  return c;
}

// Writes depth z (mm) at (x, y) when it is nearer than what is there.
void put(std::vector<float>& depth, int x, int y, double z) {
  if (x < 0 || y < 0 || x >= kW || y >= kH) return;
  float& d = depth[std::size_t(y) * kW + std::size_t(x)];
  if (d == 0 || z < d) d = float(z);
}

// A ball of radius r mm centred at pixel (u, v), its centre z mm away.
void ball(std::vector<float>& depth, double u, double v, double z, double r) {
  const double px = kF / z;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double ox = (x - u) / px, oy = (y - v) / px;
      const double q = r * r - ox * ox - oy * oy;
      if (q > 0) put(depth, x, y, z - std::sqrt(q));
    }
}

// An open hand (palm disc of radius 45 mm, four 80 mm fingers pointing up) at depth z centred
// at pixel (u, v), with a forearm 56 mm wide from the bottom edge into the palm.
void handWithForearm(std::vector<float>& depth, double u, double v, double z) {
  const double px = kF / z;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double ox = (x - u) / px, oy = (y - v) / px;
      bool in = ox * ox + oy * oy < 45.0 * 45.0;
      for (int f = 0; f < 4 && !in; ++f)
        in = -oy > 30 && -oy < 110 && std::abs(ox - (-27 + 18 * f)) < 7;
      if (in) put(depth, x, y, z - 10 * std::cos(std::hypot(ox, oy) / 60.0));
      // The forearm: below the palm's centre to the image's edge, farther as it goes down.
      if (y > v && std::abs(ox) < 28) put(depth, x, y, z + 0.25 * (y - v) / px);
    }
}

RgbdFrame frame(int i) {
  std::vector<float> depth(std::size_t(kW) * kH, 0.0f);
  ball(depth, 235, 110, 600, 55);
  if (i >= kHandFrom) handWithForearm(depth, 85, 110, 470);
  RgbdFrame f;
  f.resize(kW, kH, false);
  for (std::size_t k = 0; k < depth.size(); ++k)
    f.depthData()[k] = std::uint16_t(std::lround(depth[k]));
  f.index = i;
  f.timestamp_s = i / 30.0;
  return f;
}

struct Outcome {
  std::vector<TrackStatus> statuses;
  std::vector<double> tips_x;  // the fingertips' mean x, mm (the hand at x < 0, the ball > 0)
};

Outcome track(int recheck_every) {
  hotrack::TrackerOptions options;
  options.camera = camera();
  options.part_classifier = hotrack::PartClassifierChoice::kNone;
  options.recheck_every = recheck_every;
  options.input.hand_region.arm_bonus = 1.0;  // the hand's forearm wins it the frame-alone score
  auto tracker = hotrack::Tracker::create(options);
  EXPECT_TRUE(tracker.ok()) << tracker.status().toString();
  Outcome run;
  if (!tracker.ok()) return run;
  for (int i = 0; i < kFrames; ++i) {
    const RgbdFrame f = frame(i);
    TrackResult r;
    const hotrack::Status s = (*tracker)->track(f.view(), &r);
    EXPECT_TRUE(s.ok()) << s.toString();
    double x = 0;
    for (const auto& t : r.fingertips) x += t.x() / 5.0;
    run.statuses.push_back(r.status);
    run.tips_x.push_back(x);
  }
  return run;
}

TEST(TrackerRecheck, AStartOnABallIsLeftForTheHandThatComesIntoView) {
  const Outcome on = track(5);
  ASSERT_EQ(int(on.statuses.size()), kFrames);
  EXPECT_EQ(on.statuses[0], TrackStatus::kInitialized);
  EXPECT_GT(on.tips_x[kHandFrom - 1], 0) << "started on the ball";
  int switched = -1;
  for (int i = kHandFrom; i < kFrames && switched < 0; ++i)
    if (on.statuses[std::size_t(i)] == TrackStatus::kInitialized) switched = i;
  std::printf("recheck every 5 frames: switched to the hand on frame %d (in view from %d)\n",
              switched, kHandFrom);
  ASSERT_GE(switched, kHandFrom);
  EXPECT_LE(switched, kHandFrom + 15) << "three checks, five frames apart";
  EXPECT_LT(on.tips_x.back(), 0) << "on the hand at the end";

  const Outcome off = track(0);
  ASSERT_EQ(int(off.statuses.size()), kFrames);
  for (int i = 1; i < kFrames; ++i)
    EXPECT_NE(off.statuses[std::size_t(i)], TrackStatus::kInitialized) << "frame " << i;
  EXPECT_GT(off.tips_x.back(), 0) << "without the check it stays on the ball";
}

}  // namespace
