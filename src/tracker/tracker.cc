// The Tracker facade: per-frame state, the stages of architecture.md, the two proposals on two
// threads and the selection of Eq. (2).
#include "hotrack/tracker.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "energy/combined_terms.h"
#include "energy/terms.h"
#include "energy/touch_set.h"
#include "tracker/frame_input.h"
#include "tracker/initialise.h"
#include "tracker/proposal_worker.h"
#include "tracker/scale_estimate.h"
#include "tracker/working_resolution.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using Clock = std::chrono::steady_clock;

// The hand-size measure (measureScale): frames whose wrist-to-fingers axis is within about 37°
// of the view are skipped; data leaves count when within 2.5 σ + this of a model Gaussian.
constexpr double kScaleMaxAxisView = 0.8;
constexpr double kScaleNearMm = 10.0;
constexpr double kScaleMinVisibility = 0.5;
// Arm pixels (every second each way) the initialiser needs to take the arm's direction.
constexpr int kMinArmSamples = 60;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// One proposal: its objective, its optimiser and the terms evaluated for the report. Each
// proposal owns its objects, so the two can run on two threads at once.
struct Proposal {
  std::unique_ptr<CombinedEnergy> objective;
  std::unique_ptr<Optimizer> optimizer;
  AlignmentTerm alignment;
  SemanticTerm semantic;
  JointLimitTerm limits;
  TemporalTerm temporal;
  ContactTerm contact;
  OcclusionTerm occlusion;
  SilhouetteTerm silhouette;
  HandSilhouetteTerm hand_silhouette;
  DataCoverageTerm coverage;
  ScenePose pose;
  OptimizerReport report;
  ProposalEnergies energies;
  double similarity = 0;  // cosine of data and model mixtures at the optimum
  Status status;
  // Terms added with Tracker::addEnergyTerm: this proposal's own objects, evaluated at its
  // optimum for the reported energies (the objective holds another object of each).
  struct UserTerm {
    std::unique_ptr<EnergyTerm> term;
    double weight = 0;
    EnergyTermPlacement where;
  };
  std::vector<UserTerm> user_terms;

  explicit Proposal(const EnergyOptions& options)
      : alignment(options), semantic(options), coverage(options) {}
};

}  // namespace

struct Tracker::Impl {
  TrackerOptions options;
  HandModel hand_model;
  ObjectModel object_model;
  std::shared_ptr<PartClassifier> classifier;

  // The camera the input stage works at (options.camera reduced by working_width).
  CameraIntrinsics camera;
  // Stages 1–4 and the silhouette: one frame in, one FrameInput out.
  internal::FrameInputStage frame_input;
  // The same at the full camera, for the frames an initialisation starts from when frames are
  // reduced (TrackerOptions::full_resolution_init); configured only then.
  internal::FrameInputStage full_input;
  bool use_full_input = false;
  // This frame's input: frame_input at the working camera, or full_input at the full camera
  // on an initialisation frame. Everything after the frame-input stage reads it, and its
  // camera (active->camera()).
  const internal::FrameInputStage* active = &frame_input;

  VisibilityMap visibility;
  internal::TouchSet touches;
  HandKinematics kinematics;
  std::vector<IsotropicGaussian> object_gaussians;

  std::unique_ptr<Proposal> proposals[2];
  std::unique_ptr<CombinedEnergy> init_search, init_val;
  std::unique_ptr<Optimizer> screen_optimizer, init_optimizer, refine_optimizer;
  std::unique_ptr<internal::ProposalWorker> worker;
  std::function<void()> worker_job;

  internal::HandScaleEstimate scale_estimate;

  bool initialised = false;
  bool object_initialised = false;
  int poor_frames = 0;
  ScenePose previous, before_previous;
  EnergyInputs inputs;

  Status build();
  Status trackFrame(const RgbdFrameView& frame, TrackResult* result);
  void runProposal(int k);
  void fillInitWorkspace(internal::InitWorkspace* ws);
  Status visibilityAndTouchesAt(internal::InitWorkspace& ws, const ScenePose& pose);
  void useTouches(TrackResult* result);
  void fillEnergies(Proposal& p);
  void fillResult(const ScenePose& pose, TrackResult* result);
  Status measureScale(const ScenePose& best);
  HandRegionHint handRegionHint();
  // The stages of trackFrame after the frame-input stage, in order.
  void noHand(TrackResult* result);
  Status initialiseStage(internal::InitWorkspace& ws, bool has_object, TrackStatus* status,
                         TrackResult* result);
  Status visibilityStage(internal::InitWorkspace& ws, TrackResult* result);
  Status optimiseStage(internal::InitWorkspace& ws, bool has_object, int* chosen,
                       TrackResult* result);
  Status historyStage(TrackStatus status, int chosen, TrackResult* result);
};

