// Tests of hotrack/camera.h: CameraIntrinsics projection, validation, scaling, equality.
#include <gtest/gtest.h>
#include <hotrack/camera.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace {

using hotrack::CameraIntrinsics;
using hotrack::StatusCode;

CameraIntrinsics camera320() {
  CameraIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = 287.5;
  c.fy = 288.25;
  c.cx = 159.25;
  c.cy = 121.75;
  return c;
}

CameraIntrinsics camera640() {
  CameraIntrinsics c;
  c.width = 640;
  c.height = 480;
  c.fx = 575.0;
  c.fy = 577.0;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

TEST(CameraIntrinsics, ProjectInvertsBackProjectAtRandomPixels) {
  const CameraIntrinsics cam = camera320();
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u_dist(-0.5, cam.width - 0.5);
  std::uniform_real_distribution<double> v_dist(-0.5, cam.height - 0.5);
  std::uniform_real_distribution<double> z_dist(100.0, 5000.0);
  for (int i = 0; i < 1000; ++i) {
    const double u = u_dist(rng);
    const double v = v_dist(rng);
    const double z = z_dist(rng);
    const Eigen::Vector3d p = cam.backProject(u, v, z);
    EXPECT_DOUBLE_EQ(p.z(), z);
    const Eigen::Vector2d uv = cam.project(p);
    EXPECT_NEAR(uv.x(), u, 1e-9) << "u=" << u << " v=" << v << " z=" << z;
    EXPECT_NEAR(uv.y(), v, 1e-9) << "u=" << u << " v=" << v << " z=" << z;
  }
}

TEST(CameraIntrinsics, BackProjectUsesThePinholeModel) {
  const CameraIntrinsics cam = camera640();
  const Eigen::Vector3d p = cam.backProject(319.5 + 57.5, 239.5 - 115.4, 1000.0);
  EXPECT_NEAR(p.x(), 100.0, 1e-9);   // 57.5 px · 1000 mm / 575 px
  EXPECT_NEAR(p.y(), -200.0, 1e-9);  // -115.4 px · 1000 mm / 577 px
  EXPECT_DOUBLE_EQ(p.z(), 1000.0);

  const Eigen::Vector2d uv = cam.project(Eigen::Vector3d(100.0, -200.0, 1000.0));
  EXPECT_NEAR(uv.x(), 377.0, 1e-9);
  EXPECT_NEAR(uv.y(), 124.1, 1e-9);
}

TEST(CameraIntrinsics, BackProjectOfPrincipalPointIsOnTheAxis) {
  const CameraIntrinsics cam = camera320();
  for (double z : {1.0, 250.0, 1234.5}) {
    const Eigen::Vector3d p = cam.backProject(cam.cx, cam.cy, z);
    EXPECT_EQ(p.x(), 0.0);
    EXPECT_EQ(p.y(), 0.0);
    EXPECT_EQ(p.z(), z);
  }
}

TEST(CameraIntrinsics, ContainsUsesPixelCentres) {
  const CameraIntrinsics cam = camera320();
  EXPECT_TRUE(cam.contains(0, 0));
  EXPECT_TRUE(cam.contains(-0.5, -0.5));
  EXPECT_FALSE(cam.contains(-0.51, 0));
  EXPECT_FALSE(cam.contains(0, -0.51));
  EXPECT_TRUE(cam.contains(319.49, 239.49));
  EXPECT_FALSE(cam.contains(319.5, 100));
  EXPECT_FALSE(cam.contains(100, 239.5));
}

TEST(CameraIntrinsics, ValidateAcceptsANormalCamera) {
  const hotrack::Status s = camera320().validate();
  EXPECT_TRUE(s.ok()) << s.toString();
  EXPECT_TRUE(camera640().validate().ok());
}

TEST(CameraIntrinsics, ValidateAcceptsBoundaryValues) {
  CameraIntrinsics c = camera320();
  c.cx = 0;
  c.cy = 0;
  EXPECT_TRUE(c.validate().ok());
  c.cx = c.width;
  c.cy = c.height;
  EXPECT_TRUE(c.validate().ok());
  c.width = 8192;
  c.height = 1;
  c.cy = 0.5;
  EXPECT_TRUE(c.validate().ok()) << c.validate().toString();
}

TEST(CameraIntrinsics, DefaultIsInvalid) { EXPECT_FALSE(CameraIntrinsics().validate().ok()); }

struct BadField {
  const char* name;
  void (*spoil)(CameraIntrinsics&);
  const char* field;
};

TEST(CameraIntrinsics, ValidateRejectsEachFieldOutOfRangeAndNamesIt) {
  const BadField cases[] = {
      {"width 0", [](CameraIntrinsics& c) { c.width = 0; }, "camera.width"},
      {"width -1", [](CameraIntrinsics& c) { c.width = -1; }, "camera.width"},
      {"width 8193", [](CameraIntrinsics& c) { c.width = 8193; }, "camera.width"},
      {"height 9000", [](CameraIntrinsics& c) { c.height = 9000; }, "camera.height"},
      {"height 0", [](CameraIntrinsics& c) { c.height = 0; }, "camera.height"},
      {"fx 0", [](CameraIntrinsics& c) { c.fx = 0; }, "camera.fx"},
      {"fx -3", [](CameraIntrinsics& c) { c.fx = -3; }, "camera.fx"},
      {"fx inf", [](CameraIntrinsics& c) { c.fx = std::numeric_limits<double>::infinity(); },
       "camera.fx"},
      {"fy NaN", [](CameraIntrinsics& c) { c.fy = std::numeric_limits<double>::quiet_NaN(); },
       "camera.fy"},
      {"fy -1", [](CameraIntrinsics& c) { c.fy = -1; }, "camera.fy"},
      {"fx 1e300", [](CameraIntrinsics& c) { c.fx = 1e300; }, "camera.fx"},
      {"fy 2e5", [](CameraIntrinsics& c) { c.fy = 2e5; }, "camera.fy"},
      {"cx > width", [](CameraIntrinsics& c) { c.cx = c.width + 0.5; }, "camera.cx"},
      {"cx < 0", [](CameraIntrinsics& c) { c.cx = -0.25; }, "camera.cx"},
      {"cx NaN", [](CameraIntrinsics& c) { c.cx = std::numeric_limits<double>::quiet_NaN(); },
       "camera.cx"},
      {"cy negative", [](CameraIntrinsics& c) { c.cy = -1.0; }, "camera.cy"},
      {"cy > height", [](CameraIntrinsics& c) { c.cy = c.height + 1.0; }, "camera.cy"},
  };
  for (const BadField& bad : cases) {
    SCOPED_TRACE(bad.name);
    CameraIntrinsics c = camera320();
    bad.spoil(c);
    const hotrack::Status s = c.validate();
    EXPECT_FALSE(s.ok());
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find(bad.field), std::string::npos) << s.message();
    // Only that field is named.
    for (const char* other :
         {"camera.width", "camera.height", "camera.fx", "camera.fy", "camera.cx", "camera.cy"}) {
      if (std::string(other) != bad.field) {
        EXPECT_EQ(s.message().find(std::string(other) + " "), std::string::npos) << s.message();
      }
    }
  }
}

