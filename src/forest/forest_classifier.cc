// The two-layer forest classifier of §3: layer one (hand / arm / background) on every
// foreground pixel, layer two (the parts) on the pixels layer one finds likely to be hand, with
// the part forest of the hand's viewpoint.
#include "hotrack/forest_classifier.h"

#include <dlfcn.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>

#include "core/option_check.h"
#include "forest/forest.h"
#include "forest/forest_engine.h"
#include "forest/forest_frame.h"
#include "forest/forest_io.h"

#ifndef HOTRACK_INSTALLED_FOREST_DIR
#define HOTRACK_INSTALLED_FOREST_DIR ""
#endif
#ifndef HOTRACK_SOURCE_FOREST_DIR
#define HOTRACK_SOURCE_FOREST_DIR ""
#endif

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using internal::Forest;
using internal::ForestDepth;
using internal::ForestLayer;

constexpr int kAnySlot = 4;  // parts_any's slot after the four viewpoints
constexpr const char* kPartFiles[5] = {"parts_front.htf", "parts_back.htf", "parts_thumb.htf",
                                       "parts_little.htf", "parts_any.htf"};
// Layer two runs where layer one gives the hand at least this much: below it the parts cannot
// change the histogram's argmax away from background or arm by much, and skipping them halves
// the work on frames with a long sleeve.
constexpr float kMinHandProbability = 0.1f;

// A left hand is a mirrored right hand: negating the horizontal offsets mirrors every feature.
void mirror(Forest* forest) {
  for (internal::DecisionTree& tree : forest->trees) {
    for (float& u : tree.ux) u = -u;
    for (float& v : tree.vx) v = -v;
  }
}

Expected<Forest> loadChecked(const std::filesystem::path& path, ForestLayer layer, int viewpoint,
                             bool mirrored) {
  Expected<Forest> forest = internal::loadForest(path.string());
  if (!forest) return forest.status();
  if (forest->layer != layer || forest->viewpoint != viewpoint) {
    return Status(StatusCode::kParseError,
                  path.string() + ": holds the " +
                      (forest->layer == ForestLayer::kHandArm ? "hand-arm" : "parts") +
                      " forest of viewpoint " + std::to_string(forest->viewpoint) +
                      ", expected the " + (layer == ForestLayer::kHandArm ? "hand-arm" : "parts") +
                      " forest of viewpoint " + std::to_string(viewpoint));
  }
  if (mirrored) mirror(&*forest);
  return forest;
}

}  // namespace

Status ForestClassifierOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(internal::checkIntRange("forest.threads", threads, 1, 2));
  return Status();
}

// <libdir>/../share/hotrack/forest of the loaded library itself: right wherever the package
// was installed (cmake --install --prefix P may differ from the configured prefix).
static std::string besideLibrary() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&defaultForestDirectory), &info) == 0 ||
      info.dli_fname == nullptr) {
    return "";
  }
  std::error_code ec;
  const std::filesystem::path lib = std::filesystem::canonical(info.dli_fname, ec);
  if (ec) return "";
  return (lib.parent_path().parent_path() / "share" / "hotrack" / "forest").string();
}

std::string defaultForestDirectory() {
  if (const char* env = std::getenv("HOTRACK_FOREST_DIR"); env != nullptr && env[0] != '\0') {
    return env;
  }
  std::error_code ec;
  if (const std::string beside = besideLibrary();
      !beside.empty() && std::filesystem::is_directory(beside, ec)) {
    return beside;
  }
  const std::string installed = HOTRACK_INSTALLED_FOREST_DIR;
  if (!installed.empty() && std::filesystem::is_directory(installed, ec)) return installed;
  return HOTRACK_SOURCE_FOREST_DIR;
}

struct ForestClassifier::Impl {
  ForestClassifierOptions options;
  HandSide side = HandSide::kRight;
  internal::ForestEngine hand_arm;
  std::array<internal::ForestEngine, 5> parts;
  std::optional<HandViewpoint> forced;
  int last_viewpoint = -1;
  long long last_visits = 0;
  // The forearm's frame of the last frame (forearmFrame); identity before the first.
  internal::ProbeFrame forearm;

