// The renderer: each primitive's ray intersection against its signed distance, analytic depth
// of a sphere, a box, a cylinder and planes, labels against depth, the hand's parts and
// keypoints, and the errors.
#include "hotrack/render.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "hotrack/hand_model.h"
#include "sim/render_hand.h"
#include "sim/render_primitives.h"
#include "sim/render_scene.h"

namespace hotrack {
namespace {

using internal::RayHit;
using internal::RenderPrimitive;

constexpr double kPi = 3.14159265358979323846;

CameraIntrinsics testCamera() {
  CameraIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = 224.5;
  c.fy = 230.5;
  c.cx = 159.5;
  c.cy = 119.5;
  return c;
}

Eigen::Vector3d pixelRay(const CameraIntrinsics& c, int u, int v) {
  return {(u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0};
}

struct Rendered {
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  int width = 0;
  std::uint16_t depth(int u, int v) const { return frame.depthData()[v * width + u]; }
  std::uint8_t label(int u, int v) const { return labels[std::size_t(v) * width + u]; }
};

Rendered render(const RenderScene& scene, const CameraIntrinsics& camera = testCamera()) {
  Expected<Renderer> renderer = Renderer::create(camera);
  EXPECT_TRUE(renderer.ok()) << renderer.status().toString();
  Rendered r;
  r.width = camera.width;
  const Status s = renderer->render(scene, &r.frame, &r.labels);
  EXPECT_TRUE(s.ok()) << s.toString();
  return r;
}

// ---- Primitives against their signed distance ----

// The ray from the camera centre through direction `ray` must, according to `sdf`, be outside
// the shape everywhere before the reported hit, on the surface at it, and never inside when no
// hit is reported: a first-hit test that does not reuse the intersection code.
template <typename Sdf>
void expectFirstHit(const RenderPrimitive& p, const Eigen::Vector3d& ray, Sdf sdf, double far_z,
                    int* hits) {
  RayHit hit;
  const bool got = internal::intersect(p, ray, std::numeric_limits<double>::infinity(), &hit);
  const double end = got ? hit.z : far_z;
  for (double z = 0.05; z < end - 0.05; z += 0.05) {
    ASSERT_GT(sdf(z * ray), -1e-6) << "inside at z = " << z << " before the hit (" << got << ", "
                                   << end << ") for ray " << ray.transpose();
  }
  if (!got) return;
  ++*hits;
  const Eigen::Vector3d x = hit.z * ray;
  EXPECT_NEAR(sdf(x), 0.0, 1e-6) << "hit off the surface, ray " << ray.transpose();
  EXPECT_NEAR(hit.normal.norm(), 1.0, 1e-9);
  // The normal is the distance's gradient (central differences), pointing out.
  const double h = 1e-5;
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = h;
    g[k] = (sdf(x + e) - sdf(x - e)) / (2 * h);
  }
  if (g.norm() > 0.5) {
    EXPECT_GT(g.normalized().dot(hit.normal), 0.999) << ray.transpose();
  }
  EXPECT_LT(hit.normal.dot(ray), 1e-9) << "normal faces away from the camera";
}

struct PrimitiveCase {
  RenderPrimitive primitive;
  double far_z;
};

std::vector<PrimitiveCase> primitiveCases() {
  std::vector<PrimitiveCase> cases;
  const Eigen::Vector3d a(10, -20, 300), b(40, 15, 330);
  cases.push_back({internal::makeRoundCone(a, 12, b, 12), 400});  // capsule
  cases.push_back({internal::makeRoundCone(a, 15, b, 6), 400});   // tapering
  cases.push_back({internal::makeRoundCone(a, 4, b, 20), 400});   // widening
  cases.push_back(
      {internal::makeRoundCone(Eigen::Vector3d(0, 0, 260), 10, Eigen::Vector3d(0, 0, 320), 25),
       400});  // along the line of sight
  cases.push_back({internal::makeRoundCone(a, 30, a + Eigen::Vector3d(1, 1, 1), 10), 400});
  cases.push_back({internal::makeSphere(Eigen::Vector3d(-15, 10, 280), 35), 400});
  cases.push_back({internal::makeBox(RigidPose::fromAxisAngle(Eigen::Vector3d(0.4, -0.7, 0.2),
                                                              Eigen::Vector3d(5, 5, 300)),
                                     Eigen::Vector3d(60, 40, 100)),
                   450});
  cases.push_back({internal::makeCylinder(RigidPose::fromAxisAngle(Eigen::Vector3d(1.1, 0.3, 0),
                                                                   Eigen::Vector3d(-5, 10, 300)),
                                          50, 90),
                   450});
  return cases;
}

TEST(RenderPrimitive, FirstHitAgreesWithSignedDistance) {
  std::mt19937_64 rng(5);
  for (const PrimitiveCase& c : primitiveCases()) {
    // Rays over a little more than the bounding sphere's cone: hits and misses.
    const double reach = 1.3 * c.primitive.bound_radius / c.primitive.bound_centre.z();
    std::uniform_real_distribution<double> spread(-reach, reach);
    int hits = 0;
    for (int i = 0; i < 400; ++i) {
      const Eigen::Vector3d ray(
          c.primitive.bound_centre.x() / c.primitive.bound_centre.z() + spread(rng),
          c.primitive.bound_centre.y() / c.primitive.bound_centre.z() + spread(rng), 1.0);
      auto sdf = [&](const Eigen::Vector3d& x) { return internal::signedDistance(c.primitive, x); };
      expectFirstHit(c.primitive, ray, sdf, c.far_z, &hits);
      if (HasFatalFailure()) return;
    }
    EXPECT_GT(hits, 20) << "kind " << int(c.primitive.kind);
    EXPECT_LT(hits, 390) << "kind " << int(c.primitive.kind);
  }
}

// The palm's rounded slab is the slab plus a capsule per edge: the polygon swept by a sphere,
// whose exact distance is the distance to the polygon minus the radius.
TEST(RenderPrimitive, SlabAndEdgeCapsulesMakeASweptPolygon) {
  const Eigen::Vector3d origin(-10, 5, 320);
  const Eigen::Vector3d x_axis = Eigen::Vector3d(1, 0.2, -0.3).normalized();
  const Eigen::Vector3d y_axis =
      (Eigen::Vector3d(0, 1, 0.5) - x_axis.dot(Eigen::Vector3d(0, 1, 0.5)) * x_axis).normalized();
  const std::array<Eigen::Vector2d, 5> corners = {
      {{-30, 0}, {25, -5}, {35, 40}, {0, 60}, {-30, 45}}};
  const double r = 12;
  std::vector<RenderPrimitive> parts;
  parts.push_back(internal::makeSlab(origin, x_axis, y_axis, r, corners.data(), 5));
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector2d& c0 = corners[k];
    const Eigen::Vector2d& c1 = corners[(k + 1) % 5];
    parts.push_back(internal::makeRoundCone(origin + c0.x() * x_axis + c0.y() * y_axis, r,
                                            origin + c1.x() * x_axis + c1.y() * y_axis, r));
  }
  auto sdf = [&](const Eigen::Vector3d& x) {
    double d = std::numeric_limits<double>::infinity();
    for (const RenderPrimitive& p : parts) d = std::min(d, internal::signedDistance(p, x));
    return d;
  };
  // The union's first hit is the nearest of the parts' first hits.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> spread(-0.2, 0.2);
  int hits = 0;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Vector3d ray(origin.x() / origin.z() + spread(rng),
                              origin.y() / origin.z() + spread(rng), 1.0);
    RayHit best;
    best.z = std::numeric_limits<double>::infinity();
    for (const RenderPrimitive& p : parts) {
      RayHit h;
      if (internal::intersect(p, ray, best.z, &h)) best = h;
    }
    const double end = std::isfinite(best.z) ? best.z : 420.0;
    for (double z = 0.05; z < end - 0.05; z += 0.05) ASSERT_GT(sdf(z * ray), -1e-6);
    if (!std::isfinite(best.z)) continue;
    ++hits;
    EXPECT_NEAR(sdf(best.z * ray), 0.0, 1e-6);
  }
  EXPECT_GT(hits, 100);
}

