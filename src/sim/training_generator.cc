// Training images for the hand-part forests (§3): random hand poses within the joint limits
// mixed with the scripted sequences' articulations, seen from the four viewpoint classes, with
// an object placed at random between the thumb and one other finger; hand–object intersections
// are rejected and drawn again.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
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

constexpr std::uint64_t kTrainingPoseStream = 0x5452'4149'4E00'0001ull;
constexpr std::uint64_t kTrainingNoiseStream = 0x5452'4149'4E00'0002ull;
constexpr std::uint64_t kTrainingClutterStream = 0x5452'4149'4E00'0003ull;
constexpr std::uint64_t kTrainingMeshStream = 0x5452'4149'4E00'0004ull;
constexpr double kPi = 3.14159265358979323846;

// Object colours well away from the skin's hue (≈ 11 in OpenCV HSV).
constexpr std::array<std::array<std::uint8_t, 3>, 5> kObjectColours{{
    {{200, 60, 30}},   // blue
    {{50, 170, 40}},   // green
    {{170, 45, 140}},  // purple
    {{200, 170, 30}},  // cyan
    {{40, 40, 190}},   // red
}};

Eigen::Vector3d randomUnit(internal::SynthRng* rng) {
  for (;;) {
    const Eigen::Vector3d v(rng->normal(), rng->normal(), rng->normal());
    const double n = v.norm();
    if (n > 1e-6) return v / n;
  }
}

Eigen::Matrix3d randomRotation(internal::SynthRng* rng) {
  Eigen::Quaterniond q(rng->normal(), rng->normal(), rng->normal(), rng->normal());
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
  return q.normalized().toRotationMatrix();
}

// The rotation taking unit vector a onto unit vector b (the shortest turn).
Eigen::Matrix3d alignVectors(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// The palm's centre in the hand frame: halfway from the wrist to the middle finger's base.
Eigen::Vector3d palmCentreLocal(const HandModel& model) {
  return Eigen::Vector3d(0, 0.5 * model.boneLength(HandBone::kPalm), 0);
}

// A random articulation within the limits. Most are coupled (each finger curled by one random
// amount, its joints together, as real hands move); some are drawn joint by joint.
std::array<double, kHandNumAngles> randomAngles(const HandModel& model, internal::SynthRng* rng) {
  std::array<double, kHandNumAngles> a{};
  const bool independent = rng->bernoulli(0.3);
  for (int i = 0; i < kHandNumAngles; ++i) {
    const HandAngleLimit& l = model.limit(i);
    a[i] = rng->uniform(l.lower, l.upper);
  }
  if (!independent) {
    for (int f = 1; f < kHandNumFingers; ++f) {
      const int first = 4 * f;
      const double curl = rng->uniform();
      auto along = [&](int joint, double amount) {
        const HandAngleLimit& l = model.limit(first + joint);
        const double lo = std::max(l.lower, 0.0);
        return std::clamp(lo + (l.upper - lo) * amount, l.lower, l.upper);
      };
      a[first + 0] = along(0, std::clamp(curl + 0.15 * rng->normal(), 0.0, 1.0));
      a[first + 2] = along(2, std::clamp(curl + 0.10 * rng->normal(), 0.0, 1.0));
      a[first + 3] = along(3, std::clamp(0.8 * curl + 0.10 * rng->normal(), 0.0, 1.0));
      const HandAngleLimit& ab = model.limit(first + 1);
      a[first + 1] =
          std::clamp(0.5 * (1 - curl) * rng->uniform(ab.lower, ab.upper), ab.lower, ab.upper);
    }
  }
  return a;
}

// A table under the hand: its normal the image's up (−y) leant towards the camera and turned
// about the optical axis; it passes below the hand and the object by a random gap,
// so that it never cuts the hand (the forearm may rest on it or pass through it, as on a real
// table). Table pixels are background: the forests must learn to reject them inside the depth
// cut, where the tracker's segmentation keeps them.
Status addTable(const HandModel& model, const RenderScene& scene, HandKinematics* kinematics,
                internal::SynthRng* rng, std::vector<RenderPlane>* planes) {
  HOTRACK_RETURN_IF_ERROR(model.evaluate(scene.hand_pose, kinematics, false));
  const double lean = rng->uniform(10, 70) * kPi / 180, turn = rng->uniform(-30, 30) * kPi / 180;
  const Eigen::Vector3d leant(0, -std::cos(lean), -std::sin(lean));
  const Eigen::Vector3d up = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * leant;
  // The lowest point of the hand's Gaussians (two sigmas: about the skin) and of the object.
  double lowest = std::numeric_limits<double>::infinity();
  for (const IsotropicGaussian& g : kinematics->gaussians)
    lowest = std::min(lowest, up.dot(g.mean) - 2 * g.sigma);
  if (scene.object.shape != ObjectShape::kNone)
    lowest = std::min(lowest, up.dot(scene.cam_from_object.translation) -
                                  0.9 * scene.object.size_mm.maxCoeff());
  const double offset = lowest - rng->uniform(0, 60);
  planes->push_back(internal::tablePlane(up, offset, rng));
  return Status();
}

}  // namespace