  // Per-frame scratch, reused.
  std::vector<std::int32_t> xs, ys;  // foreground pixels
  std::vector<float> layer1;         // n × 3
  std::vector<float> likelihood;     // handProbability's layer one, count × 3
  std::vector<std::int32_t> hand_xs, hand_ys;
  std::vector<int> hand_index;           // into xs of each hand pixel
  std::vector<float> layer2, candidate;  // m × 7

  int choosePartForest(const PartClassifierInput& input, const Eigen::Vector3d& centre);
  internal::ProbeFrame forearmFrame(const internal::ForearmCentroids& centroids,
                                    const internal::ForearmCentroids& border,
                                    const PartClassifierInput& input,
                                    const Eigen::Vector3d& centre) const;
  void runParts(int slot, const ForestDepth& depth, std::vector<float>* probs);
};

void ForestClassifier::Impl::runParts(int slot, const ForestDepth& depth,
                                      std::vector<float>* probs) {
  const int m = static_cast<int>(hand_xs.size());
  probs->resize(std::size_t(m) * internal::kPartClasses);
  internal::ForestEngine& engine = parts[std::size_t(slot)];
  ForestDepth turned = depth;
  if (engine.forearmFrame()) turned.frame = forearm;
  last_visits += engine.classify(turned, hand_xs.data(), hand_ys.data(), m, probs->data());
}

// The forearm's frame (forest_frame.h): from layer one's arm and hand, else from the
// foreground on the image's border, else from the previous pose's hand axis (wrist to fingers)
// as projected at the hand's centre, else the last frame's.
internal::ProbeFrame ForestClassifier::Impl::forearmFrame(
    const internal::ForearmCentroids& centroids, const internal::ForearmCentroids& border,
    const PartClassifierInput& input, const Eigen::Vector3d& centre) const {
  if (auto frame = centroids.frame()) return *frame;
  if (auto frame = border.frame(internal::kMinBorderWeight)) return *frame;
  if (input.previous_hand_rotation && centre.z() > 0) {
    const Eigen::Vector3d ahead = centre + 50.0 * input.previous_hand_rotation->col(1);
    if (ahead.z() > 0) {
      const Eigen::Vector2d axis = input.camera.project(ahead) - input.camera.project(centre);
      if (auto frame = internal::frameAlong(axis.x(), axis.y())) return *frame;
    }
  }
  return forearm;
}

int ForestClassifier::Impl::choosePartForest(const PartClassifierInput& input,
                                             const Eigen::Vector3d& centre) {
  if (forced) return static_cast<int>(*forced);
  if (!options.viewpoint_selection) return kAnySlot;
  if (input.previous_hand_rotation) {
    return static_cast<int>(viewpointOf(*input.previous_hand_rotation, centre, side));
  }
  return -1;  // unknown: try all four
}

ForestClassifier::ForestClassifier(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ForestClassifier::~ForestClassifier() = default;

Expected<std::unique_ptr<ForestClassifier>> ForestClassifier::load(
    const ForestClassifierOptions& options, HandSide side) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (side != HandSide::kLeft && side != HandSide::kRight)
    return invalidArgument("forest: unknown hand side " + std::to_string(static_cast<int>(side)));
  const std::filesystem::path dir =
      options.model_dir.empty() ? defaultForestDirectory() : options.model_dir;
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) {
    return Status(StatusCode::kNotFound,
                  "forest model directory '" + dir.string() +
                      "' does not exist (set forest.model_dir or HOTRACK_FOREST_DIR)");
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->side = side;
  const bool mirrored = side == HandSide::kLeft;
  internal::ForestInferenceOptions run_options;
  run_options.threads = options.threads;
  auto runner = internal::ForestRunner::create(run_options);
  if (!runner) return runner.status();
  std::shared_ptr<internal::ForestRunner> shared_runner = std::move(runner).value();
  Expected<Forest> hand_arm =
      loadChecked(dir / "hand_arm.htf", ForestLayer::kHandArm, internal::kAnyViewpoint, mirrored);
  if (!hand_arm) return hand_arm.status();
  HOTRACK_RETURN_IF_ERROR(
      impl->hand_arm.build(*hand_arm, shared_runner).withContext((dir / "hand_arm.htf").string()));
  for (int slot = 0; slot < 5; ++slot) {
    const int viewpoint = slot == kAnySlot ? internal::kAnyViewpoint : slot;
    Expected<Forest> parts =
        loadChecked(dir / kPartFiles[slot], ForestLayer::kParts, viewpoint, mirrored);
    if (!parts) return parts.status();
    HOTRACK_RETURN_IF_ERROR(impl->parts[std::size_t(slot)]
                                .build(*parts, shared_runner)
                                .withContext((dir / kPartFiles[slot]).string()));
  }
  return std::unique_ptr<ForestClassifier>(new ForestClassifier(std::move(impl)));
}

