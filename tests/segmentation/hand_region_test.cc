// Finding the hand (hotrack/hand_region.h): scenes built pixel by pixel with a torso behind the
// hand, an arm entering from the image's edge beside a jar, a moving hand followed by its hint;
// the real SR305 frames of tests/data/sr305 against their annotations; and every bad input.
#include <gtest/gtest.h>
#include <hotrack/hand_region.h>
#include <hotrack/input_pipeline.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <hotrack/input_overlay.h>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "support/sr305.h"

namespace {

using hotrack::CameraIntrinsics;
using hotrack::HandRegion;
using hotrack::HandRegionFinder;
using hotrack::HandRegionHint;
using hotrack::HandRegionOptions;
using hotrack::PixelRect;

// A float depth scene (mm) with the pixels' true roles.
struct Scene {
  CameraIntrinsics camera;
  std::vector<float> depth, object;
  std::vector<std::uint8_t> is_hand;  // 1: hand (or its object), what must be kept

  explicit Scene(int w = 320, int h = 240) {
    camera.width = w, camera.height = h;
    camera.fx = camera.fy = 0.875 * w;
    camera.cx = 0.5 * w, camera.cy = 0.5 * h;
    depth.assign(std::size_t(w) * h, 0.0f);
    object.assign(depth.size(), 0.0f);
    is_hand.assign(depth.size(), 0);
  }
  int w() const { return camera.width; }
  int h() const { return camera.height; }
  std::size_t at(int x, int y) const { return std::size_t(y) * std::size_t(w()) + x; }
  // A hand: a palm disc of radius 45 mm and four 80 mm fingers pointing along (dx, dy), at
  // depth z, centred at pixel (u, v).
  void hand(double u, double v, double z, double dx = 0, double dy = -1) {
    const double px = camera.fx / z;  // px per mm
    for (int y = 0; y < h(); ++y) {
      for (int x = 0; x < w(); ++x) {
        const double ox = (x - u) / px, oy = (y - v) / px;  // mm
        bool in = ox * ox + oy * oy < 45.0 * 45.0;
        const double along = ox * dx + oy * dy, across = -ox * dy + oy * dx;
        for (int f = 0; f < 4 && !in; ++f)
          in = along > 30 && along < 110 && std::abs(across - (-27 + 18 * f)) < 7;
        if (!in) continue;
        depth[at(x, y)] = float(z - 10 * std::cos(std::hypot(ox, oy) / 60.0));
        is_hand[at(x, y)] = 1;
      }
    }
  }
  // A band of half-width hw px from (u0, v0, z0) to (u1, v1, z1), depth interpolated.
  void band(double u0, double v0, double z0, double u1, double v1, double z1, double hw) {
    const double len = std::hypot(u1 - u0, v1 - v0);
    for (int y = 0; y < h(); ++y) {
      for (int x = 0; x < w(); ++x) {
        const double t = ((x - u0) * (u1 - u0) + (y - v0) * (v1 - v0)) / (len * len);
        if (t < 0 || t > 1) continue;
        const double cx = u0 + t * (u1 - u0), cy = v0 + t * (v1 - v0);
        if (std::hypot(x - cx, y - cy) > hw || depth[at(x, y)] > 0) continue;
        depth[at(x, y)] = float(z0 + t * (z1 - z0));
      }
    }
  }
  void rect(int x0, int y0, int x1, int y1, float z) {
    for (int y = std::max(0, y0); y < std::min(h(), y1); ++y)
      for (int x = std::max(0, x0); x < std::min(w(), x1); ++x)
        if (depth[at(x, y)] == 0) depth[at(x, y)] = z;
  }
  PixelRect all() const { return PixelRect{0, 0, w(), h()}; }
  // Kept pixels that are not hand, and hand pixels kept, as fractions.
  void score(double* wrong, double* hand_kept) const {
    int kept = 0, bad = 0, hand = 0, hand_in = 0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
      hand += is_hand[i];
      if (!(depth[i] > 0 || object[i] > 0)) continue;
      ++kept;
      bad += is_hand[i] ? 0 : 1;
      hand_in += is_hand[i];
    }
    *wrong = kept ? double(bad) / kept : 1.0;
    *hand_kept = hand ? double(hand_in) / hand : 0.0;
  }
};

// What keeps is: the hand plus at most a stretch of arm.
constexpr double kArmAllowance = 0.45;