TEST(RenderPrimitive, ScreenBoxContainsEveryPixelThatHits) {
  const CameraIntrinsics camera = testCamera();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d centre(250 * unit(rng), 180 * unit(rng), 300 + 150 * unit(rng));
    const double radius = 20 + 40 * std::abs(unit(rng));
    const RenderPrimitive sphere = internal::makeSphere(centre, radius);
    int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
    const bool any = internal::screenBox(camera, centre, radius, &u0, &u1, &v0, &v1);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        RayHit hit;
        if (!internal::intersect(sphere, pixelRay(camera, u, v), 1e9, &hit)) continue;
        ASSERT_TRUE(any);
        ASSERT_TRUE(u >= u0 && u <= u1 && v >= v0 && v <= v1) << u << "," << v;
      }
    }
  }
  int u0, u1, v0, v1;
  EXPECT_FALSE(internal::screenBox(camera, Eigen::Vector3d(0, 0, -100), 50, &u0, &u1, &v0, &v1));
}

// ---- Depth against the analytic value ----

TEST(Renderer, SphereDepthMatchesAnalyticValue) {
  const CameraIntrinsics camera = testCamera();
  RenderScene scene;
  scene.object.shape = ObjectShape::kSphere;
  scene.object.size_mm = Eigen::Vector3d(80, 0, 0);
  const Eigen::Vector3d c(25, -15, 480);
  scene.cam_from_object = RigidPose::fromAxisAngle(Eigen::Vector3d(0.3, 0.2, 0.1), c);
  const Rendered r = render(scene);
  int compared = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d d = pixelRay(camera, u, v);
      // |t·d − c|² = R²: the nearer root.
      const double a = d.squaredNorm(), b = d.dot(c), cc = c.squaredNorm() - 40.0 * 40.0;
      const double disc = b * b - a * cc;
      if (disc < 0) {
        ASSERT_EQ(r.depth(u, v), 0) << u << "," << v;
        ASSERT_EQ(r.label(u, v), 0);
        continue;
      }
      const double z = (b - std::sqrt(disc)) / a;
      ASSERT_NEAR(r.depth(u, v), z, 0.5 + 1e-9) << u << "," << v;
      ASSERT_EQ(r.label(u, v), static_cast<int>(PartLabel::kObject));
      ++compared;
    }
  }
  EXPECT_GT(compared, 800);
}

