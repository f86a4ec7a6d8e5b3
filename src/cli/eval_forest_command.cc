// `hotrack eval-forest`: per-pixel accuracy of the forests (§3) on a labelled training set
// (`hotrack synth training`, images the forests were not trained on): per layer, per viewpoint,
// with and without viewpoint selection, and the confusion matrices.
//
//   hotrack eval-forest SET_DIR [--model DIR_OR_FILE] [--json FILE] [--frames N]
//
// hand_arm_accuracy: over the foreground pixels (labelledForeground), the share whose largest
// of P(background), P(arm), P(hand) = Σ P(part) is the true one. parts_accuracy: over the true
// hand pixels (labels palm … little), the share whose largest part bin is the true part — with
// the part forest of the image's true viewpoint (what viewpoint selection picks when the last
// frame's pose is right). Also reported: parts with parts_any (no viewpoint selection) and with
// the classifier's own choice when it has no previous pose (the most confident forest).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "hotrack/hotrack.h"
#include "hotrack/forest_classifier.h"

namespace fs = std::filesystem;

namespace hotrack_cli {

namespace {

struct EvalForestOptions {
  std::string set;
  std::string model;
  std::string json;
  std::int64_t frames = 0;
};

constexpr int kParts = 6;
constexpr int kFirstPart = static_cast<int>(hotrack::PartLabel::kPalm);
const char* const kHandArmNames[3] = {"background", "arm", "hand"};
const char* const kPartNames[kParts] = {"palm", "thumb", "index", "middle", "ring", "little"};

int fail(const hotrack::Status& status) {
  std::cerr << "hotrack eval-forest: " << status.toString() << "\n";
  return 1;
}

struct Counts {
  long long fg = 0, hand_arm_right = 0, hand = 0, parts_right = 0;
  double handArm() const { return fg ? double(hand_arm_right) / fg : 0; }
  double parts() const { return hand ? double(parts_right) / hand : 0; }
};

int handArmClass(int label) { return label <= 1 ? label : 2; }

// Scores one classified frame into `counts` (and the confusion matrices when given).
void score(const hotrack::PartHistograms& hist, const std::vector<float>& depth,
           const std::vector<std::uint8_t>& labels, Counts* counts,
           std::array<std::array<long long, 3>, 3>* hand_arm_confusion,
           std::array<std::array<long long, kParts>, kParts>* parts_confusion) {
  const int w = hist.width(), h = hist.height();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      if (!(depth[i] > 0)) continue;
      const float* b = hist.pixel(x, y);
      const int truth = labels[i];
      float hand = 0;
      for (int p = 0; p < kParts; ++p) hand += b[kFirstPart + p];
      const float layer1[3] = {b[0], b[1], hand};
      const int got1 = int(std::max_element(layer1, layer1 + 3) - layer1);
      const int want1 = handArmClass(truth);
      ++counts->fg;
      counts->hand_arm_right += got1 == want1;
      if (hand_arm_confusion) ++(*hand_arm_confusion)[std::size_t(want1)][std::size_t(got1)];
      if (want1 != 2) continue;
      const int got2 = int(std::max_element(b + kFirstPart, b + kFirstPart + kParts) -
                           (b + kFirstPart));
      const int want2 = truth - kFirstPart;
      ++counts->hand;
      counts->parts_right += got2 == want2;
      if (parts_confusion) ++(*parts_confusion)[std::size_t(want2)][std::size_t(got2)];
    }
  }
}

template <std::size_t N>
void printConfusion(const char* title, const std::array<std::array<long long, N>, N>& m,
                    const char* const* names) {
  std::printf("\n%s (rows: truth, columns: classified, %% of the row)\n%-11s", title, "");
  for (std::size_t c = 0; c < N; ++c) std::printf("%8.8s", names[c]);
  std::printf("\n");
  for (std::size_t r = 0; r < N; ++r) {
    long long total = 0;
    for (long long v : m[r]) total += v;
    std::printf("%-11s", names[r]);
    for (std::size_t c = 0; c < N; ++c) {
      std::printf("%7.1f%%", total ? 100.0 * double(m[r][c]) / double(total) : 0.0);
    }
    std::printf("\n");
  }
}

template <std::size_t N>
nlohmann::json confusionJson(const std::array<std::array<long long, N>, N>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : m) rows.push_back(row);
  return rows;
}

