// The sensor noise model: its random numbers, determinism under the seed, the statistics of each
// effect against its option, and the option checks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "hotrack/render.h"
#include "sim/noise_random.h"

namespace hotrack {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Values of this implementation, pinned (see the tests that use them).
constexpr double kPinnedNormalSum = 51.369798307734982;
constexpr std::uint64_t kPinnedFrameHash = 3043735490831178390ull;

CameraIntrinsics testCamera() {
  CameraIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = 224.5;
  c.fy = 224.5;
  c.cx = 159.5;  // the image centre, where the noise model puts the principal point
  c.cy = 119.5;
  return c;
}

// Every effect off: each test turns on the one it measures.
SensorNoiseOptions quiet() {
  SensorNoiseOptions o;
  o.depth_sigma_at_1m_mm = 0;
  o.silhouette_dropout = 0;
  o.grazing_angle_deg = 90;
  o.random_dropout = 0;
  o.flying_pixel_probability = 0;
  o.color_sigma = 0;
  o.focal_length_px = testCamera().fx;
  return o;
}

RgbdFrame renderScene(const RenderScene& scene) {
  Expected<Renderer> renderer = Renderer::create(testCamera());
  EXPECT_TRUE(renderer.ok());
  RgbdFrame frame;
  const Status s = renderer->render(scene, &frame, nullptr);
  EXPECT_TRUE(s.ok()) << s.toString();
  return frame;
}

RgbdFrame wallAt(double z) {
  RenderScene scene;
  RenderPlane wall;
  wall.offset_mm = -z;
  scene.planes.push_back(wall);
  return renderScene(scene);
}

// A ball of 120 mm at 500 mm in front of a wall at 800 mm.
RgbdFrame ballBeforeWall(bool with_wall = true) {
  RenderScene scene;
  scene.object.shape = ObjectShape::kSphere;
  scene.object.size_mm = Eigen::Vector3d(120, 0, 0);
  scene.cam_from_object.translation = Eigen::Vector3d(0, 0, 500);
  if (with_wall) {
    RenderPlane wall;
    wall.offset_mm = -800;
    scene.planes.push_back(wall);
  }
  return renderScene(scene);
}

std::vector<std::uint16_t> depthOf(const RgbdFrame& f) {
  return {f.depthData(), f.depthData() + std::size_t(f.width()) * f.height()};
}
std::vector<std::uint8_t> colorOf(const RgbdFrame& f) {
  return {f.colorData(), f.colorData() + std::size_t(f.width()) * f.height() * 3};
}

// Pixels with a 4-neighbour across a jump larger than `jump` or without a reading.
std::vector<bool> silhouette(const RgbdFrame& f, double jump) {
  const int w = f.width(), h = f.height();
  std::vector<bool> s(std::size_t(w) * h, false);
  const std::uint16_t* d = f.depthData();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int z = d[v * w + u];
      if (z == 0) continue;
      const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int nu = u + du[k], nv = v + dv[k];
        if (nu < 0 || nv < 0 || nu >= w || nv >= h) continue;
        const int zn = d[nv * w + nu];
        if (zn == 0 || std::abs(zn - z) > jump) s[v * w + u] = true;
      }
    }
  }
  return s;
}

// ---- Random numbers ----

TEST(PortableRandom, LogMatchesTheStandardLibrary) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100000; ++i) {
    const double x = std::ldexp(1.0 + double(rng() >> 11) * 0x1.0p-53, int(rng() % 200) - 150);
    const double expected = std::log(x);
    ASSERT_NEAR(internal::portableLog(x), expected, 4e-16 * std::max(1.0, std::abs(expected))) << x;
  }
  EXPECT_EQ(internal::portableLog(1.0), 0.0);
  EXPECT_NEAR(internal::portableLog(0x1.0p-1070), -1070 * std::log(2.0), 1e-12);  // subnormal
}

TEST(PortableRandom, UniformIsTheEnginesTopBits) {
  internal::PortableRandom random(42);
  std::mt19937_64 engine(42);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(random.uniform(), double(engine() >> 11) * 0x1.0p-53);
  }
}

TEST(PortableRandom, NormalsHaveUnitVariance) {
  for (const bool rough : {false, true}) {
    internal::PortableRandom random(7);
    double sum = 0, squares = 0, fourth = 0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
      const double x = rough ? random.roughNormal() : random.normal();
      sum += x;
      squares += x * x;
      fourth += x * x * x * x;
    }
    const double mean = sum / n;
    EXPECT_NEAR(mean, 0.0, 0.01) << rough;
    EXPECT_NEAR(squares / n - mean * mean, 1.0, 0.01) << rough;
    // A Gaussian's kurtosis is 3; the sum of four uniforms has 2.7.
    EXPECT_NEAR(fourth / n, rough ? 2.7 : 3.0, 0.05) << rough;
  }
}

