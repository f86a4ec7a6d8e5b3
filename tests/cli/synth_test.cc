// `hotrack synth` run as outside scripts run it: a process, its exit code, its output files.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli/cli_runner.h"
#include "hotrack/sequence.h"
#include "support/test_support.h"

using hotrack_test::TempDir;
namespace fs = std::filesystem;

using hotrack_test::CliRun;
using hotrack_test::runCli;

TEST(SynthCommand, BenchmarkWritesTheSixSequences) {
  TempDir scratch("cli-synth"), dir("cli-synth-bench");
  const CliRun run =
      runCli("synth benchmark --out '" + dir.path() + "' --frames 3 --seed 9 --noise off", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Not a terminal: plain progress lines, ending at 100 %.
  EXPECT_NE(run.err.find("100%"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find('\r'), std::string::npos);
  for (const char* name : {"Rigid", "Rotate", "Occlusion", "Grasp1", "Grasp2", "Pinch"}) {
    auto source = hotrack::ImageSequenceSource::open(dir.file(name));
    ASSERT_TRUE(source.ok()) << name << ": " << source.status().toString();
    EXPECT_EQ((*source)->frameCount(), 3) << name;
    EXPECT_TRUE((*source)->hasGroundTruth()) << name;
    EXPECT_TRUE((*source)->hasLabels()) << name;
  }
}

TEST(SynthCommand, BenchmarkWithDistractorsDrawsMoreInTheDepthCut) {
  TempDir scratch("cli-synth"), plain("cli-synth-plain"), busy("cli-synth-busy");
  CliRun run = runCli("synth benchmark --out '" + plain.path() + "' --frames 1 --noise off",
                      scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = runCli("synth benchmark --out '" + busy.path() +
                   "' --frames 1 --noise off --distractors person,table",
               scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto a = hotrack::ImageSequenceSource::open(plain.file("Rigid"));
  auto b = hotrack::ImageSequenceSource::open(busy.file("Rigid"));
  ASSERT_TRUE(a.ok() && b.ok());
  hotrack::RgbdFrame fa, fb;
  ASSERT_TRUE((*a)->read(0, &fa).ok() && (*b)->read(0, &fb).ok());
  int nearer = 0;
  for (int i = 0; i < fa.width() * fa.height(); ++i)
    nearer += fb.depthData()[i] > 0 && fb.depthData()[i] + 20 < fa.depthData()[i];
  EXPECT_GT(nearer, 2000) << "a person and things on a table come in front of the wall";
}

TEST(SynthCommand, BenchmarkAt640x480HasTheSameFieldOfView) {
  TempDir scratch("cli-synth"), dir("cli-synth-640");
  const CliRun run = runCli("synth benchmark --out '" + dir.path() +
                                "' --frames 1 --noise off --resolution 640x480",
                            scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto source = hotrack::ImageSequenceSource::open(dir.file("Rigid"));
  ASSERT_TRUE(source.ok()) << source.status().toString();
  const hotrack::CameraIntrinsics c = (*source)->intrinsics();
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_NEAR(c.fx, 2 * 224.502, 1e-6);
  EXPECT_NEAR(c.cx, 320.0, 1e-6);
}

TEST(SynthCommand, TrainingWritesASet) {
  TempDir scratch("cli-synth"), dir("cli-synth-train");
  const CliRun run =
      runCli("synth training --out '" + dir.path() + "' --count 4 --seed 2", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok()) << source.status().toString();
  EXPECT_EQ((*source)->frameCount(), 4);
  EXPECT_TRUE(fs::exists(dir.file("training.yaml")));
}

TEST(SynthCommand, BadCommandLinesFailWithAMessage) {
  TempDir scratch("cli-synth");
  CliRun run = runCli("synth", scratch);
  EXPECT_NE(run.exit_code, 0);
  run = runCli("synth benchmark", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("--out"), std::string::npos) << run.err;
  run = runCli("synth benchmark --out /tmp/x --noise maybe", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_FALSE(run.signalled);
  run = runCli("synth training --out /tmp/x", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("--count"), std::string::npos) << run.err;
  run = runCli("synth training --out /tmp/x --count 0", scratch);
  EXPECT_NE(run.exit_code, 0);
  run = runCli("synth benchmark --out /tmp/x --distractors person,sofa", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("sofa"), std::string::npos) << run.err;
  run = runCli("synth benchmark --out /tmp/x --resolution 800x600", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("800x600"), std::string::npos) << run.err;
  run = runCli("synth training --out /tmp/x --count 2 --person 1.5", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("--person"), std::string::npos) << run.err;
  // A directory that cannot be created: a library error, exit 1, on stderr.
  TempDir blocked("cli-synth-blocked");
  hotrack_test::writeTextFile(blocked.file("file"), "not a directory");
  run = runCli("synth benchmark --frames 1 --out '" + blocked.file("file") + "'", scratch);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("hotrack synth:"), std::string::npos) << run.err;
}

TEST(SynthCommand, HandMeshDrawsTheMeshOrNamesTheBadFile) {
  TempDir scratch("cli-synth"), dir("cli-synth-mesh");
  const std::string mesh =
      std::string(HOTRACK_TEST_SOURCE_DIR) + "/models/meshes/webxr-generic-hand/right.glb";
  // Grasp2's hand is a left one: the right mesh is mirrored for it.
  CliRun run = runCli("synth benchmark --out '" + dir.file("bench") +
                          "' --frames 1 --noise off --hand-mesh '" + mesh + "'",
                      scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir.file("bench/Grasp2/labels/000000.png")));
  run = runCli(
      "synth training --out '" + dir.file("train") + "' --count 2 --hand-mesh '" + mesh + "'",
      scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir.file("train/labels/000001.png")));
  run = runCli("synth training --out '" + dir.file("bad") + "' --count 1 --hand-mesh /no/hand.glb",
               scratch);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("/no/hand.glb"), std::string::npos) << run.err;
}
