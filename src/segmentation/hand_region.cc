// Finding the hand (hotrack/hand_region.h): depth-connected components, the hint's component or
// the candidates' extremities, then the kept ball and depth window.
#include "hotrack/hand_region.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/option_check.h"
#include "segmentation/unchecked.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

// Extremity pixels per candidate given to the likelihood (its cost is per pixel).
constexpr int kLikelihoodSamples = 256;
// The likelihood's weight in the candidate score: mean P(hand) 0.5 scores 0, 0.05 scores
// −kLikelihoodWeight · 2.3, as much as a candidate 10 times too large or too small would
// lose by its area at weight 1.
constexpr double kLikelihoodWeight = 1.0;
// An arm leads to a candidate when the walked slice before its extremity is as wide as a
// forearm (its area over its length): not a strip along the image's border or a table's edge
// (5–10 mm), not a torso or a wall (200 mm and more). A forearm is 50–90 mm wide, less seen
// at a slant or cut by the slice; mm, of the default hand.
constexpr double kMinForearmWidthMm = 20.0;
constexpr double kMaxForearmWidthMm = 150.0;

Status checkRange(const char* field, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    return internal::fieldError(
        field, value, "must be " + internal::numberText(lo) + " to " + internal::numberText(hi));
  return Status();
}

}  // namespace

Status HandRegionOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.depth_jump_mm", depth_jump_mm, 1, 500));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.min_area_mm2", min_area_mm2, 0, 1e6));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.hand_area_mm2", hand_area_mm2, 100, 1e6));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.slice_depth_mm", slice_depth_mm, 20, 2000));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.hand_length_mm", hand_length_mm, 20, 1000));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.keep_radius_mm", keep_radius_mm, 20, 2000));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.window_front_mm", window_front_mm, 0, 2000));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.window_back_mm", window_back_mm, 0, 2000));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.hint_reach_mm", hint_reach_mm, 1, 2000));
  HOTRACK_RETURN_IF_ERROR(
      checkRange("hand_region.min_object_area_mm2", min_object_area_mm2, 0, 1e6));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.held_object_bonus", held_object_bonus, 0, 10));
  HOTRACK_RETURN_IF_ERROR(checkRange("hand_region.arm_bonus", arm_bonus, 0, 10));
  return internal::checkIntRange("hand_region.max_candidates", max_candidates, 1, 16);
}

Status HandRegionFinder::find(const CameraIntrinsics& camera, const PixelRect& roi,
                              const HandRegionOptions& options, const HandRegionHint& hint,
                              float* hand_depth_mm, float* object_depth_mm,
                              std::uint8_t* object_mask, HandRegion* region) {
  if (region == nullptr) return invalidArgument("hand region: the output is null");
  Status valid = options.validate();
  if (valid.ok()) valid = camera.validate();
  if (!valid.ok()) {
    *region = HandRegion();
    return valid;
  }
  return findUnchecked(camera, roi, options, hint, hand_depth_mm, object_depth_mm, object_mask,
                       region);
}

