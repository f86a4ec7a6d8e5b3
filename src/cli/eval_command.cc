// `hotrack eval`: scores tracker output against a sequence's ground truth with the library's
// error measure (hotrack/eval.h) and prints the paper's Table 1 (mean ± sd per part and per
// sequence) and points of its Fig. 4b curve; optionally a JSON report and the Fig. 4b plot.
//
//   hotrack eval SEQ TRACKED.csv [SEQ TRACKED.csv ...] [--json FILE] [--plot FILE.png]
//   hotrack eval SEQUENCES_DIR RESULTS_DIR [--json FILE] [--plot FILE.png]
//
// With more than one sequence (or the directory form) there is an "overall" row that pools all
// frames of all sequences, so a long sequence weighs more than a short one, as in the paper's
// "average error over all frames of the 6 sequences".
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/eval_plot.h"
#include "hotrack/hotrack.h"

namespace fs = std::filesystem;

namespace hotrack_cli {

namespace {

struct EvalOptions {
  std::vector<std::string> paths;
  std::string json;
  std::string plot;
  double plot_max_mm = 50;
};

// The thresholds reported in the table and under "fraction_below_mm".
constexpr int kReportedThresholds[] = {10, 20, 30, 40, 50};
// The curve is sampled every 1/kCurveSteps mm: fine enough for a smooth plot, and every whole
// millimetre is an exact sample (k / 4.0 is exact in binary).
constexpr int kCurveSteps = 4;

int fail(const hotrack::Status& status) {
  std::cerr << "hotrack eval: " << status.toString() << "\n";
  return 1;
}

// One sequence to evaluate and the tracker output to score.
struct EvalInput {
  std::string name;      // the table row and the key under "sequences"
  std::string sequence;  // the sequence directory, as given or found
  std::string tracked;   // the tracker's CSV
};

struct SequenceResult {
  EvalInput input;
  hotrack::SequenceEvaluation evaluation;
};

// What one table row and one JSON entry show: a sequence's evaluation, or all pooled.
struct Summary {
  hotrack::ErrorStats fingertips, corners, combined;
  int truth_rows = 0;
  int skipped_frames = 0;
  int missing_estimate_rows = 0;
  int unmatched_estimate_rows = 0;
  std::vector<hotrack::ThresholdPoint> curve;
};

bool hasSequenceFile(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "sequence.yaml", ec) ||
         fs::is_regular_file(dir / "sequence.json", ec);
}

// The last path component, ignoring trailing slashes ("runs/Rigid/" -> "Rigid").
std::string baseName(const std::string& path) {
  fs::path p(path);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();
  const std::string name = p.filename().string();
  return name.empty() ? path : name;
}

// The directory form: every subdirectory of `sequences_dir` holding a sequence.yaml, with its
// result at <results_dir>/<name>/tracked.csv or <results_dir>/<name>.csv (exactly one of them).
hotrack::Expected<std::vector<EvalInput>> findDirectoryInputs(const std::string& sequences_dir,
                                                              const std::string& results_dir) {
  std::error_code ec;
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(sequences_dir, ec)) {
    std::error_code entry_ec;
    if (entry.is_directory(entry_ec) && hasSequenceFile(entry.path()))
      names.push_back(entry.path().filename().string());
  }
  if (ec) return hotrack::ioError(sequences_dir + ": cannot list (" + ec.message() + ")");
  if (names.empty())
    return hotrack::notFound(sequences_dir +
                             ": neither a sequence (no sequence.yaml) nor a directory of "
                             "sequences (no subdirectory has a sequence.yaml)");
  if (!fs::is_directory(results_dir, ec))
    return hotrack::notFound(results_dir +
                             ": no such results directory (with a directory of "
                             "sequences, the second argument is the directory of their results)");
  std::sort(names.begin(), names.end());
  std::vector<EvalInput> inputs;
  for (const std::string& name : names) {
    const std::string nested = (fs::path(results_dir) / name / "tracked.csv").string();
    const std::string flat = (fs::path(results_dir) / (name + ".csv")).string();
    const bool has_nested = fs::is_regular_file(nested, ec),
               has_flat = fs::is_regular_file(flat, ec);
    if (has_nested && has_flat)
      return hotrack::invalidArgument("sequence '" + name + "': both " + nested + " and " + flat +
                                      " exist; remove one so that it is clear which to score");
    if (!has_nested && !has_flat)
      return hotrack::notFound("sequence '" + name + "': no result, expected " + nested + " or " +
                               flat);
    inputs.push_back({name, (fs::path(sequences_dir) / name).string(), has_nested ? nested : flat});
  }
  return inputs;
}

