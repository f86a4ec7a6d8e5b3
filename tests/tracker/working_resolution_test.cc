// The working resolution (TrackerOptions::working_width, issue 20 §1): the reduction's camera
// and pixels, the option's checks, and one generated sequence rendered at 640×480 tracked at the
// working resolution and at the full one against the same scene rendered at 320×240.
#include "tracker/working_resolution.h"

#include <gtest/gtest.h>
#include <hotrack/eval.h>
#include <hotrack/part_classifier.h>
#include <hotrack/sequence.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <cstdio>
#include <memory>

#include "support/test_support.h"

using namespace hotrack;

namespace {

CameraIntrinsics vgaCamera() { return defaultSynthCamera().scaled(2.0); }

TEST(WorkingResolution, TheSmallestWholeFactorThatFits) {
  CameraIntrinsics c = vgaCamera();
  ASSERT_EQ(c.width, 640);
  EXPECT_EQ(internal::reductionFactor(c, 320), 2);
  EXPECT_EQ(internal::reductionFactor(c, 640), 1);
  EXPECT_EQ(internal::reductionFactor(c, 0), 1);
  EXPECT_EQ(internal::reductionFactor(c, 300), 3);
  c.width = 1280;
  EXPECT_EQ(internal::reductionFactor(c, 320), 4);
  c.width = 848;  // RealSense: 848 / 3 = 282 px
  EXPECT_EQ(internal::reductionFactor(c, 320), 3);
  EXPECT_EQ(internal::reductionFactor(defaultSynthCamera(), 320), 1);
}

// Reduced pixel (u, v) is the full frame's (k·u, k·v): a point projects to k times its reduced
// coordinates, and back-projects to the same place from either.
TEST(WorkingResolution, TheReducedCameraSeesThroughTheSampledPixels) {
  const CameraIntrinsics full = vgaCamera();
  for (int k : {2, 3, 4}) {
    const CameraIntrinsics r = internal::reducedCamera(full, k);
    EXPECT_EQ(r.width, full.width / k);
    EXPECT_EQ(r.height, full.height / k);
    EXPECT_TRUE(r.validate().ok());
    const Eigen::Vector3d p(37.0, -21.0, 480.0);
    const Eigen::Vector2d uf = full.project(p), ur = r.project(p);
    EXPECT_NEAR(uf.x(), k * ur.x(), 1e-9);
    EXPECT_NEAR(uf.y(), k * ur.y(), 1e-9);
    const Eigen::Vector3d back = r.backProject(ur.x(), ur.y(), p.z());
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-9);
  }
  EXPECT_EQ(internal::reducedCamera(full, 1), full);
}

TEST(WorkingResolution, SamplesThePixelOrTheFirstOfItsBlockWithDepth) {
  RgbdFrame full;
  full.resize(8, 4, true);
  for (int i = 0; i < 32; ++i) {
    full.depthData()[i] = std::uint16_t(100 + i);
    for (int c = 0; c < 3; ++c) full.colorData()[3 * i + c] = std::uint8_t(i);
  }
  full.depthData()[0] = 0;  // (0,0) empty: (1,0) of its block is taken
  full.depthData()[2] = 0;  // block (1,0): (2,0) and (3,0) empty, (2,1) taken
  full.depthData()[3] = 0;
  for (int i : {4, 5, 12, 13}) full.depthData()[i] = 0;  // block (2,0) has no depth at all
  full.depth_scale_mm = 0.5;
  full.index = 7;
  RgbdFrame reduced;
  reduced.resize(4, 2, true);
  internal::reduceFrame(full.view(), 2, &reduced);
  EXPECT_EQ(reduced.depthData()[0], 101);       // (1,0)
  EXPECT_EQ(reduced.colorData()[0], 1);         // its colour
  EXPECT_EQ(reduced.depthData()[1], 100 + 10);  // (2,1)
  EXPECT_EQ(reduced.colorData()[3], 10);
  EXPECT_EQ(reduced.depthData()[2], 0);
  EXPECT_EQ(reduced.depthData()[3], 106);  // (6,0): the pixel itself
  EXPECT_EQ(reduced.depthData()[4], 116);  // (0,2)
  EXPECT_EQ(reduced.depth_scale_mm, 0.5);
  EXPECT_EQ(reduced.index, 7);

  // Rows with padding (a stride longer than the row) read the same.
  std::vector<std::uint16_t> padded(4 * 10, 0);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) padded[std::size_t(y * 10 + x)] = full.depthData()[y * 8 + x];
  RgbdFrameView view = full.view();
  view.depth.data = padded.data();
  view.depth.stride_bytes = 20;
  view.color = ColorImageView();
  RgbdFrame again;
  again.resize(4, 2, false);
  internal::reduceFrame(view, 2, &again);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(again.depthData()[i], reduced.depthData()[i]) << i;
}

