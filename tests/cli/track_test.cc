// `hotrack track` run as a user runs it: on a short generated sequence it writes tracked.csv
// (the ground truth's 25 columns first, one row per frame), summary.json, overlay pictures and
// a video, and `hotrack eval` scores its output; bad arguments exit 1 naming what was wrong.
#include <gtest/gtest.h>
#include <hotrack/groundtruth.h>
#include <hotrack/synth.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_runner.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using hotrack_test::CliRun;
using hotrack_test::runCli;
using hotrack_test::TempDir;
using nlohmann::json;

namespace {

constexpr int kFrames = 8;

// One generated Rotate sequence of kFrames frames per process.
const std::string& sequence() {
  static TempDir dir("cli-track-seq");
  static const std::string path = [] {
    hotrack::BenchmarkOptions options;
    options.frames = kFrames;
    const hotrack::Status s =
        hotrack::writeBenchmarkSequence(hotrack::BenchmarkSequence::kRotate, dir.path(), options);
    EXPECT_TRUE(s.ok()) << s.toString();
    return dir.path();
  }();
  return path;
}

std::string quoted(const std::string& path) { return "'" + path + "'"; }

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

json readJson(const std::string& path) {
  const std::string text = hotrack_test::readTextFile(path);
  return json::parse(text, nullptr, false);
}

TEST(TrackCommand, WritesTheTableTheSummaryTheOverlaysAndAVideo) {
  TempDir scratch("cli"), out("cli-track-out");
  const std::string video = out.file("v.avi");
  const CliRun run = runCli("track " + quoted(sequence()) + " --out " + quoted(out.path()) +
                                " --quiet --video " + quoted(video),
                            scratch);
  ASSERT_FALSE(run.signalled) << "crashed: " << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("of 8 frames"), std::string::npos) << run.out;
  std::printf("%s", run.out.c_str());

  // tracked.csv: the 25 columns of groundtruth.csv first, then the tracker's; a row per frame.
  const std::vector<std::string> lines =
      splitLines(hotrack_test::readTextFile(out.file("tracked.csv")));
  ASSERT_EQ(lines.size(), std::size_t(kFrames + 1));
  const std::vector<std::string> header = splitCells(lines[0]);
  const std::vector<std::string>& known = hotrack::pointTableColumns();
  ASSERT_EQ(known.size(), 25u);
  ASSERT_GT(header.size(), known.size());
  for (std::size_t i = 0; i < known.size(); ++i) EXPECT_EQ(header[i], known[i]) << "column " << i;
  EXPECT_EQ(header[25], "status");
  for (int i = 1; i <= kFrames; ++i) {
    const std::vector<std::string> cells = splitCells(lines[std::size_t(i)]);
    EXPECT_EQ(cells.size(), header.size()) << "row " << i;
    EXPECT_EQ(cells[0], std::to_string(i - 1));
    EXPECT_FALSE(cells[1].empty()) << "row " << i << " has no thumb";
  }
  auto table = hotrack::readPointTable(out.file("tracked.csv"));
  ASSERT_TRUE(table.ok()) << table.status().toString();
  EXPECT_EQ(table->rows.size(), std::size_t(kFrames));

  // summary.json
  const json summary = readJson(out.file("summary.json"));
  ASSERT_FALSE(summary.is_discarded()) << hotrack_test::readTextFile(out.file("summary.json"));
  EXPECT_EQ(summary.value("frames", -1), kFrames);
  ASSERT_TRUE(summary.contains("tracked_frames"));
  EXPECT_GT(summary["tracked_frames"].get<int>(), 0);
  EXPECT_LE(summary["tracked_frames"].get<int>(), kFrames);
  ASSERT_TRUE(summary.contains("median_ms"));
  ASSERT_TRUE(summary.contains("p95_ms"));
  EXPECT_GT(summary["median_ms"].get<double>(), 0.0);
  EXPECT_GE(summary["p95_ms"].get<double>(), summary["median_ms"].get<double>());
  ASSERT_TRUE(summary.contains("stage_median_ms"));
  for (const char* stage : {"segment", "mixture", "optimise"}) {
    ASSERT_TRUE(summary["stage_median_ms"].contains(stage)) << stage;
    EXPECT_GE(summary["stage_median_ms"][stage].get<double>(), 0.0);
  }
  EXPECT_EQ(summary.value("classifier", ""), "forest");  // the default, labels/ or not
  int counted = 0;
  for (const auto& [name, count] : summary["status_counts"].items()) {
    EXPECT_TRUE(name == "tracked" || name == "initialised" || name == "lost" || name == "no_hand")
        << name;
    counted += count.get<int>();
  }
  EXPECT_EQ(counted, kFrames);
  std::printf("summary: %s\n", summary.dump().c_str());

  // Overlays and video.
  for (const char* kind : {"color", "depth"}) {
    const std::string png = out.file(std::string("overlay/") + kind + "/000000.png");
    const cv::Mat image = cv::imread(png, cv::IMREAD_UNCHANGED);
    EXPECT_FALSE(image.empty()) << png;
    EXPECT_TRUE(fs::exists(out.file(std::string("overlay/") + kind + "/000007.png")));
  }
  ASSERT_TRUE(fs::exists(video));
  EXPECT_GT(fs::file_size(video), 1000u);

  // hotrack eval reads the table.
  const std::string report = out.file("eval.json");
  const CliRun eval = runCli("eval " + quoted(sequence()) + " " + quoted(out.file("tracked.csv")) +
                                 " --json " + quoted(report),
                             scratch);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const json scores = readJson(report);
  ASSERT_FALSE(scores.is_discarded());
  EXPECT_EQ(scores.value("frames_evaluated", -1) + scores.value("frames_missing", -1), kFrames);
  EXPECT_TRUE(scores["combined_mm"].is_number()) << scores.dump();
  std::printf("eval: combined %s mm over %d frames\n", scores["combined_mm"].dump().c_str(),
              scores.value("frames_evaluated", -1));
}