TEST(HandRegion, TorsoBehindTheHandIsDropped) {
  Scene s;
  s.rect(150, 40, 320, 240, 760.0f);                  // torso, to the image's edge
  s.band(155, 190, 755, 95, 125, 470, 9);             // forearm from the torso to the hand
  s.hand(80, 100, 450, -0.3, -1);                     // the hand, 300 mm in front
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  ASSERT_TRUE(region.found);
  double wrong = 0, kept = 0;
  s.score(&wrong, &kept);
  EXPECT_GE(kept, 0.98);
  EXPECT_LE(wrong, kArmAllowance);
  // Nothing of the torso (all at 755+ mm) survives.
  for (float d : s.depth) EXPECT_TRUE(d == 0 || d < 700) << d;
  EXPECT_GT(region.dropped_pixels, 10000);
  EXPECT_NEAR(region.centre_mm.z(), 450, 40);
}

TEST(HandRegion, EgocentricArmFromTheBorderBesideAJar) {
  Scene s;
  s.hand(170, 90, 520, 0, -1);                        // reaching away from the camera
  s.band(175, 240, 330, 171, 100, 512, 16);           // the forearm from the bottom edge, nearer
  s.rect(40, 60, 90, 130, 500.0f);                    // a jar, nearer than the hand
  s.rect(230, 120, 300, 200, 560.0f);                 // a tray
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  ASSERT_TRUE(region.found);
  EXPECT_GE(region.candidates, 2);
  double wrong = 0, kept = 0;
  s.score(&wrong, &kept);
  EXPECT_GE(kept, 0.95);
  EXPECT_LE(wrong, kArmAllowance);
  // The jar and the tray are gone.
  EXPECT_EQ(s.depth[s.at(60, 90)], 0.0f);
  EXPECT_EQ(s.depth[s.at(260, 160)], 0.0f);
  // The centre is the hand's, not the forearm's nearest point.
  const Eigen::Vector2d c = s.camera.project(region.centre_mm);
  EXPECT_NEAR(c.x(), 170, 25);
  EXPECT_LT(c.y(), 140);
}

TEST(HandRegion, HintFollowsTheHandPastANearerDistractor) {
  Scene s;
  s.hand(220, 120, 600);
  s.band(225, 240, 640, 222, 150, 605, 12);
  s.rect(20, 40, 90, 200, 420.0f);                    // something nearer: no hint would pick it
  HandRegionHint hint;
  hint.has_centre = true;
  hint.centre_mm = s.camera.backProject(214, 126, 590);  // last frame's centre, a little off
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  ASSERT_TRUE(region.found);
  EXPECT_TRUE(region.from_hint);
  EXPECT_EQ(s.depth[s.at(50, 100)], 0.0f);
  double wrong = 0, kept = 0;
  s.score(&wrong, &kept);
  EXPECT_GE(kept, 0.98);
}

// An object-coloured box of object depth z over [x0, x1) × [y0, y1).
void objectBox(Scene* s, int x0, int y0, int x1, int y1, float z) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) s->object[s->at(x, y)] = z, s->depth[s->at(x, y)] = 0.0f;
}

TEST(HandRegion, AnObjectApartFromTheHandIsKeptAndSpecksAreNot) {
  // Before the grasp: the object stands on its own 250 px from the hand; an object-coloured
  // speck (a 3x3 patch) elsewhere is not the object.
  Scene s;
  s.hand(60, 120, 500);
  s.band(60, 240, 520, 60, 160, 505, 12);
  objectBox(&s, 220, 100, 260, 160, 550.0f);
  objectBox(&s, 150, 20, 153, 23, 540.0f);
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  ASSERT_TRUE(region.found);
  EXPECT_EQ(region.object_pixels, 40 * 60);
  EXPECT_GT(s.object[s.at(240, 130)], 0.0f);
  EXPECT_EQ(s.object[s.at(151, 21)], 0.0f);
  EXPECT_GE(region.box.x + region.box.width, 260);  // the region spans hand and object
}

