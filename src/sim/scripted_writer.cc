// Writing the scripted benchmark sequences: render each frame, decide the ground truth's
// visibility from the noise-free depth, add the sensor noise, write through SequenceWriter.
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "hotrack/synth.h"
#include "sim/distractors.h"
#include "sim/scripted_geometry.h"
#include "sim/synth_random.h"
#include "core/number_text.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

// Stream identifiers of deriveSeed, so that no two uses of the user's seed coincide.
constexpr std::uint64_t kBenchmarkNoiseStream = 0x4245'4E43'484E'0000ull;  // + kind
constexpr std::uint64_t kBenchmarkClutterStream = 0x4245'4E43'484E'1000ull;  // + kind

}  // namespace

Status BenchmarkOptions::validate() const {
  if (frames < 0 || frames > 100000)
    return invalidArgument("frames = " + std::to_string(frames) +
                           ": must be 0 (the script's length) or 1 to 100000");
  if (!std::isfinite(fps) || fps < 1 || fps > 240)
    return invalidArgument("fps = " + internal::numberText(fps) + ": must be in [1, 240]");
  if (!(hand_scale == 0.0 || (hand_scale >= 0.5 && hand_scale <= 2.0)))
    return invalidArgument("hand_scale = " + internal::numberText(hand_scale) +
                           ": must be 0 (the script's own) or in [0.5, 2]");
  HOTRACK_RETURN_IF_ERROR(camera.validate());
  if (noise) {
    const Status s = noise_options.validate();
    if (!s.ok()) return s;
  }
  return Status();
}

std::vector<std::string> benchmarkExtraColumns() {
  std::vector<std::string> names = {"hand_tx", "hand_ty", "hand_tz",
                                    "hand_rx", "hand_ry", "hand_rz"};
  for (int i = 0; i < kHandNumAngles; ++i)
    names.push_back(std::string("hand_") + handDofName(kHandNumGlobalDofs + i));
  for (const char* n :
       {"object_qw", "object_qx", "object_qy", "object_qz", "object_tx", "object_ty", "object_tz"})
    names.push_back(n);
  return names;
}

Expected<AnnotatedPoints> benchmarkGroundTruthRow(
    const HandModel& hand_model, const BenchmarkFrameState& state, const ObjectShapeSpec& object,
    const CameraIntrinsics& camera, const std::uint16_t* rendered_depth_mm, std::int64_t frame) {
  HandKinematics kin;
  HOTRACK_RETURN_IF_ERROR(hand_model.evaluate(state.hand_pose, &kin, false));
  AnnotatedPoints row;
  row.frame = frame;
  auto shown = [&](const Eigen::Vector3d& p) {
    return rendered_depth_mm == nullptr || internal::pointVisible(camera, rendered_depth_mm, p);
  };
  for (int f = 0; f < kNumFingertips; ++f) {
    const Eigen::Vector3d& tip = kin.fingertip(static_cast<HandFinger>(f));
    if (shown(tip)) row.fingertips[f] = tip;
  }
  const auto corners = objectCornersLocal(object);
  for (int c = 0; c < kNumCorners; ++c) {
    if (!corners[c]) continue;
    const Eigen::Vector3d p = state.cam_from_object * *corners[c];
    if (shown(p)) row.corners[c] = p;
  }
  const std::array<double, kHandNumDofs> v = state.hand_pose.toVector();
  for (double x : v) row.extra.emplace_back(x);
  Eigen::Quaterniond q = state.cam_from_object.quaternion().normalized();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one of the two signs, fixed: w >= 0
  for (double x : {q.w(), q.x(), q.y(), q.z()}) row.extra.emplace_back(x);
  for (int i = 0; i < 3; ++i) row.extra.emplace_back(state.cam_from_object.translation[i]);
  return row;
}