// What the hand finder knows before the frame: the hand's size, and while tracking the last
// pose's hand centre and object centre.
HandRegionHint Tracker::Impl::handRegionHint() {
  HandRegionHint hint;
  hint.scale = hand_model.scale();
  if (initialised && hand_model.evaluate(previous.hand, &kinematics, false).ok()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const IsotropicGaussian& g : kinematics.gaussians) sum += g.mean.cast<double>();
    hint.centre_mm = sum / double(kinematics.gaussians.size());
    hint.has_centre = hint.centre_mm.allFinite() && hint.centre_mm.z() > 0;
  }
  if (initialised && object_initialised && !object_model.empty()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const IsotropicGaussian& g : object_model.localGaussians()) sum += g.mean.cast<double>();
    hint.object_centre_mm = previous.object * (sum / double(object_model.localGaussians().size()));
    hint.has_object_centre = hint.object_centre_mm.allFinite() && hint.object_centre_mm.z() > 0;
  }
  return hint;
}

Status Tracker::Impl::build() {
  const int reduction = internal::reductionFactor(options.camera, options.working_width);
  camera = internal::reducedCamera(options.camera, reduction);
  frame_input.configure(options, camera, reduction);
  use_full_input = reduction > 1 && options.full_resolution_init;
  if (use_full_input) full_input.configure(options, options.camera, 1);
  active = &frame_input;
  for (int k = 0; k < 2; ++k) {
    proposals[k] = std::make_unique<Proposal>(options.energy);
    auto objective = CombinedEnergy::create(k == 0 ? EnergyKind::kAlign : EnergyKind::kLabel,
                                            options.weights, options.energy);
    HOTRACK_RETURN_IF_ERROR(objective.status());
    proposals[k]->objective = std::move(objective).value();
    auto optimizer = Optimizer::create(options.optimizer);
    HOTRACK_RETURN_IF_ERROR(optimizer.status());
    proposals[k]->optimizer = std::move(optimizer).value();
  }
  // The initialiser's brief searches leave E_d out: with it they picked an upside-down hand
  // on one of the six generated sequences (docs/accuracy.md, 2026-12-24); the frames after
  // the initialisation then use it.
  EnergyWeights search_weights = options.weights;
  search_weights.coverage = 0;
  auto search = CombinedEnergy::create(EnergyKind::kLabel, search_weights, options.energy);
  HOTRACK_RETURN_IF_ERROR(search.status());
  init_search = std::move(search).value();
  auto val = CombinedEnergy::create(EnergyKind::kVal, options.weights, options.energy);
  HOTRACK_RETURN_IF_ERROR(val.status());
  init_val = std::move(val).value();
  OptimizerOptions init_options = options.optimizer;
  init_options.iterations = options.init.iterations;
  auto init_opt = Optimizer::create(init_options);
  HOTRACK_RETURN_IF_ERROR(init_opt.status().withContext("init"));
  init_optimizer = std::move(init_opt).value();
  if (options.init.screen_iterations > 0) {
    init_options.iterations = options.init.screen_iterations;
    auto screen = Optimizer::create(init_options);
    HOTRACK_RETURN_IF_ERROR(screen.status().withContext("init"));
    screen_optimizer = std::move(screen).value();
  }
  if (options.init.refine_iterations > 0) {
    init_options.iterations = options.init.refine_iterations;
    auto refine = Optimizer::create(init_options);
    HOTRACK_RETURN_IF_ERROR(refine.status().withContext("init"));
    refine_optimizer = std::move(refine).value();
  }
  if (options.two_threads && options.proposals == ProposalMode::kBoth) {
    worker = std::make_unique<internal::ProposalWorker>();
    worker_job = [this] { runProposal(1); };
  }
  return Status();
}