// ---- Options ----

Status TrainingSetOptions::validate() const {
  if (count < 1 || count > 10000000)
    return invalidArgument("count = " + std::to_string(count) + ": must be 1 to 10000000");
  if (!(hand_scale_min >= 0.5 && hand_scale_min <= 2))
    return invalidArgument("hand_scale_min = " + internal::numberText(hand_scale_min) + ": must be in [0.5, 2]");
  if (!(hand_scale_max >= 0.5 && hand_scale_max <= 2))
    return invalidArgument("hand_scale_max = " + internal::numberText(hand_scale_max) + ": must be in [0.5, 2]");
  if (hand_scale_min > hand_scale_max)
    return invalidArgument("hand_scale_min = " + internal::numberText(hand_scale_min) +
                           ": must be <= hand_scale_max = " + internal::numberText(hand_scale_max));
  if (!(scripted_fraction >= 0 && scripted_fraction <= 1))
    return invalidArgument("scripted_fraction = " + internal::numberText(scripted_fraction) +
                           ": must be in [0, 1]");
  if (!(object_probability >= 0 && object_probability <= 1))
    return invalidArgument("object_probability = " + internal::numberText(object_probability) +
                           ": must be in [0, 1]");
  if (!(hand_mesh_probability >= 0 && hand_mesh_probability <= 1))
    return invalidArgument("hand_mesh_probability = " + internal::numberText(hand_mesh_probability) +
                           ": must be in [0, 1]");
  if (!(person_probability >= 0 && person_probability <= 1))
    return invalidArgument("person_probability = " + internal::numberText(person_probability) +
                           ": must be in [0, 1]");
  if (!(table_objects_probability >= 0 && table_objects_probability <= 1))
    return invalidArgument("table_objects_probability = " + internal::numberText(table_objects_probability) +
                           ": must be in [0, 1]");
  if (!(table_probability >= 0 && table_probability <= 1))
    return invalidArgument("table_probability = " + internal::numberText(table_probability) +
                           ": must be in [0, 1]");
  if (!(min_distance_mm >= 200 && min_distance_mm <= 1500))
    return invalidArgument("min_distance_mm = " + internal::numberText(min_distance_mm) +
                           ": must be in [200, 1500]");
  if (!(max_distance_mm >= 200 && max_distance_mm <= 1500))
    return invalidArgument("max_distance_mm = " + internal::numberText(max_distance_mm) +
                           ": must be in [200, 1500]");
  if (min_distance_mm > max_distance_mm)
    return invalidArgument("min_distance_mm = " + internal::numberText(min_distance_mm) +
                           ": must be <= max_distance_mm = " + internal::numberText(max_distance_mm));
  HOTRACK_RETURN_IF_ERROR(camera.validate());
  if (noise) HOTRACK_RETURN_IF_ERROR(noise_options.validate());
  return Status();
}

