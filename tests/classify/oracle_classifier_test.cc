// The oracle classifier against rendered, labelled frames: its histograms' argmax is the label
// image, its softening and flipping do what the options say, and bad input gives errors.
#include <gtest/gtest.h>
#include <hotrack/part_classifier.h>
#include <hotrack/render.h>
#include <hotrack/segmentation.h>
#include <hotrack/sequence.h>
#include <hotrack/synth.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace hotrack;
using hotrack_test::TempDir;

namespace {

// A few rendered frames of a hand holding a box before a wall, written as a sequence with
// labels, kept in memory too.
struct RenderedSequence {
  CameraIntrinsics camera;
  std::vector<RgbdFrame> frames;
  std::vector<std::vector<std::uint8_t>> labels;
};

RenderedSequence writeRenderedSequence(const std::string& dir, int frames = 3) {
  RenderedSequence seq;
  seq.camera = defaultSynthCamera().scaled(0.5);  // 160×120: fast
  const HandModel model;
  Expected<Renderer> renderer = Renderer::create(seq.camera);
  EXPECT_TRUE(renderer.ok()) << renderer.status().toString();
  SequenceInfo info;
  info.camera = seq.camera;
  info.object.shape = ObjectShape::kBox;
  info.object.size_mm = Eigen::Vector3d(40, 60, 90);
  auto writer = SequenceWriter::create(dir, info);
  EXPECT_TRUE(writer.ok()) << writer.status().toString();
  for (int i = 0; i < frames; ++i) {
    RenderScene scene;
    scene.hand_model = &model;
    scene.hand_pose.rotation << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // palm to the camera, fingers up
    scene.hand_pose.translation = Eigen::Vector3d(10.0 * i, 60, 450);
    scene.hand_pose.angles[angleIndex(HandDof::kIndexMcpFlexion)] = 0.3 * i;
    scene.object = info.object;
    scene.cam_from_object =
        RigidPose::fromAxisAngle(Eigen::Vector3d(0.2, 0.4, 0), Eigen::Vector3d(40, -10, 400));
    scene.planes.push_back(RenderPlane());  // a wall at 900 mm: every pixel has a label
    seq.frames.emplace_back();
    seq.labels.emplace_back();
    EXPECT_TRUE(renderer->render(scene, &seq.frames.back(), &seq.labels.back()).ok());
    seq.frames.back().index = i;
    EXPECT_TRUE((*writer)->write(seq.frames.back().view(), seq.labels.back().data()).ok());
  }
  EXPECT_TRUE((*writer)->finish().ok());
  return seq;
}

// Every pixel with a depth reading counts as a hand pixel: the depth as floats, roi = image.
struct WholeFrameInput {
  std::vector<float> depth_mm;
  PartClassifierInput input;
};

WholeFrameInput wholeFrame(const RgbdFrame& frame, const CameraIntrinsics& camera) {
  WholeFrameInput w;
  const int n = frame.width() * frame.height();
  w.depth_mm.resize(n);
  for (int i = 0; i < n; ++i) w.depth_mm[i] = static_cast<float>(frame.depthData()[i]);
  w.input.frame = frame.view();
  w.input.hand_depth = DepthMmView{w.depth_mm.data(), frame.width(), frame.height()};
  w.input.roi = PixelRect{0, 0, frame.width(), frame.height()};
  w.input.camera = camera;
  return w;
}

std::unique_ptr<OracleLabelClassifier> makeOracle(const std::string& dir,
                                                  const OracleLabelOptions& options = {}) {
  auto oracle = OracleLabelClassifier::fromSequence(dir, options);
  EXPECT_TRUE(oracle.ok()) << oracle.status().toString();
  return oracle.ok() ? std::move(oracle).value() : nullptr;
}

TEST(OracleClassifier, ArgmaxIsTheLabelImageOnEveryPixel) {
  TempDir dir("oracle-argmax");
  const RenderedSequence seq = writeRenderedSequence(dir.path());
  auto oracle = makeOracle(dir.path());
  ASSERT_NE(oracle, nullptr);
  EXPECT_STREQ(oracle->name(), "oracle");
  PartHistograms out;
  std::array<int, kNumPartLabels> seen{};
  for (std::size_t f = 0; f < seq.frames.size(); ++f) {
    WholeFrameInput w = wholeFrame(seq.frames[f], seq.camera);
    ASSERT_TRUE(oracle->classify(w.input, &out).ok());
    ASSERT_EQ(out.width(), seq.camera.width);
    ASSERT_EQ(out.height(), seq.camera.height);
    for (int y = 0; y < out.height(); ++y) {
      for (int x = 0; x < out.width(); ++x) {
        const int label = seq.labels[f][y * out.width() + x];
        ASSERT_EQ(static_cast<int>(out.argmax(x, y)), label) << x << "," << y;
        ++seen[label];
        // One-hot: exactly 1 on the label, 0 elsewhere.
        for (int k = 0; k < kNumPartLabels; ++k)
          ASSERT_EQ(out.pixel(x, y)[k], k == label ? 1.0f : 0.0f);
      }
    }
  }
  // The frames show every class (so the test means something).
  for (int k = 0; k < kNumPartLabels; ++k) EXPECT_GT(seen[k], 0) << partLabelName(PartLabel(k));
}

TEST(OracleClassifier, OnlyHandPixelsInsideTheRoiGetHistograms) {
  TempDir dir("oracle-hand");
  const RenderedSequence seq = writeRenderedSequence(dir.path(), 1);
  auto oracle = makeOracle(dir.path());
  ASSERT_NE(oracle, nullptr);
  // The real segmentation: the wall is cut by far_mm, the box has no colour range (hand).
  SegmentedFrame segmented;
  ASSERT_TRUE(
      segmented.compute(seq.frames[0].view(), DepthRangeOptions(), ObjectSegmentationOptions())
          .ok());
  ASSERT_GT(segmented.handPixelCount(), 500);
  PartClassifierInput input;
  input.frame = seq.frames[0].view();
  input.hand_depth = DepthMmView{segmented.handDepthMm(), segmented.width(), segmented.height()};
  input.roi = segmented.roi();
  input.camera = seq.camera;
  PartHistograms out;
  ASSERT_TRUE(oracle->classify(input, &out).ok());
  int hand = 0;
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      const int i = y * out.width() + x;
      float sum = 0;
      for (int k = 0; k < kNumPartLabels; ++k) sum += out.pixel(x, y)[k];
      if (segmented.handDepthMm()[i] > 0) {
        ++hand;
        ASSERT_EQ(sum, 1.0f);
        ASSERT_EQ(static_cast<int>(out.argmax(x, y)), seq.labels[0][i]);
      } else {
        ASSERT_EQ(sum, 0.0f) << "not a hand pixel: no evidence";
      }
    }
  }
  EXPECT_EQ(hand, segmented.handPixelCount());
}

