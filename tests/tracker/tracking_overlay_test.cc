// The tracking overlay on a rendered frame: the true pose's bones carry their finger's colour,
// the object's wireframe passes through its projected corners and outline, bad input is an
// error, points behind the camera are skipped.
#include <gtest/gtest.h>
#include <hotrack/render.h>
#include <hotrack/synth.h>
#include <hotrack/tracking_overlay.h>

#include <cmath>

using namespace hotrack;

namespace {

struct Scene {
  CameraIntrinsics camera = defaultSynthCamera();
  HandModel model;
  HandPose pose;
  HandKinematics kinematics;
  ObjectShapeSpec box;
  RigidPose cam_from_box;
  RgbdFrame frame;

  Scene() {
    // Palm to the camera, fingers up, the box to the left of the hand (away from it).
    pose.rotation << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    pose.translation = Eigen::Vector3d(10, 60, 450);
    box.shape = ObjectShape::kBox;
    box.size_mm = Eigen::Vector3d(40, 60, 90);
    cam_from_box =
        RigidPose::fromAxisAngle(Eigen::Vector3d(0.3, 0.5, 0.1), Eigen::Vector3d(-120, 10, 420));
    EXPECT_TRUE(model.evaluate(pose, &kinematics, false).ok());
    RenderScene scene;
    scene.hand_model = &model;
    scene.hand_pose = pose;
    scene.object = box;
    scene.cam_from_object = cam_from_box;
    scene.planes.push_back(RenderPlane());
    Expected<Renderer> renderer = Renderer::create(camera);
    EXPECT_TRUE(renderer.ok());
    EXPECT_TRUE(renderer->render(scene, &frame, nullptr).ok());
  }

  TrackingOverlayInput input() const {
    TrackingOverlayInput in;
    in.hand_keypoints = kinematics.keypoints;
    in.object_shape = box;
    in.cam_from_object = cam_from_box;
    return in;
  }
};

int colourDistance(const cv::Vec3b& p, const cv::Scalar& c) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(p[k] - static_cast<int>(c[k])));
  return d;
}

// The picture pixel of a camera point at `scale`.
cv::Point pictureOf(const CameraIntrinsics& camera, const Eigen::Vector3d& p, int scale = 1) {
  const Eigen::Vector2d uv = camera.project(p);
  return cv::Point(static_cast<int>(std::lround((uv.x() + 0.5) * scale - 0.5)),
                   static_cast<int>(std::lround((uv.y() + 0.5) * scale - 0.5)));
}

// The smallest colour distance to `c` within `radius` px of `at`.
int nearestColour(const cv::Mat& image, cv::Point at, const cv::Scalar& c, int radius) {
  int best = 1000;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point q(at.x + dx, at.y + dy);
      if (q.x < 0 || q.y < 0 || q.x >= image.cols || q.y >= image.rows) continue;
      best = std::min(best, colourDistance(image.at<cv::Vec3b>(q), c));
    }
  return best;
}

// The largest G − max(B, R) within `radius` px of `at`: high only where a green line is drawn
// (even blended by anti-aliasing with its black rim), low on the wall, the box, the skin.
int greenness(const cv::Mat& image, cv::Point at, int radius) {
  int best = -255;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point q(at.x + dx, at.y + dy);
      if (q.x < 0 || q.y < 0 || q.x >= image.cols || q.y >= image.rows) continue;
      const cv::Vec3b p = image.at<cv::Vec3b>(q);
      best = std::max(best, int(p[1]) - std::max(int(p[0]), int(p[2])));
    }
  return best;
}