// Turns the positional arguments into the list of sequences: pairs, or two directories.
hotrack::Expected<std::vector<EvalInput>> resolveInputs(const std::vector<std::string>& paths,
                                                        bool* directory_form) {
  *directory_form = false;
  std::error_code ec;
  if (paths.size() == 2 && fs::is_directory(paths[0], ec) && !hasSequenceFile(paths[0])) {
    *directory_form = true;
    return findDirectoryInputs(paths[0], paths[1]);
  }
  if (paths.size() < 2 || paths.size() % 2 != 0)
    return hotrack::invalidArgument(
        "expected pairs of <sequence> <tracked.csv>, or <sequences dir> <results dir>; got " +
        std::to_string(paths.size()) + (paths.size() == 1 ? " path" : " paths"));
  std::vector<EvalInput> inputs;
  for (std::size_t i = 0; i < paths.size(); i += 2)
    inputs.push_back({baseName(paths[i]), paths[i], paths[i + 1]});
  // Two sequences of one name (e.g. a/seq and b/seq): name the rows by the paths as given.
  std::set<std::string> seen;
  bool repeated = false;
  for (const EvalInput& in : inputs) repeated |= !seen.insert(in.name).second;
  if (repeated)
    for (EvalInput& in : inputs) in.name = in.sequence;
  return inputs;
}

std::string frameRange(const std::vector<std::int64_t>& frames) {
  if (frames.empty()) return "none";
  return std::to_string(frames.front()) + ".." + std::to_string(frames.back());
}

hotrack::Expected<SequenceResult> evaluateInput(const EvalInput& input,
                                                const hotrack::EvaluationOptions& options) {
  auto info = hotrack::readSequenceInfo(input.sequence);
  if (!info) return info.status();
  const std::string truth_path = (fs::path(input.sequence) / "groundtruth.csv").string();
  std::error_code ec;
  // Only nothing there is "no ground truth"; a directory, FIFO or unreadable file there is
  // readPointTable's error saying which.
  if (!fs::exists(fs::symlink_status(truth_path, ec)))
    return hotrack::notFound(truth_path +
                             ": file not found (the sequence has no ground truth "
                             "to evaluate against)");
  auto truth = hotrack::readPointTable(truth_path);
  if (!truth) return truth.status();
  if (fs::is_directory(input.tracked, ec))
    return hotrack::invalidArgument(input.tracked + ": is a directory, expected the tracker's CSV");
  if (!fs::exists(fs::symlink_status(input.tracked, ec)))
    return hotrack::notFound(input.tracked + ": file not found (the tracker's CSV)");
  auto tracked = hotrack::readPointTable(input.tracked);
  if (!tracked) return tracked.status();

  auto evaluation = hotrack::evaluateSequence(*tracked, *truth, info->object, options);
  if (!evaluation) return evaluation.status().withContext(input.tracked);

  // A sequence without any annotated frame (possible in short synthetic ones) is reported, with
  // n/a means, rather than failing the whole run. But no estimate for any annotated frame is
  // almost always the wrong file (or the wrong sequence): say so instead of a row of n/a.
  if (evaluation->evaluated_frames == 0 && evaluation->missing_estimate_rows == 0) {
    std::cerr << "hotrack eval: note: " << input.name << ": " << truth_path
              << " has no annotated frame; nothing to score\n";
  } else if (evaluation->evaluated_frames == 0) {
    std::vector<std::int64_t> tracked_frames, annotated_frames;
    for (const hotrack::AnnotatedPoints& row : tracked->rows) tracked_frames.push_back(row.frame);
    for (const hotrack::FrameError& f : evaluation->frames)
      if (f.outcome != hotrack::FrameOutcome::kNoAnnotation) annotated_frames.push_back(f.frame);
    return hotrack::invalidArgument(
        input.tracked + ": has no row for any annotated frame of " + truth_path + " (its " +
        std::to_string(tracked_frames.size()) + " rows are frames " + frameRange(tracked_frames) +
        "; the annotated frames are " + frameRange(annotated_frames) + ")");
  }
  if (evaluation->missing_estimate_rows > 0)
    std::cerr << "hotrack eval: note: " << input.name << ": " << evaluation->missing_estimate_rows
              << " annotated frames have no row in " << input.tracked
              << "; they count as tracking failures\n";
  if (evaluation->unmatched_estimate_rows > 0)
    std::cerr << "hotrack eval: note: " << input.name << ": " << evaluation->unmatched_estimate_rows
              << " rows of " << input.tracked
              << " are frames without a ground-truth row; they are ignored\n";
  return SequenceResult{input, std::move(*evaluation)};
}