TEST(OracleClassifier, ConfidenceSpreadsTheRestEvenly) {
  TempDir dir("oracle-confidence");
  const RenderedSequence seq = writeRenderedSequence(dir.path(), 1);
  OracleLabelOptions options;
  options.confidence = 0.6;
  auto oracle = makeOracle(dir.path(), options);
  ASSERT_NE(oracle, nullptr);
  WholeFrameInput w = wholeFrame(seq.frames[0], seq.camera);
  PartHistograms out;
  ASSERT_TRUE(oracle->classify(w.input, &out).ok());
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      const int label = seq.labels[0][y * out.width() + x];
      ASSERT_EQ(static_cast<int>(out.argmax(x, y)), label);
      double sum = 0;
      for (int k = 0; k < kNumPartLabels; ++k) {
        ASSERT_NEAR(out.pixel(x, y)[k], k == label ? 0.6 : 0.05, 1e-6);
        sum += out.pixel(x, y)[k];
      }
      ASSERT_NEAR(sum, 1.0, 1e-5);
    }
  }
}

// The fraction of pixels whose argmax is not their label, checking each flip is a hand part.
double flippedFraction(const PartHistograms& out, const std::vector<std::uint8_t>& labels) {
  int flipped = 0;
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      const int label = labels[y * out.width() + x];
      const int got = static_cast<int>(out.argmax(x, y));
      if (got == label) continue;
      ++flipped;
      EXPECT_GE(got, static_cast<int>(PartLabel::kPalm));
      EXPECT_LE(got, static_cast<int>(PartLabel::kLittle));
    }
  }
  return static_cast<double>(flipped) / (out.width() * out.height());
}

