// The hand's size from the data (issue 19 §5): the estimate's rule, forSequence's default, and a
// generated sequence of a small hand tracked with no scale given.
#include <gtest/gtest.h>
#include <hotrack/part_classifier.h>
#include <hotrack/sequence.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "support/test_support.h"
#include "tracker/scale_estimate.h"

using namespace hotrack;

namespace {

TEST(HandScaleEstimate, UpperQuartileOfTheMeasuresThenFrozen) {
  internal::HandScaleEstimate e(5, 0.75);
  e.reset(1.0);
  EXPECT_DOUBLE_EQ(e.scale(), 1.0);
  EXPECT_FALSE(e.frozen());
  EXPECT_DOUBLE_EQ(e.add(0.90), 0.90);
  EXPECT_DOUBLE_EQ(e.add(std::numeric_limits<double>::quiet_NaN()), 0.90);  // ignored
  e.add(0.80);
  e.add(1.00);
  e.add(0.85);
  EXPECT_FALSE(e.frozen());
  // 0.80 0.85 0.90 0.95 1.00: the upper quartile is 0.95.
  EXPECT_NEAR(e.add(0.95), 0.95, 1e-12);
  EXPECT_TRUE(e.frozen());
  EXPECT_NEAR(e.add(2.0), 0.95, 1e-12);  // frozen: no change
  EXPECT_EQ(e.frames(), 5);
  e.reset(1.1);
  EXPECT_FALSE(e.frozen());
  EXPECT_DOUBLE_EQ(e.scale(), 1.1);
}

TEST(HandScale, ForSequenceEstimatesOnlyWithoutAGivenScale) {
  SequenceInfo info;
  info.camera = defaultSynthCamera();
  EXPECT_TRUE(TrackerOptions::forSequence(info).estimate_hand_scale);
  info.has_hand_scale = true;
  info.hand_scale = 0.9;
  const TrackerOptions o = TrackerOptions::forSequence(info);
  EXPECT_FALSE(o.estimate_hand_scale);
  EXPECT_DOUBLE_EQ(o.hand_scale, 0.9);
  TrackerOptions bad = o;
  bad.hand_scale_step = 0;
  EXPECT_NE(bad.validate().message().find("hand_scale_step"), std::string::npos);
  bad = o;
  bad.hand_scale_min_confidence = 2;
  EXPECT_NE(bad.validate().message().find("hand_scale_min_confidence"), std::string::npos);
}

TEST(HandScale, WrittenOnlyWhenGiven) {
  hotrack_test::TempDir dir("hand_scale_info");
  SequenceInfo info;
  info.camera = defaultSynthCamera();
  ASSERT_TRUE(writeSequenceInfo(dir.path(), info).ok());
  auto read = readSequenceInfo(dir.path());
  ASSERT_TRUE(read.ok()) << read.status().toString();
  EXPECT_FALSE(read->has_hand_scale);
  info.has_hand_scale = true;
  ASSERT_TRUE(writeSequenceInfo(dir.path(), info).ok());
  read = readSequenceInfo(dir.path());
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(read->has_hand_scale);
  EXPECT_DOUBLE_EQ(read->hand_scale, 1.0);
}

// The Rigid script with a hand of scale 0.88, tracked from its first frame (automatic
// initialisation, the sequence's labels) by a tracker that is told nothing of the size and
// starts at 1.0 (13.6 % too large): after 45 frames the estimate is frozen within 5 %.
TEST(HandScale, ASmallHandIsMeasuredWithin5PercentFromTheData) {
  hotrack_test::TempDir dir("hand_scale_rigid");
  BenchmarkOptions bench;
  bench.frames = 45;
  bench.hand_scale = 0.88;
  ASSERT_TRUE(writeBenchmarkSequence(BenchmarkSequence::kRigid, dir.path(), bench).ok());
  auto source = ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok()) << source.status().toString();
  SequenceInfo info = (*source)->info();
  ASSERT_NEAR(info.hand_scale, 0.88, 1e-9);
  info.has_hand_scale = false;  // as a recording without hand.scale
  info.hand_scale = 1.0;
  TrackerOptions options = TrackerOptions::forSequence(info);
  ASSERT_TRUE(options.estimate_hand_scale);
  options.part_classifier = PartClassifierChoice::kNone;
  auto tracker = Tracker::create(options);
  ASSERT_TRUE(tracker.ok()) << tracker.status().toString();
  auto oracle = OracleLabelClassifier::fromSequence(dir.path());
  ASSERT_TRUE(oracle.ok());
  (*tracker)->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(oracle).value()));
  RgbdFrame frame;
  TrackResult r;
  int frozen_at = -1;
  for (int i = 0; i < 45; ++i) {
    ASSERT_TRUE((*source)->next(&frame).ok());
    ASSERT_TRUE((*tracker)->track(frame.view(), &r).ok());
    if (frozen_at < 0 && r.hand_scale_frozen) frozen_at = i;
  }
  std::printf("estimated scale %.3f (true 0.88, start 1.0), frozen at frame %d\n", r.hand_scale,
              frozen_at);
  EXPECT_TRUE(r.hand_scale_frozen);
  EXPECT_NEAR(r.hand_scale / 0.88, 1.0, 0.05);
  EXPECT_DOUBLE_EQ((*tracker)->handModel().scale(), r.hand_scale);
}

}  // namespace