void Tracker::Impl::fillInitWorkspace(internal::InitWorkspace* ws) {
  const bool has_object = !object_model.empty();
  ws->hand_model = &hand_model;
  ws->object_model = has_object ? &object_model : nullptr;
  ws->hand_data = &active->input().handData();
  ws->object_data = has_object ? &active->input().objectData() : nullptr;
  ws->camera = active->camera();
  ws->visibility_options = options.visibility;
  ws->data_self_overlap = active->input().data_self_overlap;
  ws->search_energy = init_search.get();
  ws->val_energy = init_val.get();
  ws->screen = screen_optimizer.get();
  ws->search = init_optimizer.get();
  ws->refine = refine_optimizer.get();
  ws->visibility = &visibility;
  ws->kinematics = &kinematics;
  ws->object_gaussians = &object_gaussians;
}

// Visibility f_i, f̂_i and the touch set at `pose` (§5, §7); options.touch as create()
// validated it.
Status Tracker::Impl::visibilityAndTouchesAt(internal::InitWorkspace& ws, const ScenePose& pose) {
  HOTRACK_RETURN_IF_ERROR(internal::computeVisibility(ws, pose));
  return touches.update(hand_model, kinematics, object_gaussians.data(),
                        static_cast<int>(object_gaussians.size()), options.touch);
}

// The energies' inputs and the result take the touch set as it is now.
void Tracker::Impl::useTouches(TrackResult* result) {
  inputs.touches = touches.constraints().data();
  inputs.touch_count = static_cast<int>(touches.constraints().size());
  result->touches = inputs.touch_count;
}

void Tracker::Impl::runProposal(int k) {
  Proposal& p = *proposals[k];
  p.pose = previous;
  p.status = p.optimizer->minimize(*p.objective, inputs, &p.pose, &p.report);
  if (!p.status.ok()) {
    // The error a term of the user's recorded says more than the optimiser's "not finite".
    if (!p.objective->lastStatus().ok()) p.status = p.objective->lastStatus();
    return;
  }
  fillEnergies(p);
}

void Tracker::Impl::fillEnergies(Proposal& p) {
  ProposalEnergies& e = p.energies;
  const EnergyWeights& w = options.weights;
  auto value = [&](EnergyTerm& term) {
    double v = 0;
    const Status s = term.evaluate(inputs, p.pose, &v, nullptr);
    if (!s.ok() && p.status.ok()) p.status = s;
    return v;
  };
  e.alignment = value(p.alignment);
  const AlignmentTerm::Parts& parts = p.alignment.lastParts();
  p.similarity =
      parts.data > 0 && parts.model > 0 ? parts.cross / std::sqrt(parts.data * parts.model) : 0.0;
  e.semantic = value(p.semantic);
  e.joint_limits = value(p.limits);
  e.temporal = value(p.temporal);
  e.contact = value(p.contact);
  e.occlusion = value(p.occlusion);
  e.silhouette = value(p.silhouette);
  e.hand_silhouette = value(p.hand_silhouette);
  e.coverage = w.coverage > 0 ? value(p.coverage) : 0.0;
  // The sums as CombinedEnergy::create makes them (energy/combined_terms.h).
  std::array<double, internal::kEnergyTermKinds> values{};
  values[std::size_t(EnergyTermKind::kAlignment)] = e.alignment;
  values[std::size_t(EnergyTermKind::kSemantic)] = e.semantic;
  values[std::size_t(EnergyTermKind::kJointLimits)] = e.joint_limits;
  values[std::size_t(EnergyTermKind::kTemporal)] = e.temporal;
  values[std::size_t(EnergyTermKind::kContact)] = e.contact;
  values[std::size_t(EnergyTermKind::kOcclusion)] = e.occlusion;
  values[std::size_t(EnergyTermKind::kSilhouette)] = e.silhouette;
  values[std::size_t(EnergyTermKind::kHandSilhouette)] = e.hand_silhouette;
  values[std::size_t(EnergyTermKind::kCoverage)] = e.coverage;
  e.align = internal::combinedValue(EnergyKind::kAlign, w, values);
  e.label = internal::combinedValue(EnergyKind::kLabel, w, values);
  e.val = internal::combinedValue(EnergyKind::kVal, w, values);
  for (Proposal::UserTerm& u : p.user_terms) {
    double v = 0;
    Status s = u.term->evaluate(inputs, p.pose, &v, nullptr);
    if (s.ok() && !std::isfinite(v)) {
      s = Status(StatusCode::kInvalidArgument,
                 std::string("energy term '") + u.term->name() + "': the value is not finite");
    }
    if (!s.ok() && p.status.ok()) p.status = s;
    if (u.where.align) e.align += u.weight * v;
    if (u.where.label) e.label += u.weight * v;
    if (u.where.val) e.val += u.weight * v;
  }
  e.evaluations = p.report.evaluations;
}