std::vector<std::string> trainingExtraColumns() {
  std::vector<std::string> names = {"viewpoint", "source", "hand_scale"};
  for (const std::string& n : benchmarkExtraColumns()) {
    if (n.rfind("object_", 0) == 0) continue;
    names.push_back(n);
  }
  for (const char* n :
       {"object_shape", "object_size_0", "object_size_1", "object_size_2", "object_qw", "object_qx",
        "object_qy", "object_qz", "object_tx", "object_ty", "object_tz"})
    names.push_back(n);
  return names;
}

// ---- Generator ----

struct TrainingImageGenerator::Impl {
  TrainingSetOptions options;
  SensorNoiseOptions noise;
  Renderer renderer;
  std::vector<BenchmarkScript> scripts;
  std::vector<std::uint16_t> clean_depth;
  HandKinematics kinematics;
  std::vector<internal::RenderPrimitive> primitives;
  std::optional<MeshHand> hand_mesh;  // options.hand_mesh, mirrored to hand_side if need be

  Impl(const TrainingSetOptions& o, Renderer r) : options(o), renderer(std::move(r)) {}
};

TrainingImageGenerator::TrainingImageGenerator(std::unique_ptr<Impl> impl)
    : impl_(std::move(impl)) {}
TrainingImageGenerator::TrainingImageGenerator(TrainingImageGenerator&&) noexcept = default;
TrainingImageGenerator& TrainingImageGenerator::operator=(TrainingImageGenerator&&) noexcept =
    default;
TrainingImageGenerator::~TrainingImageGenerator() = default;

Expected<TrainingImageGenerator> TrainingImageGenerator::create(const TrainingSetOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  auto renderer = Renderer::create(options.camera);
  if (!renderer) return renderer.status();
  auto impl = std::make_unique<Impl>(options, std::move(*renderer));
  impl->noise = options.noise_options;
  impl->noise.enabled = options.noise && impl->noise.enabled;
  if (impl->noise.focal_length_px <= 0) impl->noise.focal_length_px = options.camera.fx;
  impl->hand_mesh = options.hand_mesh;
  if (impl->hand_mesh && impl->hand_mesh->side() != options.hand_side)
    impl->hand_mesh = impl->hand_mesh->mirrored();
  if (options.scripted_fraction > 0) {
    for (BenchmarkSequence kind : allBenchmarkSequences()) {
      auto script = BenchmarkScript::create(kind);
      if (!script) return script.status();
      impl->scripts.push_back(std::move(*script));
    }
  }
  return TrainingImageGenerator(std::move(impl));
}

const TrainingSetOptions& TrainingImageGenerator::options() const { return impl_->options; }