TEST(OracleClassifier, FlipFractionFlipsThatShareToWrongHandParts) {
  TempDir dir("oracle-flip");
  const RenderedSequence seq = writeRenderedSequence(dir.path(), 2);
  for (double fraction : {0.05, 0.2, 0.5, 1.0}) {
    OracleLabelOptions options;
    options.flip_fraction = fraction;
    options.confidence = 0.8;
    auto oracle = makeOracle(dir.path(), options);
    ASSERT_NE(oracle, nullptr);
    PartHistograms out;
    for (int f = 0; f < 2; ++f) {
      WholeFrameInput w = wholeFrame(seq.frames[f], seq.camera);
      ASSERT_TRUE(oracle->classify(w.input, &out).ok());
      // 19200 pixels: the binomial standard deviation is at most 0.0036.
      EXPECT_NEAR(flippedFraction(out, seq.labels[f]), fraction, 0.015) << fraction;
    }
  }
}

TEST(OracleClassifier, FlipsAreDeterministicPerSeedAndFrame) {
  TempDir dir("oracle-seed");
  const RenderedSequence seq = writeRenderedSequence(dir.path(), 2);
  OracleLabelOptions options;
  options.flip_fraction = 0.3;
  auto a = makeOracle(dir.path(), options);
  auto b = makeOracle(dir.path(), options);
  options.seed = 2;
  auto c = makeOracle(dir.path(), options);
  ASSERT_TRUE(a && b && c);
  PartHistograms ha, hb, hc;
  WholeFrameInput w0 = wholeFrame(seq.frames[0], seq.camera);
  WholeFrameInput w1 = wholeFrame(seq.frames[1], seq.camera);
  // a sees frame 0 then 1; b sees only frame 1: frame 1's flips are the same.
  ASSERT_TRUE(a->classify(w0.input, &ha).ok());
  ASSERT_TRUE(a->classify(w1.input, &ha).ok());
  ASSERT_TRUE(b->classify(w1.input, &hb).ok());
  ASSERT_TRUE(c->classify(w1.input, &hc).ok());
  const std::size_t n = std::size_t(ha.width()) * ha.height() * kNumPartLabels;
  EXPECT_TRUE(std::equal(ha.data(), ha.data() + n, hb.data()));
  EXPECT_FALSE(std::equal(ha.data(), ha.data() + n, hc.data()));
}

TEST(OracleClassifier, NoAllocationAfterTheFirstFrame) {
  TempDir dir("oracle-steady");
  const RenderedSequence seq = writeRenderedSequence(dir.path(), 3);
  auto oracle = makeOracle(dir.path());
  ASSERT_NE(oracle, nullptr);
  PartHistograms out;
  WholeFrameInput w = wholeFrame(seq.frames[0], seq.camera);
  ASSERT_TRUE(oracle->classify(w.input, &out).ok());
  const float* first = out.data();
  ASSERT_NE(first, nullptr);
  for (int round = 0; round < 3; ++round) {
    for (std::size_t f = 0; f < seq.frames.size(); ++f) {
      WholeFrameInput wf = wholeFrame(seq.frames[f], seq.camera);
      wf.input.roi = PixelRect{5 * round, 3 * round, 100, 80};  // the roi moves
      ASSERT_TRUE(oracle->classify(wf.input, &out).ok());
      EXPECT_EQ(out.data(), first);
      EXPECT_EQ(out.view().data, first);
    }
  }
}

