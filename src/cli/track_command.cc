// `hotrack track <sequence> --out DIR`: tracks a recorded sequence with the Tracker facade and
// writes tracked.csv, overlay pictures (and optionally a video) and summary.json.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "hotrack/hotrack.h"
#include "hotrack/tracked_table.h"
#include "hotrack/tracker.h"
#include "hotrack/input_overlay.h"
#include "hotrack/tracking_overlay.h"

namespace hotrack_cli {

namespace {

namespace fs = std::filesystem;

struct TrackCliOptions {
  std::string sequence;
  std::string out;
  std::string labels = "forest";
  std::string forest_dir;
  bool no_viewpoint_selection = false;
  int overlay_every = 1;
  std::string video;
  int frames = 0;
  std::string proposals = "both";
  std::string optimizer = "lbfgs";
  int iterations = 10;
  int threads = 2;
  double self_overlap_weight = -1;
  double object_self_overlap_weight = -1;
  bool no_semantic = false;
  bool no_occlusion = false;
  bool no_contact = false;
  bool no_object_turns = false;
  double object_turn_min_difference = -1;  // < 0: the library's default
  int working_width = -1;                  // < 0: the library's default
  int recheck_every = -1;                  // < 0: the library's default
  bool no_full_resolution_init = false;
  double held_object_bonus = -1;           // < 0: the library's default
  bool score_by_classifier = false;
  double arm_bonus = -1;                   // < 0: the library's default
  std::string hand_scale;                  // empty: sequence.yaml's, estimated when absent
  bool keep_plane = false;
  bool no_hand_region = false;
  bool no_temporal = false;
  bool data_only = false;
  bool quiet = false;
  bool init_from_truth = false;
  bool truth_every_frame = false;
  std::string hand_model;
  bool raw_alignment = false;
  std::vector<std::string> weights;
};

int fail(const hotrack::Status& status) {
  std::cerr << "hotrack track: " << status.toString() << "\n";
  return 1;
}

int fail(const std::string& message) {
  std::cerr << "hotrack track: " << message << "\n";
  return 1;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = q * double(values.size() - 1);
  const std::size_t lo = std::size_t(pos);
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - double(lo)) * (values[hi] - values[lo]);
}

std::string frameName(std::int64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(index));
  return name;
}