TEST(HandRegion, TheObjectHintPicksItsComponentOverALargerOne) {
  Scene s;
  s.hand(60, 120, 500);
  objectBox(&s, 200, 30, 230, 60, 600.0f);    // the tracked object, small
  objectBox(&s, 200, 140, 300, 230, 650.0f);  // a larger object-coloured thing
  HandRegionHint hint;
  hint.has_object_centre = true;
  hint.object_centre_mm = s.camera.backProject(212, 47, 610);
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  EXPECT_GT(s.object[s.at(215, 45)], 0.0f);
  EXPECT_EQ(s.object[s.at(250, 185)], 0.0f);
  EXPECT_EQ(region.object_pixels, 30 * 30);
  // Without the hint the one nearest the hand is taken, though it is the smaller.
  Scene t;
  t.hand(60, 120, 500);
  objectBox(&t, 150, 30, 180, 60, 520.0f);
  objectBox(&t, 220, 140, 310, 230, 650.0f);
  ASSERT_TRUE(finder.find(t.camera, t.all(), {}, {}, t.depth.data(), t.object.data(), nullptr,
                          &region).ok());
  EXPECT_GT(t.object[t.at(165, 45)], 0.0f);
  EXPECT_EQ(t.object[t.at(250, 185)], 0.0f);
  EXPECT_EQ(region.object_pixels, 30 * 30);
  // With no hand in view, the largest.
  Scene u;
  objectBox(&u, 150, 30, 180, 60, 520.0f);
  objectBox(&u, 220, 140, 310, 230, 650.0f);
  ASSERT_TRUE(finder.find(u.camera, u.all(), {}, {}, u.depth.data(), u.object.data(), nullptr,
                          &region).ok());
  EXPECT_FALSE(region.found);
  EXPECT_EQ(region.object_pixels, 90 * 90);
}

TEST(HandRegion, AHandCutInTwoByItsObjectKeepsBothPieces) {
  // Seen from the side, the held object hides the hand's middle: the fingertips beyond it are
  // a component of their own, 60 mm behind the palm's, which the hint reaches.
  Scene s;
  s.hand(150, 130, 500, 0, -1);
  s.band(150, 240, 520, 150, 170, 505, 12);
  for (int y = 0; y < s.h(); ++y)
    for (int x = 0; x < s.w(); ++x)
      if (y < 90 && s.depth[s.at(x, y)] > 0) s.depth[s.at(x, y)] += 60.0f;  // the far fingers
  objectBox(&s, 110, 88, 190, 104, 470.0f);
  HandRegionHint hint;
  hint.has_centre = true;
  hint.centre_mm = s.camera.backProject(150, 115, 510);
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  ASSERT_TRUE(region.found);
  EXPECT_GE(region.components, 2);
  double wrong = 0, kept = 0;
  s.score(&wrong, &kept);
  EXPECT_GE(kept, 0.98);
  // The centre is the hand's pixels', not pulled onto the nearer object.
  EXPECT_GT(region.centre_mm.z(), 490);
}

// A likelihood that calls pixels right of column `split` hand-like and the rest not.
class SplitLikelihood final : public hotrack::HandLikelihood {
 public:
  explicit SplitLikelihood(int split) : split_(split) {}
  hotrack::Status handProbability(const float*, const CameraIntrinsics&, const int* xs,
                                  const int*, int count, float* out) override {
    ++calls;
    for (int i = 0; i < count; ++i) out[i] = xs[i] < split_ ? 0.9f : 0.05f;
    return hotrack::Status();
  }
  int calls = 0;

 private:
  int split_;
};

// A hand with its forearm from the image's bottom, and a box on the table beside it that is
// nearer and hand-sized: the frame-alone score's first choice.
// The finder's options without the arm bonus: the forearm of handBesideANearerBox would win
// the hand its place by itself, and these tests are of the other rules.
HandRegionOptions withoutArmBonus() {
  HandRegionOptions options;
  options.arm_bonus = 0.0;
  return options;
}

Scene handBesideANearerBox() {
  Scene s;
  s.hand(90, 120, 520);
  s.band(90, 239, 560, 90, 135, 522, 14);  // the forearm, from the border into the palm
  s.rect(210, 95, 260, 145, 420.0f);
  return s;
}