// The same numbers on every machine: a few values pinned. If this fails, the generator or the
// conversion changed, and every noisy sequence written before changes with it.
TEST(PortableRandom, ValuesArePinned) {
  internal::PortableRandom random(2024);
  double sum = 0;
  for (int i = 0; i < 1000; ++i) sum += random.normal();
  EXPECT_NEAR(sum, kPinnedNormalSum, 1e-9);
}

// ---- Determinism ----

TEST(SensorNoise, SameSeedSameBytesOtherSeedOtherBytes) {
  const RgbdFrame clean = ballBeforeWall();
  SensorNoiseOptions options;  // the defaults: every effect on
  options.flying_pixel_probability = 0.3;
  RgbdFrame a = clean, b = clean, c = clean;
  ASSERT_TRUE(applySensorNoise(options, 11, &a).ok());
  ASSERT_TRUE(applySensorNoise(options, 11, &b).ok());
  ASSERT_TRUE(applySensorNoise(options, 12, &c).ok());
  EXPECT_EQ(depthOf(a), depthOf(b));
  EXPECT_EQ(colorOf(a), colorOf(b));
  EXPECT_NE(depthOf(a), depthOf(c));
  EXPECT_NE(colorOf(a), colorOf(c));
  EXPECT_NE(depthOf(a), depthOf(clean));
}

// A checksum of a noisy frame, pinned: the bytes must not depend on the standard library.
TEST(SensorNoise, BytesArePinned) {
  RgbdFrame frame = ballBeforeWall();
  SensorNoiseOptions options;
  options.flying_pixel_probability = 0.3;
  ASSERT_TRUE(applySensorNoise(options, 5, &frame).ok());
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  auto mix = [&](std::uint8_t byte) { hash = (hash ^ byte) * 1099511628211ull; };
  for (std::uint16_t d : depthOf(frame)) {
    mix(std::uint8_t(d & 0xff));
    mix(std::uint8_t(d >> 8));
  }
  for (std::uint8_t c : colorOf(frame)) mix(c);
  EXPECT_EQ(hash, kPinnedFrameHash);
}

TEST(SensorNoise, DisabledLeavesTheFrameUntouched) {
  const RgbdFrame clean = ballBeforeWall();
  RgbdFrame frame = clean;
  SensorNoiseOptions options;
  options.enabled = false;
  options.random_dropout = 1;
  ASSERT_TRUE(applySensorNoise(options, 3, &frame).ok());
  EXPECT_EQ(depthOf(frame), depthOf(clean));
  EXPECT_EQ(colorOf(frame), colorOf(clean));
}

TEST(SensorNoise, AllOffLeavesTheFrameUntouched) {
  const RgbdFrame clean = ballBeforeWall();
  RgbdFrame frame = clean;
  ASSERT_TRUE(applySensorNoise(quiet(), 3, &frame).ok());
  EXPECT_EQ(depthOf(frame), depthOf(clean));
  EXPECT_EQ(colorOf(frame), colorOf(clean));
}

// ---- Statistics ----

// σ of the depth noise on a flat wall, at 1 m (the option) and at 2 m (four times it).
TEST(SensorNoise, DepthNoiseGrowsWithDistanceSquared) {
  for (const double z : {1000.0, 2000.0}) {
    const RgbdFrame clean = wallAt(z);
    RgbdFrame frame = clean;
    SensorNoiseOptions options = quiet();
    options.depth_sigma_at_1m_mm = 3.0;
    ASSERT_TRUE(applySensorNoise(options, 1, &frame).ok());
    double sum = 0, squares = 0;
    int n = 0;
    for (std::uint16_t d : depthOf(frame)) {
      ASSERT_NE(d, 0);
      const double e = d - z;
      sum += e;
      squares += e * e;
      ++n;
    }
    const double mean = sum / n;
    const double sigma = std::sqrt(squares / n - mean * mean);
    const double expected = 3.0 * (z / 1000) * (z / 1000);
    EXPECT_NEAR(sigma, expected, 0.2 * expected) << "at " << z << " mm";
    EXPECT_NEAR(sigma, expected, 0.05 * expected) << "at " << z << " mm (5%)";
    EXPECT_NEAR(mean, 0.0, 0.1) << "at " << z << " mm";
  }
}