Status HandRegionFinder::findUnchecked(const CameraIntrinsics& camera, const PixelRect& roi,
                                       const HandRegionOptions& options, const HandRegionHint& hint,
                                       float* hand_depth_mm, float* object_depth_mm,
                                       std::uint8_t* object_mask, HandRegion* region) {
  *region = HandRegion();
  if (!(hint.scale > 0.3 && hint.scale <= 3.0))
    return internal::fieldError("hand_region.hint.scale", hint.scale, "must be in (0.3, 3]");
  if (hint.has_centre && !(hint.centre_mm.allFinite() && hint.centre_mm.z() > 0))
    return invalidArgument(
        "hand region: the hint's centre is not finite or not in front of the "
        "camera");
  if (hint.has_object_centre &&
      !(hint.object_centre_mm.allFinite() && hint.object_centre_mm.z() > 0))
    return invalidArgument(
        "hand region: the hint's object centre is not finite or not in front "
        "of the camera");
  if (hint.excluded_centres_mm.size() > 8)
    return invalidArgument("hand region: the hint excludes " +
                           std::to_string(hint.excluded_centres_mm.size()) + " centres, at most 8");
  for (const Eigen::Vector3d& c : hint.excluded_centres_mm)
    if (!c.allFinite()) return invalidArgument("hand region: an excluded centre is not finite");
  if (hand_depth_mm == nullptr || object_depth_mm == nullptr)
    return invalidArgument("hand region: a depth image is null");
  const int W = camera.width, H = camera.height;
  if (roi.empty()) return Status();
  if (roi.x < 0 || roi.y < 0 || roi.x + roi.width > W || roi.y + roi.height > H)
    return invalidArgument("hand region: the region of interest is outside the " +
                           std::to_string(W) + "x" + std::to_string(H) + " image");

  const double s = hint.scale;
  const double jump = options.depth_jump_mm;
  const double min_area = options.min_area_mm2 * s * s;
  const double slice_depth = options.slice_depth_mm * s;
  const double hand_length = options.hand_length_mm * s;
  const double hand_area = options.hand_area_mm2 * s * s;
  const double keep_r2 = std::pow(options.keep_radius_mm * s, 2);
  const double inv_fx = 1.0 / camera.fx, inv_fy = 1.0 / camera.fy;
  const int rx = roi.x, ry = roi.y, rw = roi.width, rh = roi.height;
  const std::size_t n = std::size_t(rw) * std::size_t(rh);
  // Sized for the whole image once, so that a region of interest that grows does not allocate.
  const std::size_t image = std::size_t(W) * std::size_t(H);
  if (labels_.size() < image) {
    labels_.resize(image), queue_.resize(image), walk_mm_.resize(image);
    object_labels_.resize(image);
    components_.reserve(1024), order_.reserve(1024);  // more only on noise-like frames
    object_components_.reserve(1024), object_kept_.reserve(1024);
  }
  std::fill_n(labels_.begin(), n, -1);
  components_.clear();

  // The roi's foreground depth (hand, else object) and hand flags, copied once row by row: the
  // passes below read them per pixel and neighbour, where an index division each would cost
  // more than the rest of the work.
  if (roi_depth_.size() < image) roi_depth_.resize(image), roi_hand_.resize(image);
  for (int y = 0; y < rh; ++y) {
    const float* h = hand_depth_mm + std::size_t(y + ry) * W + rx;
    const float* o = object_depth_mm + std::size_t(y + ry) * W + rx;
    float* d = roi_depth_.data() + std::size_t(y) * rw;
    std::uint8_t* is_hand = roi_hand_.data() + std::size_t(y) * rw;
    for (int x = 0; x < rw; ++x) {
      is_hand[x] = h[x] > 0;
      d[x] = h[x] > 0 ? h[x] : (o[x] > 0 ? o[x] : 0.0f);
    }
  }
  // The foreground depth of roi-relative pixel i (hand or object), 0 when none.
  auto depthAt = [&](std::size_t i) { return roi_depth_[i]; };
  auto isHand = [&](std::size_t i) { return roi_hand_[i] != 0; };
  // Roi-relative column and row of pixel i, with one 32-bit division.
  auto columnRow = [&](std::size_t i, int* x, int* y) {
    const std::uint32_t row = std::uint32_t(i) / std::uint32_t(rw);
    *y = int(row);
    *x = int(std::uint32_t(i) - row * std::uint32_t(rw));
  };
  auto point = [&](std::size_t i, double d) {
    int xi = 0, yi = 0;
    columnRow(i, &xi, &yi);
    const double x = double(xi + rx), y = double(yi + ry);
    return Eigen::Vector3d((x - camera.cx) * d * inv_fx, (y - camera.cy) * d * inv_fy, d);
  };

  // Labels `c` the foreground pixels 4-connected to `seed` under the jump rule that `member`
  // accepts and `labels` has not labelled yet, breadth first, calling visit(i, depth) on each.
  auto flood = [&](std::size_t seed, int c, std::vector<std::int32_t>& labels, auto&& member,
                   auto&& visit) {
    std::size_t head = 0, tail = 0;
    queue_[tail++] = static_cast<std::int32_t>(seed);
    labels[seed] = c;
    while (head < tail) {
      const std::size_t i = std::size_t(queue_[head++]);
      const float d = depthAt(i);
      visit(i, d);
      int x = 0, y = 0;
      columnRow(i, &x, &y);
      const std::size_t nb[4] = {i - 1, i + 1, i - rw, i + rw};
      const bool ok[4] = {x > 0, x + 1 < rw, y > 0, y + 1 < rh};
      for (int k = 0; k < 4; ++k) {
        if (!ok[k] || labels[nb[k]] >= 0 || !member(nb[k])) continue;
        const float dn = depthAt(nb[k]);
        if (!(dn > 0) || std::abs(dn - d) > jump) continue;
        labels[nb[k]] = c;
        queue_[tail++] = static_cast<std::int32_t>(nb[k]);
      }
    }
  };

  // 1. Depth-connected components (4-neighbours, the jump rule), with their sizes.
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (labels_[seed] >= 0 || !(depthAt(seed) > 0)) continue;
    Component comp;
    comp.near_mm = std::numeric_limits<float>::max();
    comp.hint_dist2 = std::numeric_limits<double>::max();
    flood(
        seed, static_cast<int>(components_.size()), labels_, [](std::size_t) { return true; },
        [&](std::size_t i, float d) {
          ++comp.pixels;
          if (isHand(i)) comp.area_mm2 += double(d) * d * inv_fx * inv_fy;
          comp.near_mm = std::min(comp.near_mm, d);
          if (hint.has_centre)
            comp.hint_dist2 =
                std::min(comp.hint_dist2, (point(i, d) - hint.centre_mm).squaredNorm());
        });
    components_.push_back(comp);
  }
  region->components = static_cast<int>(components_.size());

  // 2. The hint's component, its centre followed into the data by mean shift.
  int chosen = -1;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  // Over the hand's components and their hand pixels: a held object does not pull the centre.
  auto meanShift = [&](Eigen::Vector3d start, double radius) {
    const double r2 = radius * radius;
    for (int it = 0; it < 3; ++it) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double count = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (labels_[i] < 0 || !components_[std::size_t(labels_[i])].is_hand || !isHand(i)) continue;
        const Eigen::Vector3d p = point(i, depthAt(i));
        if ((p - start).squaredNorm() > r2) continue;
        sum += p;
        count += 1;
      }
      if (count < 1) break;
      start = sum / count;
    }
    return start;
  };
  if (hint.has_centre) {
    const double reach2 = std::pow(options.hint_reach_mm * s, 2);
    double best = reach2;
    for (int c = 0; c < int(components_.size()); ++c) {
      if (components_[c].area_mm2 < min_area || components_[c].hint_dist2 > best) continue;
      best = components_[c].hint_dist2;
      chosen = c;
    }
    if (chosen >= 0) {
      // The object or a finger can cut the hand into pieces: those the hint reaches are the
      // hand's too, unless torso-sized.
      components_[std::size_t(chosen)].is_hand = true;
      for (Component& c : components_) {
        if (c.area_mm2 >= min_area && c.hint_dist2 <= reach2 && c.area_mm2 <= 4 * hand_area)
          c.is_hand = true;
      }
      centre = meanShift(hint.centre_mm, 0.5 * hand_length);
      region->from_hint = true;
    }
  }

  // 3. Without a hint: the nearest few components' extremities, scored. With a hint and
  // score_alone: scored too, for the tracker's check, but the hint's choice stands (choose
  // false). The hint's components keep is_hand; the walks read only labels and depths.
  auto searchAlone = [&](bool choose) {
    order_.clear();
    for (int c = 0; c < int(components_.size()); ++c)
      if (components_[c].area_mm2 >= min_area) order_.push_back(c);
    std::sort(order_.begin(), order_.end(),
              [&](int a, int b) { return components_[a].near_mm < components_[b].near_mm; });
    if (int(order_.size()) > options.max_candidates) order_.resize(options.max_candidates);
    std::fill_n(walk_mm_.begin(), n, -1.0f);
    double best_score = -std::numeric_limits<double>::max(), best_object_area = 0;
    double hint_score = -std::numeric_limits<double>::max();
    int best_c = -1;
    Eigen::Vector3d best_centre = Eigen::Vector3d::Zero();
    const double global_near = order_.empty() ? 0.0 : components_[order_[0]].near_mm;
    for (int c : order_) {
      const float slice_far = components_[c].near_mm + float(slice_depth);
      // Roots: slice pixels on the image's border, or next to the component going on deeper.
      std::size_t head = 0, tail = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (labels_[i] != c) continue;
        const float d = depthAt(i);
        if (d > slice_far) continue;
        int x = 0, y = 0;
        columnRow(i, &x, &y);
        const int gx = x + rx, gy = y + ry;
        bool root = gx == 0 || gy == 0 || gx == W - 1 || gy == H - 1;
        const std::size_t nb[4] = {i - 1, i + 1, i - rw, i + rw};
        const bool ok[4] = {x > 0, x + 1 < rw, y > 0, y + 1 < rh};
        for (int k = 0; k < 4 && !root; ++k)
          root = ok[k] && labels_[nb[k]] == c && depthAt(nb[k]) > slice_far;
        if (!root) continue;
        walk_mm_[i] = 0.0f;
        queue_[tail++] = static_cast<std::int32_t>(i);
      }
      // The walk: breadth first over the slice (8-neighbours), adding each step's 3D length.
      double longest = 0;
      while (head < tail) {
        const std::size_t i = std::size_t(queue_[head++]);
        const float d = depthAt(i);
        int x = 0, y = 0;
        columnRow(i, &x, &y);
        const double px = d * inv_fx;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || x + dx < 0 || x + dx >= rw || y + dy < 0 || y + dy >= rh)
              continue;
            const std::size_t j = std::size_t(int(i) + dy * rw + dx);
            if (labels_[j] != c || walk_mm_[j] >= 0) continue;
            const float dj = depthAt(j);
            if (dj > slice_far || std::abs(dj - d) > jump) continue;
            const double lateral = px * ((dx != 0 && dy != 0) ? 1.41421356 : 1.0);
            walk_mm_[j] =
                float(walk_mm_[i] + std::sqrt(lateral * lateral + double(dj - d) * (dj - d)));
            longest = std::max(longest, double(walk_mm_[j]));
            queue_[tail++] = static_cast<std::int32_t>(j);
          }
        }
      }
      // The extremity: the last hand length of the walk, and within a hand length of its far
      // end (so that a torso in the slice, walked as far from the image's edge, stays out);
      // the whole slice when nothing leaves it.
      const bool rooted = tail > 0;
      const double from = rooted ? std::max(0.0, longest - hand_length) : 0.0;
      Eigen::Vector3d tip = Eigen::Vector3d::Zero();
      if (rooted) {
        for (std::size_t k = 0; k < tail; ++k) {
          const std::size_t i = std::size_t(queue_[k]);
          if (walk_mm_[i] == float(longest)) {
            tip = point(i, depthAt(i));
            break;
          }
        }
      }
      const double tip_r2 = hand_length * hand_length;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double count = 0, area = 0, object_area = 0, arm_area = 0;
      // Every stride-th extremity pixel goes to the likelihood: at most about kLikelihoodSamples.
      const int stride = std::max(1, components_[c].pixels / kLikelihoodSamples);
      sample_xs_.clear(), sample_ys_.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (labels_[i] != c) continue;
        const float d = depthAt(i);
        if (rooted && d <= slice_far && walk_mm_[i] >= 0 && walk_mm_[i] < from && isHand(i))
          arm_area += double(d) * d * inv_fx * inv_fy;
        if (d > slice_far || (rooted && !(walk_mm_[i] >= from))) continue;
        if (rooted && (point(i, d) - tip).squaredNorm() > tip_r2) continue;
        if (!isHand(i)) {  // the object is walked through, not counted as hand
          object_area += double(d) * d * inv_fx * inv_fy;
          continue;
        }
        sum += point(i, d);
        if (likelihood_ != nullptr && int(count) % stride == 0) {
          int x = 0, y = 0;
          columnRow(i, &x, &y);
          sample_xs_.push_back(x + rx);
          sample_ys_.push_back(y + ry);
        }
        count += 1;
        area += double(d) * d * inv_fx * inv_fy;
      }
      if (count < 1) continue;
      bool excluded = false;
      for (const Eigen::Vector3d& e : hint.excluded_centres_mm)
        excluded = excluded || (sum / count - e).squaredNorm() < 0.25 * hand_length * hand_length;
      if (excluded) continue;
      ++region->candidates;
      // A hand-sized extremity, near the camera: the hand is held up in front of what else is
      // in view (torso, face, a wall); the depth counts most (a face is hand-sized). With a
      // likelihood, what looks like a hand to it: a fruit or a box on the table in front of
      // the hand is hand-sized and nearer, but not hand-like.
      double score = -std::abs(std::log(area / hand_area)) -
                     2.5 * (components_[c].near_mm - global_near) / slice_depth;
      if (object_area >= options.min_object_area_mm2 * s * s) score += options.held_object_bonus;
      if (rooted && longest > hand_length) {
        const double width = arm_area / (longest - hand_length);
        if (width >= kMinForearmWidthMm * s && width <= kMaxForearmWidthMm * s)
          score += options.arm_bonus;
      }
      if (!sample_xs_.empty()) {
        sample_p_.resize(sample_xs_.size());
        const Status scored = likelihood_->handProbability(
            hand_depth_mm, camera, sample_xs_.data(), sample_ys_.data(), int(sample_xs_.size()),
            sample_p_.data());
        if (scored.ok()) {
          double mean = 0;
          for (float p : sample_p_) mean += double(p);
          mean /= double(sample_p_.size());
          score += kLikelihoodWeight * std::log(std::max(mean, 0.02) / 0.5);
        }
      }
      if (hint.has_centre &&
          (sum / count - hint.centre_mm).squaredNorm() <= hand_length * hand_length)
        hint_score = std::max(hint_score, score);
      if (score > best_score) {
        best_score = score;
        best_object_area = object_area;
        best_c = c;
        best_centre = sum / count;
      }
    }
    if (!choose) {
      region->alone_scored = true;
      region->alone_best_score = best_score;
      region->alone_best_centre_mm = best_c >= 0 ? best_centre : Eigen::Vector3d::Zero();
      region->alone_hint_score = hint_score;
      return;
    }
    chosen = best_c;
    centre = best_centre;
    region->score = chosen >= 0 ? best_score : 0.0;
    region->held_object_mm2 = chosen >= 0 && best_object_area >= options.min_object_area_mm2 * s * s
                                  ? best_object_area
                                  : 0.0;
    if (chosen >= 0) components_[std::size_t(chosen)].is_hand = true;
  };
  if (chosen < 0) {
    searchAlone(true);
  } else if (hint.score_alone) {
    searchAlone(false);
  }

  // 4. The object's colour components (object pixels only, the jump rule): the one the object
  // hint reaches, else the one nearest the hand (a jar of the same colour on the table is
  // farther than the object the hand holds or reaches for), else (no hand) the largest; specks
  // are not the object.
  std::fill_n(object_labels_.begin(), n, -1);
  object_components_.clear();
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (object_labels_[seed] >= 0 || isHand(seed) || !(depthAt(seed) > 0)) continue;
    ObjectComponent comp;
    comp.hint_dist2 = std::numeric_limits<double>::max();
    comp.centre_dist2 = std::numeric_limits<double>::max();
    flood(
        seed, static_cast<int>(object_components_.size()), object_labels_,
        [&](std::size_t i) { return !isHand(i); },
        [&](std::size_t i, float d) {
          comp.area_mm2 += double(d) * d * inv_fx * inv_fy;
          if (chosen >= 0) {
            const double d2 = (point(i, d) - centre).squaredNorm();
            comp.centre_dist2 = std::min(comp.centre_dist2, d2);
            if (d2 <= keep_r2) comp.held = true;
          }
          if (hint.has_object_centre)
            comp.hint_dist2 =
                std::min(comp.hint_dist2, (point(i, d) - hint.object_centre_mm).squaredNorm());
        });
    object_components_.push_back(comp);
  }
  object_kept_.assign(object_components_.size(), 0);
  {
    const double min_object_area = options.min_object_area_mm2 * s * s;
    const double reach2 = std::pow(options.hint_reach_mm * s, 2);
    int pick = -1;
    for (int c = 0; c < int(object_components_.size()); ++c) {
      const ObjectComponent& o = object_components_[c];
      if (o.area_mm2 < min_object_area) continue;
      if (hint.has_object_centre) {
        if (o.hint_dist2 <= reach2 &&
            (pick < 0 || o.hint_dist2 < object_components_[pick].hint_dist2))
          pick = c;
      } else if (pick < 0 ||
                 (chosen >= 0 && o.centre_dist2 < object_components_[pick].centre_dist2) ||
                 (chosen < 0 && o.area_mm2 > object_components_[pick].area_mm2)) {
        pick = c;  // the nearest to the hand, else the largest
      }
    }
    if (pick >= 0) object_kept_[pick] = 1;
  }

  // 5. Keep the chosen component's pixels in the ball and the window (and any nearer than the
  // centre); object pixels in the ball (held) or of the object's component.
  const double near = centre.z() - options.window_front_mm * s;
  const double far = centre.z() + options.window_back_mm * s;
  int x0 = W, x1 = -1, y0 = H, y1 = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(roi_depth_[i] > 0)) continue;
    int rx_i = 0, ry_i = 0;
    columnRow(i, &rx_i, &ry_i);
    const std::size_t g = std::size_t(ry_i + ry) * std::size_t(W) + std::size_t(rx_i + rx);
    const float h = hand_depth_mm[g], o = object_depth_mm[g];
    if (!(h > 0) && !(o > 0)) continue;
    bool keep = !(h > 0) && object_labels_[i] >= 0 && object_kept_[object_labels_[i]] != 0;
    if (chosen >= 0 && !keep) {
      const float d = h > 0 ? h : o;
      // Other components count in front of the centre (a finger bent toward the camera is
      // cut from the palm by a depth jump), or behind it when finger-sized (under min_area:
      // fingertips seen past the object or through a pinch's loop); a torso, face, wall or a
      // jar on the table is larger.
      const int l = labels_[i];
      const Component& comp = components_[std::size_t(l)];
      const double d2 = (point(i, d) - centre).squaredNorm();
      keep = h > 0 ? (d2 <= keep_r2 && d >= near && d <= far &&
                      (comp.is_hand || d <= centre.z() || comp.area_mm2 < min_area))
                   : d2 <= keep_r2;
    }
    if (!keep) {
      hand_depth_mm[g] = 0.0f;
      object_depth_mm[g] = 0.0f;
      if (object_mask != nullptr) object_mask[g] = 0;
      ++region->dropped_pixels;
      continue;
    }
    (h > 0 ? region->hand_pixels : region->object_pixels) += 1;
    const int x = rx_i + rx, y = ry_i + ry;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (x1 < 0) return Status();
  region->box = PixelRect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
  if (chosen < 0) return Status();  // the object alone, when it stands apart
  region->found = true;
  region->centre_mm = centre;
  region->near_mm = near;
  region->far_mm = far;
  return Status();
}

