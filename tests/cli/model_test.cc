// `hotrack model hand|object FILE` on good and malformed model files.
#include <string>

#include <gtest/gtest.h>

#include "cli/cli_runner.h"

using hotrack_test::CliRun;
using hotrack_test::runCli;
using hotrack_test::TempDir;

namespace {

// Replaces the first occurrence of `from` in the file, failing the test if it is absent.
void edit(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = hotrack_test::readTextFile(path);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  hotrack_test::writeTextFile(path, text);
}

TEST(ModelCommand, WritesAndReadsTheDefaultModels) {
  TempDir dir("cli-model");
  CliRun run = runCli("model hand --write-default '" + dir.file("hand.yaml") + "'", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = runCli("model hand '" + dir.file("hand.yaml") + "'", dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("wrist to middle fingertip 185.0 mm"), std::string::npos) << run.out;
  run = runCli("model object --write-default '" + dir.file("box.yaml") + "'", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = runCli("model object '" + dir.file("box.yaml") + "'", dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("gaussians    32"), std::string::npos) << run.out;
}

TEST(ModelCommand, MalformedFilesExitNonZeroNamingTheKey) {
  TempDir dir("cli-model-bad");
  ASSERT_EQ(runCli("model hand --write-default '" + dir.file("hand.yaml") + "'", dir).exit_code, 0);
  ASSERT_EQ(runCli("model object --write-default '" + dir.file("box.yaml") + "'", dir).exit_code,
            0);
  edit(dir.file("hand.yaml"), "length_mm: 84.", "length_mm: -84.");
  CliRun run = runCli("model hand '" + dir.file("hand.yaml") + "'", dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("bones[0].length_mm"), std::string::npos) << run.err;

  edit(dir.file("box.yaml"), "n_gaussians: 32", "n_gaussians: 999");
  run = runCli("model object '" + dir.file("box.yaml") + "'", dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("n_gaussians"), std::string::npos) << run.err;

  hotrack_test::writeTextFile(dir.file("garbage.yaml"), "garbage: [\n");
  for (const char* kind : {"hand", "object"}) {
    run = runCli(std::string("model ") + kind + " '" + dir.file("garbage.yaml") + "'", dir);
    EXPECT_EQ(run.exit_code, 1) << kind;
    EXPECT_FALSE(run.signalled);
    EXPECT_NE(run.err.find("garbage.yaml"), std::string::npos) << run.err;
  }
  run = runCli("model hand '" + dir.file("missing.yaml") + "'", dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("not found"), std::string::npos) << run.err;
  run = runCli("model shoe '" + dir.file("hand.yaml") + "'", dir);
  EXPECT_NE(run.exit_code, 0);
}

}  // namespace