TEST(PartHistograms, ResetClearsWhatWasWritten) {
  PartHistograms h;
  h.reset(20, 10);
  float* bins = h.writable(PixelRect{3, 2, 5, 4});
  for (int y = 2; y < 6; ++y)
    for (int x = 3; x < 8; ++x) bins[(y * 20 + x) * kNumPartLabels + 4] = 2.0f;
  EXPECT_EQ(h.argmax(4, 3), PartLabel::kIndex);
  h.reset(20, 10);
  for (int i = 0; i < 20 * 10 * kNumPartLabels; ++i) ASSERT_EQ(h.data()[i], 0.0f);
  EXPECT_EQ(h.argmax(4, 3), PartLabel::kBackground);
  // A smaller size keeps the buffer.
  const float* before = h.data();
  h.reset(10, 5);
  EXPECT_EQ(h.data(), before);
  EXPECT_EQ(h.view().width, 10);
  h.reset(-3, 4);
  EXPECT_EQ(h.width(), 0);
  EXPECT_EQ(h.data(), nullptr);
}

// ---- Errors ----

TEST(OracleClassifier, RejectsASequenceWithoutLabels) {
  TempDir dir("oracle-nolabels");
  hotrack_test::TestSequenceOptions options;
  options.labels = false;
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path(), options).ok());
  auto oracle = OracleLabelClassifier::fromSequence(dir.path());
  ASSERT_FALSE(oracle.ok());
  EXPECT_EQ(oracle.status().code(), StatusCode::kNotFound);
  EXPECT_NE(oracle.status().message().find("labels/"), std::string::npos)
      << oracle.status().message();
  // A directory that is no sequence at all.
  auto none = OracleLabelClassifier::fromSequence(dir.file("nothing"));
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("nothing"), std::string::npos);
}

TEST(OracleClassifier, RejectsBadOptionsNamingTheField) {
  TempDir dir("oracle-options");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  struct Case {
    double confidence, flip;
    const char* field;
  };
  for (const Case& c : {Case{0.1, 0, "oracle.confidence"}, Case{1.0 / 9, 0, "oracle.confidence"},
                        Case{1.5, 0, "oracle.confidence"}, Case{NAN, 0, "oracle.confidence"},
                        Case{1, -0.1, "oracle.flip_fraction"}, Case{1, 2, "oracle.flip_fraction"},
                        Case{1, NAN, "oracle.flip_fraction"}}) {
    OracleLabelOptions options;
    options.confidence = c.confidence;
    options.flip_fraction = c.flip;
    EXPECT_FALSE(options.validate().ok());
    auto oracle = OracleLabelClassifier::fromSequence(dir.path(), options);
    ASSERT_FALSE(oracle.ok());
    EXPECT_EQ(oracle.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(oracle.status().message().find(c.field), std::string::npos)
        << oracle.status().message();
  }
  OracleLabelOptions edge;
  edge.confidence = 0.12;
  edge.flip_fraction = 1;
  EXPECT_TRUE(edge.validate().ok());
}

// The test sequence (32×24, 4 frames) with its depth as the hand.
struct SmallSequence {
  TempDir dir{"oracle-small"};
  std::unique_ptr<ImageSequenceSource> source;
  RgbdFrame frame;
  std::vector<float> depth;
  PartClassifierInput input;

  explicit SmallSequence(std::int64_t index = 0) {
    EXPECT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
    source = std::move(ImageSequenceSource::open(dir.path())).value();
    EXPECT_TRUE(source->read(index, &frame).ok());
    depth.assign(frame.depthData(), frame.depthData() + 32 * 24);
    input.frame = frame.view();
    input.hand_depth = DepthMmView{depth.data(), 32, 24};
    input.roi = PixelRect{0, 0, 32, 24};
    input.camera = source->intrinsics();
  }
};

// A classify error leaves out all zero (or empty) and names `needle`.
void expectClassifyError(OracleLabelClassifier* oracle, const PartClassifierInput& input,
                         const std::string& needle) {
  PartHistograms out;
  const Status status = oracle->classify(input, &out);
  ASSERT_FALSE(status.ok()) << needle;
  EXPECT_NE(status.message().find(needle), std::string::npos) << status.message();
  const std::size_t n = std::size_t(out.width()) * out.height() * kNumPartLabels;
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(out.data()[i], 0.0f);
}

TEST(OracleClassifier, SmallSequenceLabelsMatch) {
  SmallSequence s(2);
  auto oracle = makeOracle(s.dir.path());
  PartHistograms out;
  ASSERT_TRUE(oracle->classify(s.input, &out).ok());
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) ASSERT_EQ(static_cast<int>(out.argmax(x, y)), (x + y) % 9);
}