// Samples along each finger's bones, clear of the joint dots at their ends, have the finger's
// colour.
void expectBoneColours(const Scene& s, const cv::Mat& image, const TrackingOverlayOptions& o) {
  const double clear_px = o.joint_radius_px + 2.5;
  int checked = 0;
  for (int f = 0; f < kHandNumFingers; ++f) {
    // The three bones between the first joint and the tip (the wrist's bones meet there).
    for (int j = 1; j <= 3; ++j) {
      const Eigen::Vector3d& a = s.kinematics.keypoints[1 + 4 * f + j - 1];
      const Eigen::Vector3d& b = s.kinematics.keypoints[1 + 4 * f + j];
      const Eigen::Vector2d pa = s.camera.project(a), pb = s.camera.project(b);
      const double length_px = (pb - pa).norm() * o.scale;
      if (length_px < 2 * clear_px + 2) continue;  // too short to see between its dots
      ++checked;
      int good = 0;
      for (int i = 0; i < 9; ++i) {
        const double t = (clear_px + (length_px - 2 * clear_px) * i / 8.0) / length_px;
        const cv::Point p = pictureOf(s.camera, a + t * (b - a), o.scale);
        ASSERT_TRUE(p.x >= 0 && p.y >= 0 && p.x < image.cols && p.y < image.rows);
        good += colourDistance(image.at<cv::Vec3b>(p), o.finger_bgr[f]) <= 40;
      }
      EXPECT_GE(good, 8) << handFingerName(HandFinger(f)) << " bone " << j;
    }
  }
  EXPECT_GE(checked, 10);
}

TEST(TrackingOverlay, BonesHaveTheirFingersColour) {
  const Scene s;
  const TrackingOverlayOptions options;
  cv::Mat colour, depth;
  ASSERT_TRUE(
      drawTrackingOverlay(s.frame.view(), s.camera, s.input(), options, &colour, &depth).ok());
  ASSERT_EQ(colour.size(), cv::Size(320, 240));
  ASSERT_EQ(depth.size(), cv::Size(320, 240));
  ASSERT_EQ(colour.type(), CV_8UC3);
  ASSERT_EQ(depth.type(), CV_8UC3);
  expectBoneColours(s, colour, options);
  expectBoneColours(s, depth, options);
  // Joints are dots of the joint colour.
  for (int k : {6, 10, 14}) {
    const cv::Point p = pictureOf(s.camera, s.kinematics.keypoints[k]);
    EXPECT_LE(colourDistance(colour.at<cv::Vec3b>(p), options.joint_bgr), 10) << k;
  }
  // Far from every drawing, the colour picture is the frame's colour.
  const cv::Vec3b corner = colour.at<cv::Vec3b>(230, 310);
  const std::uint8_t* src = s.frame.colorData() + (230 * 320 + 310) * 3;
  EXPECT_EQ(corner, cv::Vec3b(src[0], src[1], src[2]));
}

TEST(TrackingOverlay, ScaleEnlargesThePicture) {
  const Scene s;
  TrackingOverlayOptions options;
  options.scale = 2;
  options.bone_thickness_px = 3;
  cv::Mat colour;
  ASSERT_TRUE(
      drawTrackingOverlay(s.frame.view(), s.camera, s.input(), options, &colour, nullptr).ok());
  ASSERT_EQ(colour.size(), cv::Size(640, 480));
  expectBoneColours(s, colour, options);
}

TEST(TrackingOverlay, BoxWireframePassesThroughItsCorners) {
  const Scene s;
  TrackingOverlayOptions options;
  options.wireframe_bgr = cv::Scalar(0, 255, 0);  // green: neither the wall nor the box
  cv::Mat colour;
  ASSERT_TRUE(
      drawTrackingOverlay(s.frame.view(), s.camera, s.input(), options, &colour, nullptr).ok());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1 ? 20 : -20), (i & 2 ? 30 : -30), (i & 4 ? 45 : -45));
    const cv::Point p = pictureOf(s.camera, s.cam_from_box * local);
    EXPECT_GE(greenness(colour, p, 1), 80) << "corner " << i;
    // And the middle of each edge from it.
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (i & bit) continue;
      Eigen::Vector3d other = local;
      other[bit == 1 ? 0 : bit == 2 ? 1 : 2] *= -1;
      const cv::Point m = pictureOf(s.camera, s.cam_from_box * (0.5 * (local + other)));
      EXPECT_GE(greenness(colour, m, 1), 80) << i << "/" << bit;
    }
  }
  // The box's projected centre is on no edge.
  const cv::Point c = pictureOf(s.camera, s.cam_from_box.translation);
  EXPECT_LT(greenness(colour, c, 1), 20);
}

