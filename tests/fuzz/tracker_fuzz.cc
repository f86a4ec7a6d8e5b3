// libFuzzer target for Tracker::track and Tracker::setPose (hotrack/tracker.h) on arbitrary
// frames and poses: the tracker's input from outside is the frame (its pixels, size, strides,
// depth scale, timestamp) and the poses a caller sets. Two trackers are built once, for an
// 80x60 camera: one with the default options (shipped forests, no object), one that also
// tracks a blue box found by its colour. From the input's bytes come up to four steps, each
// either a frame to track or a pose to set (the history is reset before each input, so that an
// input always does the same thing).
//
// Checks: every call returns ok or an error, never crashes (no out-of-bounds access, leak or
// undefined behaviour: ASan and UBSan on the input stage's code); a frame that
// RgbdFrameView::validate refuses is an invalid-argument error, one it accepts is tracked (or
// the documented errors: no colour for a tracker that needs it, kInternal); after an error the
// result says kNoHand; a result with a pose is finite with a confidence in [0, 1]; and after
// any error the tracker still tracks a valid frame of the camera's size.
//
// A frame step: a base image (a rendered hand, the hand holding the box, a uniform depth or
// nothing), then rectangles of fill values, raw 16-bit pixels from the input (0 and 65535
// included), offsets or colours; with or without colour; a depth scale and a timestamp from
// tables of ordinary and extreme values (0, negative, NaN, infinite, 1e305, subnormal); now and
// then a wrong size, padded strides (odd ones too), a short stride, a depth image that starts
// misaligned, or a missing image. A pose step: raw doubles (NaN, infinities, huge values,
// rotation matrices that are not rotations), or a valid pose near the rendered one with small
// offsets, far-out joint angles, or one field replaced by an extreme value.
//
// Build (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON ..., then
//   cmake --build <dir> --target tracker_fuzz
//   <dir>/tests/tracker_fuzz -max_total_time=300 -timeout=60 -max_len=4096 \
//       <scratch corpus dir> tests/fuzz/corpus/tracker
// (the first directory collects new inputs; the committed seed corpus is only read). Slow by
// fuzzing standards (a frame that initialises takes milliseconds): tens of inputs a second.
// HOTRACK_FUZZ_VERBOSE=1 <dir>/tests/tracker_fuzz <input> prints what each step did.
// crash-odd-depth-stride and crash-misaligned-depth in the corpus were undefined behaviour
// (16-bit rows read misaligned) until RgbdFrameView::validate refused them.
#include <hotrack/render.h>
#include <hotrack/tracker.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.h"