TEST(HandRegion, TheLikelihoodTurnsTheChoiceFromANearerBlob) {
  Scene plain = handBesideANearerBox();
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder
                  .find(plain.camera, plain.all(), withoutArmBonus(), {}, plain.depth.data(),
                        plain.object.data(), nullptr, &region)
                  .ok());
  ASSERT_TRUE(region.found);
  EXPECT_GT(region.centre_mm.x(), 0) << "without a likelihood the nearer box is taken";
  Scene scored = handBesideANearerBox();
  SplitLikelihood likelihood(170);
  finder.setLikelihood(&likelihood);
  ASSERT_TRUE(finder
                  .find(scored.camera, scored.all(), withoutArmBonus(), {}, scored.depth.data(),
                        scored.object.data(), nullptr, &region)
                  .ok());
  ASSERT_TRUE(region.found);
  EXPECT_GE(likelihood.calls, 2);
  EXPECT_LT(region.centre_mm.x(), 0) << "the hand-like candidate is taken";
  double wrong = 0, kept = 0;
  scored.score(&wrong, &kept);
  EXPECT_GE(kept, 0.95);
  finder.setLikelihood(nullptr);
}

// The same hand holding an object at its fingertips: with held_object_bonus the frame-alone
// score prefers the hand that holds the object to the nearer box (issue 18: a box on the table
// took the place of the hand holding the tracked object); without it the box still wins.
TEST(HandRegion, TheHeldObjectBonusPrefersTheHandThatHoldsTheObject) {
  auto holding = [] {
    Scene s = handBesideANearerBox();
    objectBox(&s, 72, 50, 108, 72, 505.0f);
    return s;
  };
  HandRegionFinder finder;
  HandRegion region;
  HandRegionOptions options = withoutArmBonus();
  options.held_object_bonus = 0.0;
  Scene plain = holding();
  ASSERT_TRUE(finder.find(plain.camera, plain.all(), options, {}, plain.depth.data(),
                          plain.object.data(), nullptr, &region).ok());
  ASSERT_TRUE(region.found);
  EXPECT_GT(region.centre_mm.x(), 0) << "without the bonus the nearer box is taken";
  EXPECT_EQ(region.held_object_mm2, 0.0);
  options = withoutArmBonus();
  EXPECT_EQ(options.held_object_bonus, 1.0);  // the default
  Scene held = holding();
  ASSERT_TRUE(finder.find(held.camera, held.all(), options, {}, held.depth.data(),
                          held.object.data(), nullptr, &region).ok());
  ASSERT_TRUE(region.found);
  EXPECT_LT(region.centre_mm.x(), 0) << "the hand holding the object is taken";
  EXPECT_GT(region.held_object_mm2, options.min_object_area_mm2);
  options.held_object_bonus = 11;
  EXPECT_NE(options.validate().message().find("held_object_bonus"), std::string::npos);
}

// The hand's forearm runs to the image's border, the box's nothing: with arm_bonus the hand
// wins over the nearer box; without it (the default) the box does.
TEST(HandRegion, TheArmBonusPrefersTheCandidateAnArmLeadsTo) {
  HandRegionFinder finder;
  HandRegion region;
  HandRegionOptions options;
  EXPECT_EQ(options.arm_bonus, 0.0);
  options.arm_bonus = 1.0;
  Scene armed = handBesideANearerBox();
  ASSERT_TRUE(finder.find(armed.camera, armed.all(), options, {}, armed.depth.data(),
                          armed.object.data(), nullptr, &region).ok());
  ASSERT_TRUE(region.found);
  EXPECT_LT(region.centre_mm.x(), 0) << "the candidate with an arm is taken";
  EXPECT_LT(region.centre_mm.y(), 20) << "its hand, not the forearm's end";
  options.arm_bonus = 0.0;
  Scene plain = handBesideANearerBox();
  ASSERT_TRUE(finder
                  .find(plain.camera, plain.all(), options, {}, plain.depth.data(),
                        plain.object.data(), nullptr, &region)
                  .ok());
  EXPECT_GT(region.centre_mm.x(), 0) << "without the bonus the nearer box is taken";
  options.arm_bonus = -1;
  EXPECT_NE(options.validate().message().find("arm_bonus"), std::string::npos);
}