TEST(TrackingOverlay, CylinderAndSphereWireframes) {
  const Scene s;
  TrackingOverlayOptions options;
  options.wireframe_bgr = cv::Scalar(0, 255, 0);
  TrackingOverlayInput in;
  in.object_shape.shape = ObjectShape::kCylinder;
  in.object_shape.size_mm = Eigen::Vector3d(50, 100, 0);
  in.cam_from_object =
      RigidPose::fromAxisAngle(Eigen::Vector3d(1.2, 0, 0), Eigen::Vector3d(0, 0, 500));
  cv::Mat colour;
  ASSERT_TRUE(drawTrackingOverlay(s.frame.view(), s.camera, in, options, &colour, nullptr).ok());
  for (double z : {-50.0, 50.0}) {
    for (int k = 0; k < 12; ++k) {
      const double t = 2 * M_PI * k / 12;
      const Eigen::Vector3d rim(25 * std::cos(t), 25 * std::sin(t), z);
      EXPECT_GE(greenness(colour, pictureOf(s.camera, in.cam_from_object * rim), 1), 80)
          << z << " " << k;
    }
  }
  // A side line at angle 0, halfway.
  EXPECT_GE(
      greenness(colour, pictureOf(s.camera, in.cam_from_object * Eigen::Vector3d(25, 0, 0)), 1),
      80);

  // A sphere of radius 40 on the optical axis at 500 mm: its outline is the ellipse of
  // semi-axes f·r/√(d² − r²) about the principal point.
  in.object_shape.shape = ObjectShape::kSphere;
  in.object_shape.size_mm = Eigen::Vector3d(80, 0, 0);
  in.cam_from_object =
      RigidPose::fromAxisAngle(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 500));
  ASSERT_TRUE(drawTrackingOverlay(s.frame.view(), s.camera, in, options, &colour, nullptr).ok());
  const double k = 40.0 / std::sqrt(500.0 * 500 - 40 * 40);
  for (int i = 0; i < 16; ++i) {
    const double t = 2 * M_PI * i / 16;
    const cv::Point p(static_cast<int>(std::lround(s.camera.cx + s.camera.fx * k * std::cos(t))),
                      static_cast<int>(std::lround(s.camera.cy + s.camera.fy * k * std::sin(t))));
    EXPECT_GE(greenness(colour, p, 1), 80) << i;
  }
  EXPECT_LT(greenness(colour, cv::Point(160, 120), 3), 20);
}

TEST(TrackingOverlay, ReferenceGaussiansAndText) {
  const Scene s;
  TrackingOverlayOptions options;
  options.reference_bgr = cv::Scalar(0, 255, 0);
  TrackingOverlayInput in;
  std::array<Eigen::Vector3d, kHandNumKeypoints> reference = s.kinematics.keypoints;
  for (Eigen::Vector3d& p : reference) p.x() += 60;  // beside the estimate
  in.reference_keypoints = reference;
  in.hand_gaussians.assign(s.kinematics.gaussians.begin(), s.kinematics.gaussians.end());
  for (int g = 0; g < kHandNumGaussians; ++g)
    in.hand_gaussian_parts.push_back(s.model.gaussian(g).part);
  in.text = "frame 12  tracked  18.3 ms";
  cv::Mat colour;
  ASSERT_TRUE(drawTrackingOverlay(s.frame.view(), s.camera, in, options, &colour, nullptr).ok());
  // The reference's middle-finger bones.
  for (int j = 10; j <= 11; ++j) {
    const Eigen::Vector3d mid = 0.5 * (reference[j] + reference[j + 1]);
    EXPECT_GE(greenness(colour, pictureOf(s.camera, mid), 1), 80);
  }
  // The text band: black with white text in the top-left corner.
  int white = 0, black = 0;
  for (int y = 0; y < 14; ++y)
    for (int x = 0; x < 120; ++x) {
      const cv::Vec3b p = colour.at<cv::Vec3b>(y, x);
      white += p[0] > 200 && p[1] > 200 && p[2] > 200;
      black += p == cv::Vec3b(0, 0, 0);
    }
  EXPECT_GT(white, 30);
  EXPECT_GT(black, 500);
  // A fingertip Gaussian's circle, in its finger's colour, σ·f/z from its centre.
  const int g = s.model.fingertipGaussian(HandFinger::kLittle);
  const IsotropicGaussian& tip = s.kinematics.gaussians[g];
  const double r = tip.sigma * 0.5 * (s.camera.fx + s.camera.fy) / tip.mean.z();
  const Eigen::Vector2d c = s.camera.project(tip.mean);
  const cv::Point above(static_cast<int>(std::lround(c.x())),
                        static_cast<int>(std::lround(c.y() - r)));
  EXPECT_LE(nearestColour(colour, above, options.finger_bgr[4], 1), 80);
}