TEST(WorkingResolution, TheOptionIsCheckedAndTheTrackerReportsItsCamera) {
  TrackerOptions o;
  o.camera = vgaCamera();
  o.part_classifier = PartClassifierChoice::kNone;
  for (int bad : {-1, 1, 63, 8193}) {
    o.working_width = bad;
    const Status s = o.validate();
    EXPECT_NE(s.message().find("tracker.working_width"), std::string::npos) << s.toString();
  }
  o.camera.width = 8192;
  o.camera.height = 100;
  o.camera.cx = 4000;
  o.camera.cy = 50;
  o.working_width = 64;  // 8192 / 128 = 64 px wide, 0 rows high
  EXPECT_NE(o.validate().message().find("reduced"), std::string::npos) << o.validate().toString();

  o.camera = vgaCamera();
  o.working_width = 320;
  auto tracker = Tracker::create(o);
  ASSERT_TRUE(tracker.ok()) << tracker.status().toString();
  EXPECT_EQ((*tracker)->workingCamera().width, 320);
  EXPECT_EQ((*tracker)->workingCamera().height, 240);
  EXPECT_EQ((*tracker)->lastReducedFrame().depth.data, nullptr);  // nothing tracked yet
  o.working_width = 0;
  tracker = Tracker::create(o);
  ASSERT_TRUE(tracker.ok());
  EXPECT_EQ((*tracker)->workingCamera(), o.camera);
}

struct TrackedRun {
  double combined = 0;
  int frames = 0;
  int hand_gaussians = 0;
  double stage_ms = 0, total_ms = 0;  // summed over the frames
};

// Tracks `dir` from its first frame with the oracle (the forests aside: this compares the
// resolutions) and scores each frame.
TrackedRun trackSequence(const std::string& dir, int working_width, int frames) {
  TrackedRun run;
  auto source = ImageSequenceSource::open(dir);
  EXPECT_TRUE(source.ok()) << source.status().toString();
  if (!source.ok()) return run;
  const SequenceInfo info = (*source)->info();
  auto truth = (*source)->readGroundTruth();
  EXPECT_TRUE(truth.ok());
  if (!truth.ok()) return run;
  TrackerOptions options = TrackerOptions::forSequence(info);
  options.part_classifier = PartClassifierChoice::kNone;
  options.working_width = working_width;
  auto tracker = Tracker::create(options);
  EXPECT_TRUE(tracker.ok()) << tracker.status().toString();
  auto oracle = OracleLabelClassifier::fromSequence(dir);
  EXPECT_TRUE(oracle.ok());
  if (!tracker.ok() || !oracle.ok()) return run;
  (*tracker)->setPartClassifier(std::shared_ptr<PartClassifier>(std::move(oracle).value()));
  RgbdFrame frame;
  TrackResult r;
  for (int i = 0; i < frames; ++i) {
    EXPECT_TRUE((*source)->read(i, &frame).ok());
    const Status s = (*tracker)->track(frame.view(), &r);
    EXPECT_TRUE(s.ok()) << s.toString();
    if (r.status == TrackStatus::kNoHand) continue;
    AnnotatedPoints estimate;
    estimate.frame = truth->rows[std::size_t(i)].frame;
    for (int f = 0; f < kNumFingertips; ++f)
      estimate.fingertips[std::size_t(f)] = r.fingertips[std::size_t(f)];
    estimate.corners = r.corners;
    auto e = evaluateFrame(estimate, truth->rows[std::size_t(i)], info.object);
    if (e.ok() && e->combined_mm) run.combined += *e->combined_mm, ++run.frames;
    run.hand_gaussians += r.hand_data_gaussians;
    run.stage_ms += r.ms.segment + r.ms.classify + r.ms.mixture + r.ms.visibility + r.ms.optimize +
                    r.ms.initialize;
    run.total_ms += r.ms.total;
  }
  if (run.frames > 0) run.combined /= run.frames;
  return run;
}

// The Rotate script's first 30 frames rendered at 640×480 and at 320×240 (the same motion and
// noise seed). At the working resolution the 640×480 frames give about the data of the 320×240
// ones and an error within a few mm of theirs; at the full resolution four times the data.
TEST(WorkingResolution, A640By480SequenceTracksLikeTheSameSceneAt320By240) {
  const int frames = 30;
  hotrack_test::TempDir small("working_320"), large("working_640");
  BenchmarkOptions bench;
  bench.frames = frames;
  ASSERT_TRUE(writeBenchmarkSequence(BenchmarkSequence::kRotate, small.path(), bench).ok());
  bench.camera = vgaCamera();
  ASSERT_TRUE(writeBenchmarkSequence(BenchmarkSequence::kRotate, large.path(), bench).ok());
  const TrackedRun at320 = trackSequence(small.path(), 320, frames);
  const TrackedRun reduced = trackSequence(large.path(), 320, frames);
  const TrackedRun full = trackSequence(large.path(), 0, frames);
  std::printf(
      "Rotate, %d frames, oracle labels: 320x240 %.2f mm (%d hand Gaussians a frame); 640x480 "
      "reduced to 320 %.2f mm (%d); 640x480 in full %.2f mm (%d)\n",
      frames, at320.combined, at320.hand_gaussians / frames, reduced.combined,
      reduced.hand_gaussians / frames, full.combined, full.hand_gaussians / frames);
  EXPECT_EQ(at320.frames, frames);
  EXPECT_EQ(reduced.frames, frames);
  EXPECT_LT(reduced.combined, at320.combined + 5.0);
  EXPECT_LT(reduced.hand_gaussians, 1.5 * at320.hand_gaussians);
  EXPECT_GT(full.hand_gaussians, 2 * reduced.hand_gaussians);
  // Every per-frame cost is inside a stage (issue 20 §2): the stages add up to the total
  // within 5 % over the frames (summed, so that one frame the machine preempted does not
  // decide).
  for (const TrackedRun* r : {&at320, &reduced, &full}) {
    std::printf("stages %.1f ms of %.1f ms in total\n", r->stage_ms, r->total_ms);
    EXPECT_NEAR(r->stage_ms, r->total_ms, 0.05 * r->total_ms);
  }
}

}  // namespace