// What leads to the candidate must be as wide as a forearm: a strip 7 mm wide from the image's
// border (a table's or a shoulder's edge on the SR305 frames) is not an arm, nor a slab 250 mm
// wide (a torso), so the nearer box keeps its place even with the arm bonus.
TEST(HandRegion, AStripOrATorsoIsNoArm) {
  HandRegionOptions options;
  options.arm_bonus = 1.0;
  for (const double half_width_px : {2.0, 65.0}) {
    Scene s;
    s.hand(90, 120, 520);
    s.band(90, 239, 560, 90, 135, 522, half_width_px);
    s.rect(210, 95, 260, 145, 420.0f);
    HandRegionFinder finder;
    HandRegion region;
    ASSERT_TRUE(
        finder.find(s.camera, s.all(), options, {}, s.depth.data(), s.object.data(), nullptr,
                    &region)
            .ok());
    ASSERT_TRUE(region.found);
    EXPECT_GT(region.centre_mm.x(), 0) << "half width " << half_width_px << " px: no arm";
  }
}

// The tracker's check (TrackerOptions::recheck_every): following the box by its hint, the
// finder keeps the box but also scores the frame alone, where the hand with its arm wins; the
// followed box is a candidate too, with its own lower score. Without score_alone nothing of
// this is reported.
TEST(HandRegion, ScoreAloneReportsABetterCandidateAwayFromTheHint) {
  Scene first = handBesideANearerBox();
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder
                  .find(first.camera, first.all(), withoutArmBonus(), {}, first.depth.data(),
                        first.object.data(), nullptr, &region)
                  .ok());
  ASSERT_GT(region.centre_mm.x(), 0) << "the box, without the arm bonus";
  HandRegionOptions armed;
  armed.arm_bonus = 1.0;
  HandRegionHint hint;
  hint.has_centre = true;
  hint.centre_mm = region.centre_mm;
  Scene followed = handBesideANearerBox();
  ASSERT_TRUE(finder
                  .find(followed.camera, followed.all(), armed, hint, followed.depth.data(),
                        followed.object.data(), nullptr, &region)
                  .ok());
  EXPECT_TRUE(region.from_hint);
  EXPECT_FALSE(region.alone_scored);
  hint.score_alone = true;
  Scene checked = handBesideANearerBox();
  ASSERT_TRUE(finder
                  .find(checked.camera, checked.all(), armed, hint, checked.depth.data(),
                        checked.object.data(), nullptr, &region)
                  .ok());
  ASSERT_TRUE(region.found);
  EXPECT_TRUE(region.from_hint);
  EXPECT_GT(region.centre_mm.x(), 0) << "the hint's choice stands";
  ASSERT_TRUE(region.alone_scored);
  EXPECT_LT(region.alone_best_centre_mm.x(), 0) << "the hand is the frame-alone best";
  EXPECT_GT(region.alone_hint_score, -1e300) << "the box is a candidate";
  // By the arm bonus (1) less the box's lead without it (0.41).
  EXPECT_NEAR(region.alone_best_score - region.alone_hint_score, 0.59, 0.05)
      << "the hand's lead: " << region.alone_best_score << " against " << region.alone_hint_score;
  // The box's pixels are dropped as before: the check changes nothing of what is kept.
  EXPECT_EQ(checked.depth, followed.depth);
}

// The tracker's retry: a candidate that held no hand is excluded and the next one is taken.
TEST(HandRegion, AnExcludedCandidateIsPassedOver) {
  Scene s = handBesideANearerBox();
  Scene first = s;
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder
                  .find(first.camera, first.all(), withoutArmBonus(), {}, first.depth.data(),
                        first.object.data(), nullptr, &region)
                  .ok());
  ASSERT_TRUE(region.found);
  ASSERT_GT(region.centre_mm.x(), 0);
  HandRegionHint hint;
  hint.excluded_centres_mm.push_back(region.centre_mm);
  ASSERT_TRUE(finder
                  .find(s.camera, s.all(), withoutArmBonus(), hint, s.depth.data(), s.object.data(),
                        nullptr, &region)
                  .ok());
  ASSERT_TRUE(region.found);
  EXPECT_LT(region.centre_mm.x(), 0) << "the hand, once the box is excluded";
  // Bad exclusions are errors that name them.
  hint.excluded_centres_mm.assign(9, Eigen::Vector3d(0, 0, 500));
  hotrack::Status bad = finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(),
                                    nullptr, &region);
  EXPECT_NE(bad.message().find("at most 8"), std::string::npos) << bad.toString();
  hint.excluded_centres_mm.assign(1, Eigen::Vector3d(0, std::nan(""), 500));
  bad = finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(), nullptr,
                    &region);
  EXPECT_NE(bad.message().find("excluded centre"), std::string::npos) << bad.toString();
}