// Applies the command line's choices to the tracker options; an error names the flag.
// --labels forest (the default): the shipped forests. The sequence's own labels/ are the answer
// key and enter the tracker only when asked for (--labels oracle, an ablation), so that a user
// who evaluates on a labelled dataset gets the tracker's figures, not the oracle's.
hotrack::Status applyFlags(const TrackCliOptions& o, hotrack::TrackerOptions* options) {
  const std::string& labels = o.labels;
  if (labels == "forest") {
    options->part_classifier = hotrack::PartClassifierChoice::kForest;
    options->forest.model_dir = o.forest_dir;
    options->forest.viewpoint_selection = !o.no_viewpoint_selection;
    options->forest.threads = o.threads;
  } else if (labels == "oracle" || labels == "none") {
    options->part_classifier = hotrack::PartClassifierChoice::kNone;
  } else {
    return hotrack::invalidArgument("--labels " + o.labels +
                                    ": must be forest, oracle or none");
  }
  if (o.proposals == "both") {
    options->proposals = hotrack::ProposalMode::kBoth;
  } else if (o.proposals == "align") {
    options->proposals = hotrack::ProposalMode::kAlignOnly;
  } else if (o.proposals == "label") {
    options->proposals = hotrack::ProposalMode::kLabelOnly;
  } else {
    return hotrack::invalidArgument("--proposals " + o.proposals + ": must be both, align or label");
  }
  if (o.optimizer == "gd") {
    options->optimizer.kind = hotrack::OptimizerKind::kGradientDescent;
  } else if (o.optimizer == "lbfgs") {
    options->optimizer.kind = hotrack::OptimizerKind::kLbfgs;
  } else {
    return hotrack::invalidArgument("--optimizer " + o.optimizer + ": must be gd or lbfgs");
  }
  options->optimizer.iterations = o.iterations;
  if (o.threads != 1 && o.threads != 2)
    return hotrack::invalidArgument("--threads " + std::to_string(o.threads) + ": must be 1 or 2");
  options->two_threads = o.threads == 2;
  if (o.raw_alignment) {
    options->energy.normalize_alignment = false;
    options->energy.self_overlap_weight = 1.0;
    options->energy.object_self_overlap_weight = -1.0;  // β = 1 for the object too
    // The paper's weights (no E_d), keeping E_f as --raw-alignment always has.
    options->weights = hotrack::TrackerOptions::paper().weights;
    options->weights.silhouette = hotrack::EnergyWeights().silhouette;
  }
  for (const std::string& w : o.weights) {
    const auto eq = w.find('=');
    double* target = nullptr;
    const std::string key = w.substr(0, eq);
    if (key == "limits") target = &options->weights.limits;
    if (key == "temporal") target = &options->weights.temporal;
    if (key == "semantic") target = &options->weights.semantic;
    if (key == "contact") target = &options->weights.contact;
    if (key == "occlusion") target = &options->weights.occlusion;
    if (key == "silhouette") target = &options->weights.silhouette;
    if (key == "hand_silhouette") target = &options->weights.hand_silhouette;
    if (key == "coverage") target = &options->weights.coverage;
    if (eq == std::string::npos || target == nullptr)
      return hotrack::invalidArgument("--weight " + w +
                                      ": must be NAME=VALUE with NAME limits, temporal, "
                                      "semantic, contact, occlusion, silhouette, "
                                      "hand_silhouette or coverage");
    try {
      *target = std::stod(w.substr(eq + 1));
    } catch (const std::exception&) {
      return hotrack::invalidArgument("--weight " + w + ": the value is not a number");
    }
  }
  if (o.self_overlap_weight >= 0) options->energy.self_overlap_weight = o.self_overlap_weight;
  if (o.object_self_overlap_weight >= 0)
    options->energy.object_self_overlap_weight = o.object_self_overlap_weight;
  if (o.no_semantic) options->weights.semantic = 0;
  if (o.no_occlusion) options->weights.occlusion = 0;
  if (o.no_contact) options->weights.contact = 0;
  if (o.no_object_turns) options->object_turns = false;
  if (o.hand_scale == "auto") {
    options->estimate_hand_scale = true;
  } else if (!o.hand_scale.empty()) {
    char* end = nullptr;
    const double scale = std::strtod(o.hand_scale.c_str(), &end);
    if (end == o.hand_scale.c_str() || *end != '\0' || !(scale >= 0.3 && scale <= 3.0)) {
      return hotrack::invalidArgument("--hand-scale " + o.hand_scale +
                                      ": must be auto or a number in [0.3, 3]");
    }
    options->hand_scale = scale;
    options->estimate_hand_scale = false;
  }
  if (o.object_turn_min_difference >= 0)
    options->object_turn_min_difference = o.object_turn_min_difference;
  if (o.working_width >= 0) options->working_width = o.working_width;
  if (o.recheck_every >= 0) options->recheck_every = o.recheck_every;
  if (o.no_full_resolution_init) options->full_resolution_init = false;
  if (o.held_object_bonus >= 0) options->input.hand_region.held_object_bonus = o.held_object_bonus;
  if (o.score_by_classifier) options->input.hand_region.score_by_classifier = true;
  if (o.arm_bonus >= 0) options->input.hand_region.arm_bonus = o.arm_bonus;
  if (o.keep_plane) options->input.plane.enabled = false;
  if (o.no_hand_region) options->input.hand_region.enabled = false;
  if (o.no_temporal) options->weights.temporal = 0;
  if (o.data_only) {
    options->weights = hotrack::EnergyWeights{0, 0, 0, 0, 0, 0};
    options->proposals = hotrack::ProposalMode::kAlignOnly;
  }
  return options->validate();
}