Status TrainingImageGenerator::generate(std::int64_t index, TrainingImage* out) {
  if (out == nullptr) return invalidArgument("TrainingImageGenerator::generate: out is null");
  if (index < 0) return invalidArgument("index = " + std::to_string(index) + ": must be >= 0");
  Impl& m = *impl_;
  const TrainingSetOptions& o = m.options;
  const CameraIntrinsics& cam = o.camera;
  internal::SynthRng rng(internal::deriveSeed(o.seed, kTrainingPoseStream, std::uint64_t(index)));

  // The viewpoint classes in turn: exactly equal shares over any four consecutive images.
  const HandViewpoint viewpoint = static_cast<HandViewpoint>(index % kNumHandViewpoints);
  const double scale = rng.uniform(o.hand_scale_min, o.hand_scale_max);
  HandModelSpec spec = internal::perturbedHandSpec(o.hand_side, scale, 0.03, 0.05, &rng);
  auto built = HandModel::create(spec);
  if (!built) return built.status();
  const HandModel& model = *built;
  const double thumb_sign = model.side() == HandSide::kRight ? 1.0 : -1.0;

  RenderScene scene;
  scene.hand_model = &model;
  bool mesh_hand = false;
  if (m.hand_mesh) {
    internal::SynthRng pick(internal::deriveSeed(o.seed, kTrainingMeshStream, std::uint64_t(index)));
    mesh_hand = pick.bernoulli(o.hand_mesh_probability);
    if (mesh_hand) scene.hand_mesh = &*m.hand_mesh;
  }
  scene.draw_forearm = true;
  scene.forearm_length_mm = 450;
  scene.forearm_width_mm = 58.0 * scale;
  scene.skin_bgr = {{static_cast<std::uint8_t>(110 + rng.index(30)),
                     static_cast<std::uint8_t>(140 + rng.index(30)),
                     static_cast<std::uint8_t>(190 + rng.index(40))}};
  if (rng.bernoulli(0.5)) {
    RenderPlane wall;
    wall.offset_mm = -rng.uniform(900, 1300);
    const std::uint8_t grey = static_cast<std::uint8_t>(100 + rng.index(80));
    wall.bgr = {{grey, grey, grey}};
    scene.planes.push_back(wall);
  }

  bool from_script = false;
  bool placed = false;
  for (int attempt = 0; attempt < 10 && !placed; ++attempt) {
    // Articulation.
    from_script = !m.scripts.empty() && rng.bernoulli(o.scripted_fraction);
    HandPose pose;
    if (from_script) {
      const BenchmarkScript& script = m.scripts[rng.index(int(m.scripts.size()))];
      auto state = script.stateAt(rng.uniform(0, script.duration()));
      if (!state) return state.status();
      pose.angles = state->hand_pose.angles;
      pose = model.clamped(pose);
    } else {
      pose.angles = randomAngles(model, &rng);
    }

    // Where the palm is: a random depth, a pixel in the image's central area.
    const double z = rng.uniform(o.min_distance_mm, o.max_distance_mm);
    const double u = rng.uniform(0.3, 0.7) * cam.width, v = rng.uniform(0.3, 0.7) * cam.height;
    const Eigen::Vector3d centre = cam.backProject(u, v, z);
    const Eigen::Vector3d to_camera = (-centre).normalized();

    // Orientation: the direction to the camera, in the hand's frame, within the viewpoint's
    // class; a random roll about it, the forearm at most about 37° toward the camera (z > −0.6:
    // in Grasp1 it comes down toward the camera at up to 29°, z ≈ −0.48).
    Eigen::Vector3d axis;
    switch (viewpoint) {
      case HandViewpoint::kFront: axis = Eigen::Vector3d(0, 0, 1); break;
      case HandViewpoint::kBack: axis = Eigen::Vector3d(0, 0, -1); break;
      case HandViewpoint::kThumbSide: axis = Eigen::Vector3d(thumb_sign, 0, 0); break;
      case HandViewpoint::kLittleSide: axis = Eigen::Vector3d(-thumb_sign, 0, 0); break;
    }
    bool oriented = false;
    for (int k = 0; k < 50 && !oriented; ++k) {
      const Eigen::Vector3d d = (axis + 0.6 * randomUnit(&rng)).normalized();
      const double roll = rng.uniform(-kPi, kPi);
      const Eigen::Matrix3d r =
          Eigen::AngleAxisd(roll, to_camera).toRotationMatrix() * alignVectors(d, to_camera);
      pose.rotation = r;
      pose.translation = centre - r * palmCentreLocal(model);
      const Eigen::Vector3d forearm = -r.col(1);
      oriented = forearm.z() > -0.6 && classifyHandViewpoint(model, pose) == viewpoint;
    }
    scene.hand_pose = pose;
    if (!oriented) continue;

    // The object between the thumb and another finger, pruned when it meets the hand.
    scene.object = ObjectShapeSpec();
    if (!rng.bernoulli(o.object_probability)) {
      placed = true;
      break;
    }
    HOTRACK_RETURN_IF_ERROR(
        internal::handSurface(model, pose, scene, &m.kinematics, &m.primitives));
    for (int k = 0; k < 20 && !placed; ++k) {
      ObjectShapeSpec shape;
      const double pick = rng.uniform();
      if (pick < 0.6) {
        shape.shape = ObjectShape::kBox;
        shape.size_mm =
            Eigen::Vector3d(rng.uniform(20, 90), rng.uniform(20, 90), rng.uniform(20, 90));
      } else if (pick < 0.85) {
        shape.shape = ObjectShape::kCylinder;
        shape.size_mm = Eigen::Vector3d(rng.uniform(20, 70), rng.uniform(30, 120), 0);
      } else {
        shape.shape = ObjectShape::kSphere;
        shape.size_mm = Eigen::Vector3d(rng.uniform(20, 70), 0, 0);
      }
      const HandFinger other = static_cast<HandFinger>(1 + rng.index(4));
      const Eigen::Vector3d& thumb = m.kinematics.fingertip(HandFinger::kThumb);
      const Eigen::Vector3d& tip = m.kinematics.fingertip(other);
      RigidPose object_pose;
      object_pose.rotation = randomRotation(&rng);
      object_pose.translation = thumb + rng.uniform(0.3, 0.7) * (tip - thumb) +
                                Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 4.0;
      if (!(object_pose.translation.z() > 100)) continue;
      if (internal::handShapeDistance(m.primitives, shape, object_pose) < 0) continue;
      scene.object = shape;
      scene.cam_from_object = object_pose;
      scene.object_bgr = kObjectColours[rng.index(int(kObjectColours.size()))];
      placed = true;
    }
  }
  if (!placed) {
    // Every configuration met the hand: keep the last hand pose without an object.
    scene.object = ObjectShapeSpec();
  }
  const bool has_table = rng.bernoulli(o.table_probability);
  if (has_table) {
    HOTRACK_RETURN_IF_ERROR(addTable(model, scene, &m.kinematics, &rng, &scene.planes));
  }
  // Distractors draw from a stream of their own, so that sets without them are unchanged.
  internal::SynthRng clutter_rng(
      internal::deriveSeed(o.seed, kTrainingClutterStream, std::uint64_t(index)));
  const bool person = clutter_rng.bernoulli(o.person_probability);
  const bool objects = has_table && clutter_rng.bernoulli(o.table_objects_probability);
  if (person || objects) {
    HOTRACK_RETURN_IF_ERROR(model.evaluate(scene.hand_pose, &m.kinematics, false));
    std::vector<internal::KeepOut> keep_out;
    internal::appendKeepOut(scene, m.kinematics, &keep_out);
    if (person)
      internal::addPerson(keep_out, clutter_rng.bernoulli(0.5), PartLabel::kArm, &clutter_rng,
                          &scene.clutter);
    if (objects)
      internal::addTableObjects(keep_out, cam, scene.object_bgr, clutter_rng.bernoulli(0.5),
                                &clutter_rng, &scene.planes,
                                &scene.clutter);
  }

  HOTRACK_RETURN_IF_ERROR(m.renderer.render(scene, &out->frame, &out->labels));
  const std::size_t pixels = std::size_t(cam.width) * cam.height;
  m.clean_depth.assign(out->frame.depthData(), out->frame.depthData() + pixels);
  BenchmarkFrameState state;
  state.hand_pose = scene.hand_pose;
  state.cam_from_object = scene.cam_from_object;
  auto row = benchmarkGroundTruthRow(model, state, scene.object, cam, m.clean_depth.data(), index);
  if (!row) return row.status();
  out->points = std::move(*row);
  out->points.extra.clear();
  if (m.noise.enabled) {
    HOTRACK_RETURN_IF_ERROR(applySensorNoise(
        m.noise, internal::deriveSeed(o.seed, kTrainingNoiseStream, std::uint64_t(index)),
        &out->frame));
  }
  out->frame.index = index;
  out->frame.timestamp_s = double(index) / 30.0;
  out->viewpoint = classifyHandViewpoint(model, scene.hand_pose);
  out->from_script = from_script;
  out->hand_scale = scale;
  out->mesh_hand = mesh_hand;
  out->hand_model = model;
  out->hand_pose = scene.hand_pose;
  out->object = scene.object;
  out->cam_from_object = scene.cam_from_object;
  return Status();
}