// A box's depth: the nearest of its six face planes whose hit lies on the face.
std::optional<double> analyticBoxDepth(const RigidPose& pose, const Eigen::Vector3d& size,
                                       const Eigen::Vector3d& ray) {
  std::optional<double> best;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector3d n = side * pose.rotation.col(axis);
      const Eigen::Vector3d p0 = pose.translation + 0.5 * size[axis] * n;
      const double dn = n.dot(ray);
      if (std::abs(dn) < 1e-12) continue;
      const double t = n.dot(p0) / dn;
      const Eigen::Vector3d local = pose.rotation.transpose() * (t * ray - pose.translation);
      bool on_face = true;
      for (int k = 0; k < 3; ++k) {
        if (k != axis && std::abs(local[k]) > 0.5 * size[k]) on_face = false;
      }
      if (on_face && t > 0 && (!best || t < *best)) best = t;
    }
  }
  return best;
}

TEST(Renderer, BoxDepthMatchesAnalyticValue) {
  const CameraIntrinsics camera = testCamera();
  RenderScene scene;
  scene.object.shape = ObjectShape::kBox;
  scene.object.size_mm = Eigen::Vector3d(60, 40, 100);
  scene.cam_from_object =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0.5, -0.6, 0.3), Eigen::Vector3d(-20, 10, 420));
  const Rendered r = render(scene);
  int compared = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const std::optional<double> z =
          analyticBoxDepth(scene.cam_from_object, scene.object.size_mm, pixelRay(camera, u, v));
      if (!z) {
        ASSERT_EQ(r.depth(u, v), 0) << u << "," << v;
        ASSERT_EQ(r.label(u, v), 0);
        continue;
      }
      ASSERT_NEAR(r.depth(u, v), *z, 0.5 + 1e-9) << u << "," << v;
      ASSERT_EQ(r.label(u, v), static_cast<int>(PartLabel::kObject));
      ++compared;
    }
  }
  EXPECT_GT(compared, 1500);
}