TEST(TrackingOverlay, WithoutColourTheColourPictureIsGreyDepth) {
  const Scene s;
  RgbdFrameView view = s.frame.view();
  view.color = ColorImageView();
  TrackingOverlayInput in;  // nothing to draw
  cv::Mat colour, depth;
  ASSERT_TRUE(
      drawTrackingOverlay(view, s.camera, in, TrackingOverlayOptions(), &colour, &depth).ok());
  // The wall at 900 mm: grey; the hand nearer: brighter grey.
  const cv::Vec3b wall = colour.at<cv::Vec3b>(230, 310);
  EXPECT_EQ(wall[0], wall[1]);
  EXPECT_EQ(wall[1], wall[2]);
  const cv::Point palm = pictureOf(s.camera, s.kinematics.keypoints[9] + Eigen::Vector3d(0, 25, 0));
  EXPECT_GT(colour.at<cv::Vec3b>(palm)[0], wall[0] + 40);
  // The colourised depth: near is red, far is blue; no reading is black.
  const cv::Vec3b near = depth.at<cv::Vec3b>(palm);
  const cv::Vec3b far = depth.at<cv::Vec3b>(230, 310);
  EXPECT_GT(near[2], near[0]);
  EXPECT_GT(far[0], far[2]);
  RgbdFrame holes = s.frame;
  holes.depthData()[0] = 0;
  ASSERT_TRUE(
      drawTrackingOverlay(holes.view(), s.camera, in, TrackingOverlayOptions(), nullptr, &depth)
          .ok());
  EXPECT_EQ(depth.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
}

TEST(TrackingOverlay, PointsBehindTheCameraAreSkipped) {
  const Scene s;
  TrackingOverlayInput in = s.input();
  // The whole hand behind the camera; and a hand crossing the camera plane; and far away.
  for (double z : {-450.0, 0.0, 60.0, 1e12}) {
    HandPose pose = s.pose;
    pose.translation.z() = z;
    pose.rotation = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    HandKinematics k;
    ASSERT_TRUE(s.model.evaluate(pose, &k, false).ok());
    in.hand_keypoints = k.keypoints;
    in.hand_gaussians.assign(k.gaussians.begin(), k.gaussians.end());
    in.cam_from_object.translation = Eigen::Vector3d(0, 0, z);
    cv::Mat colour, depth;
    EXPECT_TRUE(
        drawTrackingOverlay(s.frame.view(), s.camera, in, TrackingOverlayOptions(), &colour, &depth)
            .ok())
        << z;
  }
  // Wholly behind: nothing drawn over the frame's colour.
  HandPose behind = s.pose;
  behind.translation.z() = -450;
  HandKinematics k;
  ASSERT_TRUE(s.model.evaluate(behind, &k, false).ok());
  in = TrackingOverlayInput();
  in.hand_keypoints = k.keypoints;
  cv::Mat colour;
  ASSERT_TRUE(
      drawTrackingOverlay(s.frame.view(), s.camera, in, TrackingOverlayOptions(), &colour, nullptr)
          .ok());
  const cv::Mat original(240, 320, CV_8UC3, const_cast<std::uint8_t*>(s.frame.colorData()));
  EXPECT_EQ(cv::norm(colour, original, cv::NORM_INF), 0);
}

// An error, naming `needle`, with the outputs left as they were.
void expectError(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                 const TrackingOverlayInput& in, const TrackingOverlayOptions& options,
                 const std::string& needle) {
  cv::Mat colour, depth;
  const Status status = drawTrackingOverlay(frame, camera, in, options, &colour, &depth);
  ASSERT_FALSE(status.ok()) << needle;
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find(needle), std::string::npos) << status.message();
  EXPECT_TRUE(colour.empty());
  EXPECT_TRUE(depth.empty());
}

