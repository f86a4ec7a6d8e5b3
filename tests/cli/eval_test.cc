// `hotrack eval` run as outside scripts run it: a process, its exit code, its table, its JSON
// and its plot. The tracked CSVs have known offsets from the ground truth, so every number of
// the report is known exactly.
#include "hotrack/eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "cli/cli_runner.h"
#include "hotrack/groundtruth.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using hotrack_test::CliRun;
using hotrack_test::runCli;
using hotrack_test::TempDir;
using nlohmann::json;

namespace {

// A box corner layout (60 x 40 x 100 mm, axis-aligned at 600 mm): any symmetry other than the
// identity moves a corner by 40 mm or more, so small offsets are scored as given.
hotrack::AnnotatedPoints truthRow(std::int64_t frame, bool with_corners) {
  hotrack::AnnotatedPoints row;
  row.frame = frame;
  for (int i = 0; i < hotrack::kNumFingertips; ++i)
    row.fingertips[i] = Eigen::Vector3d(-40.5 + 20 * i, 10.25 + frame, 450 + 2 * i);
  if (with_corners) {
    row.corners[0] = Eigen::Vector3d(-30, -20, 550 + frame);
    row.corners[1] = Eigen::Vector3d(30, -20, 550 + frame);
    row.corners[2] = Eigen::Vector3d(-30, 20, 550 + frame);
  }
  return row;
}

// The truth row moved: fingertips by `tips_mm` along (0.6, 0.8, 0), corners by `corners_mm`
// along (0, 0.6, 0.8); whole-millimetre offsets keep every distance exact.
hotrack::AnnotatedPoints trackedRow(const hotrack::AnnotatedPoints& truth, double tips_mm,
                                    double corners_mm) {
  hotrack::AnnotatedPoints row;
  row.frame = truth.frame;
  for (int i = 0; i < hotrack::kNumFingertips; ++i)
    row.fingertips[i] = *truth.fingertips[i] + tips_mm * Eigen::Vector3d(0.6, 0.8, 0);
  // The tracker fills every cell, also for corners the truth leaves empty.
  const Eigen::Vector3d placeholder(0, 0, 600);
  for (int k = 0; k < hotrack::kNumCorners; ++k)
    row.corners[k] = truth.corners[k]
                         ? *truth.corners[k] + corners_mm * Eigen::Vector3d(0, 0.6, 0.8)
                         : placeholder;
  row.extra = {0.0, 1.5};
  return row;
}

// A sequence (the small test one, ground truth replaced) with `frames` annotated frames.
void writeSequence(const std::string& dir, int frames, bool with_corners) {
  hotrack_test::TestSequenceOptions options;
  options.frames = frames;
  options.color = false;
  options.labels = false;
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir, options).ok());
  hotrack::PointTable truth;
  for (int i = 0; i < frames; ++i) truth.rows.push_back(truthRow(i, with_corners));
  ASSERT_TRUE(hotrack::writePointTable(dir + "/groundtruth.csv", truth).ok());
}

// A tracked CSV, as `hotrack track` writes it (with its own extra columns): row i of the truth
// moved by tips_mm[i] and corners_mm[i]; only as many rows as tips_mm has.
void writeTracked(const std::string& path, const std::vector<double>& tips_mm,
                  const std::vector<double>& corners_mm, bool with_corners,
                  std::int64_t first_frame = 0) {
  hotrack::PointTable table;
  table.extra_columns = {"status", "energy"};
  for (std::size_t i = 0; i < tips_mm.size(); ++i) {
    hotrack::AnnotatedPoints row =
        trackedRow(truthRow(static_cast<std::int64_t>(i), with_corners), tips_mm[i], corners_mm[i]);
    row.frame = first_frame + static_cast<std::int64_t>(i);
    table.rows.push_back(row);
  }
  fs::create_directories(fs::path(path).parent_path());
  ASSERT_TRUE(hotrack::writePointTable(path, table).ok());
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / v.size();
}

double populationStd(const std::vector<double>& v) {
  const double m = mean(v);
  double sq = 0;
  for (double x : v) sq += (x - m) * (x - m);
  return std::sqrt(sq / v.size());
}

json readJson(const std::string& path) {
  const std::string text = hotrack_test::readTextFile(path);
  return json::parse(text, nullptr, /*allow_exceptions=*/false);
}

std::string quoted(const std::string& path) { return "'" + path + "'"; }