// Row `row` (the first frame: 0) of the synthetic ground truth's extra columns (synth.h) as
// the tracker's pose.
hotrack::Status startFromTruth(const hotrack::ImageSequenceSource& source,
                               hotrack::Tracker* tracker, std::size_t row = 0) {
  auto truth = source.readGroundTruth();
  if (!truth) return truth.status();
  const std::vector<std::string> names = hotrack::benchmarkExtraColumns();
  if (truth->rows.size() <= row || truth->extra_columns != names)
    return hotrack::invalidArgument(
        "--init-from-groundtruth: groundtruth.csv has no hand_* / object_* pose columns");
  const auto& extra = truth->rows[row].extra;
  for (const auto& v : extra)
    if (!v) return hotrack::invalidArgument("--init-from-groundtruth: the pose is empty");
  std::array<double, hotrack::kHandNumDofs> hand{};
  for (int i = 0; i < hotrack::kHandNumDofs; ++i) hand[std::size_t(i)] = *extra[std::size_t(i)];
  hotrack::ScenePose pose;
  pose.hand = hotrack::HandPose::fromVector(hand);
  const Eigen::Quaterniond q(*extra[26], *extra[27], *extra[28], *extra[29]);
  pose.object = hotrack::RigidPose::fromQuaternion(
      q, Eigen::Vector3d(*extra[30], *extra[31], *extra[32]));
  return tracker->setPose(pose);
}