Status ForestClassifier::setHandSide(HandSide side) {
  if (side == impl_->side) return Status();
  auto other = load(impl_->options, side);
  if (!other) return other.status().withContext("forest: setHandSide");
  (*other)->impl_->forced = impl_->forced;
  std::swap(impl_, (*other)->impl_);
  return Status();
}

Status ForestClassifier::handProbability(const float* depth_mm, const CameraIntrinsics& camera,
                                         const int* xs, const int* ys, int count, float* out) {
  if (count < 0)
    return invalidArgument("forest hand probability: count " + std::to_string(count) +
                           " is negative");
  if (count == 0) return Status();
  if (depth_mm == nullptr || xs == nullptr || ys == nullptr || out == nullptr)
    return invalidArgument("forest hand probability: a null depth, pixel or output pointer");
  HOTRACK_RETURN_IF_ERROR(camera.validate().withContext("forest hand probability"));
  for (int i = 0; i < count; ++i) {
    if (xs[i] < 0 || ys[i] < 0 || xs[i] >= camera.width || ys[i] >= camera.height)
      return invalidArgument("forest hand probability: pixel (" + std::to_string(xs[i]) + ", " +
                             std::to_string(ys[i]) + ") is outside the " +
                             std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                             " image");
  }
  Impl& s = *impl_;
  const ForestDepth depth{depth_mm,
                          camera.width,
                          camera.height,
                          static_cast<float>(camera.fx),
                          static_cast<float>(camera.fy),
                          {}};
  s.likelihood.resize(std::size_t(count) * internal::kHandArmClasses);
  s.hand_arm.classify(depth, xs, ys, count, s.likelihood.data());
  for (int i = 0; i < count; ++i)
    out[i] = s.likelihood[std::size_t(i) * internal::kHandArmClasses + 2];
  return Status();
}

