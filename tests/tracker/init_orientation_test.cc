// The initialisation from one frame (issue 19 §1) on hands the labelled frame alone does not
// place: the Rigid script's first hand rendered as it is, turned 90° about the view axis,
// upside down, and with its palm turned away from the camera (the back of the hand seen: the
// palm's normal mirrored), each with the true labels, with the shipped forests, and with no
// labels. The error is the mean distance of the 21 keypoints from their truth after the one
// frame.
#include <gtest/gtest.h>
#include <hotrack/part_classifier.h>
#include <hotrack/render.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace hotrack;

namespace {

// The rendered labels as one-hot bins: the oracle of a frame that has no sequence on disk.
class RenderedLabels : public PartClassifier {
 public:
  explicit RenderedLabels(const std::vector<std::uint8_t>* labels) : labels_(labels) {}
  Status classify(const PartClassifierInput& input, PartHistograms* out) override {
    out->reset(input.camera.width, input.camera.height);
    float* bins = out->writable(input.roi);
    for (int y = input.roi.y; y < input.roi.y + input.roi.height; ++y) {
      for (int x = input.roi.x; x < input.roi.x + input.roi.width; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(input.camera.width) + std::size_t(x);
        if (input.hand_depth.data[i] > 0) bins[i * kNumPartLabels + (*labels_)[i]] = 1.0f;
      }
    }
    return Status();
  }
  const char* name() const override { return "rendered"; }

 private:
  const std::vector<std::uint8_t>* labels_;
};

struct Case {
  const char* name;
  Eigen::Matrix3d turn;  // about the hand's centre, in the camera frame
  double forest_bound_mm;
};

struct Rendered {
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  std::array<Eigen::Vector3d, kHandNumKeypoints> keypoints;
  HandPose pose;
};

class InitOrientation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto script = BenchmarkScript::create(BenchmarkSequence::kRigid);
    ASSERT_TRUE(script.ok()) << script.status().toString();
    script_ = new BenchmarkScript(std::move(script).value());
  }
  static void TearDownTestSuite() { delete script_; }

  // The script's first frame with the hand turned by `turn` about its keypoints' centroid,
  // the object left out (the hand alone is initialised), with the sensor's noise.
  static Rendered render(const Eigen::Matrix3d& turn) {
    Rendered out;
    auto scene = script_->sceneAt(0.0);
    auto state = script_->stateAt(0.0);
    EXPECT_TRUE(scene.ok() && state.ok());
    HandKinematics k;
    const HandModel& model = script_->handModel();
    EXPECT_TRUE(model.evaluate(state->hand_pose, &k, false).ok());
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : k.keypoints) c += p;
    c /= double(kHandNumKeypoints);
    HandPose pose = state->hand_pose;
    pose.rotation = turn * pose.rotation;
    pose.translation = turn * (pose.translation - c) + c;
    scene->hand_pose = pose;
    scene->object.shape = ObjectShape::kNone;
    auto renderer = Renderer::create(defaultSynthCamera());
    EXPECT_TRUE(renderer.ok());
    EXPECT_TRUE(renderer->render(*scene, &out.frame, &out.labels).ok());
    EXPECT_TRUE(applySensorNoise(SensorNoiseOptions{}, 5, &out.frame).ok());
    out.frame.index = 0;
    EXPECT_TRUE(model.evaluate(pose, &k, false).ok());
    out.keypoints = k.keypoints;
    out.pose = pose;
    return out;
  }

  // The keypoints' mean error after the tracker's first frame.
  static double initError(const Rendered& r, const std::string& labels) {
    SequenceInfo info = script_->sequenceInfo(BenchmarkOptions{});
    info.object = ObjectShapeSpec();
    TrackerOptions options = TrackerOptions::forSequence(info);
    if (labels != "forest") options.part_classifier = PartClassifierChoice::kNone;
    auto tracker = Tracker::create(options);
    EXPECT_TRUE(tracker.ok()) << tracker.status().toString();
    if (!tracker.ok()) return 1e9;
    if (labels == "true")
      (*tracker)->setPartClassifier(std::make_shared<RenderedLabels>(&r.labels));
    TrackResult result;

    const Status s = (*tracker)->track(r.frame.view(), &result);

    EXPECT_TRUE(s.ok()) << s.toString();
    EXPECT_EQ(result.status, TrackStatus::kInitialized);
    double sum = 0;
    for (int i = 0; i < kHandNumKeypoints; ++i)
      sum += (result.keypoints[std::size_t(i)] - r.keypoints[std::size_t(i)]).norm();
    return sum / kHandNumKeypoints;
  }

  static BenchmarkScript* script_;
};

BenchmarkScript* InitOrientation::script_ = nullptr;

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

TEST_F(InitOrientation, TurnedAndMirroredHandsAreFoundFromOneFrame) {
  auto state = script_->stateAt(0.0);
  ASSERT_TRUE(state.ok());
  const Eigen::Vector3d finger_axis = state->hand_pose.rotation.col(1);
  const std::vector<Case> cases = {
      {"as scripted", Eigen::Matrix3d::Identity(), 25},
      {"turned 90 deg about the view", about(Eigen::Vector3d::UnitZ(), 90), 25},
      {"turned -90 deg about the view", about(Eigen::Vector3d::UnitZ(), -90), 25},
      {"upside down", about(Eigen::Vector3d::UnitZ(), 180), 25},
      // The forests label the back of the hand poorly: started at the true rotation the brief
      // search ends 25 mm off (2026-12-25). A known gap, bounded so that it does not grow.
      {"palm turned away", about(finger_axis, 180), 45},
  };
  std::printf("%-32s %10s %10s %10s\n", "hand", "true", "forest", "none");
  for (const Case& c : cases) {
    const Rendered r = render(c.turn);
    const double truth = initError(r, "true"), forest = initError(r, "forest"),
                 none = initError(r, "none");
    std::printf("%-32s %8.1f mm %8.1f mm %8.1f mm\n", c.name, truth, forest, none);
    // 2026-12-25: 10–17 mm with the true labels, 18–21 mm with the forests (36 palm away),
    // 23–31 mm with no labels. The hypotheses' orientations are not what limits it: with the
    // true rotation added as a hypothesis the true labels give 11–15 mm; the generic finger
    // curl of the start shapes is.
    EXPECT_LT(truth, 20.0) << c.name;
    EXPECT_LT(forest, c.forest_bound_mm) << c.name;
    EXPECT_LT(none, 40.0) << c.name;
  }
}

}  // namespace