void Tracker::Impl::fillResult(const ScenePose& pose, TrackResult* result) {
  result->hand = pose.hand;
  result->hand_params = pose.hand.toVector();
  if (hand_model.evaluate(pose.hand, &kinematics, false).ok()) {
    result->keypoints = kinematics.keypoints;
    for (int f = 0; f < kHandNumFingers; ++f)
      result->fingertips[std::size_t(f)] = kinematics.fingertip(static_cast<HandFinger>(f));
  }
  result->has_object = !object_model.empty() && object_initialised;
  result->object = pose.object;
  result->corners = {};
  if (result->has_object) result->corners = object_model.cornersInCamera(pose.object);
}

// One frame's measure of the hand's size: the hand data's extent along the hand's own axis
// (wrist to fingers) against the posed model's (its visible Gaussians' centres ± σ), times the
// model's scale. Curled fingers shorten both alike; what hides part of the hand shortens the
// data only, which the estimate's upper quantile allows for. Both ends are taken from the data
// because a fit of a hand of the wrong size slides along its axis: its wrist or palm centre is
// no fixed point. The energies were no guide: E_val and both objectives fall with the hand's
// size (dev sequences, seed 31: estimates 0.5–0.95 for true 0.94–1.08). Frames whose fingers
// point along the view are skipped. At most hand_scale_step from the scale a frame.
Status Tracker::Impl::measureScale(const ScenePose& best) {
  HOTRACK_RETURN_IF_ERROR(hand_model.evaluate(best.hand, &kinematics, false));
  const Eigen::Vector3d axis = best.hand.rotation.col(1);
  const Eigen::Vector3d view = kinematics.keypoints[0].normalized();
  if (std::abs(axis.dot(view)) > kScaleMaxAxisView) return Status();
  // The model's extent over its visible Gaussians only (f_i of this frame's visibility pass):
  // fingertips behind the object have no data to reach.
  double model_low = 1e300, model_high = -1e300;
  const float* visible = visibility.visibility().data();
  for (int g = 0; g < kHandNumGaussians; ++g) {
    if (visible[g] < kScaleMinVisibility) continue;
    const IsotropicGaussian& m = kinematics.gaussians[std::size_t(g)];
    model_low = std::min(model_low, m.mean.dot(axis) - m.sigma);
    model_high = std::max(model_high, m.mean.dot(axis) + m.sigma);
  }
  // The data's extent: the third farthest leaf near the model at each end (a stray leaf or two
  // aside).
  const DataMixture& data = active->input().handData();
  std::array<double, 3> high = {-1e300, -1e300, -1e300}, low = {-1e300, -1e300, -1e300};
  for (int i = 0; i < data.size(); ++i) {
    const Eigen::Vector3d p(data.x()[i], data.y()[i], data.z()[i]);
    bool near = false;
    for (const IsotropicGaussian& g : kinematics.gaussians) {
      const double reach = 2.5 * g.sigma + kScaleNearMm;
      if ((p - g.mean).squaredNorm() <= reach * reach) {
        near = true;
        break;
      }
    }
    if (!near) continue;
    const double y = p.dot(axis);
    if (y > high[0]) {
      high[0] = y;
      std::sort(high.begin(), high.end());
    }
    if (-y > low[0]) {
      low[0] = -y;
      std::sort(low.begin(), low.end());
    }
  }
  const double data_length = high[0] + low[0], model_length = model_high - model_low;
  if (!(data_length > 20.0) || !(model_length > 20.0)) return Status();
  const double s0 = hand_model.scale(), step = options.hand_scale_step;
  const double measured =
      std::clamp(s0 * data_length / model_length, s0 * (1 - step), s0 * (1 + step));
  const double next = std::clamp(scale_estimate.add(measured), 0.3, 3.0);
  if (std::abs(next - s0) > 1e-6 * s0) {
    HandModelSpec spec = hand_model.spec();
    spec.scale = next;
    auto model = HandModel::create(spec);
    HOTRACK_RETURN_IF_ERROR(model.status());
    hand_model = std::move(model).value();
  }
  return Status();
}