TEST(HandRegion, HintTooFarSearchesTheFrameAlone) {
  Scene s;
  s.hand(160, 120, 500);
  HandRegionHint hint;
  hint.has_centre = true;
  hint.centre_mm = Eigen::Vector3d(400, 0, 900);
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  EXPECT_TRUE(region.found);
  EXPECT_FALSE(region.from_hint);
}

TEST(HandRegion, ObjectNextToTheHandIsKeptAndAFarOneDropped) {
  Scene s;
  s.hand(160, 140, 500);
  std::vector<std::uint8_t> mask(s.depth.size(), 0);
  for (int y = 85; y < 115; ++y)
    for (int x = 170; x < 200; ++x)  // in front of the fingers: those pixels are the object's
      s.object[s.at(x, y)] = 470.0f, mask[s.at(x, y)] = 255, s.depth[s.at(x, y)] = 0;
  for (int y = 10; y < 40; ++y)
    for (int x = 10; x < 40; ++x) s.object[s.at(x, y)] = 800.0f, mask[s.at(x, y)] = 255;
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), mask.data(),
                          &region).ok());
  EXPECT_EQ(region.object_pixels, 900);
  EXPECT_GT(s.object[s.at(180, 95)], 0.0f);
  EXPECT_EQ(s.object[s.at(20, 20)], 0.0f);
  EXPECT_EQ(mask[s.at(20, 20)], 0);
}

TEST(HandRegion, NothingHandSizedIsNotFound) {
  Scene s;
  s.rect(100, 100, 104, 104, 500.0f);  // 16 px: below min_area_mm2
  HandRegionFinder finder;
  HandRegion region;
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  EXPECT_FALSE(region.found);
  for (float d : s.depth) ASSERT_EQ(d, 0.0f);
  // And an empty frame.
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  EXPECT_FALSE(region.found);
}

TEST(HandRegion, BadInputIsAnErrorThatNamesItAndChangesNothing) {
  Scene s;
  s.hand(160, 120, 500);
  const std::vector<float> before = s.depth;
  HandRegionFinder finder;
  HandRegion region;
  auto expectError = [&](const hotrack::Status& st, const std::string& piece) {
    EXPECT_FALSE(st.ok());
    EXPECT_NE(st.message().find(piece), std::string::npos) << st.message();
    EXPECT_EQ(s.depth, before);
  };
  HandRegionOptions o;
  o.depth_jump_mm = 0;
  expectError(finder.find(s.camera, s.all(), o, {}, s.depth.data(), s.object.data(), nullptr,
                          &region), "hand_region.depth_jump_mm");
  o = HandRegionOptions();
  o.keep_radius_mm = std::nan("");
  expectError(finder.find(s.camera, s.all(), o, {}, s.depth.data(), s.object.data(), nullptr,
                          &region), "hand_region.keep_radius_mm");
  o = HandRegionOptions();
  o.max_candidates = 0;
  expectError(finder.find(s.camera, s.all(), o, {}, s.depth.data(), s.object.data(), nullptr,
                          &region), "hand_region.max_candidates");
  HandRegionHint hint;
  hint.scale = 0;
  expectError(finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(), nullptr,
                          &region), "scale");
  hint = HandRegionHint();
  hint.has_centre = true;
  hint.centre_mm = Eigen::Vector3d(0, 0, std::nan(""));
  expectError(finder.find(s.camera, s.all(), {}, hint, s.depth.data(), s.object.data(), nullptr,
                          &region), "hint");
  expectError(finder.find(s.camera, PixelRect{300, 0, 40, 10}, {}, {}, s.depth.data(),
                          s.object.data(), nullptr, &region), "outside");
  expectError(finder.find(s.camera, s.all(), {}, {}, nullptr, s.object.data(), nullptr, &region),
              "null");
  expectError(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr,
                          nullptr), "null");
  CameraIntrinsics bad = s.camera;
  bad.fx = -1;
  expectError(finder.find(bad, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr, &region),
              "fx");
  // Still usable afterwards.
  ASSERT_TRUE(finder.find(s.camera, s.all(), {}, {}, s.depth.data(), s.object.data(), nullptr,
                          &region).ok());
  EXPECT_TRUE(region.found);
}

