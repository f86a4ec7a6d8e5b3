// hotrack/hand_region.h — finding the hand before anything else reads the frame (architecture.md
// step 1b). Real scenes hold more than the hand: a torso and face behind it, a table and jars
// beside it, a wall in range, an arm entering from the image's edge in an egocentric view. The
// depth cut keeps all of it; this stage keeps the hand, a stretch of its forearm and the object
// it holds, and drops the rest, so that the region of interest follows the hand instead of
// spanning every pixel in range.
//
// How (src/segmentation/hand_region.cc):
// 1. The foreground (the depth cut's hand and object pixels) is split into depth-connected
//    components: 4-neighbours whose depths differ by at most `depth_jump_mm`.
// 2. With a hint (the previous frame's hand centre while tracking), the component that comes
//    nearest the hint is the hand's, and so are the others it reaches that are not
//    torso-sized (a held object or a finger can cut the hand in pieces); the centre follows
//    their hand pixels by a few mean-shift steps.
// 3. Without one, each of the nearest few components is a candidate: its near slice (the
//    pixels within a hand's depth of its nearest point) is walked from where the arm leaves it
//    (the image's border, or the slice's back edge where the component goes on deeper) and the
//    hand is the last hand length of that walk, the extremity. Candidates are scored by how
//    hand-sized that extremity is and how near the camera.
// 4. The region kept: the chosen component's pixels within a ball of `keep_radius_mm` around
//    the hand's centre and inside a depth window around it (and, of other components, those
//    in front of the centre, or behind it when smaller than half a hand: a finger bent toward
//    the camera, the far fingers seen through a pinch, while a torso or a wall lies behind and
//    is larger); object pixels within the ball too.
// 5. The object, found by colour, is kept where it touches the ball (held) and also where it
//    stands apart (before the grasp, after release): the object-coloured component nearest
//    the object's hint while it is tracked, else one the hand holds, else the largest;
//    object-coloured specks and look-alikes elsewhere are dropped.
// All lengths are of the default hand (scale 1) and are multiplied by HandRegionHint::scale.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"