const char* const kEntryKeys[] = {"fingertips_mm",     "object_mm",      "combined_mm",
                                  "fingertips_std_mm", "object_std_mm",  "combined_std_mm",
                                  "frames_evaluated",  "frames_missing", "fraction_below_mm"};

TEST(EvalCommand, OneSequenceGivesTheKnownErrorsAndFractions) {
  TempDir scratch("cli-eval"), seq("cli-eval-seq");
  writeSequence(seq.path(), 5, true);
  // Frame 4 has no tracked row: a failure, in the fractions' denominators, not in the means.
  const std::vector<double> tips = {5, 15, 20, 45}, corners = {10, 10, 10, 10};
  writeTracked(scratch.file("tracked.csv"), tips, corners, true);

  const CliRun run =
      runCli("eval " + quoted(seq.path()) + " " + quoted(scratch.file("tracked.csv")) + " --json " +
                 quoted(scratch.file("eval.json")),
             scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("1 annotated frames have no row"), std::string::npos) << run.err;
  for (const char* expected : {"fingertips (mm)", "object (mm)", "combined (mm)", "<=10mm",
                               "<=50mm", "21.25 ± 14.74", "10.00 ± 0.00", "20.0%"}) {
    EXPECT_NE(run.out.find(expected), std::string::npos) << "missing '" << expected << "' in\n"
                                                         << run.out;
  }
  EXPECT_EQ(run.out.find("overall"), std::string::npos) << run.out;

  const json j = readJson(scratch.file("eval.json"));
  ASSERT_TRUE(j.is_object()) << hotrack_test::readTextFile(scratch.file("eval.json"));
  for (const char* key : kEntryKeys) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.contains("sequences"));
  EXPECT_EQ(j["sequence"], seq.path());
  EXPECT_NEAR(j["fingertips_mm"].get<double>(), mean(tips), 1e-9);
  EXPECT_NEAR(j["fingertips_std_mm"].get<double>(), populationStd(tips), 1e-9);
  EXPECT_NEAR(j["object_mm"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["object_std_mm"].get<double>(), 0.0, 1e-9);
  // Combined = mean over the 8 points of a frame: (5 · tips + 3 · 10) / 8.
  std::vector<double> combined;
  for (double t : tips) combined.push_back((5 * t + 30) / 8);  // 6.875, 13.125, 16.25, 31.875
  EXPECT_NEAR(j["combined_mm"].get<double>(), mean(combined), 1e-9);
  EXPECT_NEAR(j["combined_std_mm"].get<double>(), populationStd(combined), 1e-9);
  EXPECT_EQ(j["frames_evaluated"], 4);
  EXPECT_EQ(j["frames_missing"], 1);
  const json& below = j["fraction_below_mm"];
  EXPECT_DOUBLE_EQ(below["10"].get<double>(), 1.0 / 5);
  EXPECT_DOUBLE_EQ(below["20"].get<double>(), 3.0 / 5);
  EXPECT_DOUBLE_EQ(below["30"].get<double>(), 3.0 / 5);
  EXPECT_DOUBLE_EQ(below["40"].get<double>(), 4.0 / 5);
  EXPECT_DOUBLE_EQ(below["50"].get<double>(), 4.0 / 5);
}

// Two sequences: A (4 frames, everything 5 mm off) and B (2 frames, fingertips exactly 10 mm
// off, no object annotated).
struct TwoSequences {
  TempDir sequences{"cli-eval-seqs"};
  TempDir results{"cli-eval-results"};
  TwoSequences() {
    writeSequence(sequences.file("A"), 4, true);
    writeSequence(sequences.file("B"), 2, false);
    fs::create_directories(sequences.file("notes"));  // no sequence.yaml: not a sequence
    hotrack_test::writeTextFile(sequences.file("notes/readme.txt"), "not a sequence\n");
  }
  void writeResults(const std::string& a_path, const std::string& b_path) const {
    writeTracked(a_path, {5, 5, 5, 5}, {5, 5, 5, 5}, true);
    writeTracked(b_path, {10, 10}, {0, 0}, false);
  }
};