TEST(OracleClassifier, PerFrameErrorsNameTheLabelFile) {
  SmallSequence s;
  auto oracle = makeOracle(s.dir.path());
  ASSERT_NE(oracle, nullptr);
  // Frame 1: a label image of the wrong size.
  cv::imwrite(sequenceFramePath(s.dir.path(), "labels", 1),
              cv::Mat(12, 16, CV_8UC1, cv::Scalar(2)));
  // Frame 2: not a PNG.
  std::ofstream(sequenceFramePath(s.dir.path(), "labels", 2)) << "garbage, not a PNG";
  // Frame 3: removed after opening.
  fs::remove(sequenceFramePath(s.dir.path(), "labels", 3));
  // Frame 0: a label above 8.
  cv::imwrite(sequenceFramePath(s.dir.path(), "labels", 0),
              cv::Mat(24, 32, CV_8UC1, cv::Scalar(9)));
  for (int i = 0; i < 4; ++i) {
    s.input.frame_index = i;
    expectClassifyError(oracle.get(), s.input, "labels/00000" + std::to_string(i) + ".png");
  }
  s.input.frame_index = 1;
  PartHistograms out;
  EXPECT_NE(oracle->classify(s.input, &out).message().find("16x12"), std::string::npos);
}

TEST(OracleClassifier, BadInputIsAnErrorNotACrash) {
  SmallSequence s;
  auto oracle = makeOracle(s.dir.path());
  ASSERT_NE(oracle, nullptr);
  PartHistograms out;
  EXPECT_FALSE(oracle->classify(s.input, nullptr).ok());

  PartClassifierInput in = s.input;
  in.frame_index = 4;  // the sequence has 4 frames
  expectClassifyError(oracle.get(), in, "frame 4");
  in.frame_index = -1;
  in.frame.index = -1;
  expectClassifyError(oracle.get(), in, "frame -1");

  in = s.input;
  in.hand_depth.data = nullptr;
  expectClassifyError(oracle.get(), in, "hand_depth is null");
  in = s.input;
  in.hand_depth.width = 16;
  expectClassifyError(oracle.get(), in, "hand_depth is 16x24");
  in = s.input;
  in.roi = PixelRect{20, 0, 20, 24};
  expectClassifyError(oracle.get(), in, "roi");
  in = s.input;
  in.camera.fx = -1;
  expectClassifyError(oracle.get(), in, "camera.fx");
  in = s.input;
  in.frame.depth.data = nullptr;
  expectClassifyError(oracle.get(), in, "depth");

  // A frame (and camera) of another size than the sequence's.
  std::vector<std::uint16_t> big(64 * 48, 500);
  std::vector<float> big_mm(64 * 48, 500.0f);
  in = s.input;
  in.frame.depth = DepthImageView{big.data(), 64, 48, 0};
  in.frame.color = ColorImageView();
  in.hand_depth = DepthMmView{big_mm.data(), 64, 48};
  in.camera.width = 64;
  in.camera.height = 48;
  in.roi = PixelRect{0, 0, 64, 48};
  expectClassifyError(oracle.get(), in, "64x48");

  // Still works afterwards.
  ASSERT_TRUE(oracle->classify(s.input, &out).ok());
  // An empty roi classifies nothing.
  in = s.input;
  in.roi = PixelRect();
  ASSERT_TRUE(oracle->classify(in, &out).ok());
  for (int i = 0; i < 32 * 24 * kNumPartLabels; ++i) ASSERT_EQ(out.data()[i], 0.0f);
}

}  // namespace