Summary summarize(const hotrack::SequenceEvaluation& ev) {
  Summary s;
  s.fingertips = ev.fingertips;
  s.corners = ev.corners;
  s.combined = ev.combined;
  s.truth_rows = ev.truth_rows;
  s.skipped_frames = ev.skipped_frames;
  s.missing_estimate_rows = ev.missing_estimate_rows;
  s.unmatched_estimate_rows = ev.unmatched_estimate_rows;
  s.curve = ev.curve;
  return s;
}

// Mean and population deviation of the scored per-frame errors of one part, as the library
// computes them for one sequence.
hotrack::ErrorStats poolStats(const std::vector<SequenceResult>& results,
                              hotrack::PartOutcome hotrack::FrameError::*outcome,
                              std::optional<double> hotrack::FrameError::*value) {
  hotrack::ErrorStats s;
  std::vector<double> values;
  for (const SequenceResult& r : results) {
    for (const hotrack::FrameError& f : r.evaluation.frames) {
      if (f.*outcome == hotrack::PartOutcome::kMissingEstimate) ++s.missing_estimate_frames;
      if (f.*outcome == hotrack::PartOutcome::kScored) values.push_back(*(f.*value));
    }
  }
  s.scored_frames = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0, squares = 0;
  for (double v : values) sum += v;
  const double mean = sum / values.size();
  for (double v : values) squares += (v - mean) * (v - mean);
  s.mean_mm = mean;
  s.stddev_mm = std::sqrt(squares / values.size());
  return s;
}

// All frames of all sequences as one: every sequence was evaluated with the same thresholds.
Summary pool(const std::vector<SequenceResult>& results) {
  Summary s;
  using FE = hotrack::FrameError;
  s.fingertips = poolStats(results, &FE::fingertips, &FE::fingertips_mm);
  s.corners = poolStats(results, &FE::corners, &FE::corners_mm);
  s.combined = poolStats(results, &FE::combined, &FE::combined_mm);
  s.curve = results.front().evaluation.curve;
  for (hotrack::ThresholdPoint& p : s.curve) p.frames_under = p.frames_total = 0;
  for (const SequenceResult& r : results) {
    const hotrack::SequenceEvaluation& ev = r.evaluation;
    s.truth_rows += ev.truth_rows;
    s.skipped_frames += ev.skipped_frames;
    s.missing_estimate_rows += ev.missing_estimate_rows;
    s.unmatched_estimate_rows += ev.unmatched_estimate_rows;
    for (std::size_t i = 0; i < s.curve.size(); ++i) {
      s.curve[i].frames_under += ev.curve[i].frames_under;
      s.curve[i].frames_total += ev.curve[i].frames_total;
    }
  }
  for (hotrack::ThresholdPoint& p : s.curve)
    p.fraction = p.frames_total > 0 ? double(p.frames_under) / p.frames_total : 0.0;
  return s;
}