// ---- Writing a set ----

Status writeTrainingSet(const std::string& dir, const TrainingSetOptions& options) {
  auto generator = TrainingImageGenerator::create(options);
  if (!generator) return generator.status();
  SequenceInfo info;
  info.fps = 30.0;
  info.camera = options.camera;
  info.hand_side = options.hand_side;
  info.hand_scale = 0.5 * (options.hand_scale_min + options.hand_scale_max);
  auto writer = SequenceWriter::create(dir, info);
  if (!writer) return writer.status();
  PointTable table;
  table.extra_columns = trainingExtraColumns();
  std::array<int, kNumHandViewpoints> per_view{};
  std::vector<int> viewpoints;
  int scripted = 0, with_object = 0, with_mesh = 0;
  TrainingImage image;
  for (int i = 0; i < options.count; ++i) {
    HOTRACK_RETURN_IF_ERROR(generator->generate(i, &image));
    HOTRACK_RETURN_IF_ERROR((*writer)->write(image.frame.view(), image.labels.data()));
    AnnotatedPoints row = image.points;
    row.frame = i;
    row.extra.clear();
    row.extra.emplace_back(static_cast<int>(image.viewpoint));
    row.extra.emplace_back(image.from_script ? 1.0 : 0.0);
    row.extra.emplace_back(image.hand_scale);
    for (double x : image.hand_pose.toVector()) row.extra.emplace_back(x);
    row.extra.emplace_back(static_cast<int>(image.object.shape));
    const bool has_object = image.object.shape != ObjectShape::kNone;
    for (int k = 0; k < 3; ++k) {
      if (has_object && k < image.object.sizeCount()) {
        row.extra.emplace_back(image.object.size_mm[k]);
      } else {
        row.extra.emplace_back(std::nullopt);
      }
    }
    Eigen::Quaterniond q = image.cam_from_object.quaternion().normalized();
    if (q.w() < 0) q.coeffs() *= -1.0;
    for (double x :
         {q.w(), q.x(), q.y(), q.z(), image.cam_from_object.translation.x(),
          image.cam_from_object.translation.y(), image.cam_from_object.translation.z()}) {
      if (has_object) {
        row.extra.emplace_back(x);
      } else {
        row.extra.emplace_back(std::nullopt);
      }
    }
    table.rows.push_back(std::move(row));
    ++per_view[static_cast<int>(image.viewpoint)];
    viewpoints.push_back(static_cast<int>(image.viewpoint));
    scripted += image.from_script ? 1 : 0;
    with_object += has_object ? 1 : 0;
    with_mesh += image.mesh_hand ? 1 : 0;
    if (options.progress && !options.progress(SynthProgress{"training", i + 1, options.count}))
      return Status(StatusCode::kFailedPrecondition,
                    "training: stopped by the caller after " + std::to_string(i + 1) + " images");
  }
  (*writer)->setGroundTruth(std::move(table));
  HOTRACK_RETURN_IF_ERROR((*writer)->finish());

  const std::string path = dir + "/training.yaml";
  try {
    cv::FileStorage out(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!out.isOpened()) return ioError(path + ": cannot open for writing");
    out << "format_version" << 1;
    out << "count" << options.count;
    out << "seed" << std::to_string(options.seed);
    out << "hand_side" << handSideName(options.hand_side);
    out << "hand_scale_min" << options.hand_scale_min;
    out << "hand_scale_max" << options.hand_scale_max;
    out << "scripted_fraction" << options.scripted_fraction;
    out << "object_probability" << options.object_probability;
    out << "min_distance_mm" << options.min_distance_mm;
    out << "max_distance_mm" << options.max_distance_mm;
    out << "noise" << (options.noise ? 1 : 0);
    out << "images_from_scripts" << scripted;
    out << "images_with_object" << with_object;
    out << "person_probability" << options.person_probability;
    out << "table_objects_probability" << options.table_objects_probability;
    out << "hand_mesh_probability" << (options.hand_mesh ? options.hand_mesh_probability : 0.0);
    out << "images_with_mesh_hand" << with_mesh;
    out << "viewpoint_names"
        << "[";
    for (int v = 0; v < kNumHandViewpoints; ++v)
      out << handViewpointName(static_cast<HandViewpoint>(v));
    out << "]";
    out << "viewpoint_counts"
        << "{";
    for (int v = 0; v < kNumHandViewpoints; ++v)
      out << handViewpointName(static_cast<HandViewpoint>(v)) << per_view[v];
    out << "}";
    out << "viewpoints"
        << "[:";
    for (int v : viewpoints) out << v;
    out << "]";
    out.release();
  } catch (const cv::Exception& e) {
    return ioError(path + ": cannot write (" + e.msg + ")");
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