TEST(Renderer, CylinderSeenEndOnShowsItsCapAtExactDepth) {
  const CameraIntrinsics camera = testCamera();
  RenderScene scene;
  scene.object.shape = ObjectShape::kCylinder;
  scene.object.size_mm = Eigen::Vector3d(70, 100, 0);  // diameter, height; axis along z
  scene.cam_from_object =
      RigidPose::fromAxisAngle(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 500));
  const Rendered r = render(scene);
  int cap = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d d = pixelRay(camera, u, v);
      const double radial = 450 * std::hypot(d.x(), d.y());  // on the near cap, z = 450
      if (radial < 34.9) {
        ASSERT_EQ(r.depth(u, v), 450) << u << "," << v;
        ++cap;
      } else if (radial > 35.1) {
        ASSERT_EQ(r.depth(u, v), 0) << u << "," << v;  // the side wall is never seen
      }
    }
  }
  EXPECT_GT(cap, 800);
}

TEST(Renderer, PlaneDepthIsExact) {
  const CameraIntrinsics camera = testCamera();
  RenderScene scene;
  scene.planes.push_back(RenderPlane());  // the wall at z = 900
  RenderPlane table;
  table.normal = Eigen::Vector3d(0, -0.8, -0.6);  // a floor below the camera, tilted up
  table.offset_mm = -300;
  scene.planes.push_back(table);
  const Rendered r = render(scene);
  int on_table = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d d = pixelRay(camera, u, v);
      double z = 900;
      const double dn = table.normal.dot(d);
      const double t = table.offset_mm / dn;
      if (dn != 0 && t > 0 && t < z) {
        z = t;
        ++on_table;
      }
      ASSERT_NEAR(r.depth(u, v), z, 0.5 + 1e-9) << u << "," << v;
      ASSERT_EQ(r.label(u, v), 0);
    }
  }
  EXPECT_GT(on_table, 1000);
  // The wall is fronto-parallel: exactly 900 wherever it is seen.
  EXPECT_EQ(r.depth(160, 10), 900);
}

TEST(Renderer, ShadingIsLambertianFromTheCamera) {
  RenderScene scene;
  scene.object.shape = ObjectShape::kSphere;
  scene.object.size_mm = Eigen::Vector3d(100, 0, 0);
  scene.cam_from_object.translation = Eigen::Vector3d(0, 0, 500);
  scene.object_bgr = {{200, 100, 50}};
  const Rendered r = render(scene);
  // Seen head-on at the centre: the full albedo. At the rim: dark, but not black (ambient).
  const std::uint8_t* centre = r.frame.colorData() + 3 * (120 * 320 + 160);
  EXPECT_NEAR(centre[0], 200, 2);
  EXPECT_NEAR(centre[1], 100, 2);
  EXPECT_NEAR(centre[2], 50, 2);
  int u = 160;
  while (u < 320 && r.depth(u + 1, 120) != 0) ++u;  // the last pixel on the sphere
  const std::uint8_t* rim = r.frame.colorData() + 3 * (120 * 320 + u);
  EXPECT_LT(rim[0], 120);
  EXPECT_GE(rim[0], 200 * 0.2 - 1);
  EXPECT_EQ(r.frame.colorData()[0], 0);  // nothing hit: black
}

// ---- Labels against depth ----

HandPose frontalPose(double z = 450) {
  HandPose pose;
  // Palm toward the camera, fingers up (image −y): hand x → camera x, y → −y, z → −z.
  pose.rotation << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  pose.translation = Eigen::Vector3d(0, 60, z);
  return pose;
}