// The curve point at exactly `mm` (thresholds are k / kCurveSteps, so whole mm are exact).
const hotrack::ThresholdPoint& curveAt(const Summary& s, int mm) {
  return s.curve[static_cast<std::size_t>(mm) * kCurveSteps];
}

nlohmann::json optionalJson(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json summaryJson(const Summary& s) {
  nlohmann::json j;
  j["fingertips_mm"] = optionalJson(s.fingertips.mean_mm);
  j["fingertips_std_mm"] = optionalJson(s.fingertips.stddev_mm);
  j["fingertips_frames"] = s.fingertips.scored_frames;
  j["fingertips_frames_missing"] = s.fingertips.missing_estimate_frames;
  j["object_mm"] = optionalJson(s.corners.mean_mm);
  j["object_std_mm"] = optionalJson(s.corners.stddev_mm);
  j["object_frames"] = s.corners.scored_frames;
  j["object_frames_missing"] = s.corners.missing_estimate_frames;
  j["combined_mm"] = optionalJson(s.combined.mean_mm);
  j["combined_std_mm"] = optionalJson(s.combined.stddev_mm);
  j["frames_evaluated"] = s.combined.scored_frames;
  j["frames_missing"] = s.combined.missing_estimate_frames;
  j["frames_missing_rows"] = s.missing_estimate_rows;
  j["frames_without_annotation"] = s.skipped_frames;
  j["truth_rows"] = s.truth_rows;
  j["unmatched_estimate_rows"] = s.unmatched_estimate_rows;
  nlohmann::json below = nlohmann::json::object();
  for (int mm : kReportedThresholds) {
    const hotrack::ThresholdPoint& p = curveAt(s, mm);
    below[std::to_string(mm)] = p.frames_total > 0 ? nlohmann::json(p.fraction) : nullptr;
  }
  j["fraction_below_mm"] = below;
  return j;
}

// Pads to `width` characters on the left; "±" is two bytes but one character.
std::string padLeft(const std::string& text, std::size_t width) {
  std::size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80;
  return chars >= width ? text : std::string(width - chars, ' ') + text;
}

std::string meanCell(const hotrack::ErrorStats& s) {
  if (!s.mean_mm) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f ± %.2f", *s.mean_mm, *s.stddev_mm);
  return text;
}

void printTable(const std::vector<std::pair<std::string, Summary>>& rows) {
  std::size_t name_width = 8;
  for (const auto& row : rows) name_width = std::max(name_width, row.first.size());
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out =
        cells[0] + std::string(name_width - std::min(name_width, cells[0].size()), ' ');
    const std::size_t widths[] = {18, 18, 18, 8, 8};
    for (std::size_t i = 1; i < cells.size(); ++i)
      out += "  " + padLeft(cells[i], i <= 5 ? widths[i - 1] : 7);
    std::printf("%s\n", out.c_str());
  };
  std::vector<std::string> header = {"sequence",      "fingertips (mm)", "object (mm)",
                                     "combined (mm)", "frames",          "missing"};
  for (int mm : kReportedThresholds) header.push_back("<=" + std::to_string(mm) + "mm");
  line(header);
  for (const auto& [name, s] : rows) {
    std::vector<std::string> cells = {name,
                                      meanCell(s.fingertips),
                                      meanCell(s.corners),
                                      meanCell(s.combined),
                                      std::to_string(s.combined.scored_frames),
                                      std::to_string(s.combined.missing_estimate_frames)};
    for (int mm : kReportedThresholds) {
      char text[16];
      const hotrack::ThresholdPoint& p = curveAt(s, mm);
      std::snprintf(text, sizeof text, "%.1f%%", 100.0 * p.fraction);
      cells.push_back(p.frames_total > 0 ? text : "n/a");
    }
    line(cells);
  }
}

hotrack::Status writeJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return hotrack::ioError(path + ": cannot open for writing");
  out << j.dump(2) << "\n";
  out.close();
  if (!out) return hotrack::ioError(path + ": write failed");
  return hotrack::Status();
}