Status SegmentedFrame::keepHandRegion(HandRegionFinder& finder, const CameraIntrinsics& camera,
                                      const HandRegionOptions& options, const HandRegionHint& hint,
                                      HandRegion* region) {
  if (region == nullptr) return invalidArgument("hand region: the output is null");
  if (options.enabled) {  // the finder's options and camera; unused when it is off
    Status valid = options.validate();
    if (valid.ok()) valid = camera.validate();
    if (!valid.ok()) {
      *region = HandRegion();
      clearRoi();
      return valid;
    }
  }
  return keepHandRegionUnchecked(finder, camera, options, hint, region);
}

Status SegmentedFrame::keepHandRegionUnchecked(HandRegionFinder& finder,
                                               const CameraIntrinsics& camera,
                                               const HandRegionOptions& options,
                                               const HandRegionHint& hint, HandRegion* region) {
  if (region == nullptr) return invalidArgument("hand region: the output is null");
  dropped_pixels_ = 0;
  if (camera.width != width_ || camera.height != height_) {
    clearRoi();
    return invalidArgument("hand region: the camera is " + std::to_string(camera.width) + "x" +
                           std::to_string(camera.height) + " but the segmented frame is " +
                           std::to_string(width_) + "x" + std::to_string(height_));
  }
  if (!options.enabled) {
    *region = HandRegion();
    region->found = hand_pixels_ + object_pixels_ > 0;
    region->hand_pixels = hand_pixels_;
    region->object_pixels = object_pixels_;
    region->box = roi_;
    return Status();
  }
  const Status s =
      internal::SegmentationAccess::find(finder, camera, roi_, options, hint, hand_depth_.data(),
                                         object_depth_.data(), object_mask_.data(), region);
  if (!s.ok()) {
    clearRoi();
    return s;
  }
  hand_pixels_ = region->hand_pixels;
  object_pixels_ = region->object_pixels;
  dropped_pixels_ = region->dropped_pixels;
  if (region->box.empty()) {
    roi_ = PixelRect{};
    return Status();
  }
  const PixelRect& b = region->box;
  setRoiAround(b.x, b.x + b.width - 1, b.y, b.y + b.height - 1, margin_px_);
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