TEST(Renderer, LabelsAgreeWithDepth) {
  const HandModel model;
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = frontalPose();
  scene.hand_pose.angles[angleIndex(HandDof::kIndexMcpFlexion)] = 0.6;
  scene.object.shape = ObjectShape::kBox;
  scene.object.size_mm = Eigen::Vector3d(50, 40, 90);
  scene.cam_from_object =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0.2, 0.4, 0), Eigen::Vector3d(30, -20, 400));
  RenderScene bare = scene;  // without the wall
  scene.planes.push_back(RenderPlane());
  RenderScene object_only;
  object_only.object = scene.object;
  object_only.cam_from_object = scene.cam_from_object;

  const Rendered full = render(scene);
  const Rendered no_wall = render(bare);
  const Rendered object = render(object_only);
  int object_pixels = 0, hand_pixels = 0;
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) {
      const int label = full.label(u, v);
      if (no_wall.depth(u, v) == 0) {
        // Nothing but the wall here: background label, the wall's depth.
        ASSERT_EQ(label, 0) << u << "," << v;
        ASSERT_EQ(full.depth(u, v), 900);
        continue;
      }
      ASSERT_NE(label, 0) << u << "," << v;
      ASSERT_EQ(label, no_wall.label(u, v));
      ASSERT_EQ(full.depth(u, v), no_wall.depth(u, v));
      if (label == static_cast<int>(PartLabel::kObject)) {
        ++object_pixels;
        ASSERT_EQ(full.depth(u, v), object.depth(u, v)) << "the object was hit here";
      } else {
        ++hand_pixels;
        // A hand pixel in front of the object, or where the object is not.
        ASSERT_TRUE(object.depth(u, v) == 0 || object.depth(u, v) >= full.depth(u, v));
      }
    }
  }
  EXPECT_GT(object_pixels, 500);
  EXPECT_GT(hand_pixels, 2000);
  for (std::size_t i = 0; i < no_wall.labels.size(); ++i) {
    ASSERT_EQ(no_wall.labels[i] == 0, no_wall.frame.depthData()[i] == 0) << i;
  }
}

// ---- The hand ----

class HandRendering : public ::testing::TestWithParam<HandSide> {};

TEST_P(HandRendering, FrontalRestPoseShowsEveryPart) {
  const HandModel model = *HandModel::defaultModel(GetParam());
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = frontalPose();
  const Rendered r = render(scene);
  std::array<int, kNumPartLabels> count{};
  for (std::uint8_t l : r.labels) ++count[l];
  for (int label = 1; label <= 7; ++label) {
    EXPECT_GT(count[label], 40) << partLabelName(static_cast<PartLabel>(label));
  }
  EXPECT_EQ(count[static_cast<int>(PartLabel::kObject)], 0);
}

TEST_P(HandRendering, KeypointsLandOnTheirFingers) {
  const HandModel model = *HandModel::defaultModel(GetParam());
  const CameraIntrinsics camera = testCamera();
  for (const double z : {350.0, 600.0}) {
    RenderScene scene;
    scene.hand_model = &model;
    scene.hand_pose = frontalPose(z);
    scene.hand_pose.angles[angleIndex(HandDof::kMiddleMcpAbduction)] = 0.1;
    const Rendered r = render(scene, camera);
    HandKinematics k;
    ASSERT_TRUE(model.evaluate(scene.hand_pose, &k, false).ok());
    for (int f = 0; f < kHandNumFingers; ++f) {
      const int label = static_cast<int>(handFingerPart(static_cast<HandFinger>(f)));
      const Eigen::Vector3d tip = k.keypoints[4 + 4 * f];
      const Eigen::Vector3d dip = k.keypoints[3 + 4 * f];
      const Eigen::Vector3d pip = k.keypoints[2 + 4 * f];
      // A few mm in from the tip, the DIP (IP) and the PIP (MCP) joints: all on the finger.
      for (const Eigen::Vector3d& p :
           {Eigen::Vector3d(tip - 4 * (tip - dip).normalized()), dip, pip}) {
        const Eigen::Vector2d px = camera.project(p);
        const int u = int(std::lround(px.x())), v = int(std::lround(px.y()));
        ASSERT_TRUE(camera.contains(px.x(), px.y()));
        EXPECT_EQ(r.label(u, v), label) << handFingerName(static_cast<HandFinger>(f)) << " at "
                                        << p.transpose() << ", z = " << z;
        // Seen from the front, the surface is at most a finger's radius before the axis.
        EXPECT_LT(r.depth(u, v), p.z() + 1) << handFingerName(static_cast<HandFinger>(f));
        EXPECT_GT(r.depth(u, v), p.z() - 13) << handFingerName(static_cast<HandFinger>(f));
      }
    }
    // The wrist is on the palm or the forearm.
    const Eigen::Vector2d wrist = camera.project(k.keypoints[0]);
    const int wl = r.label(int(std::lround(wrist.x())), int(std::lround(wrist.y())));
    EXPECT_TRUE(wl == static_cast<int>(PartLabel::kPalm) ||
                wl == static_cast<int>(PartLabel::kArm));
  }
}

