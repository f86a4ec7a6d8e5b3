// Object segmentation on frames from the renderer (issue 5's check): a hand in front of a wall
// holding a blue box, IoU of the object mask against the rendered object labels.
#include <gtest/gtest.h>
#include <hotrack/hand_model.h>
#include <hotrack/render.h>
#include <hotrack/segmentation.h>

#include "segmentation/synthetic_scene.h"

namespace {

struct RenderedFrame {
  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels;
};

// The box half covers the fingers, as in the Occlusion sequence; `shift` moves hand and box.
RenderedFrame renderHandAndBox(double shift_mm) {
  hotrack::CameraIntrinsics camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = 224.502;
  camera.fy = 230.494;
  camera.cx = 160;
  camera.cy = 120;
  auto renderer = hotrack::Renderer::create(camera);
  EXPECT_TRUE(renderer.ok()) << renderer.status().toString();
  auto model = hotrack::HandModel::defaultModel(hotrack::HandSide::kRight, 1.0);
  EXPECT_TRUE(model.ok());

  hotrack::RenderScene scene;
  scene.hand_model = &*model;
  scene.hand_pose.translation = Eigen::Vector3d(shift_mm, -70, 480);  // fingers point down (+y)
  scene.hand_pose.angles[hotrack::angleIndex(hotrack::HandDof::kIndexPipFlexion)] = 0.6;
  scene.object.shape = hotrack::ObjectShape::kBox;
  scene.object.size_mm = Eigen::Vector3d(50, 70, 40);
  scene.cam_from_object = hotrack::RigidPose::fromAxisAngle(Eigen::Vector3d(0.2, 0.4, 0.1),
                                                           Eigen::Vector3d(shift_mm + 15, 40, 430));
  scene.planes.resize(1);  // a wall at 900 mm
  RenderedFrame out;
  hotrack::Status status = renderer->render(scene, &out.frame, &out.labels);
  EXPECT_TRUE(status.ok()) << status.toString();
  return out;
}

hotrack::ObjectSegmentationOptions blueObject() {
  hotrack::ObjectSegmentationOptions options;
  hotrack::HsvRange blue;
  blue.h_low = 100;
  blue.h_high = 130;
  blue.s_low = 120;
  blue.v_low = 40;
  options.colors.push_back(blue);
  return options;
}

// Object pixels that the segmentation can see: object label and a depth reading.
std::vector<std::uint8_t> truthMask(const RenderedFrame& r) {
  std::vector<std::uint8_t> truth(r.labels.size());
  for (std::size_t i = 0; i < truth.size(); ++i)
    truth[i] = r.labels[i] == static_cast<std::uint8_t>(hotrack::PartLabel::kObject) &&
               r.frame.depthData()[i] != 0;
  return truth;
}

TEST(RenderedSegmentation, CleanFramesReachIoU095) {
  for (double shift : {-40.0, 0.0, 35.0}) {
    SCOPED_TRACE(shift);
    const RenderedFrame r = renderHandAndBox(shift);
    const std::vector<std::uint8_t> truth = truthMask(r);
    std::size_t object_pixels = 0;
    for (std::uint8_t t : truth) object_pixels += t;
    ASSERT_GT(object_pixels, 500u) << "the box must be in view";
    hotrack::SegmentedFrame seg;
    ASSERT_TRUE(seg.compute(r.frame.view(), {}, blueObject()).ok());
    const double iou = hotrack_test::iou(seg.objectMask(), truth);
    EXPECT_GE(iou, 0.95);
    std::printf("clean frame, shift %+.0f mm: IoU %.4f over %zu object pixels\n", shift, iou,
                object_pixels);
  }
}

TEST(RenderedSegmentation, NoisyFramesReachIoU090) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    RenderedFrame r = renderHandAndBox(10.0 * double(seed));
    hotrack::SensorNoiseOptions noise;  // the documented defaults: on
    ASSERT_TRUE(hotrack::applySensorNoise(noise, seed, &r.frame).ok());
    const std::vector<std::uint8_t> truth = truthMask(r);
    hotrack::SegmentedFrame seg;
    ASSERT_TRUE(seg.compute(r.frame.view(), {}, blueObject()).ok());
    const double iou = hotrack_test::iou(seg.objectMask(), truth);
    EXPECT_GE(iou, 0.9);
    std::printf("noisy frame, seed %llu: IoU %.4f\n", static_cast<unsigned long long>(seed), iou);
  }
}

TEST(RenderedSegmentation, PickedRangeFromOnePixelSegmentsTheBox) {
  const RenderedFrame r = renderHandAndBox(0.0);
  const std::vector<std::uint8_t> truth = truthMask(r);
  // The user points at a pixel of the box: the first object pixel near the image centre row.
  int px = -1, py = -1;
  for (int y = 100; y < 240 && px < 0; ++y)
    for (int x = 100; x < 220 && px < 0; ++x)
      if (truth[std::size_t(y) * 320 + x]) px = x + 3, py = y + 3;
  ASSERT_GE(px, 0);
  auto range = hotrack::pickHsvRange(r.frame.view().color, px, py, hotrack::HsvPickOptions());
  ASSERT_TRUE(range.ok()) << range.status().toString();
  hotrack::ObjectSegmentationOptions options;
  options.colors.push_back(*range);
  hotrack::SegmentedFrame seg;
  ASSERT_TRUE(seg.compute(r.frame.view(), {}, options).ok());
  EXPECT_GE(hotrack_test::iou(seg.objectMask(), truth), 0.9);
}

}  // namespace