Status writeBenchmarkSequence(BenchmarkSequence kind, const std::string& dir,
                              const BenchmarkOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  auto script = options.hand_scale > 0 ? BenchmarkScript::create(kind, options.hand_scale)
                                       : BenchmarkScript::create(kind);
  if (!script) return script.status();
  const std::string name = benchmarkSequenceName(kind);
  const SequenceInfo info = script->sequenceInfo(options);
  auto writer = SequenceWriter::create(dir, info);
  if (!writer) return writer.status();
  auto renderer = Renderer::create(options.camera);
  if (!renderer) return renderer.status();
  std::optional<MeshHand> hand_mesh = options.hand_mesh;
  if (hand_mesh && hand_mesh->side() != info.hand_side) hand_mesh = hand_mesh->mirrored();
  SensorNoiseOptions noise = options.noise_options;
  noise.enabled = options.noise && noise.enabled;
  if (noise.focal_length_px <= 0) noise.focal_length_px = options.camera.fx;

  // Distractors: placed once, clear of the hand and object at every 5th frame.
  std::vector<RenderPlane> planes = script->planes();
  std::vector<RenderClutter> clutter;
  if (options.distractor_person || options.distractor_table) {
    std::vector<internal::KeepOut> keep_out;
    HandKinematics kin;
    for (int i = 0; i < info.frames; i += 5) {
      auto scene = script->sceneAt(i / options.fps);
      if (!scene) return scene.status();
      HOTRACK_RETURN_IF_ERROR(script->handModel().evaluate(scene->hand_pose, &kin, false));
      internal::appendKeepOut(*scene, kin, &keep_out);
    }
    internal::SynthRng rng(internal::deriveSeed(
        options.seed, kBenchmarkClutterStream + static_cast<std::uint64_t>(kind), 0));
    // A right hand held up by a person facing the camera is on the image's left of the body.
    const bool hand_right = script->handModel().side() == HandSide::kLeft;
    // The other arm is background here: a finder that keeps it has kept the wrong arm.
    if (options.distractor_person)
      internal::addPerson(keep_out, hand_right, PartLabel::kBackground, &rng, &clutter);
    if (options.distractor_table)
      internal::addTableObjects(keep_out, options.camera, script->objectBgr(),
                                options.distractor_lookalike, &rng, &planes, &clutter);
  }

  PointTable table;
  table.extra_columns = benchmarkExtraColumns();
  RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  std::vector<std::uint16_t> clean_depth;
  const std::size_t pixels = std::size_t(options.camera.width) * options.camera.height;
  for (int i = 0; i < info.frames; ++i) {
    const double t = i / options.fps;
    auto scene = script->sceneAt(t);
    if (!scene) return scene.status().withContext(name + " frame " + std::to_string(i));
    scene->planes = planes;
    scene->clutter = clutter;
    if (hand_mesh) scene->hand_mesh = &*hand_mesh;
    HOTRACK_RETURN_IF_ERROR(renderer->render(*scene, &frame, &labels)
                                .withContext(name + " frame " + std::to_string(i)));
    clean_depth.assign(frame.depthData(), frame.depthData() + pixels);
    BenchmarkFrameState state;
    state.hand_pose = scene->hand_pose;
    state.cam_from_object = scene->cam_from_object;
    auto row = benchmarkGroundTruthRow(script->handModel(), state, script->object(), options.camera,
                                       clean_depth.data(), i);
    if (!row) return row.status();
    table.rows.push_back(std::move(*row));
    if (noise.enabled) {
      const std::uint64_t seed = internal::deriveSeed(
          options.seed, kBenchmarkNoiseStream + static_cast<std::uint64_t>(kind), i);
      HOTRACK_RETURN_IF_ERROR(applySensorNoise(noise, seed, &frame));
    }
    frame.index = i;
    frame.timestamp_s = t;
    RgbdFrameView view = frame.view();
    if (!options.write_color) view.color = ColorImageView();
    HOTRACK_RETURN_IF_ERROR((*writer)->write(view, options.write_labels ? labels.data() : nullptr));
    if (options.progress && !options.progress(SynthProgress{name, i + 1, info.frames}))
      return Status(StatusCode::kFailedPrecondition,
                    name + ": stopped by the caller after " + std::to_string(i + 1) + " frames");
  }
  (*writer)->setGroundTruth(std::move(table));
  HOTRACK_RETURN_IF_ERROR((*writer)->finish());
  return script->handModel().save(dir + "/hand_model.yaml");
}

Status writeBenchmark(const std::string& dir, const BenchmarkOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  for (BenchmarkSequence kind : allBenchmarkSequences()) {
    HOTRACK_RETURN_IF_ERROR(
        writeBenchmarkSequence(kind, dir + "/" + benchmarkSequenceName(kind), options));
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