int run(const TrackCliOptions& o) {
  auto source = hotrack::ImageSequenceSource::open(o.sequence);
  if (!source) return fail(source.status());
  const hotrack::SequenceInfo& info = (*source)->info();
  hotrack::TrackerOptions options = hotrack::TrackerOptions::forSequence(info);
  hotrack::Status status = applyFlags(o, &options);
  if (!status.ok()) return fail(status);
  auto tracker = hotrack::Tracker::create(options);
  if (!tracker) return fail(tracker.status());
  if (!o.hand_model.empty()) {
    auto model = hotrack::HandModel::load(o.hand_model);
    if (!model) return fail(model.status().withContext("--hand-model"));
    status = (*tracker)->setHandModel(*model);
    if (!status.ok()) return fail(status.withContext("--hand-model"));
  }
  hotrack::ObjectModel object;
  if (info.object.shape != hotrack::ObjectShape::kNone) {
    auto model = hotrack::ObjectModel::fromShape(info.object);
    if (!model) return fail(model.status().withContext("object model"));
    object = std::move(model).value();
    (*tracker)->setObjectModel(object);
  }
  std::string classifier_name =
      options.part_classifier == hotrack::PartClassifierChoice::kForest ? "forest" : "none";
  if (o.labels == "oracle") {
    auto oracle = hotrack::OracleLabelClassifier::fromSequence(o.sequence);
    if (!oracle) return fail(oracle.status());
    (*tracker)->setPartClassifier(std::shared_ptr<hotrack::PartClassifier>(std::move(*oracle)));
    classifier_name = "oracle";
  }

  if (o.init_from_truth || o.truth_every_frame) {
    status = startFromTruth(**source, tracker->get());
    if (!status.ok()) return fail(status);
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) return fail("cannot create " + o.out + ": " + ec.message());
  // A run that fails must not leave an earlier run's summary beside its own tracked.csv: both
  // go first, and summary.json is written under a temporary name and renamed when complete.
  for (const char* name : {"/summary.json", "/tracked.csv"}) {
    fs::remove(o.out + name, ec);
    if (ec) return fail("cannot remove the earlier " + o.out + name + ": " + ec.message());
  }
  const std::string overlay_dir = o.out + "/overlay";
  if (o.overlay_every > 0) {
    fs::create_directories(overlay_dir + "/color", ec);
    fs::create_directories(overlay_dir + "/depth", ec);
    fs::create_directories(overlay_dir + "/input", ec);
    if (ec) return fail("cannot create " + overlay_dir + ": " + ec.message());
  }
  auto table = hotrack::TrackedTableWriter::open(o.out + "/tracked.csv",
                                                 hotrack::TrackedTableLayout::forTracker());
  if (!table) return fail(table.status());

  const std::int64_t total =
      o.frames > 0 ? std::min<std::int64_t>(o.frames, (*source)->frameCount())
                   : (*source)->frameCount();
  Progress progress("hotrack track", total);
  cv::VideoWriter video;
  std::vector<std::uint8_t> region_classes;
  hotrack::TrackingOverlayOptions overlay_options;
  overlay_options.scale = info.camera.width < 480 ? 2 : 1;
  const hotrack::HandModel& hand_model = (*tracker)->handModel();

  hotrack::RgbdFrame frame;
  hotrack::TrackResult result;
  std::vector<double> total_ms;
  std::vector<std::vector<double>> stage_ms(hotrack::kStageNames.size());
  std::map<std::string, int> status_counts;
  int tracked_frames = 0;
  std::int64_t scale_frozen_frame = -1;
  hotrack::HandKinematics kinematics;
  for (std::int64_t i = 0; i < total; ++i) {
    status = (*source)->next(&frame);
    if (status.code() == hotrack::StatusCode::kEndOfStream) break;
    if (!status.ok()) return fail(status);
    if (o.truth_every_frame && i > 0) {
      status = startFromTruth(**source, tracker->get(), std::size_t(i));
      if (!status.ok()) return fail(status);
    }
    status = (*tracker)->track(frame.view(), &result);
    if (!status.ok()) return fail(status.withContext("frame " + std::to_string(i)));
    const char* status_name = hotrack::trackStatusName(result.status);
    if (scale_frozen_frame < 0 && result.hand_scale_frozen) scale_frozen_frame = i;
    ++status_counts[status_name];
    const bool tracked = hotrack::hasPose(result.status);
    if (tracked) ++tracked_frames;
    total_ms.push_back(result.ms.total);
    for (std::size_t s = 0; s < hotrack::kStageNames.size(); ++s)
      stage_ms[s].push_back(hotrack::stageTime(result.ms, int(s)));

    const hotrack::TrackedRow row =
        hotrack::TrackedRow::fromResult(result, frame.view().index >= 0 ? frame.view().index : i);
    status = (*table)->write(row);
    if (!status.ok()) return fail(status);

    const bool draw = (o.overlay_every > 0 && i % o.overlay_every == 0) || !o.video.empty();
    if (draw) {
      hotrack::TrackingOverlayInput in;
      if (tracked) {
        in.hand_keypoints = result.keypoints;
        if (hand_model.evaluate(result.hand, &kinematics, false).ok()) {
          in.hand_gaussians.assign(kinematics.gaussians.begin(), kinematics.gaussians.end());
          for (int g = 0; g < hotrack::kHandNumGaussians; ++g)
            in.hand_gaussian_parts.push_back(hand_model.gaussian(g).part);
        }
        if (result.has_object) {
          in.object_shape = info.object;
          in.cam_from_object = result.object;
        }
      }
      char text[160];
      std::snprintf(text, sizeof text, "frame %lld  %s  p%d  conf %.2f  %.2f ms",
                    static_cast<long long>(row.frame), status_name, result.chosen_proposal,
                    result.confidence, result.ms.total);
      in.text = text;
      cv::Mat colour, depth;
      status = hotrack::drawTrackingOverlay(frame.view(), info.camera, in, overlay_options,
                                            &colour, &depth);
      if (!status.ok()) return fail(status.withContext("overlay of frame " + std::to_string(i)));
      if (o.overlay_every > 0 && i % o.overlay_every == 0) {
        // What the input stage kept: the hand found, layer one's arm, the object, the rest.
        const hotrack::PartHistograms& hist = (*tracker)->lastPartHistograms();
        const hotrack::PartHistogramView hist_view = hist.view();
        // At the working resolution: the input stage's own frame and camera.
        const hotrack::RgbdFrameView reduced = (*tracker)->lastReducedFrame();
        const hotrack::CameraIntrinsics& working = (*tracker)->workingCamera();
        status = (*tracker)->lastInput().regionClasses(
            reduced.depth.data != nullptr ? reduced : frame.view(),
            hist.width() > 0 ? &hist_view : nullptr, &region_classes);
        cv::Mat regions;
        if (status.ok()) {
          auto drawn = hotrack::drawInputRegions(region_classes, working.width, working.height,
                                                 (*tracker)->lastInput().handRegion(), working);
          if (!drawn) return fail(drawn.status().withContext("input overlay of frame " +
                                                             std::to_string(i)));
          regions = *drawn;
        }
        if (!cv::imwrite(overlay_dir + "/color/" + frameName(row.frame), colour) ||
            !cv::imwrite(overlay_dir + "/depth/" + frameName(row.frame), depth) ||
            (!regions.empty() &&
             !cv::imwrite(overlay_dir + "/input/" + frameName(row.frame), regions))) {
          return fail("cannot write the overlay pictures in " + overlay_dir);
        }
      }
      if (!o.video.empty()) {
        cv::Mat both;
        cv::hconcat(colour, depth, both);
        if (!video.isOpened()) {
          video.open(o.video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), info.fps, both.size());
          if (!video.isOpened()) return fail("cannot open the video " + o.video + " for writing");
        }
        video.write(both);
      }
    }
    if (!o.quiet) progress.update("frames", i + 1, total);
  }
  if (!o.quiet) progress.finish();
  status = (*table)->close();
  if (!status.ok()) return fail(status);

  nlohmann::json summary;
  summary["sequence"] = o.sequence;
  summary["frames"] = total_ms.size();
  summary["tracked_frames"] = tracked_frames;
  summary["median_ms"] = percentile(total_ms, 0.5);
  summary["p95_ms"] = percentile(total_ms, 0.95);
  summary["max_ms"] = total_ms.empty() ? 0.0 : *std::max_element(total_ms.begin(), total_ms.end());
  nlohmann::json stages;
  for (std::size_t s = 0; s < hotrack::kStageNames.size(); ++s)
    stages[hotrack::kStageNames[s]] = percentile(stage_ms[s], 0.5);
  summary["stage_median_ms"] = stages;
  summary["status_counts"] = status_counts;
  summary["classifier"] = classifier_name;
  // The hand's scale the tracker ended with; estimated (issue 19 §5) when sequence.yaml gives
  // none or --hand-scale auto; the frame from which it stayed fixed (null: never settled).
  summary["hand_scale"] = (*tracker)->handModel().scale();
  summary["hand_scale_estimated"] = options.estimate_hand_scale;
  summary["hand_scale_frozen_frame"] =
      scale_frozen_frame >= 0 ? nlohmann::json(scale_frozen_frame) : nlohmann::json(nullptr);
  summary["proposals"] = o.proposals;
  summary["optimizer"] = o.optimizer;
  summary["iterations"] = o.iterations;
  summary["threads"] = o.threads;
  const std::string summary_path = o.out + "/summary.json";
  {
    std::ofstream out(summary_path + ".tmp");
    out << summary.dump(2) << "\n";
    out.close();
    if (!out) return fail("cannot write " + summary_path + ".tmp");
  }
  fs::rename(summary_path + ".tmp", summary_path, ec);
  if (ec) return fail("cannot rename " + summary_path + ".tmp: " + ec.message());
  std::printf("tracked %d of %zu frames of %s: median %.2f ms, p95 %.2f ms per frame -> %s\n",
              tracked_frames, total_ms.size(), o.sequence.c_str(), percentile(total_ms, 0.5),
              percentile(total_ms, 0.95), o.out.c_str());
  return 0;
}

}  // namespace