TEST(CameraIntrinsics, ValidateMessageShowsTheValueAndTheRule) {
  CameraIntrinsics c = camera320();
  c.fx = -3;
  EXPECT_EQ(c.validate().message(), "camera.fx = -3: must be > 0");
  c = camera320();
  c.height = 9000;
  EXPECT_EQ(c.validate().message(), "camera.height = 9000: must be 1 to 8192");
}

TEST(CameraIntrinsics, Scaled640To320) {
  const CameraIntrinsics full = camera640();
  const CameraIntrinsics half = full.scaled(0.5);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  EXPECT_DOUBLE_EQ(half.fx, 287.5);
  EXPECT_DOUBLE_EQ(half.fy, 288.5);
  // The centre of the image stays the centre: 319.5 → 159.5, 239.5 → 119.5.
  EXPECT_DOUBLE_EQ(half.cx, 159.5);
  EXPECT_DOUBLE_EQ(half.cy, 119.5);
  EXPECT_TRUE(half.validate().ok()) << half.validate().toString();
}

TEST(CameraIntrinsics, ScaledMapsPixelCentresAsDocumented) {
  const CameraIntrinsics full = camera640();
  for (double factor : {0.5, 0.25, 2.0}) {
    SCOPED_TRACE(factor);
    const CameraIntrinsics s = full.scaled(factor);
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> xy(-500.0, 500.0);
    std::uniform_real_distribution<double> zd(300.0, 3000.0);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d p(xy(rng), xy(rng), zd(rng));
      const Eigen::Vector2d uv = full.project(p);
      const Eigen::Vector2d uv_scaled = s.project(p);
      EXPECT_NEAR(uv_scaled.x(), (uv.x() + 0.5) * factor - 0.5, 1e-9);
      EXPECT_NEAR(uv_scaled.y(), (uv.y() + 0.5) * factor - 0.5, 1e-9);
    }
  }
  // Pixel (0, 0) of the half image covers pixels 0 and 1 of the full one: its centre is full
  // pixel 0.5 → (0.5 + 0.5)·0.5 − 0.5 = 0.
  const CameraIntrinsics half = full.scaled(0.5);
  const Eigen::Vector3d p = full.backProject(0.5, 0.5, 1000.0);
  const Eigen::Vector2d uv = half.project(p);
  EXPECT_NEAR(uv.x(), 0.0, 1e-9);
  EXPECT_NEAR(uv.y(), 0.0, 1e-9);
}

TEST(CameraIntrinsics, ScaledByOneIsTheSame) {
  EXPECT_TRUE(camera640().scaled(1.0) == camera640());
}

TEST(CameraIntrinsics, Equality) {
  const CameraIntrinsics a = camera320();
  CameraIntrinsics b = camera320();
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(b == a);
  b.width = 321;
  EXPECT_FALSE(a == b);
  b = camera320();
  b.height = 241;
  EXPECT_FALSE(a == b);
  b = camera320();
  b.fx += 1e-9;
  EXPECT_FALSE(a == b);
  b = camera320();
  b.fy += 1;
  EXPECT_FALSE(a == b);
  b = camera320();
  b.cx += 0.5;
  EXPECT_FALSE(a == b);
  b = camera320();
  b.cy -= 0.5;
  EXPECT_FALSE(a == b);
  EXPECT_FALSE(camera320() == camera640());
}

}  // namespace