void expectTwoSequenceReport(const json& j) {
  ASSERT_TRUE(j.is_object());
  ASSERT_TRUE(j.contains("sequences")) << j.dump(2);
  const json& a = j["sequences"]["A"];
  const json& b = j["sequences"]["B"];
  for (const char* key : kEntryKeys) {
    EXPECT_TRUE(a.contains(key)) << key;
    EXPECT_TRUE(b.contains(key)) << key;
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_NEAR(a["fingertips_mm"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(a["object_mm"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(a["combined_mm"].get<double>(), 5.0, 1e-9);
  EXPECT_EQ(a["frames_evaluated"], 4);
  EXPECT_NEAR(b["fingertips_mm"].get<double>(), 10.0, 1e-9);
  EXPECT_TRUE(b["object_mm"].is_null());
  EXPECT_TRUE(b["object_std_mm"].is_null());
  EXPECT_NEAR(b["combined_mm"].get<double>(), 10.0, 1e-9);
  EXPECT_EQ(b["frames_evaluated"], 2);
  // B's frames are exactly 10 mm off: "below" is "at most".
  EXPECT_DOUBLE_EQ(b["fraction_below_mm"]["10"].get<double>(), 1.0);

  // Overall pools the 6 frames: the longer sequence weighs more.
  EXPECT_EQ(j["sequence"], "overall");
  EXPECT_NEAR(j["fingertips_mm"].get<double>(), (4 * 5.0 + 2 * 10.0) / 6, 1e-9);
  EXPECT_NEAR(j["fingertips_std_mm"].get<double>(), populationStd({5, 5, 5, 5, 10, 10}), 1e-9);
  EXPECT_NEAR(j["object_mm"].get<double>(), 5.0, 1e-9);  // B has no object frames
  EXPECT_NEAR(j["combined_mm"].get<double>(), (4 * 5.0 + 2 * 10.0) / 6, 1e-9);
  EXPECT_EQ(j["frames_evaluated"], 6);
  EXPECT_EQ(j["frames_missing"], 0);
  EXPECT_DOUBLE_EQ(j["fraction_below_mm"]["10"].get<double>(), 1.0);
}

TEST(EvalCommand, DirectoryFormScoresEverySequenceAndPoolsThemOverall) {
  TempDir scratch("cli-eval");
  TwoSequences two;
  // Both result layouts: <results>/<name>/tracked.csv and <results>/<name>.csv.
  two.writeResults(two.results.file("A/tracked.csv"), two.results.file("B.csv"));
  const CliRun run =
      runCli("eval " + quoted(two.sequences.path()) + " " + quoted(two.results.path()) +
                 " --json " + quoted(scratch.file("eval.json")),
             scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* expected : {"\nA ", "\nB ", "\noverall ", "n/a"})
    EXPECT_NE(run.out.find(expected), std::string::npos) << "missing '" << expected << "' in\n"
                                                         << run.out;
  EXPECT_EQ(run.out.find("notes"), std::string::npos) << run.out;
  const json j = readJson(scratch.file("eval.json"));
  expectTwoSequenceReport(j);
  EXPECT_EQ(j["sequences"].size(), 2u);
  EXPECT_EQ(j["sequences"]["A"]["tracked"], two.results.file("A/tracked.csv"));
  EXPECT_EQ(j["sequences"]["B"]["tracked"], two.results.file("B.csv"));
}

TEST(EvalCommand, PairsFormGivesTheSameReport) {
  TempDir scratch("cli-eval");
  TwoSequences two;
  two.writeResults(two.results.file("a.csv"), two.results.file("b.csv"));
  const CliRun run =
      runCli("eval " + quoted(two.sequences.file("A")) + " " + quoted(two.results.file("a.csv")) +
                 " " + quoted(two.sequences.file("B")) + " " + quoted(two.results.file("b.csv")) +
                 " --json " + quoted(scratch.file("eval.json")),
             scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("\noverall "), std::string::npos) << run.out;
  expectTwoSequenceReport(readJson(scratch.file("eval.json")));
}

TEST(EvalCommand, PlotIsAReadablePngWithCurves) {
  TempDir scratch("cli-eval");
  TwoSequences two;
  two.writeResults(two.results.file("A.csv"), two.results.file("B.csv"));
  const std::string png = scratch.file("consistency.png");
  const CliRun run = runCli("eval " + quoted(two.sequences.path()) + " " +
                                quoted(two.results.path()) + " --plot " + quoted(png),
                            scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const cv::Mat image = cv::imread(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty()) << png;
  EXPECT_EQ(image.cols, 800);
  EXPECT_EQ(image.rows, 560);
  ASSERT_EQ(image.type(), CV_8UC3);
  int non_white = 0, coloured = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (p != cv::Vec3b(255, 255, 255)) ++non_white;
      if (std::abs(p[0] - p[1]) > 40 || std::abs(p[1] - p[2]) > 40) ++coloured;
    }
  }
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));  // white background
  EXPECT_GT(non_white, image.total() / 50) << "axes, grid and text";
  EXPECT_LT(non_white, image.total() / 2);
  EXPECT_GT(coloured, 200) << "the sequences' curves";

  // Without --plot nothing is drawn.
  fs::remove(png);
  ASSERT_EQ(
      runCli("eval " + quoted(two.sequences.path()) + " " + quoted(two.results.path()), scratch)
          .exit_code,
      0);
  EXPECT_FALSE(fs::exists(png));
}

// Every bad invocation exits 1 (a usage error: CLI11's non-zero code) with a message naming
// what is wrong, and never crashes.
TEST(EvalCommand, BadInputsFailWithAMessage) {
  TempDir scratch("cli-eval"), seq("cli-eval-seq");
  writeSequence(seq.path(), 4, true);
  const std::string tracked = scratch.file("tracked.csv");
  writeTracked(tracked, {5, 5, 5, 5}, {5, 5, 5, 5}, true);
  const std::string shifted = scratch.file("shifted.csv");
  writeTracked(shifted, {5, 5, 5, 5}, {5, 5, 5, 5}, true, /*first_frame=*/100);
  const std::string garbage = scratch.file("garbage.csv");
  hotrack_test::writeTextFile(garbage, "frame,foo\n0,1\n");
  const std::string no_truth = scratch.file("no-truth");
  hotrack_test::writeTextFile(no_truth + "/sequence.yaml",
                              hotrack_test::readTextFile(seq.file("sequence.yaml")));
  TempDir dirs("cli-eval-dirs"), results("cli-eval-dir-results");
  writeSequence(dirs.file("S"), 4, true);
  writeTracked(results.file("S/tracked.csv"), {5, 5, 5, 5}, {5, 5, 5, 5}, true);
  writeTracked(results.file("S.csv"), {5, 5, 5, 5}, {5, 5, 5, 5}, true);
  TempDir no_results("cli-eval-no-results");

  struct Case {
    std::string args;
    std::string expected;  // in stderr
  };
  const std::vector<Case> cases = {
      {quoted(seq.path()) + " " + quoted(scratch.file("missing.csv")), "missing.csv"},
      {quoted(seq.path()) + " " + quoted(shifted), "has no row for any annotated frame"},
      {quoted(seq.path()) + " " + quoted(garbage), "garbage.csv"},
      {quoted(seq.path()) + " " + quoted(tracked) + " " + quoted(seq.path()), "got 3 paths"},
      {quoted(seq.path()), "got 1 path"},
      {quoted(scratch.file("nowhere")) + " " + quoted(tracked), "nowhere"},
      {quoted(no_truth) + " " + quoted(tracked), "groundtruth.csv"},
      {quoted(seq.path()) + " " + quoted(scratch.path()), "is a directory"},
      {quoted(dirs.path()) + " " + quoted(results.path()), "both"},
      {quoted(dirs.path()) + " " + quoted(no_results.path()), "no result, expected"},
      {quoted(dirs.path()) + " " + quoted(scratch.file("absent")), "no such results directory"},
      {quoted(no_results.path()) + " " + quoted(results.path()), "no subdirectory has a"},
      {quoted(seq.path()) + " " + quoted(tracked) + " --json " +
           quoted(scratch.file("absent/x.json")),
       "x.json"},
      {quoted(seq.path()) + " " + quoted(tracked) + " --plot " +
           quoted(scratch.file("absent/x.png")),
       "x.png"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun run = runCli("eval " + c.args, scratch);
    EXPECT_FALSE(run.signalled) << "crashed";
    EXPECT_EQ(run.exit_code, 1) << run.out;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << "stderr: " << run.err;
  }

  for (const std::string& args :
       {std::string("eval"), "eval " + quoted(seq.path()) + " " + quoted(tracked) + " --frobnicate",
        "eval " + quoted(seq.path()) + " " + quoted(tracked) + " --plot-max-mm 0"}) {
    SCOPED_TRACE(args);
    const CliRun run = runCli(args, scratch);
    EXPECT_FALSE(run.signalled) << "crashed";
    EXPECT_NE(run.exit_code, 0);
    EXPECT_FALSE(run.err.empty());
  }
}

}  // namespace