Command addTrackCommand(CLI::App& app) {
  auto o = std::make_shared<TrackCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "track", "Track a recorded sequence: tracked.csv, overlay pictures, summary.json");
  sub->add_option("sequence", o->sequence, "The sequence directory (sequence.yaml, depth/, ...)")
      ->required();
  sub->add_option("--out", o->out, "Output directory")->required();
  sub->add_option("--labels", o->labels,
                  "Part labels for E_s: forest (the shipped forests), oracle (the sequence's "
                  "labels/, the answer key: an ablation), none")
      ->capture_default_str();
  sub->add_option("--forest", o->forest_dir,
                  "Forest directory (hand_arm.htf, parts_*.htf); default: the shipped forests");
  sub->add_flag("--no-viewpoint-selection", o->no_viewpoint_selection,
                "One part forest for every viewpoint (parts_any.htf): an ablation");
  sub->add_option("--overlay-every", o->overlay_every,
                  "Write overlay pictures of every N-th frame; 0: none")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  sub->add_option("--video", o->video, "Also write an MJPG video (.avi) of the overlays");
  sub->add_option("--frames", o->frames, "Track only the first N frames; 0: all")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  sub->add_option("--proposals", o->proposals, "both, align (E_align only), label (E_label only)")
      ->capture_default_str();
  sub->add_option("--optimizer", o->optimizer, "lbfgs (the default, L-BFGS) or gd (the paper's gradient descent, §6)")
      ->capture_default_str();
  sub->add_option("--iterations", o->iterations, "Optimiser iterations per proposal")
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "1 or 2 (the proposals in parallel)")
      ->capture_default_str();
  sub->add_option("--self-overlap-weight", o->self_overlap_weight,
                  "β of E_a's model–model part, [0, 1]; default: the tracker's")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--object-self-overlap-weight", o->object_self_overlap_weight,
                  "β of the object's model–model part alone, [0, 1]; default: the tracker's")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--weight", o->weights,
                  "Set an energy weight, NAME=VALUE (limits, temporal, semantic, contact, "
                  "occlusion, silhouette, hand_silhouette, coverage); repeatable");
  sub->add_flag("--raw-alignment", o->raw_alignment,
                "Ablation: E_a exactly as Eq. 5 (not normalised, β = 1) with the paper's weights");
  sub->add_flag("--no-semantic", o->no_semantic, "Ablation: w_s = 0");
  sub->add_flag("--no-occlusion", o->no_occlusion, "Ablation: w_o = 0");
  sub->add_flag("--no-contact", o->no_contact, "Ablation: w_c = 0");
  sub->add_flag("--no-object-turns", o->no_object_turns,
                "Ablation: no quarter-turn check of the object after the selection");
  sub->add_option("--hand-scale", o->hand_scale,
                  "The hand's scale: a number in [0.3, 3], or auto to estimate it from the data "
                  "(default: sequence.yaml's hand.scale, estimated when it gives none)");
  sub->add_option("--object-turn-min-difference", o->object_turn_min_difference,
                  "Quarter turns only about axes whose exchanged edges differ by at least this "
                  "share, 0 to 1 (default 0.2; 0: every turn but symmetries)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--working-width", o->working_width,
                  "The widest image the input stage works on, px: wider frames are reduced by a "
                  "whole factor first (default 320; 0: the full resolution)");
  sub->add_flag("--no-full-resolution-init", o->no_full_resolution_init,
                "Initialise from the reduced frame too, not from the frame at its full "
                "resolution (TrackerOptions::full_resolution_init)");
  sub->add_option("--recheck-every", o->recheck_every,
                  "Every N tracked frames, switch to a frame-alone hand candidate elsewhere that "
                  "outscores the followed hand (default 0: never)")
      ->check(CLI::Range(0, 1000));
  sub->add_option("--held-object-bonus", o->held_object_bonus,
                  "Score added to a frame-alone hand candidate that holds object-coloured "
                  "pixels, 0 to 10")
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--arm-bonus", o->arm_bonus,
                  "Score added to a frame-alone hand candidate an arm leads to, 0 to 10")
      ->check(CLI::Range(0.0, 10.0));
  sub->add_flag("--score-by-classifier", o->score_by_classifier,
                "Score frame-alone hand candidates also by layer one's P(hand) over their "
                "extremity (HandRegionOptions::score_by_classifier)");
  sub->add_flag("--no-temporal", o->no_temporal, "Ablation: w_t = 0");
  sub->add_flag("--no-hand-region", o->no_hand_region,
                "Ablation: keep every pixel of the depth cut (torso, table, clutter) instead of "
                "finding the hand first (hotrack/hand_region.h)");
  sub->add_flag("--keep-plane", o->keep_plane,
                "Do not remove a supporting plane (a table) after the depth cut");
  sub->add_flag("--data-only", o->data_only, "Ablation: E_a alone, one proposal");
  sub->add_option("--hand-model", o->hand_model,
                  "Track with this hand model file (YAML, hotrack/hand_model.h) instead of the "
                  "default hand of the sequence's side and scale");
  sub->add_flag("--quiet", o->quiet, "No progress bar");
  sub->add_flag("--init-from-groundtruth", o->init_from_truth,
                "Ablation: start from the ground-truth pose of the first frame (the synthetic "
                "sequences' hand_* and object_* columns) instead of initialising automatically");
  sub->add_flag("--truth-every-frame", o->truth_every_frame,
                "Analysis: start every frame from its ground-truth pose (implies "
                "--init-from-groundtruth): the error of one frame's optimisation alone, no drift");
  return [o] { return run(*o); };
}

}  // namespace hotrack_cli
