// The soak (issue 21 §13): one tracker through many frames that mix a generated sequence with
// dropped frames, frames of another size, garbage depth, empty and saturated frames, and good
// and bad poses set from outside. Every bad input is an error and leaves the tracker usable,
// nothing crashes, resident memory stays flat after the warm-up, and at the end the tracker
// tracks the clean sequence about as well as a new one does.
//
// 600 frames in the suite; the long run is HOTRACK_SOAK_FRAMES=10000 (docs/benchmarks.md).
#include <gtest/gtest.h>
#include <hotrack/hotrack.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "support/generated_sequence.h"

using namespace hotrack;

namespace {

constexpr int kSequenceFrames = 60;
constexpr int kDefaultSoakFrames = 600;
constexpr int kWarmUpFrames = 100;
// Resident memory may grow this much from the warm-up's end to the last frame: allocator
// slack, not a leak (a leak of one frame's buffers a frame would be 300 kB × frames).
constexpr double kMaxGrowthMb = 8.0;

// Resident set size of this process, MB (Linux /proc/self/statm).
double residentMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

int soakFrames() {
  const char* env = std::getenv("HOTRACK_SOAK_FRAMES");
  const int n = env != nullptr ? std::atoi(env) : kDefaultSoakFrames;
  return n > kWarmUpFrames ? n : kDefaultSoakFrames;
}

const hotrack_test::GeneratedSequence& sequence() {
  static const hotrack_test::GeneratedSequence s("soak-", BenchmarkSequence::kRotate,
                                                 kSequenceFrames);
  return s;
}

std::unique_ptr<Tracker> newTracker() {
  return sequence().tracker(TrackerOptions::forSequence(sequence().info));
}

// The clean sequence from its first frame: the mean fingertip error of its last 20 frames.
double cleanRunError(Tracker& tracker) {
  const auto& s = sequence();
  double sum = 0;
  int n = 0;
  for (int i = 0; i < kSequenceFrames; ++i) {
    TrackResult r;
    EXPECT_TRUE(tracker.track(s.frames[std::size_t(i)].view(), &r).ok()) << "frame " << i;
    const double e = s.fingertipError(i, r);
    if (i >= kSequenceFrames - 20 && std::isfinite(e)) sum += e, ++n;
  }
  return n ? sum / n : std::nan("");
}

RgbdFrame filledFrame(int w, int h, std::uint16_t depth, std::int64_t index) {
  RgbdFrame f;
  f.resize(w, h, true);
  std::fill(f.depthData(), f.depthData() + std::size_t(w) * h, depth);
  std::fill(f.colorData(), f.colorData() + std::size_t(w) * h * 3, std::uint8_t(90));
  f.index = index;
  return f;
}

TEST(TrackerSoak, MixedFramesAndPosesLeaveTheTrackerUsableAndItsMemoryFlat) {
  const auto& s = sequence();
  ASSERT_EQ(int(s.frames.size()), kSequenceFrames);
  const int w = s.info.camera.width, h = s.info.camera.height;
  auto fresh = newTracker();
  ASSERT_NE(fresh, nullptr);
  const double fresh_error = cleanRunError(*fresh);

  auto tracker = newTracker();
  ASSERT_NE(tracker, nullptr);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> event(0, 99), skip(1, 5), depth(0, 5000);
  const int frames = soakFrames();
  int cursor = 0, errors = 0, tracked = 0;
  double warm_mb = 0;
  for (int i = 0; i < frames; ++i) {
    if (i == kWarmUpFrames) warm_mb = residentMb();
    TrackResult r;
    const int e = event(rng);
    if (e < 70) {  // the sequence, with dropped frames now and then
      if (e < 10) cursor += skip(rng);
      cursor %= kSequenceFrames;
      ASSERT_TRUE(tracker->track(s.frames[std::size_t(cursor)].view(), &r).ok()) << i;
      tracked += r.status == TrackStatus::kTracked ? 1 : 0;
      ++cursor;
    } else if (e < 75) {  // another size: an error, nothing changed
      const RgbdFrame f = filledFrame(w / 2, h / 2, 500, i);
      const Status st = tracker->track(f.view(), &r);
      EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << i << ": " << st.toString();
      ++errors;
    } else if (e < 80) {  // garbage depth and colour
      RgbdFrame f = filledFrame(w, h, 0, i);
      for (std::size_t k = 0; k < std::size_t(w) * h; ++k)
        f.depthData()[k] = std::uint16_t(depth(rng));
      for (std::size_t k = 0; k < std::size_t(w) * h * 3; ++k)
        f.colorData()[k] = std::uint8_t(rng());
      const Status st = tracker->track(f.view(), &r);
      EXPECT_TRUE(st.ok()) << i << ": " << st.toString();
    } else if (e < 85) {  // empty, or saturated
      const RgbdFrame f = filledFrame(w, h, e < 83 ? 0 : 65535, i);
      const Status st = tracker->track(f.view(), &r);
      EXPECT_TRUE(st.ok()) << i << ": " << st.toString();
      EXPECT_EQ(r.status, TrackStatus::kNoHand) << i;
    } else if (e < 90) {  // a bad pose: refused, nothing changed
      ScenePose bad = s.truePose(cursor % kSequenceFrames);
      bad.hand.translation.x() = std::numeric_limits<double>::quiet_NaN();
      EXPECT_FALSE(tracker->setPose(bad).ok()) << i;
      ++errors;
    } else if (e < 95) {  // a good pose far from the hand: the tracker must find it again
      ScenePose far = s.truePose(cursor % kSequenceFrames);
      far.hand.translation += Eigen::Vector3d(150, -80, 200);
      EXPECT_TRUE(tracker->setPose(far).ok()) << i;
    } else {  // a pose from the truth
      EXPECT_TRUE(tracker->setPose(s.truePose(cursor % kSequenceFrames)).ok()) << i;
    }
    if (HasFatalFailure()) return;
  }
  const double end_mb = residentMb();
  // Straight on from whatever the soak left (the hand jumps to the sequence's first frame), and
  // again after reset(): nothing of the soak may remain in either.
  const double recovered_error = cleanRunError(*tracker);
  tracker->reset();
  const double soaked_error = cleanRunError(*tracker);
  std::printf(
      "soak: %d frames (%d tracked from the last pose, %d bad inputs refused); resident %.1f MB "
      "after %d frames, %.1f MB at the end (+%.1f); afterwards the clean sequence %.1f mm straight "
      "on, %.1f mm after reset(), against %.1f mm for a new tracker\n",
      frames, tracked, errors, warm_mb, kWarmUpFrames, end_mb, end_mb - warm_mb, recovered_error,
      soaked_error, fresh_error);
  EXPECT_GT(tracked, frames / 4);
  EXPECT_LE(end_mb - warm_mb, kMaxGrowthMb);
  EXPECT_LE(recovered_error, fresh_error + 10.0);
  EXPECT_NEAR(soaked_error, fresh_error, 1e-9) << "reset() leaves nothing of the soak";
}

}  // namespace