// The frame without a hand: keep the last pose, re-initialise when it comes back (§8 "fast
// recovery"). The object is searched for again too: it may have moved while the hand was away.
void Tracker::Impl::noHand(TrackResult* result) {
  result->status = TrackStatus::kNoHand;
  initialised = false;
  poor_frames = 0;
  fillResult(previous, result);
  object_initialised = false;
  result->confidence = 0;
}

// Automatic initialisation from the frame alone: the object when it is not tracked, then the
// hand (and both again) when the hand is not. ms.initialize stays 0 on tracked frames.
Status Tracker::Impl::initialiseStage(internal::InitWorkspace& ws, bool has_object,
                                      TrackStatus* status, TrackResult* result) {
  const internal::FrameInput& in = active->input();
  const Clock::time_point t = Clock::now();
  if (has_object && !object_initialised && !in.objectData().empty()) {
    HOTRACK_RETURN_IF_ERROR(internal::searchObjectPose(ws, &previous.object));
    before_previous.object = previous.object;
    object_initialised = true;
    result->ms.initialize = msSince(t);
  }
  if (!initialised) {
    ws.has_arm = internal::armCentroid(in, active->camera(), &ws.arm_centroid) >= kMinArmSamples;
    ScenePose best;
    double best_val = 0;
    HOTRACK_RETURN_IF_ERROR(
        internal::initialiseScene(options.init, ws, previous.object, &best, &best_val));
    previous = before_previous = best;
    touches.clear();
    initialised = true;
    poor_frames = 0;
    *status = TrackStatus::kInitialized;
    result->ms.initialize = msSince(t);
  }
  return Status();
}

// 5: visibility f_i, f̂_i and the touch set at the last pose (§5, §7), and the energies'
// inputs of this frame.
Status Tracker::Impl::visibilityStage(internal::InitWorkspace& ws, TrackResult* result) {
  const Clock::time_point t = Clock::now();
  HOTRACK_RETURN_IF_ERROR(visibilityAndTouchesAt(ws, previous));
  inputs = internal::workspaceInputs(ws, previous, before_previous);
  inputs.occlusion_weights = visibility.occlusionWeights().data();
  useTouches(result);
  const internal::FrameInput& in = active->input();
  if (in.silhouette_px != nullptr) {
    inputs.silhouette_distance_px = in.silhouette_px;
    inputs.silhouette_camera = active->camera();
  }
  result->ms.visibility += msSince(t);
  return Status();
}

// 6: the proposals, concurrently, the selection of Eq. (2) and the object's quarter turns.
// Returns the chosen proposal's index in *chosen.
Status Tracker::Impl::optimiseStage(internal::InitWorkspace& ws, bool has_object, int* chosen,
                                    TrackResult* result) {
  const Clock::time_point t = Clock::now();
  const bool run0 = options.proposals != ProposalMode::kLabelOnly;
  const bool run1 = options.proposals != ProposalMode::kAlignOnly;
  if (run0 && run1 && worker) {
    worker->start(worker_job);
    runProposal(0);
    worker->wait();
  } else {
    if (run0) runProposal(0);
    if (run1) runProposal(1);
  }
  for (int k = 0; k < 2; ++k) {
    const bool ran = k == 0 ? run0 : run1;
    if (ran)
      HOTRACK_RETURN_IF_ERROR(proposals[k]->status.withContext("proposal " + std::to_string(k)));
  }
  *chosen = run0 ? 0 : 1;
  if (run0 && run1 &&
      proposals[1]->energies.val < options.label_preference * proposals[0]->energies.val) {
    *chosen = 1;
  }
  for (int k = 0; k < 2; ++k) {
    const bool ran = k == 0 ? run0 : run1;
    if (ran) result->proposals[std::size_t(k)] = proposals[k]->energies;
  }
  result->chosen_proposal = *chosen;
  ScenePose& best = proposals[*chosen]->pose;
  result->object_turned = false;
  if (has_object && options.object_turns) {
    HOTRACK_RETURN_IF_ERROR(internal::turnObjectIfBetter(
        ws, options.object_turn_margin, options.object_turn_min_difference, previous.object, &best,
        &result->object_turned));
    if (result->object_turned) {
      // The turn lands the box on its right face but only roughly (its centre is moved along
      // the view by a guess); the chosen proposal's optimiser settles it this frame rather
      // than the next, whose start would otherwise be the rough pose. The visibility is the
      // turned box's: the last pose's hides the faces now in view. The touches are made anew:
      // the old ones name Gaussians of the faces the turn moved away. E_t predicts the object
      // at rest in its turned orientation (where it was: the turn's shift of the centre is a
      // guess), not the turn continued or undone.
      touches.clear();
      HOTRACK_RETURN_IF_ERROR(visibilityAndTouchesAt(ws, best));
      useTouches(result);
      inputs.previous.object.rotation = best.object.rotation;
      inputs.before_previous.object = inputs.previous.object;
      Proposal& p = *proposals[*chosen];
      HOTRACK_RETURN_IF_ERROR(p.optimizer->minimize(*p.objective, inputs, &p.pose, &p.report)
                                  .withContext("proposal " + std::to_string(*chosen)));
      fillEnergies(p);
      HOTRACK_RETURN_IF_ERROR(p.status.withContext("proposal " + std::to_string(*chosen)));
      result->proposals[std::size_t(*chosen)] = p.energies;
    }
  }
  result->ms.optimize = msSince(t);
  return Status();
}