TEST(SensorNoise, RandomDropoutFractionMatchesTheOption) {
  for (const double p : {0.005, 0.1, 0.5}) {
    RgbdFrame frame = wallAt(1000);
    SensorNoiseOptions options = quiet();
    options.random_dropout = p;
    ASSERT_TRUE(applySensorNoise(options, 2, &frame).ok());
    const std::vector<std::uint16_t> d = depthOf(frame);
    const double dropped = double(std::count(d.begin(), d.end(), 0)) / double(d.size());
    EXPECT_NEAR(dropped, p, 0.1 * p + 0.002) << p;
  }
}

TEST(SensorNoise, SilhouettePixelsDropWithTheirProbability) {
  for (const bool with_wall : {true, false}) {
    const RgbdFrame clean = ballBeforeWall(with_wall);
    const std::vector<bool> edge = silhouette(clean, 30);
    const int edges = int(std::count(edge.begin(), edge.end(), true));
    ASSERT_GT(edges, 100);
    for (const double p : {0.0, 0.5, 1.0}) {
      RgbdFrame frame = clean;
      SensorNoiseOptions options = quiet();
      options.silhouette_dropout = p;
      ASSERT_TRUE(applySensorNoise(options, 4, &frame).ok());
      int dropped_edges = 0;
      for (std::size_t i = 0; i < edge.size(); ++i) {
        const bool dropped = clean.depthData()[i] != 0 && frame.depthData()[i] == 0;
        if (edge[i]) {
          dropped_edges += dropped;
        } else {
          ASSERT_FALSE(dropped) << "not a silhouette pixel: " << i;
        }
      }
      EXPECT_NEAR(double(dropped_edges) / edges, p, 0.08) << p << " wall " << with_wall;
    }
  }
}

// A wall tilted by 70° about the x axis: seen at 70° ± the field of view's 28° half-height.
TEST(SensorNoise, GrazingPixelsAreDropped) {
  RenderScene scene;
  RenderPlane wall;
  const double tilt = 70 * kPi / 180;
  wall.normal = Eigen::Vector3d(0, -std::sin(tilt), -std::cos(tilt));
  wall.offset_mm = wall.normal.dot(Eigen::Vector3d(0, 0, 1000));
  scene.planes.push_back(wall);
  const RgbdFrame clean = renderScene(scene);
  const CameraIntrinsics camera = testCamera();
  for (const double limit : {60.0, 80.0}) {
    RgbdFrame frame = clean;
    SensorNoiseOptions options = quiet();
    options.grazing_angle_deg = limit;
    ASSERT_TRUE(applySensorNoise(options, 6, &frame).ok());
    int wrong = 0, seen = 0;
    for (int v = 1; v + 1 < camera.height; ++v) {
      for (int u = 1; u + 1 < camera.width; ++u) {
        const std::size_t i = std::size_t(v) * camera.width + u;
        if (clean.depthData()[i] == 0) continue;
        ++seen;
        const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1);
        const double angle = std::acos(std::abs(wall.normal.dot(ray.normalized()))) * 180 / kPi;
        if (std::abs(angle - limit) < 1.5) continue;  // the estimate is ±1 mm quantised
        wrong += (angle > limit) != (frame.depthData()[i] == 0);
      }
    }
    EXPECT_GT(seen, 50000);
    EXPECT_LT(wrong, seen / 200) << "limit " << limit;
  }
}

TEST(SensorNoise, FlyingPixelsLieBetweenForegroundAndBackground) {
  const RgbdFrame clean = ballBeforeWall();
  const std::vector<bool> edge = silhouette(clean, 30);
  RgbdFrame frame = clean;
  SensorNoiseOptions options = quiet();
  options.flying_pixel_probability = 1;
  ASSERT_TRUE(applySensorNoise(options, 8, &frame).ok());
  int flying = 0;
  for (int i = 0; i < clean.width() * clean.height(); ++i) {
    const int before = clean.depthData()[i];
    const int after = frame.depthData()[i];
    if (!edge[i]) {
      ASSERT_EQ(after, before) << i;
      continue;
    }
    // Between the ball (≥ 440 mm) and the wall (800 mm).
    ASSERT_GE(after, 440);
    ASSERT_LE(after, 800);
    flying += after != before;
  }
  EXPECT_GT(flying, 300);
}

TEST(SensorNoise, ColourNoiseHasTheOptionsSigma) {
  RgbdFrame clean = wallAt(1000);  // mid-grey: no clipping at 0 or 255
  RgbdFrame frame = clean;
  SensorNoiseOptions options = quiet();
  options.color_sigma = 6;
  ASSERT_TRUE(applySensorNoise(options, 9, &frame).ok());
  double squares = 0;
  const std::vector<std::uint8_t> a = colorOf(clean), b = colorOf(frame);
  for (std::size_t i = 0; i < a.size(); ++i) squares += double(b[i] - a[i]) * double(b[i] - a[i]);
  EXPECT_NEAR(std::sqrt(squares / double(a.size())), 6.0, 0.2 * 6.0);
  EXPECT_EQ(depthOf(frame), depthOf(clean));
}