// The real frames: a person holds up the right hand in front of the torso and face. The input
// stage with its defaults and hand finding on (depth cut 150–1000 mm, plane removal) must keep the
// hand and not the torso or face: on average at most 5 % of the kept pixels outside the
// annotated hand and forearm, more on at most one frame (20210326-230536/130.png keeps 24 %: a
// limb at the hand's depth below the wrist that the annotation does not include), and a kept
// pixel within 8 px of every annotated fingertip (the fingers are not cut off).
TEST(HandRegion, Sr305KeepsTheHandAndNotTheTorso) {
  const auto frames = hotrack_test::loadSr305(std::string(HOTRACK_TEST_SOURCE_DIR) +
                                              "/tests/data/sr305");
  ASSERT_EQ(frames.size(), 19u);
  hotrack::InputPipeline pipeline;
  hotrack::InputOptions input;
  double worst_outside = 0, sum_outside = 0, sum_outside_hand = 0;
  int frames_over = 0, tips = 0, tips_kept = 0;
  for (const auto& f : frames) {
    const hotrack::Status st = pipeline.segment(f.view(), f.info.camera, input);
    ASSERT_TRUE(st.ok()) << st.toString();
    ASSERT_TRUE(pipeline.handRegion().found) << f.source;
    const cv::Mat hand_arm = f.region(true), hand = f.region(false);
    const float* kept = pipeline.segmented().handDepthMm();
    const int w = hand.cols, h = hand.rows;
    int n = 0, outside = 0, outside_hand = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!(kept[std::size_t(y) * w + x] > 0)) continue;
        ++n;
        outside += hand_arm.at<std::uint8_t>(y, x) ? 0 : 1;
        outside_hand += hand.at<std::uint8_t>(y, x) ? 0 : 1;
      }
    }
    ASSERT_GT(n, 0);
    int frame_tips = 0, frame_tips_kept = 0;
    for (const auto& t : f.tips) {
      if (!t) continue;
      ++frame_tips;
      bool near = false;
      for (int dy = -8; dy <= 8 && !near; ++dy)
        for (int dx = -8; dx <= 8 && !near; ++dx) {
          const int x = int(std::lround(t->x)) + dx, y = int(std::lround(t->y)) + dy;
          near = dx * dx + dy * dy <= 64 && x >= 0 && y >= 0 && x < w && y < h &&
                 kept[std::size_t(y) * w + x] > 0;
        }
      frame_tips_kept += near;
    }
    if (const char* dir = std::getenv("HOTRACK_TEST_PICTURES")) {  // for looking at
      std::vector<std::uint8_t> classes;
      ASSERT_TRUE(pipeline.regionClasses(f.view(), nullptr, &classes).ok());
      auto picture = hotrack::drawInputRegions(classes, w, h, pipeline.handRegion(),
                                               f.info.camera);
      ASSERT_TRUE(picture.ok());
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(hand_arm.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      cv::drawContours(*picture, contours, -1, cv::Scalar(255, 0, 255), 1);
      cv::imwrite(std::string(dir) + "/" + f.sequence + "_" + std::to_string(f.frame) + ".png",
                  *picture);
    }
    const double out = double(outside) / n;
    std::printf("sr305 %-30s kept %6d px, outside hand+arm %5.1f %%, outside the hand alone "
                "%5.1f %%, fingertips kept %d/%d\n",
                f.source.c_str(), n, 100 * out, 100.0 * outside_hand / n, frame_tips_kept,
                frame_tips);
    EXPECT_EQ(frame_tips_kept, frame_tips) << f.source;
    EXPECT_LE(out, 0.25) << f.source;
    frames_over += out > 0.05 ? 1 : 0;
    worst_outside = std::max(worst_outside, out);
    sum_outside += out;
    sum_outside_hand += double(outside_hand) / n;
    tips += frame_tips;
    tips_kept += frame_tips_kept;
  }
  const double mean_outside = sum_outside / frames.size();
  std::printf("sr305: kept pixels outside hand+arm %.1f %% on average (worst %.1f %%, %d frame(s) "
              "over 5 %%), outside the hand alone %.1f %%; fingertips kept %d/%d\n",
              100 * mean_outside, 100 * worst_outside, frames_over,
              100 * sum_outside_hand / frames.size(), tips_kept, tips);
  EXPECT_LE(mean_outside, 0.05);
  EXPECT_LE(frames_over, 1);
}

}  // namespace