// 7: confidence, loss, the hand's size (timed with the optimisation), history, the result.
Status Tracker::Impl::historyStage(TrackStatus status, int chosen, TrackResult* result) {
  const ScenePose& best = proposals[chosen]->pose;
  result->confidence = std::clamp(proposals[chosen]->similarity, 0.0, 1.0);
  if (options.estimate_hand_scale && !scale_estimate.frozen() && status == TrackStatus::kTracked &&
      result->confidence >= options.hand_scale_min_confidence) {
    const Clock::time_point t = Clock::now();
    HOTRACK_RETURN_IF_ERROR(measureScale(best).withContext("hand scale"));
    result->ms.optimize += msSince(t);
  }
  if (result->confidence < options.lost_confidence) {
    ++poor_frames;
  } else {
    poor_frames = 0;
  }
  if (poor_frames >= options.lost_frames) {
    status = TrackStatus::kLost;
    initialised = false;
    poor_frames = 0;
  }
  before_previous = previous;
  if (result->object_turned) before_previous.object = best.object;  // no turning velocity
  previous = best;
  result->status = status;
  fillResult(best, result);
  result->hand_scale = hand_model.scale();
  result->hand_scale_frozen = !options.estimate_hand_scale || scale_estimate.frozen();
  if (status == TrackStatus::kLost) object_initialised = false;  // re-initialise it as well
  return Status();
}

// The frame path of architecture.md: each stage entered once, in order, each timed in
// result->ms (the frame-input stage times its own parts).
Status Tracker::Impl::trackFrame(const RgbdFrameView& full_frame, TrackResult* result) {
  const Clock::time_point start = Clock::now();
  result->ms = StageTimes();
  result->frame_index = full_frame.index;
  result->proposals = {};
  result->touches = 0;
  result->object_turned = false;
  // The frame's one check: the stages after it take it as valid (and options as create()
  // validated them), through the unchecked entry points of gmm/unchecked.h.
  HOTRACK_RETURN_IF_ERROR(
      full_frame.validate(options.camera.width, options.camera.height).withContext("frame"));
  // 1–4: the frame-input stage (the hand found from its last centre while tracking).
  const bool has_object = !object_model.empty();
  HOTRACK_RETURN_IF_ERROR(frame_input.run(
      full_frame, handRegionHint(),
      initialised ? std::optional<Eigen::Matrix3d>(previous.hand.rotation) : std::nullopt,
      has_object, classifier.get(), &result->ms));
  active = &frame_input;
  const internal::FrameInput& in = frame_input.input();
  if (!in.mixtures.ok() && in.mixtures.code() != StatusCode::kNotFound) return in.mixtures;
  if (in.hand_switched) initialised = false;  // another candidate outscored it: start there
  // An initialisation at the working resolution is worse than at the full one on real frames
  // (SR305: 36.4 against 14.0 px from one frame) while tracking from a pose is not: the frame
  // an initialisation starts from goes through the input stage at the full camera too, and
  // the initialisation and this frame's optimisation read that.
  if (use_full_input && !initialised && in.has_hand) {
    HOTRACK_RETURN_IF_ERROR(full_input
                                .run(full_frame, handRegionHint(), std::nullopt, has_object,
                                     classifier.get(), &result->ms)
                                .withContext("full-resolution input"));
    const internal::FrameInput& full = full_input.input();
    if (!full.mixtures.ok() && full.mixtures.code() != StatusCode::kNotFound) return full.mixtures;
    if (full.has_hand) active = &full_input;
  }
  result->hand_data_gaussians = active->input().handData().size();
  result->object_data_gaussians = active->input().objectData().size();
  if (!in.has_hand) {
    noHand(result);
    result->ms.total = msSince(start);
    return Status();
  }

  internal::InitWorkspace ws;
  fillInitWorkspace(&ws);
  TrackStatus status = TrackStatus::kTracked;
  HOTRACK_RETURN_IF_ERROR(initialiseStage(ws, has_object, &status, result));
  HOTRACK_RETURN_IF_ERROR(visibilityStage(ws, result));
  int chosen = 0;
  HOTRACK_RETURN_IF_ERROR(optimiseStage(ws, has_object, &chosen, result));
  HOTRACK_RETURN_IF_ERROR(historyStage(status, chosen, result));
  result->ms.total = msSince(start);
  return Status();
}