INSTANTIATE_TEST_SUITE_P(Sides, HandRendering, ::testing::Values(HandSide::kRight, HandSide::kLeft),
                         [](const auto& info) { return std::string(handSideName(info.param)); });

// The tip keypoint lies on the rendered surface: the fingertip sphere ends there.
TEST(Renderer, FingertipKeypointsLieOnTheSurface) {
  const HandModel model;
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = frontalPose();
  HandKinematics k;
  std::vector<RenderPrimitive> primitives;
  ASSERT_TRUE(internal::buildScenePrimitives(scene, &k, &primitives).ok());
  for (int f = 0; f < kHandNumFingers; ++f) {
    double d = std::numeric_limits<double>::infinity();
    for (const RenderPrimitive& p : primitives)
      d = std::min(d, internal::signedDistance(p, k.fingertip(static_cast<HandFinger>(f))));
    EXPECT_NEAR(d, 0.0, 1e-6) << handFingerName(static_cast<HandFinger>(f));
  }
}

TEST(Renderer, HandSizeFollowsTheModel) {
  auto pixels = [](double scale) {
    const HandModel model = *HandModel::defaultModel(HandSide::kRight, scale);
    RenderScene scene;
    scene.hand_model = &model;
    scene.hand_pose = frontalPose(500);
    scene.draw_forearm = false;
    const Rendered r = render(scene);
    return std::count_if(r.labels.begin(), r.labels.end(), [](std::uint8_t l) { return l != 0; });
  };
  const auto small = pixels(0.9);
  const auto large = pixels(1.2);
  // Area grows with the square of the size.
  EXPECT_NEAR(double(large) / double(small), (1.2 * 1.2) / (0.9 * 0.9), 0.15);
}

TEST(Renderer, NullHandModelDrawsNoHandAndNoForearm) {
  RenderScene scene;
  scene.hand_pose = frontalPose();
  scene.draw_forearm = true;
  scene.planes.push_back(RenderPlane());
  const Rendered r = render(scene);
  for (std::uint8_t l : r.labels) ASSERT_EQ(l, 0);
}

TEST(Renderer, ForearmCanBeLeftOut) {
  const HandModel model;
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = frontalPose();
  scene.draw_forearm = false;
  const Rendered r = render(scene);
  EXPECT_EQ(std::count(r.labels.begin(), r.labels.end(), std::uint8_t(PartLabel::kArm)), 0);
  EXPECT_GT(std::count(r.labels.begin(), r.labels.end(), std::uint8_t(PartLabel::kPalm)), 100);
}