// With a depth unit of 0.5 mm, quantising keeps whole millimetres (even units); dithering does
// not, and keeps the mean.
TEST(SensorNoise, QuantisationToWholeMillimetres) {
  for (const bool quantise : {true, false}) {
    RgbdFrame frame = wallAt(1000);
    for (int i = 0; i < frame.width() * frame.height(); ++i) frame.depthData()[i] = 2000;
    frame.depth_scale_mm = 0.5;
    SensorNoiseOptions options = quiet();
    options.depth_sigma_at_1m_mm = 2;
    options.quantise_to_mm = quantise;
    ASSERT_TRUE(applySensorNoise(options, 10, &frame).ok());
    int odd = 0;
    double sum = 0;
    const std::vector<std::uint16_t> d = depthOf(frame);
    for (std::uint16_t units : d) {
      odd += units % 2;
      sum += units * 0.5;
    }
    if (quantise) {
      EXPECT_EQ(odd, 0);
    } else {
      EXPECT_GT(odd, int(d.size()) / 3);
    }
    EXPECT_NEAR(sum / double(d.size()), 1000.0, 0.05);
  }
}

TEST(SensorNoise, WorksWithoutColour) {
  RgbdFrame frame;
  frame.resize(4, 3, false);
  for (int i = 0; i < 12; ++i) frame.depthData()[i] = std::uint16_t(600 + i);
  SensorNoiseOptions options;
  EXPECT_TRUE(applySensorNoise(options, 1, &frame).ok());
  EXPECT_FALSE(frame.hasColor());
  RgbdFrame empty;
  EXPECT_TRUE(applySensorNoise(options, 1, &empty).ok());
}

// ---- Errors ----

TEST(SensorNoise, ErrorsForNullFrameAndBadScale) {
  EXPECT_FALSE(applySensorNoise(SensorNoiseOptions(), 1, nullptr).ok());
  RgbdFrame frame = wallAt(1000);
  frame.depth_scale_mm = 0;
  const Status s = applySensorNoise(SensorNoiseOptions(), 1, &frame);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("depth_scale_mm"), std::string::npos) << s.message();
}

TEST(SensorNoiseOptions, ValidateNamesTheField) {
  EXPECT_TRUE(SensorNoiseOptions().validate().ok());
  struct Case {
    const char* field;
    void (*breakIt)(SensorNoiseOptions*);
  };
  const Case cases[] = {
      {"depth_sigma_at_1m_mm", [](SensorNoiseOptions* o) { o->depth_sigma_at_1m_mm = -1; }},
      {"depth_sigma_at_1m_mm", [](SensorNoiseOptions* o) { o->depth_sigma_at_1m_mm = 51; }},
      {"silhouette_jump_mm", [](SensorNoiseOptions* o) { o->silhouette_jump_mm = 0; }},
      {"silhouette_dropout", [](SensorNoiseOptions* o) { o->silhouette_dropout = 1.5; }},
      {"grazing_angle_deg", [](SensorNoiseOptions* o) { o->grazing_angle_deg = 91; }},
      {"grazing_angle_deg", [](SensorNoiseOptions* o) { o->grazing_angle_deg = std::nan(""); }},
      {"focal_length_px", [](SensorNoiseOptions* o) { o->focal_length_px = -5; }},
      {"random_dropout", [](SensorNoiseOptions* o) { o->random_dropout = -0.1; }},
      {"flying_pixel_probability", [](SensorNoiseOptions* o) { o->flying_pixel_probability = 2; }},
      {"color_sigma", [](SensorNoiseOptions* o) { o->color_sigma = 60; }},
  };
  for (const Case& c : cases) {
    SensorNoiseOptions o;
    c.breakIt(&o);
    const Status s = o.validate();
    ASSERT_FALSE(s.ok()) << c.field;
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find(std::string("noise.") + c.field), std::string::npos) << s.message();
    RgbdFrame frame = wallAt(1000);
    EXPECT_FALSE(applySensorNoise(o, 1, &frame).ok()) << c.field;
    o.enabled = false;  // checked even when off: a bad option is a bug either way
    EXPECT_FALSE(applySensorNoise(o, 1, &frame).ok()) << c.field;
  }
}

}  // namespace
}  // namespace hotrack