int run(const EvalForestOptions& o) {
  auto source = hotrack::ImageSequenceSource::open(o.set);
  if (!source) return fail(source.status());
  if (!(*source)->hasLabels()) {
    return fail(hotrack::Status(hotrack::StatusCode::kNotFound, o.set + ": has no labels/"));
  }
  auto table = (*source)->readGroundTruth();
  if (!table) return fail(table.status());
  const auto& columns = table->extra_columns;
  const auto vp_column = std::find(columns.begin(), columns.end(), "viewpoint");
  if (vp_column == columns.end()) {
    return fail(hotrack::Status(hotrack::StatusCode::kParseError,
                                o.set + "/groundtruth.csv: has no viewpoint column (not a "
                                        "training set from `hotrack synth training`?)"));
  }
  const std::size_t vp_index = std::size_t(vp_column - columns.begin());

  hotrack::ForestClassifierOptions copts;
  if (!o.model.empty()) {
    std::error_code ec;
    copts.model_dir = fs::is_regular_file(o.model, ec) ? fs::path(o.model).parent_path().string()
                                                       : o.model;
  }
  auto selected = hotrack::ForestClassifier::load(copts);
  if (!selected) return fail(selected.status());
  copts.viewpoint_selection = false;
  auto any = hotrack::ForestClassifier::load(copts);
  if (!any) return fail(any.status());
  std::printf("forests: %s\n", copts.model_dir.empty() ? hotrack::defaultForestDirectory().c_str()
                                                       : copts.model_dir.c_str());

  const std::int64_t frames =
      o.frames > 0 ? std::min(o.frames, (*source)->frameCount()) : (*source)->frameCount();
  const hotrack::CameraIntrinsics camera = (*source)->intrinsics();
  std::array<Counts, hotrack::kNumHandViewpoints> per_view{};
  Counts total, without_selection, automatic;
  std::array<std::array<long long, 3>, 3> hand_arm_confusion{};
  std::array<std::array<long long, kParts>, kParts> parts_confusion{};
  long long auto_right_view = 0, auto_frames = 0;
  double classify_ms = 0;

  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels, object_mask;
  std::vector<float> depth;
  hotrack::PartHistograms hist;
  Progress progress("eval-forest", frames);
  for (std::int64_t f = 0; f < frames; ++f) {
    progress.update("frame", f + 1, frames);
    hotrack::Status s = (*source)->read(f, &frame);
    if (s.ok()) s = (*source)->readLabels(f, &labels);
    if (!s.ok()) return fail(s);
    const hotrack::AnnotatedPoints* row = table->find(f);
    if (row == nullptr || vp_index >= row->extra.size() || !row->extra[vp_index]) {
      return fail(hotrack::Status(hotrack::StatusCode::kParseError,
                                  "frame " + std::to_string(f) + ": no viewpoint"));
    }
    const int view = static_cast<int>(*row->extra[vp_index]);
    if (view < 0 || view >= hotrack::kNumHandViewpoints) {
      return fail(hotrack::Status(hotrack::StatusCode::kParseError,
                                  "frame " + std::to_string(f) + ": viewpoint " +
                                      std::to_string(view) + " is not 0 to 3"));
    }
    const hotrack::RgbdFrameView view_of_frame = frame.view();
    if (hotrack::labelledForeground(view_of_frame, labels.data(), hotrack::DepthRangeOptions(),
                                    &depth, &object_mask) == 0) {
      continue;
    }
    hotrack::PartClassifierInput in;
    in.frame = view_of_frame;
    in.hand_depth = hotrack::DepthMmView{depth.data(), camera.width, camera.height};
    in.roi = hotrack::PixelRect{0, 0, camera.width, camera.height};
    in.object_mask = object_mask.data();
    in.camera = camera;
    in.frame_index = f;

    (*selected)->forceViewpoint(static_cast<hotrack::HandViewpoint>(view));
    const auto t0 = std::chrono::steady_clock::now();
    if (!(s = (*selected)->classify(in, &hist)).ok()) return fail(s);
    classify_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    score(hist, depth, labels, &per_view[std::size_t(view)], nullptr, nullptr);
    score(hist, depth, labels, &total, &hand_arm_confusion, &parts_confusion);

    if (!(s = (*any)->classify(in, &hist)).ok()) return fail(s);
    score(hist, depth, labels, &without_selection, nullptr, nullptr);

    (*selected)->forceViewpoint(std::nullopt);
    if (!(s = (*selected)->classify(in, &hist)).ok()) return fail(s);
    score(hist, depth, labels, &automatic, nullptr, nullptr);
    auto_right_view += (*selected)->lastViewpoint() == view;
    ++auto_frames;
  }
  progress.finish();

  std::printf("\n%lld frames, %lld foreground pixels, %lld hand pixels; %.2f ms per frame "
              "(both layers, one viewpoint)\n",
              static_cast<long long>(frames), total.fg, total.hand,
              frames ? classify_ms / double(frames) : 0.0);
  std::printf("\n%-34s %10s %10s %10s\n", "viewpoint", "pixels", "hand-arm", "parts");
  for (int v = 0; v < hotrack::kNumHandViewpoints; ++v) {
    const Counts& c = per_view[std::size_t(v)];
    std::printf("%-34s %10lld %9.1f%% %9.1f%%\n",
                hotrack::handViewpointName(static_cast<hotrack::HandViewpoint>(v)), c.fg,
                100 * c.handArm(), 100 * c.parts());
  }
  std::printf("%-34s %10lld %9.1f%% %9.1f%%\n", "all (true viewpoint's forest)", total.fg,
              100 * total.handArm(), 100 * total.parts());
  std::printf("%-34s %10lld %9.1f%% %9.1f%%\n", "all, without viewpoint selection",
              without_selection.fg, 100 * without_selection.handArm(),
              100 * without_selection.parts());
  std::printf("%-34s %10lld %9.1f%% %9.1f%%   (viewpoint right in %.1f%% of frames)\n",
              "all, no previous pose (most conf.)", automatic.fg, 100 * automatic.handArm(),
              100 * automatic.parts(),
              auto_frames ? 100.0 * double(auto_right_view) / double(auto_frames) : 0.0);
  printConfusion("hand-arm confusion", hand_arm_confusion, kHandArmNames);
  printConfusion("parts confusion (true hand pixels)", parts_confusion, kPartNames);

  if (!o.json.empty()) {
    nlohmann::json j;
    j["frames"] = frames;
    j["foreground_pixels"] = total.fg;
    j["hand_pixels"] = total.hand;
    j["hand_arm_accuracy"] = total.handArm();
    j["parts_accuracy"] = total.parts();
    j["parts_accuracy_without_viewpoint_selection"] = without_selection.parts();
    j["parts_accuracy_no_previous_pose"] = automatic.parts();
    j["viewpoint_choice_accuracy_no_previous_pose"] =
        auto_frames ? double(auto_right_view) / double(auto_frames) : 0.0;
    j["ms_per_frame"] = frames ? classify_ms / double(frames) : 0.0;
    for (int v = 0; v < hotrack::kNumHandViewpoints; ++v) {
      const Counts& c = per_view[std::size_t(v)];
      j["per_viewpoint"][hotrack::handViewpointName(static_cast<hotrack::HandViewpoint>(v))] = {
          {"foreground_pixels", c.fg},
          {"hand_arm_accuracy", c.handArm()},
          {"parts_accuracy", c.parts()}};
    }
    j["confusion_hand_arm"] = confusionJson(hand_arm_confusion);
    j["confusion_parts"] = confusionJson(parts_confusion);
    std::ofstream out(o.json);
    out << j.dump(2) << "\n";
    if (!out) {
      return fail(hotrack::Status(hotrack::StatusCode::kIoError, o.json + ": cannot write"));
    }
  }
  return 0;
}

}  // namespace

Command addEvalForestCommand(CLI::App& app) {
  auto options = std::make_shared<EvalForestOptions>();
  CLI::App* sub = app.add_subcommand(
      "eval-forest",
      "Per-pixel accuracy of the forests on a labelled training set (hotrack synth training)");
  sub->add_option("set", options->set, "Training-set directory")->required();
  sub->add_option("--model", options->model,
                  "Forest directory (or a .htf file in one); default: the shipped forests");
  sub->add_option("--json", options->json, "Write the numbers to this JSON file");
  sub->add_option("--frames", options->frames, "Evaluate only the first N frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  return [options] { return run(*options); };
}

}  // namespace hotrack_cli