// ---- Tracker ----

Tracker::Tracker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Tracker::~Tracker() = default;

Expected<std::unique_ptr<Tracker>> Tracker::create(const TrackerOptions& options) {
  // Every option, the working camera included, is validated here, once for the tracker's life
  // (the factories below check their parts again, once each): the frame path calls the
  // stages' unchecked entry points (gmm/unchecked.h, internal::TouchSet).
  HOTRACK_RETURN_IF_ERROR(options.validate());
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  auto model = HandModel::defaultModel(options.hand_side, options.hand_scale);
  HOTRACK_RETURN_IF_ERROR(model.status());
  impl->hand_model = *model;
  impl->scale_estimate.reset(options.hand_scale);
  if (options.object.shape != ObjectShape::kNone) {
    auto object = ObjectModel::fromShape(options.object);
    if (!object) return object.status().withContext("tracker.object");
    impl->object_model = std::move(object).value();
  }
  HOTRACK_RETURN_IF_ERROR(impl->build());
  if (options.part_classifier == PartClassifierChoice::kForest) {
    auto classifier = ForestClassifier::load(options.forest, options.hand_side);
    if (!classifier) return classifier.status().withContext("tracker.forest");
    impl->classifier = std::move(*classifier);
  }
  impl->frame_input.warmUp(impl->classifier.get());
  if (impl->use_full_input) impl->full_input.warmUp(impl->classifier.get());
  return std::unique_ptr<Tracker>(new Tracker(std::move(impl)));
}

Status Tracker::track(const RgbdFrameView& frame, TrackResult* result) {
  if (result == nullptr) return invalidArgument("track: result is null");
  const Status s = impl_->trackFrame(frame, result);
  if (!s.ok()) {
    // A bad frame changes nothing: the history stays as it was before this call. A failure
    // of the tracker's own (an energy or the optimiser not finite from the history) would
    // fail every later frame the same way, so the history is dropped and the next frame
    // initialises.
    result->status = TrackStatus::kNoHand;
    result->ms.total = 0;
    if (s.code() == StatusCode::kInternal) reset();
  }
  return s;
}

void Tracker::reset() {
  impl_->initialised = false;
  impl_->object_initialised = false;
  impl_->poor_frames = 0;
  impl_->touches.clear();
  impl_->previous = impl_->before_previous = ScenePose();
}

namespace {

// A rotation matrix: orthonormal to float precision, determinant +1.
bool isRotation(const Eigen::Matrix3d& r) {
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-4 &&
         r.determinant() > 0;
}

// In front of the camera and within reach of the depth range (twice its far end), so that a
// pose the tracker starts from can be seen at all.
Status checkPlacement(const char* what, const Eigen::Vector3d& t, double far_mm) {
  if (t.z() > 0 && t.norm() <= 2 * far_mm) return Status();
  return invalidArgument(std::string("setPose: the ") + what + "'s translation (" +
                         std::to_string(t.x()) + ", " + std::to_string(t.y()) + ", " +
                         std::to_string(t.z()) + ") mm is not in front of the camera within " +
                         std::to_string(2 * far_mm) + " mm (twice input.depth.far_mm)");
}

}  // namespace

