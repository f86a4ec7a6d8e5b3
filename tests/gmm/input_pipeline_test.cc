// The input stage end to end on a synthetic scene: segmentation, then the hand and object
// mixtures; bad input and the empty-frame status the tracker acts on; the overlay picture.
#include <gtest/gtest.h>
#include <hotrack/input_overlay.h>
#include <hotrack/input_pipeline.h>

#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "segmentation/synthetic_scene.h"

namespace {

using hotrack::InputOptions;
using hotrack::InputPipeline;
using hotrack::StatusCode;

InputOptions blueBall() {
  InputOptions o;
  hotrack::HsvRange blue;
  blue.h_low = 100, blue.h_high = 125, blue.s_low = 120, blue.v_low = 50;
  o.object.colors = {blue};
  return o;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(InputPipeline, SceneGivesHandAndObjectMixtures) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(160, 120);
  InputPipeline pipeline;
  const hotrack::Status s = pipeline.process(scene.view(), scene.camera, blueBall());
  ASSERT_TRUE(s.ok()) << s.toString();
  const hotrack::DataMixture& hand = pipeline.handMixture();
  const hotrack::DataMixture& object = pipeline.objectMixture();
  ASSERT_FALSE(hand.empty());
  ASSERT_FALSE(object.empty());
  // Every kept pixel is in exactly one leaf of one mixture.
  int hand_pixels = 0, object_pixels = 0;
  for (int i = 0; i < hand.size(); ++i) hand_pixels += hand.pixelCount()[i];
  for (int i = 0; i < object.size(); ++i) object_pixels += object.pixelCount()[i];
  EXPECT_EQ(hand_pixels, pipeline.segmented().handPixelCount());
  EXPECT_EQ(object_pixels, pipeline.segmented().objectPixelCount());
  // Far fewer Gaussians than pixels (§5: "N_d is much smaller than the number of pixels").
  EXPECT_LT(hand.size() + object.size(), (hand_pixels + object_pixels) / 4);
  for (int i = 0; i < hand.size(); ++i) {
    EXPECT_EQ(hand.label()[i], hotrack::kDataLabelHand);
    // Hand surface at 375–460 mm; centres lie up to a ≈ 8·460/144 = 26 mm behind it.
    EXPECT_GT(hand.z()[i], 370.0f);
    EXPECT_LT(hand.z()[i], 490.0f);
  }
  for (int i = 0; i < object.size(); ++i) {
    EXPECT_EQ(object.label()[i], static_cast<std::uint8_t>(hotrack::PartLabel::kObject));
    EXPECT_EQ(object.probability()[i], 1.0f);
  }
}

TEST(InputPipeline, HistogramsLabelTheHandOnly) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(64, 48);
  std::vector<float> hist(std::size_t(64) * 48 * hotrack::kNumPartLabels, 0.0f);
  for (std::size_t i = 0; i < hist.size(); i += hotrack::kNumPartLabels)
    hist[i + int(hotrack::PartLabel::kMiddle)] = 1.0f;
  InputPipeline pipeline;
  ASSERT_TRUE(pipeline.segment(scene.view(), scene.camera, blueBall()).ok());
  const hotrack::PartHistogramView view{hist.data(), 64, 48};
  ASSERT_TRUE(pipeline.buildMixtures(&view).ok());
  ASSERT_FALSE(pipeline.handMixture().empty());
  for (int i = 0; i < pipeline.handMixture().size(); ++i)
    EXPECT_EQ(pipeline.handMixture().label()[i], std::uint8_t(hotrack::PartLabel::kMiddle));
  for (int i = 0; i < pipeline.objectMixture().size(); ++i)
    EXPECT_EQ(pipeline.objectMixture().label()[i], std::uint8_t(hotrack::PartLabel::kObject));
  // Histograms of another size: an error naming both sizes, and no mixture.
  const hotrack::PartHistogramView wrong{hist.data(), 48, 64};
  const hotrack::Status s = pipeline.buildMixtures(&wrong);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(has(s.message(), "48x64")) << s.message();
  EXPECT_TRUE(has(s.message(), "64x48")) << s.message();
  EXPECT_TRUE(pipeline.handMixture().empty());
}

// Layer one's decision: a pixel is hand when its parts together outweigh arm and background,
// however layer two splits them. Left half: P(hand) 0.6 over two parts (0.3 each) against
// P(arm) 0.4: hand. Right half: parts 0.2 + 0.2 against arm 0.6: not hand.
TEST(InputPipeline, HandPixelsAreThoseWhosePartsOutweighTheArm) {
  const int w = 64, h = 48;
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(w, h);
  std::vector<float> hist(std::size_t(w) * h * hotrack::kNumPartLabels, 0.0f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float* b = hist.data() + (std::size_t(y) * w + x) * hotrack::kNumPartLabels;
      const bool left = x < w / 2;
      b[int(hotrack::PartLabel::kArm)] = left ? 0.4f : 0.6f;
      b[int(hotrack::PartLabel::kIndex)] = left ? 0.3f : 0.2f;
      b[int(hotrack::PartLabel::kMiddle)] = left ? 0.3f : 0.2f;
    }
  }
  InputPipeline pipeline;
  ASSERT_TRUE(pipeline.segment(scene.view(), scene.camera, blueBall()).ok());
  const hotrack::PartHistogramView view{hist.data(), w, h};
  ASSERT_TRUE(pipeline.buildMixtures(&view).ok());
  const hotrack::DataMixture& hand = pipeline.handMixture();
  ASSERT_FALSE(hand.empty());
  int left = 0, right = 0;
  for (int i = 0; i < hand.size(); ++i) {
    const double u = scene.camera.fx * hand.x()[i] / hand.z()[i] + scene.camera.cx;
    (u < w / 2.0 ? left : right) += hand.pixelCount()[i];
  }
  EXPECT_GT(left, 0);
  EXPECT_EQ(right, 0);
}