Status ForestClassifier::classify(const PartClassifierInput& input, PartHistograms* out) {
  if (out == nullptr) return invalidArgument("forest: null output histograms");
  out->reset(0, 0);
  HOTRACK_RETURN_IF_ERROR(input.validate());
  Impl& s = *impl_;
  const int width = input.camera.width, height = input.camera.height;
  out->reset(width, height);
  s.last_visits = 0;
  s.last_viewpoint = -1;
  const PixelRect& roi = input.roi;
  float* bins = out->writable(roi);

  // The foreground pixels of the roi, and the hand's rough centre for the viewpoint.
  s.xs.clear();
  s.ys.clear();
  const float* depth_mm = input.hand_depth.data;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const float d = depth_mm[std::size_t(y) * width + x];
      if (!(d > 0)) continue;
      s.xs.push_back(x);
      s.ys.push_back(y);
      centre += input.camera.backProject(x, y, d);
    }
  }
  const int n = static_cast<int>(s.xs.size());
  if (input.object_mask != nullptr) {
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
      for (int x = roi.x; x < roi.x + roi.width; ++x) {
        if (input.object_mask[std::size_t(y) * width + x] != 0) {
          bins[(std::size_t(y) * width + x) * kNumPartLabels + std::size_t(PartLabel::kObject)] =
              1.0f;
        }
      }
    }
  }
  if (n == 0) return Status();
  centre /= n;

  const ForestDepth depth{depth_mm,
                          width,
                          height,
                          static_cast<float>(input.camera.fx),
                          static_cast<float>(input.camera.fy),
                          {}};
  s.layer1.resize(std::size_t(n) * internal::kHandArmClasses);
  s.last_visits += s.hand_arm.classify(depth, s.xs.data(), s.ys.data(), n, s.layer1.data());

  s.hand_xs.clear();
  s.hand_ys.clear();
  s.hand_index.clear();
  // The arm's and hand's centroids, and (border) the same hand with the foreground on the
  // image's border standing for the arm.
  internal::ForearmCentroids centroids, border;
  for (int i = 0; i < n; ++i) {
    const float* p = &s.layer1[std::size_t(i) * internal::kHandArmClasses];
    // Layer one's arg-max, as training's labels: the frame is the same estimate.
    const bool arm = p[1] > p[0] && p[1] >= p[2], hand = p[2] > p[0] && p[2] > p[1];
    if (arm) centroids.addArm(s.xs[i], s.ys[i], 1.0);
    if (hand) centroids.addHand(s.xs[i], s.ys[i], 1.0);
    const bool on_border =
        s.xs[i] == 0 || s.ys[i] == 0 || s.xs[i] == width - 1 || s.ys[i] == height - 1;
    if ((arm || hand) && on_border) border.addArm(s.xs[i], s.ys[i], 1.0);
    float* b = bins + (std::size_t(s.ys[i]) * width + s.xs[i]) * kNumPartLabels;
    b[std::size_t(PartLabel::kBackground)] = p[0];
    b[std::size_t(PartLabel::kArm)] = p[1];
    if (p[2] >= kMinHandProbability) {
      s.hand_xs.push_back(s.xs[i]);
      s.hand_ys.push_back(s.ys[i]);
      s.hand_index.push_back(i);
    } else {
      b[std::size_t(PartLabel::kBackground)] += p[2];  // too unlikely to split into parts
    }
  }
  border.hand_w = centroids.hand_w, border.hand_x = centroids.hand_x;
  border.hand_y = centroids.hand_y;
  s.forearm = s.forearmFrame(centroids, border, input, centre);
  const int m = static_cast<int>(s.hand_xs.size());
  if (m == 0) return Status();

  int slot = s.choosePartForest(input, centre);
  if (slot < 0) {
    // No previous pose: the most confident viewpoint forest over the likely hand pixels.
    double best = -1;
    for (int v = 0; v < 4; ++v) {
      s.runParts(v, depth, &s.candidate);
      double confidence = 0;
      for (int j = 0; j < m; ++j) {
        const float* q = &s.candidate[std::size_t(j) * internal::kPartClasses];
        confidence += *std::max_element(q + 1, q + internal::kPartClasses);
      }
      if (confidence > best) {
        best = confidence;
        slot = v;
        std::swap(s.layer2, s.candidate);
      }
    }
  } else {
    s.runParts(slot, depth, &s.layer2);
  }
  s.last_viewpoint = slot;

  for (int j = 0; j < m; ++j) {
    const int i = s.hand_index[std::size_t(j)];
    const float hand = s.layer1[std::size_t(i) * internal::kHandArmClasses + 2];
    const float* q = &s.layer2[std::size_t(j) * internal::kPartClasses];
    float* b = bins + (std::size_t(s.ys[i]) * width + s.xs[i]) * kNumPartLabels;
    b[std::size_t(PartLabel::kBackground)] += hand * q[0];
    for (int c = 1; c < internal::kPartClasses; ++c) {
      b[std::size_t(PartLabel::kPalm) + std::size_t(c - 1)] = hand * q[c];
    }
  }
  return Status();
}

void ForestClassifier::forceViewpoint(std::optional<HandViewpoint> viewpoint) {
  impl_->forced = viewpoint;
}
int ForestClassifier::lastViewpoint() const { return impl_->last_viewpoint; }
void ForestClassifier::forgetLastFrame() {
  impl_->forearm = internal::ProbeFrame();
  impl_->last_viewpoint = -1;
  impl_->last_visits = 0;
}
long long ForestClassifier::lastVisits() const { return impl_->last_visits; }
int ForestClassifier::lastPixels() const { return static_cast<int>(impl_->xs.size()); }
const ForestClassifierOptions& ForestClassifier::options() const { return impl_->options; }
HandSide ForestClassifier::handSide() const { return impl_->side; }

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
