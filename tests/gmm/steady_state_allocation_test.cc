// No heap allocation per frame in the steady state: this executable replaces the global
// operator new to count allocations, warms the input stage and the visibility map up on a few
// frames, then requires zero allocations while frames of the same size keep coming.
#include <gtest/gtest.h>
#include <hotrack/input_pipeline.h>
#include <hotrack/visibility.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <new>
#include <vector>

#include "segmentation/synthetic_scene.h"

#include "support/allocation_counter.h"

namespace {

long allocationsDuring(const std::function<void()>& work) {
  const long before = hotrack_test::allocationCount();
  work();
  return hotrack_test::allocationCount() - before;
}

TEST(SteadyState, MixturesDoNotAllocate) {
  hotrack_test::SyntheticScene scene = hotrack_test::makeScene(160, 120);
  hotrack::InputPipeline pipeline;
  const hotrack::InputOptions options;  // no object colours: segmentation without OpenCV calls
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(pipeline.process(scene.view(), scene.camera, options).ok());
  // Frames change (the scene moves by a few millimetres) but keep their size.
  const long n = allocationsDuring([&] {
    for (int i = 0; i < 5; ++i) {
      for (auto& d : scene.depth)
        if (d > 0 && d < 1000) d = static_cast<std::uint16_t>(d + (i % 2 ? 3 : -3));
      EXPECT_TRUE(pipeline.process(scene.view(), scene.camera, options).ok());
    }
  });
  EXPECT_EQ(n, 0);
}

TEST(SteadyState, MixturesWithObjectAllocateOnlyInsideOpenCv) {
  // With object colours, OpenCV's morphology allocates its own scratch; buildMixtures, which
  // runs after segmentation, must not.
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(160, 120);
  hotrack::InputPipeline pipeline;
  hotrack::InputOptions options;
  hotrack::HsvRange blue;
  blue.h_low = 100, blue.h_high = 125, blue.s_low = 120, blue.v_low = 50;
  options.object.colors = {blue};
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(pipeline.process(scene.view(), scene.camera, options).ok());
  ASSERT_TRUE(pipeline.segment(scene.view(), scene.camera, options).ok());
  EXPECT_EQ(allocationsDuring([&] { EXPECT_TRUE(pipeline.buildMixtures().ok()); }), 0);
  options.object.open_radius_px = options.object.close_radius_px = 0;
  ASSERT_TRUE(pipeline.process(scene.view(), scene.camera, options).ok());
  EXPECT_EQ(allocationsDuring(
                [&] { EXPECT_TRUE(pipeline.process(scene.view(), scene.camera, options).ok()); }),
            0);
}

TEST(SteadyState, VisibilityDoesNotAllocate) {
  hotrack::CameraIntrinsics cam;
  cam.width = 320, cam.height = 240, cam.fx = cam.fy = 285, cam.cx = 159.5, cam.cy = 119.5;
  std::vector<hotrack::IsotropicGaussian> hand(30), object(32);
  for (std::size_t i = 0; i < hand.size(); ++i) {
    hand[i].mean = Eigen::Vector3d(-60.0 + 4.0 * double(i), 10.0, 500.0 + double(i));
    hand[i].sigma = 10;
  }
  for (std::size_t i = 0; i < object.size(); ++i) {
    object[i].mean = Eigen::Vector3d(-30.0 + 2.0 * double(i), -5.0, 480.0);
    object[i].sigma = 15;
  }
  hotrack::VisibilityMap map;
  ASSERT_TRUE(map.compute(cam, hand.data(), 30, object.data(), 32).ok());
  EXPECT_EQ(allocationsDuring([&] {
              for (int i = 0; i < 3; ++i)
                EXPECT_TRUE(map.compute(cam, hand.data(), 30, object.data(), 32).ok());
            }),
            0);
}

}  // namespace