TEST(Renderer, ReusedOutputsGiveTheSameImages) {
  const HandModel model;
  RenderScene scene;
  scene.hand_model = &model;
  scene.hand_pose = frontalPose();
  scene.planes.push_back(RenderPlane());
  RenderScene other;
  other.object.shape = ObjectShape::kSphere;
  other.object.size_mm = Eigen::Vector3d(50, 0, 0);
  other.cam_from_object.translation = Eigen::Vector3d(0, 0, 300);

  Expected<Renderer> renderer = Renderer::create(testCamera());
  ASSERT_TRUE(renderer.ok());
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  ASSERT_TRUE(renderer->render(other, &frame, &labels).ok());
  ASSERT_TRUE(renderer->render(scene, &frame, &labels).ok());
  const Rendered fresh = render(scene);
  EXPECT_EQ(
      std::vector<std::uint16_t>(frame.depthData(), frame.depthData() + 320 * 240),
      std::vector<std::uint16_t>(fresh.frame.depthData(), fresh.frame.depthData() + 320 * 240));
  EXPECT_EQ(
      std::vector<std::uint8_t>(frame.colorData(), frame.colorData() + 320 * 240 * 3),
      std::vector<std::uint8_t>(fresh.frame.colorData(), fresh.frame.colorData() + 320 * 240 * 3));
  EXPECT_EQ(labels, fresh.labels);
  EXPECT_EQ(frame.depth_scale_mm, 1.0);
  // Labels are optional.
  EXPECT_TRUE(renderer->render(scene, &frame, nullptr).ok());
}

// A hand reaching behind the camera, or wholly behind it, or a one-pixel camera: drawn where
// it is in front, never a crash.
TEST(Renderer, ScenesAroundTheCameraRender) {
  const HandModel model;
  for (const double z : {60.0, 0.0, -400.0}) {
    RenderScene scene;
    scene.hand_model = &model;
    scene.hand_pose = frontalPose(z);
    const Rendered r = render(scene);
    for (int i = 0; i < 320 * 240; ++i) {
      ASSERT_EQ(r.labels[i] == 0, r.frame.depthData()[i] == 0) << i;
    }
    if (z < 0) {
      EXPECT_EQ(std::count(r.labels.begin(), r.labels.end(), 0), 320 * 240) << z;
    }
  }
  CameraIntrinsics one;
  one.width = one.height = 1;
  one.fx = one.fy = 1;
  one.cx = one.cy = 0;
  RenderScene ball;
  ball.object.shape = ObjectShape::kSphere;
  ball.object.size_mm = Eigen::Vector3d(10, 0, 0);
  ball.cam_from_object.translation = Eigen::Vector3d(0, 0, 100);
  const Rendered r = render(ball, one);
  EXPECT_EQ(r.depth(0, 0), 95);
  EXPECT_EQ(r.label(0, 0), static_cast<int>(PartLabel::kObject));
}

// ---- Errors ----

TEST(Renderer, BadCameraIsAnError) {
  CameraIntrinsics camera = testCamera();
  camera.fx = 0;
  const Expected<Renderer> r = Renderer::create(camera);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("fx"), std::string::npos) << r.status().message();
  camera = testCamera();
  camera.width = 0;
  EXPECT_FALSE(Renderer::create(camera).ok());
}

TEST(Renderer, NullFrameIsAnError) {
  Expected<Renderer> renderer = Renderer::create(testCamera());
  ASSERT_TRUE(renderer.ok());
  std::vector<std::uint8_t> labels;
  EXPECT_FALSE(renderer->render(RenderScene(), nullptr, &labels).ok());
}

void expectRejected(const RenderScene& scene, const std::string& field) {
  const Status s = scene.validate();
  ASSERT_FALSE(s.ok()) << field;
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find(field), std::string::npos) << s.message();
  Expected<Renderer> renderer = Renderer::create(testCamera());
  RgbdFrame frame;
  EXPECT_FALSE(renderer->render(scene, &frame, nullptr).ok()) << field;
}