TEST(InputPipeline, AllZeroDepthIsNotFoundWithEmptyMixtures) {
  hotrack_test::SyntheticScene scene = hotrack_test::makeScene(64, 48);
  InputPipeline pipeline;
  ASSERT_TRUE(pipeline.process(scene.view(), scene.camera, blueBall()).ok());
  std::fill(scene.depth.begin(), scene.depth.end(), 0);
  const hotrack::Status s = pipeline.process(scene.view(), scene.camera, blueBall());
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_TRUE(has(s.message(), "no depth reading in [150, 1000] mm")) << s.message();
  EXPECT_TRUE(pipeline.handMixture().empty());
  EXPECT_TRUE(pipeline.objectMixture().empty());
  // Everything beyond the far cut is the same case.
  std::fill(scene.depth.begin(), scene.depth.end(), 3000);
  EXPECT_EQ(pipeline.process(scene.view(), scene.camera, blueBall()).code(), StatusCode::kNotFound);
}

TEST(InputPipeline, EmptyDepthIsAnInvalidArgument) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(64, 48);
  hotrack::RgbdFrameView view = scene.view();
  view.depth = {};
  InputPipeline pipeline;
  const hotrack::Status s = pipeline.process(view, scene.camera, blueBall());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(has(s.message(), "depth")) << s.message();
  EXPECT_TRUE(pipeline.handMixture().empty());
}

TEST(InputPipeline, SizesMustMatch) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(64, 48);
  InputPipeline pipeline;
  hotrack::RgbdFrameView view = scene.view();
  view.color.width = 32;
  hotrack::Status s = pipeline.process(view, scene.camera, blueBall());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(has(s.message(), "32x48")) << s.message();
  EXPECT_TRUE(has(s.message(), "64x48")) << s.message();
  hotrack::CameraIntrinsics other = scene.camera;
  other.width = 80;
  s = pipeline.process(scene.view(), other, blueBall());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(has(s.message(), "64x48, expected 80x48")) << s.message();
}

TEST(InputPipeline, BadOptionsNameTheField) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(64, 48);
  InputPipeline pipeline;
  InputOptions o = blueBall();
  o.quadtree.cluster_threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(has(pipeline.process(scene.view(), scene.camera, o).message(),
                  "quadtree.cluster_threshold = nan"));
  o = blueBall();
  o.depth.far_mm = -1;
  EXPECT_TRUE(has(o.validate().message(), "depth.far_mm = -1"));
  o = blueBall();
  o.object.colors[0].s_high = 999;
  EXPECT_TRUE(has(pipeline.process(scene.view(), scene.camera, o).message(),
                  "object.colors[0].s_high = 999"));
}

TEST(InputPipeline, BuildBeforeSegmentIsAFailedPrecondition) {
  InputPipeline pipeline;
  EXPECT_EQ(pipeline.buildMixtures().code(), StatusCode::kFailedPrecondition);
}

TEST(InputOverlay, DrawsTheMixturesOverTheDepth) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(160, 120);
  InputPipeline pipeline;
  ASSERT_TRUE(pipeline.process(scene.view(), scene.camera, blueBall()).ok());
  const hotrack::Expected<cv::Mat> image = hotrack::drawInputOverlay(
      pipeline.segmented(), pipeline.handMixture(), pipeline.objectMixture(), 4);
  ASSERT_TRUE(image.ok()) << image.status().toString();
  EXPECT_EQ(image->cols, 640);
  EXPECT_EQ(image->rows, 480);
  // Green circles (hand leaves) and red ones (object leaves) are drawn.
  int green = 0, red = 0;
  for (int y = 0; y < image->rows; ++y)
    for (int x = 0; x < image->cols; ++x) {
      const cv::Vec3b p = image->at<cv::Vec3b>(y, x);
      green += p[1] > 200 && p[0] < 80 && p[2] < 80;
      red += p[2] > 200 && p[0] < 80 && p[1] < 80;
    }
  EXPECT_GT(green, 100);
  EXPECT_GT(red, 100);
  // Left in the build tree for looking at.
  cv::imwrite(std::string(HOTRACK_TEST_BINARY_DIR) + "/input_overlay_test.png", *image);
  EXPECT_FALSE(hotrack::drawInputOverlay(pipeline.segmented(), pipeline.handMixture(),
                                         pipeline.objectMixture(), 0)
                   .ok());
}

}  // namespace
