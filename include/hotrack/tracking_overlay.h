// hotrack/tracking_overlay.h — pictures of the tracker's result for looking at: the tracked hand
// skeleton, the hand and object Gaussians and the object's wireframe drawn over the frame's
// colour image and over its colourised depth, with an optional second (ground-truth) skeleton
// and a line of text.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/hand_model.h"
#include "hotrack/pose.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// What to draw; everything in the camera frame, mm. Absent parts are not drawn.
struct HOTRACK_EXPORT TrackingOverlayInput {
  /// The estimated hand's 21 keypoints (HandKinematics::keypoints, HandKeypoint order).
  std::optional<std::array<Eigen::Vector3d, kHandNumKeypoints>> hand_keypoints;
  /// The hand's Gaussians (HandKinematics::gaussians), drawn as circles of their projected σ;
  /// empty: not drawn.
  std::vector<IsotropicGaussian> hand_gaussians;
  /// The part of each hand Gaussian, for its colour; empty (all drawn in the palm's colour) or
  /// one per hand Gaussian.
  std::vector<PartLabel> hand_gaussian_parts;
  /// The object's Gaussians placed in the camera (ObjectModel::gaussiansInCamera); empty: not
  /// drawn.
  std::vector<IsotropicGaussian> object_gaussians;
  /// The object's shape and pose, drawn as a wireframe: a box's 12 edges, a cylinder's two end
  /// circles and 4 side lines, a sphere's outline. Shape none: no wireframe.
  ObjectShapeSpec object_shape;
  RigidPose cam_from_object;
  /// A second skeleton (e.g. the ground truth), drawn thinner in reference_bgr.
  std::optional<std::array<Eigen::Vector3d, kHandNumKeypoints>> reference_keypoints;
  /// One line of text at the top left (frame number, status, milliseconds); empty: none.
  std::string text;
};

/// How to draw. Colours are BGR.
struct HOTRACK_EXPORT TrackingOverlayOptions {
  /// The pictures are this many times the frame's size (small frames are hard to look at);
  /// 1 to 8, default 1.
  int scale = 1;
  /// The estimated skeleton's bones, px (of the scaled picture); 1 to 20, default 2. Each bone
  /// gets a black outline 1 px wider on each side, so it shows on any background.
  int bone_thickness_px = 2;
  /// The reference skeleton's bones, px; 1 to 20, default 1.
  int reference_thickness_px = 1;
  /// Radius of the joint dots, px (with a 1 px black rim); 0 (none) to 20, default 2.
  int joint_radius_px = 2;
  /// The depth picture's colour map covers [depth_near_mm, depth_far_mm] (near red, far blue,
  /// clamped beyond); pixels without a reading are black. mm, near > 0, far > near; defaults
  /// 150 and 1000 (the depth range cut's defaults).
  double depth_near_mm = 150.0;
  double depth_far_mm = 1000.0;
  /// The colour of each finger's bones, thumb to little; defaults those of drawInputOverlay's
  /// part labels (thumb magenta, index cyan, middle yellow, ring azure, little rose).
  std::array<cv::Scalar, kHandNumFingers> finger_bgr{
      {{255, 0, 255}, {255, 255, 0}, {0, 255, 255}, {255, 128, 0}, {128, 0, 255}}};
  cv::Scalar joint_bgr{255, 255, 255};      ///< the joint dots: white
  cv::Scalar reference_bgr{255, 255, 255};  ///< the reference skeleton: white
  cv::Scalar palm_bgr{0, 255, 0};           ///< hand Gaussians without a finger: green
  cv::Scalar object_bgr{0, 0, 255};         ///< object Gaussians: red
  /// The object's wireframe: orange, with a black rim 1 px wide on each side.
  cv::Scalar wireframe_bgr{0, 165, 255};
  cv::Scalar text_bgr{255, 255, 255};  ///< the text, on a black band

  /// ok, or an error naming the field, e.g. "overlay.scale = 0: must be 1 to 8".
  Status validate() const;
};

/// Draws `in` over the frame into up to two BGR pictures of the frame's size × scale (created
/// or reused; either pointer may be null when that picture is not wanted, not both):
///   colour_out  the frame's colour image, or its depth as grey (near bright) without colour;
///   depth_out   the depth colourised over [depth_near_mm, depth_far_mm], black where 0.
/// Drawn in order: object Gaussians, object wireframe, hand Gaussians, the skeleton (bones
/// wrist → each finger's first joint → … → tip, one colour per finger; joints as dots), the
/// reference skeleton, the text. Points less than 1 mm in front of the camera are not drawn
/// and lines are clipped at that plane and at the picture's edges.
/// Errors (outputs untouched): invalid options or camera, a frame that is invalid or not of
/// the camera's size, a non-finite keypoint, Gaussian or pose ("hand_keypoints[7] is not
/// finite"), a non-positive σ, hand_gaussian_parts of another count than hand_gaussians, an
/// invalid object shape, both outputs null.
HOTRACK_EXPORT Status drawTrackingOverlay(const RgbdFrameView& frame,
                                          const CameraIntrinsics& camera,
                                          const TrackingOverlayInput& in,
                                          const TrackingOverlayOptions& options,
                                          cv::Mat* colour_out, cv::Mat* depth_out);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