namespace hotrack {
namespace internal {
struct SegmentationAccess;  // private: the unchecked entry points (src/segmentation/unchecked.h)
}  // namespace internal

inline namespace HOTRACK_ABI_NAMESPACE {

struct HOTRACK_EXPORT HandRegionOptions {
  /// Find the hand and drop the rest of the foreground; default true: on real frames with a
  /// torso behind the hand it is what makes them trackable (docs/defaults.md).
  /// false (`hotrack track --no-hand-region`): every pixel the depth cut kept goes on.
  bool enabled = true;
  /// Neighbouring pixels whose depths differ by more are not connected; mm, 1 to 500, default
  /// 30. A finger's edge against the torso 150 mm behind it is a jump; a slanted palm at 1 m
  /// (2 mm per pixel at fx 475) is not.
  double depth_jump_mm = 30.0;
  /// A component smaller than this (sum of its pixels' areas on the surface) is not a candidate;
  /// mm², 0 to 1e6, default 1500 (two fingers; a whole open hand is 10000–15000).
  double min_area_mm2 = 1500.0;
  /// The expected visible area of hand and wrist, the candidates' score peaks there; mm², 100
  /// to 1e6, default 12000.
  double hand_area_mm2 = 12000.0;
  /// The depth of a component's near slice (where the hand is looked for without a hint); mm,
  /// 20 to 2000, default 220 (a hand pointing at the camera with its wrist).
  double slice_depth_mm = 220.0;
  /// The hand's length along the arm's walk, fingertip to wrist; mm, 20 to 1000, default 190.
  double hand_length_mm = 190.0;
  /// Radius of the ball around the hand's centre that is kept (hand, object, a stretch of
  /// forearm for layer one's forearm frame); mm, 20 to 2000, default 170.
  double keep_radius_mm = 170.0;
  /// The depth window around the hand's centre: kept pixels lie at most this much nearer; mm,
  /// 0 to 2000, default 200 ...
  double window_front_mm = 200.0;
  /// ... and at most this much farther (a torso 150 mm behind the hand is cut); mm, 0 to 2000,
  /// default 130.
  double window_back_mm = 130.0;
  /// With a hint, a component is the hand's only when some pixel lies within this distance of
  /// the hinted centre; else the search runs as without a hint; mm, 1 to 2000, default 150.
  double hint_reach_mm = 150.0;
  /// Without a hint, this many components (nearest first) are tried as candidates; 1 to 16,
  /// default 4.
  int max_candidates = 4;
  /// An object-coloured component apart from the hand smaller than this is a speck, not the
  /// object; mm², 0 to 1e6, default 400 (a 20 mm face; a 50 mm cube shows 2500–4000).
  double min_object_area_mm2 = 400.0;
  /// The tracker scores frame-alone candidates also by its part classifier's hand probability
  /// when the classifier offers one (the forests' layer one: HandLikelihood; oracle labels
  /// offer none). Default false: the shipped layer one does not reject clutter well enough for
  /// it to help (docs/defaults.md); it is for a layer one trained to.
  bool score_by_classifier = false;
  /// Added to a frame-alone candidate's score when object-coloured pixels of at least
  /// min_object_area_mm2 lie within a hand length of its extremity (the hand holds or touches
  /// the object: the tracker follows a hand manipulating one); the tracker then also keeps the
  /// candidate whatever layer one says of it. 0 to 10, default 1 (a score point is what a
  /// candidate e times too large or too small loses by its area). Without it a box on a table
  /// can take the hand's place (docs/defaults.md).
  double held_object_bonus = 1.0;
  /// Added to a frame-alone candidate's score when an arm leads to it: its walk starts at the
  /// image's border or where the component goes on deeper, runs longer than hand_length_mm,
  /// and what it walks before the extremity is as wide as a forearm (20–150 mm: area over
  /// length), not a strip along an edge or a torso. A ball or a box on the table has no arm.
  /// 0 to 10, default 0: with 1 a ball no longer takes the place of a hand that enters from
  /// the image's edge, but a tray rooted in the table behind it takes another's, and over
  /// many starts it is a wash (docs/defaults.md).
  double arm_bonus = 0.0;

  /// ok, or an error naming the field ("hand_region.depth_jump_mm = 0: must be 1 to 500").
  Status validate() const;
};

/// What the tracker knows of the hand before the frame is read.
struct HOTRACK_EXPORT HandRegionHint {
  /// The hand's size relative to the default model: every length and area of the options is
  /// scaled by it (areas by its square); (0.3, 3], default 1.
  double scale = 1.0;
  /// The hand's centre in the previous frame (mm, camera frame), when tracking; false: search
  /// the frame alone.
  bool has_centre = false;
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
  /// The object's centre in the previous frame (mm, camera frame), when it is tracked; its
  /// colour component is the one within hint_reach_mm of it. false: one the hand holds, else
  /// the largest.
  bool has_object_centre = false;
  Eigen::Vector3d object_centre_mm = Eigen::Vector3d::Zero();
  /// Without a centre: candidates whose extremity's centre lies within half a hand length of
  /// one of these (mm, camera frame) are passed over. The tracker adds the last choice when it
  /// held no hand pixels (a box on the table) and searches again. At most 8, each finite.
  std::vector<Eigen::Vector3d> excluded_centres_mm;
  /// With a centre: also score the frame-alone candidates (step 3), without letting them
  /// choose, and report the best of them and the score of the one at the hinted hand
  /// (HandRegion::alone_*): the tracker's check that it is not following the wrong thing.
  /// Costs the candidates' walks, about 0.2 ms at 320×240. Default false.
  bool score_alone = false;
};

/// The found hand.
struct HOTRACK_EXPORT HandRegion {
  bool found = false;
  /// The hand's centre (mm, camera frame): the centroid of its extremity, or the hint followed.
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
  /// The kept depth window, mm.
  double near_mm = 0, far_mm = 0;
  /// The bounding box of the kept pixels (without margin).
  PixelRect box;
  int hand_pixels = 0;     ///< kept hand (and arm) pixels
  int object_pixels = 0;   ///< kept object pixels
  int dropped_pixels = 0;  ///< foreground pixels dropped (torso, table, clutter, walls)
  int components = 0;      ///< depth-connected components of the foreground
  int candidates = 0;      ///< of them, candidates scored
  bool from_hint = false;  ///< the hint's component was taken
  double score = 0;        ///< the chosen candidate's score (higher is better; 0 with a hint)
  /// Object-coloured area within a hand length of the chosen frame-alone candidate's extremity,
  /// mm²: the hand holds or touches the object (held_object_bonus). 0 with a hint and under
  /// min_object_area_mm2.
  double held_object_mm2 = 0;
  /// With HandRegionHint::score_alone and a centre: the frame-alone candidates were scored.
  bool alone_scored = false;
  /// The best frame-alone candidate's score and extremity centre (mm, camera frame); the
  /// lowest double and zero when there was none.
  double alone_best_score = 0;
  Eigen::Vector3d alone_best_centre_mm = Eigen::Vector3d::Zero();
  /// The best score among the frame-alone candidates whose extremity centre lies within a hand
  /// length of the hinted centre (the hand being followed, seen as a candidate); the lowest
  /// double when none does (what is followed is no candidate: a thing under min_area_mm2, or
  /// not among the nearest max_candidates).
  double alone_hint_score = 0;
};

/// How hand-like pixels look to a per-pixel classifier, for scoring hand candidates by more
/// than size and nearness (issue 18 §1). ForestClassifier implements it with its first layer.
class HOTRACK_EXPORT HandLikelihood {
 public:
  virtual ~HandLikelihood() = default;
  /// Writes P(hand) in [0, 1] of pixels (xs[i], ys[i]), i < count, of `depth_mm` (camera.width
  /// × camera.height, mm, 0 = no reading) to out[i]. Errors name what is wrong.
  virtual Status handProbability(const float* depth_mm, const CameraIntrinsics& camera,
                                 const int* xs, const int* ys, int count, float* out) = 0;
};

/// The hand-finding stage with its buffers (reuse one per stream; it allocates only when the
/// frame grows).
class HOTRACK_EXPORT HandRegionFinder {
 public:
  /// Scores the frame-alone candidates also by `likelihood`'s mean P(hand) over (a sample of)
  /// each candidate's extremity; nullptr (default): size and nearness only. Not owned; it must
  /// outlive the finder's use of it. A likelihood error leaves that candidate unscored by it.
  void setLikelihood(HandLikelihood* likelihood) { likelihood_ = likelihood; }

  /// Finds the hand among the pixels > 0 of hand_depth_mm and object_depth_mm (mm, width ×
  /// height of the camera, 0 = not foreground) inside `roi`, and zeroes the pixels of both that
  /// are not kept (object_mask, when not null, is zeroed with object_depth_mm). When no hand is
  /// found everything is zeroed and region->found is false. Errors (nothing changed): invalid
  /// options, camera or hint, null images, a roi outside the camera's image.
  Status find(const CameraIntrinsics& camera, const PixelRect& roi,
              const HandRegionOptions& options, const HandRegionHint& hint, float* hand_depth_mm,
              float* object_depth_mm, std::uint8_t* object_mask, HandRegion* region);

 private:
  friend struct internal::SegmentationAccess;
  // find() without validating the options and the camera, for a caller that has
  // (segmentation/unchecked.h); find() validates, then calls it. `region` is not null.
  Status findUnchecked(const CameraIntrinsics& camera, const PixelRect& roi,
                       const HandRegionOptions& options, const HandRegionHint& hint,
                       float* hand_depth_mm, float* object_depth_mm, std::uint8_t* object_mask,
                       HandRegion* region);

  HandLikelihood* likelihood_ = nullptr;
  std::vector<int> sample_xs_, sample_ys_;  // a candidate's sampled pixels (image coordinates)
  std::vector<float> sample_p_;
  std::vector<float> roi_depth_;        // roi-relative foreground depth, mm, 0 none
  std::vector<std::uint8_t> roi_hand_;  // roi-relative: 1 where a hand (not object) pixel
  std::vector<std::int32_t> labels_;    // component per pixel (roi-relative), -1 none
  std::vector<std::int32_t> queue_;
  std::vector<float> walk_mm_;  // geodesic distance from the arm's roots, mm
  struct Component {
    int pixels = 0;
    double area_mm2 = 0;    // of its hand (not object) pixels
    float near_mm = 0;      // nearest depth
    double hint_dist2 = 0;  // squared distance of the nearest pixel to the hint, mm²
    bool is_hand = false;   // chosen as (a piece of) the hand
  };
  std::vector<Component> components_;
  std::vector<int> order_;
  std::vector<std::int32_t> object_labels_;  // object-coloured component per pixel, -1 none
  struct ObjectComponent {
    double area_mm2 = 0;
    double hint_dist2 = 0;    // squared distance of its nearest pixel to the object hint, mm²
    double centre_dist2 = 0;  // squared distance of its nearest pixel to the hand's centre, mm²
    bool held = false;        // it reaches into the ball around the hand
  };
  std::vector<ObjectComponent> object_components_;
  std::vector<std::uint8_t> object_kept_;  // per object component
};

/// Per-pixel classes of what the input stage made of a frame, for looking at and for tests.
enum class InputRegionClass : std::uint8_t {
  kNone = 0,    ///< no reading, or outside the depth cut
  kRest = 1,    ///< in the depth cut, dropped (supporting plane, torso, clutter, walls)
  kHand = 2,    ///< kept as the hand (layer one's hand, or every kept pixel without a classifier)
  kArm = 3,     ///< kept, but layer one calls it arm or background
  kObject = 4,  ///< the object's pixels
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