TEST(TrackCommand, OverlayEveryAndFrames) {
  TempDir scratch("cli"), out("cli-track-out");
  const CliRun run = runCli("track " + quoted(sequence()) + " --out " + quoted(out.path()) +
                                " --quiet --frames 5 --overlay-every 2",
                            scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(splitLines(hotrack_test::readTextFile(out.file("tracked.csv"))).size(), 6u);
  EXPECT_EQ(readJson(out.file("summary.json")).value("frames", -1), 5);
  EXPECT_TRUE(fs::exists(out.file("overlay/color/000002.png")));
  EXPECT_TRUE(fs::exists(out.file("overlay/color/000004.png")));
  EXPECT_FALSE(fs::exists(out.file("overlay/color/000001.png")));
  EXPECT_FALSE(fs::exists(out.file("overlay/color/000005.png")));
}

TEST(TrackCommand, AblationFlagsRun) {
  const std::vector<std::string> flag_sets = {
      "--data-only",
      "--no-semantic --proposals align",
      "--proposals label --threads 1",
      "--no-occlusion --no-contact --no-temporal --self-overlap-weight 1",
      "--optimizer lbfgs --iterations 5 --labels none",
      "--init-from-groundtruth",
      "--optimizer gd --hand-model " + quoted(sequence() + "/hand_model.yaml"),
  };
  for (const std::string& flags : flag_sets) {
    SCOPED_TRACE(flags);
    TempDir scratch("cli"), out("cli-track-out");
    const CliRun run = runCli("track " + quoted(sequence()) + " --out " + quoted(out.path()) +
                                  " --quiet --frames 3 --overlay-every 0 " + flags,
                              scratch);
    EXPECT_FALSE(run.signalled) << "crashed";
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const json summary = readJson(out.file("summary.json"));
    ASSERT_FALSE(summary.is_discarded());
    EXPECT_EQ(summary.value("frames", -1), 3);
    if (flags.find("--labels none") != std::string::npos) {
      EXPECT_EQ(summary.value("classifier", ""), "none");
    }
    EXPECT_FALSE(fs::exists(out.file("overlay/color/000000.png")));
  }
}

// A run that fails part-way (a damaged depth file) leaves no summary.json, neither its own nor
// the earlier run's beside its partial tracked.csv.
TEST(TrackCommand, AFailedRunLeavesNoStaleSummary) {
  TempDir scratch("cli-stale"), copy("cli-stale-seq"), out("cli-stale-out");
  fs::copy(sequence(), copy.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const std::string dest = " --out " + quoted(out.path()) + " --quiet --overlay-every 0";
  CliRun run = runCli("track " + quoted(copy.path()) + dest, scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_TRUE(fs::exists(out.file("summary.json")));
  {
    std::ofstream damaged(copy.path() + "/depth/000003.png", std::ios::trunc);
    damaged << "not a png";
  }
  run = runCli("track " + quoted(copy.path()) + dest, scratch);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("000003"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out.file("summary.json")));
  EXPECT_FALSE(fs::exists(out.file("summary.json.tmp")));
}

TEST(TrackCommand, BadArgumentsExitOneNamingThem) {
  TempDir scratch("cli"), out("cli-track-out"), plain("cli-track-plain");
  hotrack_test::TestSequenceOptions small;
  small.labels = false;
  ASSERT_TRUE(hotrack_test::writeTestSequence(plain.path(), small).ok());
  struct Case {
    std::string args;
    std::string expected;  // in stderr
  };
  const std::string seq = quoted(sequence());
  const std::string dest = " --out " + quoted(out.path()) + " --quiet";
  {
    std::ofstream corrupt(scratch.file("corrupt_hand.yaml"));
    corrupt << "%YAML:1.0\n---\nformat_version: 1\nside: sideways\n";
  }
  const std::vector<Case> cases = {
      {"track " + quoted(out.file("no-such-sequence")) + dest, "no-such-sequence"},
      {"track " + seq + dest + " --hand-model " + quoted(scratch.file("missing.yaml")),
       "missing.yaml"},
      {"track " + seq + dest + " --hand-model " + quoted(scratch.file("corrupt_hand.yaml")),
       "--hand-model"},
      {"track " + seq + dest + " --proposals sometimes", "--proposals sometimes"},
      {"track " + seq + dest + " --threads 3", "--threads 3"},
      {"track " + seq + dest + " --labels bogus", "--labels bogus"},
      {"track " + seq + dest + " --optimizer newton", "--optimizer newton"},
      {"track " + seq + dest + " --iterations 0", "optimizer.iterations"},
      {"track " + quoted(plain.path()) + dest + " --labels oracle", "labels"},
      {"track " + seq + dest + " --hand-scale bogus", "--hand-scale bogus"},
      {"track " + seq + dest + " --hand-scale 5", "--hand-scale 5"},
      {"track " + quoted(plain.path()) + dest + " --init-from-groundtruth",
       "--init-from-groundtruth"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun run = runCli(c.args, scratch);
    EXPECT_FALSE(run.signalled) << "crashed";
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << "stderr: " << run.err;
    EXPECT_NE(run.err.find("hotrack track"), std::string::npos) << "stderr: " << run.err;
  }
  // Usage errors are CLI11's.
  CliRun run = runCli("track " + seq, scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("--out"), std::string::npos) << run.err;
  run = runCli("track " + seq + dest + " --overlay-every -1", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_FALSE(run.signalled);
}

}  // namespace