// Clutter draws with its own label and depth, and hides what is behind it.
TEST(Renderer, ClutterDrawsWithItsLabel) {
  RenderScene scene;
  scene.planes.push_back(RenderPlane());  // a wall at 900 mm
  RenderClutter head;
  head.shape.shape = ObjectShape::kSphere;
  head.shape.size_mm = Eigen::Vector3d(200, 0, 0);
  head.cam_from_shape.translation = Eigen::Vector3d(0, 0, 700);
  scene.clutter.push_back(head);
  RenderClutter arm = head;
  arm.shape.shape = ObjectShape::kBox;
  arm.shape.size_mm = Eigen::Vector3d(60, 60, 60);
  arm.cam_from_shape.translation = Eigen::Vector3d(200, 0, 600);
  arm.label = PartLabel::kArm;
  scene.clutter.push_back(arm);
  const CameraIntrinsics cam = testCamera();
  const Rendered r = render(scene, cam);
  const int cu = int(std::lround(cam.cx)), cv = int(std::lround(cam.cy));
  EXPECT_NEAR(r.depth(cu, cv), 600, 1);  // the sphere's near pole
  EXPECT_EQ(r.label(cu, cv), std::uint8_t(PartLabel::kBackground));
  const Eigen::Vector2d box = cam.project(Eigen::Vector3d(200, 0, 570));
  const int bu = int(std::lround(box.x())), bv = int(std::lround(box.y()));
  EXPECT_NEAR(r.depth(bu, bv), 570, 1);
  EXPECT_EQ(r.label(bu, bv), std::uint8_t(PartLabel::kArm));
  EXPECT_NEAR(r.depth(5, 5), 900, 60);  // the wall around them
}

TEST(RenderScene, ValidateNamesTheField) {
  const HandModel model;
  RenderScene good;
  good.hand_model = &model;
  good.hand_pose = frontalPose();
  good.object.shape = ObjectShape::kBox;
  good.object.size_mm = Eigen::Vector3d(10, 20, 30);
  good.planes.push_back(RenderPlane());
  EXPECT_TRUE(good.validate().ok()) << good.validate().toString();

  RenderScene s = good;
  s.forearm_length_mm = 700;
  expectRejected(s, "forearm_length_mm");
  s = good;
  s.forearm_width_mm = 5;
  expectRejected(s, "forearm_width_mm");
  s = good;
  s.forearm_width_mm = std::nan("");
  expectRejected(s, "forearm_width_mm");
  s = good;
  s.object.size_mm.z() = -1;
  expectRejected(s, "object.size_mm[2]");
  s = good;
  s.cam_from_object.rotation(0, 0) = 2;
  expectRejected(s, "cam_from_object.rotation");
  s = good;
  s.cam_from_object.translation.x() = std::numeric_limits<double>::infinity();
  expectRejected(s, "cam_from_object.translation");
  s = good;
  s.planes.push_back(RenderPlane());
  s.planes[1].normal = Eigen::Vector3d(0, 0, -2);
  expectRejected(s, "planes[1].normal");
  s = good;
  s.planes[0].offset_mm = std::nan("");
  expectRejected(s, "planes[0].offset_mm");
  s = good;
  s.hand_pose.rotation(1, 1) = 0.5;
  expectRejected(s, "hand_pose.rotation");
  s = good;
  s.hand_pose.angles[3] = std::nan("");
  expectRejected(s, "hand_pose.angles[3]");
  s = good;
  s.hand_pose.translation.z() = std::nan("");
  expectRejected(s, "hand_pose.translation");
  s = good;
  s.clutter.emplace_back();
  expectRejected(s, "clutter[0].shape");
  s.clutter[0].shape.shape = ObjectShape::kSphere;
  s.clutter[0].shape.size_mm.x() = -3;
  expectRejected(s, "clutter[0].object.size_mm[0]");
  s.clutter[0].shape.size_mm.x() = 30;
  s.clutter[0].cam_from_shape.translation.y() = std::nan("");
  expectRejected(s, "clutter[0].cam_from_shape.translation");
  s.clutter[0].cam_from_shape.translation.y() = 0;
  s.clutter[0].label = PartLabel::kPalm;
  expectRejected(s, "clutter[0].label");
  s.clutter[0].label = PartLabel::kArm;
  EXPECT_TRUE(s.validate().ok()) << s.validate().toString();
  // Without a hand model the hand pose is not looked at; with shape none neither is the object.
  s = good;
  s.hand_model = nullptr;
  s.hand_pose.rotation(1, 1) = 0.5;
  s.object.shape = ObjectShape::kNone;
  s.object.size_mm.z() = -1;
  EXPECT_TRUE(s.validate().ok());
}

}  // namespace
}  // namespace hotrack
