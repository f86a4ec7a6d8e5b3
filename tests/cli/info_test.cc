// `hotrack info` run as a user runs it: a process, its exit code, its stdout and stderr.
#include <string>

#include <gtest/gtest.h>

#include "cli/cli_runner.h"

using hotrack_test::CliRun;
using hotrack_test::runCli;
using hotrack_test::TempDir;

namespace {

TEST(InfoCommand, DescribesAWellFormedSequence) {
  TempDir scratch("cli"), dir("cli-seq");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  const CliRun run = runCli("info '" + dir.path() + "'", scratch);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  for (const char* expected :
       {"frames       4 at 30 fps", "image        32x24", "fx 40.000  fy 41.000  cx 16.000  cy 12.000",
        "hand         left, scale 1.1", "object       box, size_mm 60 40 100",
        "object hsv   [100 120 60] .. [130 255 255]", "color        yes", "labels       yes",
        "groundtruth  yes, 4 rows"}) {
    EXPECT_NE(run.out.find(expected), std::string::npos) << "missing '" << expected << "' in\n"
                                                         << run.out;
  }
}

TEST(InfoCommand, EveryBrokenSequenceExitsNonZeroWithTheReadersMessage) {
  for (const hotrack_test::BrokenSequenceCase& c : hotrack_test::brokenSequenceCases()) {
    SCOPED_TRACE(c.name);
    TempDir scratch("cli"), dir("cli-broken-" + c.name);
    ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
    c.breakIt(dir.path());
    const CliRun run = runCli("info '" + dir.path() + "'", scratch);
    EXPECT_FALSE(run.signalled) << "crashed";
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find(c.expected_message), std::string::npos) << "stderr: " << run.err;
  }
}

TEST(InfoCommand, BadCommandLinesAreUsageErrors) {
  TempDir scratch("cli");
  CliRun run = runCli("info", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("sequence is required"), std::string::npos) << run.err;
  run = runCli("frobnicate", scratch);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_FALSE(run.signalled);
  run = runCli("--version", scratch);
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("0."), std::string::npos) << run.out;
}

}  // namespace
