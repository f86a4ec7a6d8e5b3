// The shipped forests (models/forest) on rendered hands: the part forests are in the forearm's
// frame, so a hand turned in the image gets the same parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "hotrack/forest_classifier.h"
#include "hotrack/synth.h"

namespace hotrack {
namespace {

// Part labels (arg-max over the six part bins, PartLabel values: layer two's answer, whatever
// layer one says of hand against arm) at every pixel of `frame`, with the part forest of
// `viewpoint`; 255 where nothing was classified.
std::vector<std::uint8_t> classified(ForestClassifier& classifier, const RgbdFrame& frame,
                                     const std::vector<std::uint8_t>& labels,
                                     const CameraIntrinsics& camera, HandViewpoint viewpoint) {
  std::vector<float> depth;
  std::vector<std::uint8_t> object_mask;
  const RgbdFrameView view = frame.view();
  labelledForeground(view, labels.data(), DepthRangeOptions(), &depth, &object_mask);
  PartClassifierInput in;
  in.frame = view;
  in.hand_depth = DepthMmView{depth.data(), camera.width, camera.height};
  in.roi = PixelRect{0, 0, camera.width, camera.height};
  in.object_mask = object_mask.data();
  in.camera = camera;
  in.frame_index = 0;
  classifier.forceViewpoint(viewpoint);
  PartHistograms hist;
  EXPECT_TRUE(classifier.classify(in, &hist).ok());
  std::vector<std::uint8_t> out(std::size_t(camera.width) * camera.height, 255);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      if (!(depth[std::size_t(y) * camera.width + x] > 0)) continue;
      const float* b = hist.pixel(x, y);
      const float* parts = b + int(PartLabel::kPalm);
      if (*std::max_element(parts, parts + 6) <= 0) continue;  // layer two did not run here
      out[std::size_t(y) * camera.width + x] =
          static_cast<std::uint8_t>(std::max_element(parts, parts + 6) - b);
    }
  }
  return out;
}

// An image's depth and labels moved pixel by pixel: (x, y) goes to index to(x, y) of a frame
// of `width` × `height`.
struct Moved {
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
};
template <class To>
Moved moved(const TrainingImage& image, int width, int height, To to) {
  Moved m;
  m.frame.resize(width, height, false);
  m.frame.depth_scale_mm = image.frame.depth_scale_mm;
  m.labels.assign(image.labels.size(), 0);
  const int w = image.frame.width(), h = image.frame.height();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      m.frame.depthData()[to(x, y)] = image.frame.depthData()[std::size_t(y) * w + x];
      m.labels[to(x, y)] = image.labels[std::size_t(y) * w + x];
    }
  }
  return m;
}

// A quarter turn clockwise of the image: pixel (x, y) goes to (H − 1 − y, x); the camera turns
// with it (its focal lengths swap; the generator's camera has fx = fy so that pixels stay square).
TEST(ShippedForests, AHandTurnedAQuarterInTheImageGetsTheSameParts) {
  auto classifier = ForestClassifier::load(ForestClassifierOptions());
  ASSERT_TRUE(classifier.ok()) << classifier.status().toString();
  TrainingSetOptions options;
  options.count = 20;
  options.seed = 77;
  options.table_probability = 0;  // tables are always below the hand in training: not turned
  options.camera.fy = options.camera.fx;
  auto generator = TrainingImageGenerator::create(options);
  ASSERT_TRUE(generator.ok());
  long long hand = 0, same = 0, correct = 0, correct_turned = 0;
  for (std::int64_t i = 0; i < 6; ++i) {
    TrainingImage image;
    ASSERT_TRUE(generator->generate(i, &image).ok());
    const CameraIntrinsics& cam = options.camera;
    const int w = cam.width, h = cam.height;
    CameraIntrinsics turned_cam = cam;
    turned_cam.width = h, turned_cam.height = w;
    turned_cam.fx = cam.fy, turned_cam.fy = cam.fx;
    turned_cam.cx = (h - 1) - cam.cy, turned_cam.cy = cam.cx;
    auto to = [h](int x, int y) { return std::size_t(x) * h + std::size_t(h - 1 - y); };
    const Moved turned = moved(image, h, w, to);
    const auto a = classified(**classifier, image.frame, image.labels, cam, image.viewpoint);
    const auto b =
        classified(**classifier, turned.frame, turned.labels, turned_cam, image.viewpoint);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t truth = image.labels[std::size_t(y) * w + x];
        if (truth < std::uint8_t(PartLabel::kPalm) || truth > std::uint8_t(PartLabel::kLittle))
          continue;
        const std::uint8_t here = a[std::size_t(y) * w + x];
        const std::uint8_t there = b[to(x, y)];
        if (here == 255) continue;
        ++hand;
        same += here == there;
        correct += here == truth;
        correct_turned += there == truth;
      }
    }
  }
  ASSERT_GT(hand, 3000);
  const double agree = double(same) / double(hand);
  const double acc = double(correct) / double(hand), acc_turned = double(correct_turned) / hand;
  RecordProperty("agreement", std::to_string(agree));
  EXPECT_GT(agree, 0.9) << "parts agree on " << agree << " of the hand pixels";
  EXPECT_NEAR(acc, acc_turned, 0.03) << "accuracy " << acc << ", turned " << acc_turned;
  std::printf(
      "turned a quarter: parts agree on %.1f%% of hand pixels; accuracy %.1f%%, turned "
      "%.1f%%\n",
      100 * agree, 100 * acc, 100 * acc_turned);
}

// A left hand is a right hand mirrored: the mirrored image classified for a left hand gives the
// right hand's parts, pixel for pixel (the mirror is exact: x → W − 1 − x, cx → W − 1 − cx).
TEST(ShippedForests, AMirroredImageOfALeftHandGetsTheSameParts) {
  auto right = ForestClassifier::load(ForestClassifierOptions(), HandSide::kRight);
  auto left = ForestClassifier::load(ForestClassifierOptions(), HandSide::kLeft);
  ASSERT_TRUE(right.ok() && left.ok());
  TrainingSetOptions options;
  options.count = 20;
  options.seed = 78;
  auto generator = TrainingImageGenerator::create(options);
  ASSERT_TRUE(generator.ok());
  long long hand = 0, same = 0;
  for (std::int64_t i = 0; i < 4; ++i) {
    TrainingImage image;
    ASSERT_TRUE(generator->generate(i, &image).ok());
    const CameraIntrinsics& cam = options.camera;
    const int w = cam.width, h = cam.height;
    CameraIntrinsics mirrored_cam = cam;
    mirrored_cam.cx = (w - 1) - cam.cx;
    auto to = [w](int x, int y) { return std::size_t(y) * w + std::size_t(w - 1 - x); };
    const Moved mirrored = moved(image, w, h, to);
    const auto a = classified(**right, image.frame, image.labels, cam, image.viewpoint);
    const auto b =
        classified(**left, mirrored.frame, mirrored.labels, mirrored_cam, image.viewpoint);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t here = a[std::size_t(y) * w + x];
        if (here == 255) continue;
        ++hand;
        same += here == b[to(x, y)];
      }
    }
  }
  ASSERT_GT(hand, 3000);
  EXPECT_GT(double(same) / double(hand), 0.99) << same << " of " << hand;
}

}  // namespace
}  // namespace hotrack