TEST(TrackingOverlay, BadInputIsAnError) {
  const Scene s;
  const TrackingOverlayOptions ok_options;
  const TrackingOverlayInput good = s.input();
  // A frame of another size than the camera.
  CameraIntrinsics half = s.camera.scaled(0.5);
  expectError(s.frame.view(), half, good, ok_options, "160x120");
  RgbdFrameView no_depth = s.frame.view();
  no_depth.depth.data = nullptr;
  expectError(no_depth, s.camera, good, ok_options, "depth");
  CameraIntrinsics bad_camera = s.camera;
  bad_camera.fy = 0;
  expectError(s.frame.view(), bad_camera, good, ok_options, "camera.fy");

  TrackingOverlayInput in = good;
  (*in.hand_keypoints)[7].y() = NAN;
  expectError(s.frame.view(), s.camera, in, ok_options, "hand_keypoints[7] is not finite");
  in = good;
  in.reference_keypoints = s.kinematics.keypoints;
  (*in.reference_keypoints)[20].z() = INFINITY;
  expectError(s.frame.view(), s.camera, in, ok_options, "reference_keypoints[20]");
  in = good;
  in.hand_gaussians.assign(s.kinematics.gaussians.begin(), s.kinematics.gaussians.end());
  in.hand_gaussians[3].sigma = 0;
  expectError(s.frame.view(), s.camera, in, ok_options, "hand_gaussians[3].sigma");
  in.hand_gaussians[3].sigma = 5;
  in.hand_gaussian_parts.assign(4, PartLabel::kPalm);
  expectError(s.frame.view(), s.camera, in, ok_options, "hand_gaussian_parts");
  in = good;
  in.object_gaussians.push_back(IsotropicGaussian{Eigen::Vector3d(0, NAN, 1), 5, 1});
  expectError(s.frame.view(), s.camera, in, ok_options, "object_gaussians[0].mean");
  in = good;
  in.object_shape.size_mm.y() = -1;
  expectError(s.frame.view(), s.camera, in, ok_options, "object_shape");
  in = good;
  in.cam_from_object.translation.x() = NAN;
  expectError(s.frame.view(), s.camera, in, ok_options, "cam_from_object");

  TrackingOverlayOptions o;
  o.scale = 0;
  expectError(s.frame.view(), s.camera, good, o, "overlay.scale = 0");
  o = TrackingOverlayOptions();
  o.bone_thickness_px = 0;
  expectError(s.frame.view(), s.camera, good, o, "overlay.bone_thickness_px");
  o = TrackingOverlayOptions();
  o.joint_radius_px = -1;
  expectError(s.frame.view(), s.camera, good, o, "overlay.joint_radius_px");
  o = TrackingOverlayOptions();
  o.depth_far_mm = 100;
  expectError(s.frame.view(), s.camera, good, o, "overlay.depth_far_mm = 100");
  o = TrackingOverlayOptions();
  o.depth_near_mm = NAN;
  expectError(s.frame.view(), s.camera, good, o, "overlay.depth_near_mm");

  EXPECT_FALSE(
      drawTrackingOverlay(s.frame.view(), s.camera, good, ok_options, nullptr, nullptr).ok());
}

}  // namespace