Status Tracker::setPose(const ScenePose& pose) {
  if (!pose.finite()) return invalidArgument("setPose: the pose is not finite");
  if (!isRotation(pose.hand.rotation))
    return invalidArgument("setPose: the hand's rotation is not a rotation matrix");
  if (!isRotation(pose.object.rotation))
    return invalidArgument("setPose: the object's rotation is not a rotation matrix");
  const double far_mm = impl_->options.input.depth.far_mm;
  HOTRACK_RETURN_IF_ERROR(checkPlacement("hand", pose.hand.translation, far_mm));
  if (!impl_->object_model.empty())
    HOTRACK_RETURN_IF_ERROR(checkPlacement("object", pose.object.translation, far_mm));
  reset();
  impl_->previous = impl_->before_previous = pose;
  impl_->initialised = true;
  impl_->object_initialised = true;
  return Status();
}

Status Tracker::setHandModel(const HandModel& model) {
  if (auto* forest = dynamic_cast<ForestClassifier*>(impl_->classifier.get())) {
    HOTRACK_RETURN_IF_ERROR(forest->setHandSide(model.side()).withContext("setHandModel"));
  }
  impl_->hand_model = model;
  impl_->scale_estimate.reset(model.scale());
  reset();
  return Status();
}

void Tracker::setObjectModel(const ObjectModel& model) {
  impl_->object_model = model;
  reset();
}

void Tracker::setPartClassifier(std::shared_ptr<PartClassifier> classifier) {
  impl_->classifier = std::move(classifier);
}

Status Tracker::addEnergyTerm(const EnergyTermFactory& factory, double weight,
                              const EnergyTermPlacement& where) {
  if (!factory) return invalidArgument("addEnergyTerm: the factory is empty");
  if (!(std::isfinite(weight) && weight >= 0.0 && weight <= kMaxEnergyWeight)) {
    return invalidArgument("addEnergyTerm: weight = " + std::to_string(weight) +
                           ": must be finite and >= 0, at most 1e6 (as every weight)");
  }
  const bool tracking = where.align || where.label || where.val;
  if (!tracking && !where.initialize) {
    return invalidArgument("addEnergyTerm: the placement selects no energy");
  }
  if (weight == 0.0) return Status();
  Impl& m = *impl_;
  // Every object is made before any is added: a factory that fails leaves the tracker unchanged.
  std::vector<std::pair<CombinedEnergy*, std::unique_ptr<EnergyTerm>>> made;
  if (where.align) made.emplace_back(m.proposals[0]->objective.get(), nullptr);
  if (where.label) made.emplace_back(m.proposals[1]->objective.get(), nullptr);
  if (where.initialize) {
    made.emplace_back(m.init_search.get(), nullptr);
    made.emplace_back(m.init_val.get(), nullptr);
  }
  if (tracking) made.emplace_back(nullptr, nullptr);  // the proposals' report objects
  if (tracking) made.emplace_back(nullptr, nullptr);
  for (auto& slot : made) {
    slot.second = factory();
    if (slot.second == nullptr) return invalidArgument("addEnergyTerm: the factory returned null");
  }
  int report = 0;
  for (auto& slot : made) {
    if (slot.first != nullptr) {
      HOTRACK_RETURN_IF_ERROR(slot.first->add(std::move(slot.second), weight));
    } else {
      m.proposals[report++]->user_terms.push_back({std::move(slot.second), weight, where});
    }
  }
  return Status();
}

const TrackerOptions& Tracker::options() const { return impl_->options; }
const HandModel& Tracker::handModel() const { return impl_->hand_model; }
const ObjectModel& Tracker::objectModel() const { return impl_->object_model; }
const InputPipeline& Tracker::lastInput() const { return impl_->frame_input.pipeline(); }
const CameraIntrinsics& Tracker::workingCamera() const { return impl_->camera; }
RgbdFrameView Tracker::lastReducedFrame() const { return impl_->frame_input.lastReducedFrame(); }
const VisibilityMap& Tracker::lastVisibility() const { return impl_->visibility; }
const PartHistograms& Tracker::lastPartHistograms() const {
  return impl_->frame_input.histograms();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