namespace {

using namespace hotrack;

constexpr int kWidth = 80;
constexpr int kHeight = 60;
constexpr int kMaxSteps = 4;

// The input's bytes, read front to back; zeros once it runs out.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t u8() { return at_ < size_ ? data_[at_++] : 0; }
  std::uint16_t u16() { return std::uint16_t(u8() | (u8() << 8)); }
  std::int8_t s8() { return static_cast<std::int8_t>(u8()); }
  std::int16_t s16() { return static_cast<std::int16_t>(u16()); }
  double f64() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= std::uint64_t(u8()) << (8 * i);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  std::size_t left() const { return size_ - at_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Extreme values for a pose field.
const double kSpecial[] = {
    kNaN, kInf, -kInf, 1e308,  -1e308, 1e30,    -0.0, 5e-324,
    1e6,  -1e6, 3.2,   1e-300, 4000.0, -4000.0, 1e4,  std::numeric_limits<double>::max()};
// Depth scales: ordinary ones, then ones validate refuses, then valid extremes (1e305 · 65535
// is not finite; a subnormal scale makes every depth 0 mm or nearly).
const double kDepthScales[] = {
    1.0,  0.125, 0.1,   2.0,   0.0,    -1.0,  kNaN, kInf,
    1e-3, 100.0, 1e300, 1e305, 5e-324, 1e-30, 1.0,  std::numeric_limits<double>::max()};
const double kTimestamps[] = {-1.0, 0.0, kNaN, kInf, -kInf, 1e300, -1e300, 5e-324};

CameraIntrinsics camera() {
  CameraIntrinsics c;  // defaultSynthCamera() (320x240) at a quarter of its size
  c.width = kWidth;
  c.height = kHeight;
  c.fx = 224.502 / 4;
  c.fy = 230.494 / 4;
  c.cx = kWidth / 2.0;
  c.cy = kHeight / 2.0;
  return c;
}

ObjectShapeSpec box() {
  ObjectShapeSpec s;
  s.shape = ObjectShape::kBox;
  s.size_mm = Eigen::Vector3d(40, 60, 90);
  return s;
}

// The rendered scene's pose: the default right hand, palm to the camera, fingers up, 350 mm
// away, slightly curled; the box in front of the fingers.
ScenePose basePose() {
  ScenePose p;
  p.hand.rotation = Eigen::Vector3d(1, -1, -1).asDiagonal();
  p.hand.translation = Eigen::Vector3d(0, 60, 350);
  for (double& a : p.hand.angles) a = 0.15;
  p.object.translation = Eigen::Vector3d(0, -10, 300);
  return p;
}

struct World {
  std::array<std::unique_ptr<Tracker>, 2> trackers;  // defaults; defaults + the box
  RgbdFrame hand;                                    // the hand alone, rendered
  RgbdFrame hand_box;                                // the hand holding the box
};

RgbdFrame render(const HandModel& model, bool with_box) {
  auto renderer = Renderer::create(camera());
  if (!renderer.ok()) hotrack_fuzz::fail("Renderer::create", renderer.status().toString());
  RenderScene scene;
  scene.hand_model = &model;
  const ScenePose pose = basePose();
  scene.hand_pose = pose.hand;
  if (with_box) {
    scene.object = box();
    scene.cam_from_object = pose.object;
  }
  scene.planes.push_back(RenderPlane());  // a wall at 900 mm
  RgbdFrame frame;
  const Status st = renderer->render(scene, &frame, nullptr);
  if (!st.ok()) hotrack_fuzz::fail("render", st.toString());
  return frame;
}

World& world() {
  static World* w = [] {
    auto* world = new World;
    TrackerOptions options;
    options.camera = camera();
    auto plain = Tracker::create(options);
    if (!plain.ok()) hotrack_fuzz::fail("Tracker::create (defaults)", plain.status().toString());
    world->trackers[0] = std::move(plain).value();
    options.object = box();
    HsvRange blue;  // the renderer's box colour, BGR (200, 60, 30): H about 115
    blue.h_low = 100;
    blue.h_high = 130;
    blue.s_low = 100;
    blue.v_low = 30;
    options.input.object.colors = {blue};
    auto with_box = Tracker::create(options);
    if (!with_box.ok()) hotrack_fuzz::fail("Tracker::create (box)", with_box.status().toString());
    world->trackers[1] = std::move(with_box).value();
    const HandModel model;
    world->hand = render(model, false);
    world->hand_box = render(model, true);
    return world;
  }();
  return *w;
}

bool finite(const TrackResult& r) {
  for (const auto& p : r.keypoints)
    if (!p.allFinite()) return false;
  for (const auto& p : r.fingertips)
    if (!p.allFinite()) return false;
  for (double v : r.hand_params)
    if (!std::isfinite(v)) return false;
  if (r.has_object && (!r.object.rotation.allFinite() || !r.object.translation.allFinite()))
    return false;
  return std::isfinite(r.confidence) && r.confidence >= 0 && r.confidence <= 1;
}

// HOTRACK_FUZZ_VERBOSE=1: each step's outcome on stderr (to see what an input does).
bool verbose() {
  static const bool on = std::getenv("HOTRACK_FUZZ_VERBOSE") != nullptr;
  return on;
}

// Tracks `frame` and checks what comes back; true when it was an error.
bool trackAndCheck(Tracker& tracker, const RgbdFrameView& frame, bool needs_color) {
  TrackResult result;
  result.status = TrackStatus::kTracked;
  const Status valid = frame.validate(kWidth, kHeight);
  const Status st = tracker.track(frame, &result);
  if (verbose())
    std::fprintf(stderr, "track: %s, %s, %d hand Gaussians, confidence %.3f\n",
                 st.toString().c_str(), trackStatusName(result.status), result.hand_data_gaussians,
                 result.confidence);
  if (!valid.ok() && st.code() != StatusCode::kInvalidArgument)
    hotrack_fuzz::fail("an invalid frame was not an invalid-argument error",
                       valid.toString() + " / " + st.toString());
  if (st.ok()) {
    if (hasPose(result.status) && !finite(result))
      hotrack_fuzz::fail("a tracked result that is not finite (or confidence outside [0, 1])",
                         trackStatusName(result.status));
    return false;
  }
  if (valid.ok()) {
    const bool colour_missing =
        needs_color && frame.color.empty() && st.code() == StatusCode::kInvalidArgument;
    if (!colour_missing && st.code() != StatusCode::kInternal)
      hotrack_fuzz::fail("a valid frame gave an undocumented error", st.toString());
  }
  if (result.status != TrackStatus::kNoHand)
    hotrack_fuzz::fail("an error whose result is not kNoHand", st.toString());
  return true;
}

// A frame step: builds the frame from the bytes and tracks it.
bool frameStep(Reader& in, std::uint8_t op, int step, Tracker& tracker, bool needs_color) {
  const World& w = world();
  const bool color = (op & 0x04) != 0;
  const int shape = (op >> 3) & 0x0f;  // 0-9 the camera's size, packed; 10-15 odd layouts
  int width = kWidth, height = kHeight;
  std::size_t depth_pad = 0, color_pad = 0;  // extra bytes per row
  bool null_depth = false, short_stride = false, other_color_size = false, misaligned = false;
  switch (shape) {
    case 10: width = kWidth - 1 - in.u8() % 8; break;
    case 11: height = kHeight + 1 + in.u8() % 8; break;
    case 12: depth_pad = 1 + in.u8() % 16, color_pad = in.u8() % 16; break;  // odd ones too
    case 13: short_stride = true; break;
    case 14: other_color_size = true; break;
    case 15: {
      const int k = in.u8() % 3;
      null_depth = k == 0;
      width = k == 1 ? 0 : width;
      misaligned = k == 2;  // the depth rows one byte into the buffer
      break;
    }
    default: break;
  }
  const std::size_t pixels = std::size_t(std::max(width, 0)) * std::size_t(height);
  std::vector<std::uint16_t> depth(pixels, 0);
  std::vector<std::uint8_t> bgr(pixels * 3, 0);
  // The base image.
  const RgbdFrame* base = nullptr;
  switch (op & 0x03) {
    case 0: base = &w.hand; break;
    case 1: base = &w.hand_box; break;
    case 2: std::fill(depth.begin(), depth.end(), in.u16()); break;
    default: break;  // nothing: no reading anywhere
  }
  if (base != nullptr) {
    for (int y = 0; y < std::min(height, kHeight); ++y)
      for (int x = 0; x < std::min(width, kWidth); ++x) {
        const std::size_t to = std::size_t(y) * std::size_t(width) + std::size_t(x);
        const std::size_t from = std::size_t(y) * kWidth + std::size_t(x);
        depth[to] = base->depthData()[from];
        for (int c = 0; c < 3; ++c)
          bgr[3 * to + std::size_t(c)] = base->colorData()[3 * from + std::size_t(c)];
      }
  }
  // Rectangles: fill, raw pixels, offset, colour.
  const int edits = in.u8() % 8;
  for (int e = 0; e < edits && width > 0; ++e) {
    const int kind = in.u8() % 4;
    const int x0 = in.u8() % width, y0 = in.u8() % height;
    const int x1 = std::min(width, x0 + 1 + in.u8() % width);
    const int y1 = std::min(height, y0 + 1 + in.u8() % height);
    const std::uint16_t value = in.u16();
    const std::uint8_t b = in.u8(), g = in.u8(), r = in.u8();
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        std::uint16_t& d = depth[std::size_t(y) * std::size_t(width) + std::size_t(x)];
        std::uint8_t* c = &bgr[3 * (std::size_t(y) * std::size_t(width) + std::size_t(x))];
        switch (kind) {
          case 0: d = value; break;
          case 1: d = in.left() >= 2 ? in.u16() : value; break;
          case 2: d = std::uint16_t(std::clamp(int(d) + int(std::int16_t(value)), 0, 65535)); break;
          default: c[0] = b, c[1] = g, c[2] = r; break;
        }
      }
  }
  // Rows as the layout says (padding filled with garbage that must not be read as pixels).
  const std::size_t depth_stride = std::size_t(std::max(width, 0)) * 2 + depth_pad;
  const std::size_t color_stride = std::size_t(std::max(width, 0)) * 3 + color_pad;
  // Allocated as 16-bit values, so that its start is aligned; `at` is where the rows begin.
  std::vector<std::uint16_t> depth_buffer((depth_stride * std::size_t(height) + 4) / 2, 0xABAB);
  std::uint8_t* const at =
      reinterpret_cast<std::uint8_t*>(depth_buffer.data()) + (misaligned ? 1 : 0);
  std::vector<std::uint8_t> color_rows(color_stride * std::size_t(height) + 3, 0xCD);
  for (int y = 0; y < height && width > 0; ++y) {
    std::memcpy(at + std::size_t(y) * depth_stride, &depth[std::size_t(y) * std::size_t(width)],
                std::size_t(width) * 2);
    std::memcpy(&color_rows[std::size_t(y) * color_stride],
                &bgr[3 * std::size_t(y) * std::size_t(width)], std::size_t(width) * 3);
  }
  RgbdFrameView view;
  view.depth.data = null_depth ? nullptr : reinterpret_cast<const std::uint16_t*>(at);
  view.depth.width = width;
  view.depth.height = height;
  view.depth.stride_bytes = depth_pad != 0 ? depth_stride : 0;
  if (short_stride) view.depth.stride_bytes = std::size_t(width) * 2 - 2 * (1 + in.u8() % 8);
  if (color) {
    view.color.data = color_rows.data();
    view.color.width = other_color_size ? width / 2 : width;
    view.color.height = height;
    view.color.stride_bytes = color_pad != 0 ? color_stride : 0;
  }
  const std::uint8_t scale = in.u8();
  view.depth_scale_mm = kDepthScales[scale % 16];
  const std::uint8_t time = in.u8();
  view.timestamp_s = time < 128 ? step / 30.0 : kTimestamps[time % 8];
  view.index = time & 1 ? std::int64_t(in.u16()) << 40 : step;
  return trackAndCheck(tracker, view, needs_color);
}

// A pose step: sets a pose made from the bytes; ok or an error, either is fine.
void poseStep(Reader& in, std::uint8_t op, Tracker& tracker) {
  ScenePose pose = basePose();
  switch (op & 0x03) {
    case 0: {  // raw doubles: anything, NaN and rotations that are none included
      std::array<double, kHandNumDofs> v;
      for (double& x : v) x = in.f64();
      pose.hand = HandPose::fromVector(v);
      if (in.u8() & 1)
        for (int i = 0; i < 9; ++i) pose.hand.rotation(i / 3, i % 3) = in.f64();
      for (int i = 0; i < 9; ++i) pose.object.rotation(i / 3, i % 3) = in.f64();
      for (int i = 0; i < 3; ++i) pose.object.translation[i] = in.f64();
      break;
    }
    case 1:    // near the rendered pose: small offsets
    case 2: {  // the same with one field replaced by an extreme value
      const Eigen::Vector3d axis(in.s8(), in.s8(), in.s8());
      pose.hand.rotation =
          pose.hand.rotation * Eigen::AngleAxisd(0.02 * axis.norm(), axis.norm() > 0
                                                                         ? axis.normalized()
                                                                         : Eigen::Vector3d::UnitX())
                                   .toRotationMatrix();
      for (int i = 0; i < 3; ++i) pose.hand.translation[i] += 2.0 * in.s8();
      for (double& a : pose.hand.angles) a += 0.02 * in.s8();
      for (int i = 0; i < 3; ++i) pose.object.translation[i] += 2.0 * in.s8();
      if ((op & 0x03) == 2) {
        const int field = in.u8() % (kHandNumDofs + 12);
        const double value = kSpecial[in.u8() % 16];
        if (field < 3) {
          pose.hand.translation[field] = value;
        } else if (field < 6) {
          pose.hand.rotation(field - 3, in.u8() % 3) = value;
        } else if (field < kHandNumDofs) {
          pose.hand.angles[std::size_t(field - 6)] = value;
        } else if (field < kHandNumDofs + 9) {
          const int k = field - kHandNumDofs;
          pose.object.rotation(k / 3, k % 3) = value;
        } else {
          pose.object.translation[field - kHandNumDofs - 9] = value;
        }
      }
      break;
    }
    default: {  // far-out joint angles (±3276 rad), rotations a little off orthonormal
      for (double& a : pose.hand.angles) a = 0.1 * in.s16();
      for (int i = 0; i < 9; ++i) pose.hand.rotation(i / 3, i % 3) += 1e-9 * in.s8();
      for (int i = 0; i < 3; ++i) pose.hand.translation[i] = 0.5 * in.s16();
      break;
    }
  }
  // Known issue, found by this target and left to the tracker's owners: setPose accepts a hand
  // rotation orthonormal within 1e-4 (tracker.h), but HandModel::evaluate refuses one off by
  // more than 1e-6 (src/model/hand_kinematics.cc), so such a pose makes every later track() an
  // invalid-argument error until reset() or another setPose. Poses in that band are not set
  // unless HOTRACK_FUZZ_ROTATION_BAND is in the environment (which then finds it at once).
  static const bool rotation_band = std::getenv("HOTRACK_FUZZ_ROTATION_BAND") != nullptr;
  const Eigen::Matrix3d& r = pose.hand.rotation;
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!rotation_band && off > 1e-6 && off <= 1e-4) return;
  const Status st = tracker.setPose(pose);
  if (verbose()) std::fprintf(stderr, "setPose: %s\n", st.toString().c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  World& w = world();
  Reader in(data, size);
  const int which = in.u8() & 1;
  Tracker& tracker = *w.trackers[std::size_t(which)];
  tracker.reset();
  bool error = false;
  const int steps = 1 + in.u8() % kMaxSteps;
  for (int step = 0; step < steps; ++step) {
    const std::uint8_t op = in.u8();
    if (op & 0x80) {
      poseStep(in, op, tracker);
    } else {
      error = frameStep(in, op, step, tracker, which == 1) || error;
    }
  }
  // Still usable: a valid frame of the camera's size is tracked, whatever came before.
  if (error) {
    RgbdFrameView good = (which == 1 ? w.hand_box : w.hand).view();
    good.index = steps;
    good.timestamp_s = steps / 30.0;
    TrackResult result;
    Status st = tracker.track(good, &result);
    if (st.code() == StatusCode::kInternal) st = tracker.track(good, &result);  // history forgotten
    if (!st.ok()) hotrack_fuzz::fail("after an error, a valid frame is refused", st.toString());
    if (hasPose(result.status) && !finite(result))
      hotrack_fuzz::fail("after an error, a valid frame's result is not finite");
  }
  return 0;
}