hotrack_cli::ConsistencyCurve curveOf(const std::string& label, const Summary& s, bool emphasised) {
  hotrack_cli::ConsistencyCurve c;
  c.label = label;
  c.emphasised = emphasised;
  for (const hotrack::ThresholdPoint& p : s.curve) {
    c.thresholds_mm.push_back(p.threshold_mm);
    c.fractions.push_back(p.fraction);
  }
  return c;
}

int runEval(const EvalOptions& options) {
  bool directory_form = false;
  auto inputs = resolveInputs(options.paths, &directory_form);
  if (!inputs) return fail(inputs.status());

  // The curve reaches the plot's right end and at least the largest reported threshold.
  hotrack::EvaluationOptions eval_options;
  eval_options.thresholds_mm.clear();
  const int max_mm = std::max(50, static_cast<int>(std::ceil(options.plot_max_mm)));
  for (int k = 0; k <= max_mm * kCurveSteps; ++k)
    eval_options.thresholds_mm.push_back(double(k) / kCurveSteps);

  // Everything is read and scored before anything is printed: an error leaves no half report.
  std::vector<SequenceResult> results;
  for (const EvalInput& input : *inputs) {
    auto result = evaluateInput(input, eval_options);
    if (!result) return fail(result.status());
    results.push_back(std::move(*result));
  }

  const bool several = directory_form || results.size() > 1;
  std::vector<std::pair<std::string, Summary>> rows;
  for (const SequenceResult& r : results) rows.emplace_back(r.input.name, summarize(r.evaluation));
  const Summary overall = several ? pool(results) : rows.front().second;
  if (several) rows.emplace_back("overall", overall);
  printTable(rows);

  if (!options.json.empty()) {
    nlohmann::json j = summaryJson(overall);
    if (several) {
      j["sequence"] = "overall";
      nlohmann::json sequences = nlohmann::json::object();
      for (std::size_t i = 0; i < results.size(); ++i) {
        nlohmann::json entry = summaryJson(rows[i].second);
        entry["sequence"] = results[i].input.sequence;
        entry["tracked"] = results[i].input.tracked;
        sequences[results[i].input.name] = entry;
      }
      j["sequences"] = sequences;
    } else {
      j["sequence"] = results.front().input.sequence;
      j["tracked"] = results.front().input.tracked;
    }
    const hotrack::Status written = writeJson(options.json, j);
    if (!written.ok()) return fail(written);
  }

  if (!options.plot.empty()) {
    std::vector<hotrack_cli::ConsistencyCurve> curves;
    // A sequence without scored frames has no curve (a flat 0 % line would say "all failed").
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (!rows[i].second.curve.empty() && rows[i].second.curve.front().frames_total > 0)
        curves.push_back(curveOf(rows[i].first, rows[i].second, several && i + 1 == rows.size()));
    hotrack_cli::ConsistencyPlotOptions plot_options;
    plot_options.max_threshold_mm = options.plot_max_mm;
    const hotrack::Status written = writeConsistencyPlot(options.plot, curves, plot_options);
    if (!written.ok()) return fail(written);
  }
  return 0;
}

}  // namespace

Command addEvalCommand(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand(
      "eval",
      "Score tracker output against ground truth: fingertip, object and combined error (mm) per "
      "sequence and the fraction of frames under 10..50 mm");
  sub->add_option(
         "paths", options->paths,
         "<sequence> <tracked.csv> pairs, or <sequences dir> <results dir> (each "
         "sequence's result is <results dir>/<name>/tracked.csv or <results dir>/<name>.csv)")
      ->required();
  sub->add_option("--json", options->json, "Also write the results as JSON to this file");
  sub->add_option("--plot", options->plot,
                  "Also draw the consistency curve (fraction of frames under each error "
                  "threshold) into this PNG");
  sub->add_option("--plot-max-mm", options->plot_max_mm,
                  "Right end of the plot's threshold axis in mm (default 50)")
      ->check(CLI::Range(1.0, 1000.0));
  return [options] { return runEval(*options); };
}

}  // namespace hotrack_cli
