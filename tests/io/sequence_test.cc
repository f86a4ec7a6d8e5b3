// The sequence reader and writer: round trips, and every malformed sequence rejected by name.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <hotrack/sequence.h>

#include "support/test_support.h"

namespace fs = std::filesystem;
using hotrack::StatusCode;
using hotrack_test::TempDir;

namespace {

// Reads everything a sequence holds through the library; the first error, or ok.
hotrack::Status readWholeSequence(const std::string& dir) {
  auto source = hotrack::ImageSequenceSource::open(dir);
  if (!source) return source.status();
  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  for (std::int64_t i = 0;; ++i) {
    hotrack::Status status = (*source)->next(&frame);
    if (status.code() == StatusCode::kEndOfStream) break;
    if (!status.ok()) return status;
    if ((*source)->hasLabels()) HOTRACK_RETURN_IF_ERROR((*source)->readLabels(i, &labels));
  }
  if ((*source)->hasGroundTruth()) {
    auto table = (*source)->readGroundTruth();
    if (!table) return table.status();
  }
  return hotrack::Status();
}

TEST(SequenceRoundTrip, FramesInfoLabelsAndGroundTruthComeBackExactly) {
  TempDir dir("roundtrip");
  hotrack_test::TestSequenceOptions options;
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path(), options).ok());

  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok()) << source.status().toString();
  const hotrack::SequenceInfo& info = (*source)->info();
  const hotrack::SequenceInfo expected = hotrack_test::testSequenceInfo(options);
  EXPECT_EQ(info.frames, options.frames);
  EXPECT_TRUE(info.camera == expected.camera);
  EXPECT_EQ(info.hand_side, hotrack::HandSide::kLeft);
  EXPECT_DOUBLE_EQ(info.hand_scale, 1.1);
  EXPECT_EQ(info.object.shape, hotrack::ObjectShape::kBox);
  EXPECT_EQ(info.object.size_mm, Eigen::Vector3d(60, 40, 100));
  EXPECT_TRUE(info.has_hsv);
  EXPECT_EQ(info.hsv_low, (std::array<int, 3>{100, 120, 60}));
  EXPECT_EQ(info.hsv_high, (std::array<int, 3>{130, 255, 255}));
  EXPECT_TRUE((*source)->hasColor());
  EXPECT_TRUE((*source)->hasLabels());
  EXPECT_TRUE((*source)->hasGroundTruth());
  EXPECT_TRUE((*source)->intrinsics() == expected.camera);

  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  for (int i = 0; i < options.frames; ++i) {
    ASSERT_TRUE((*source)->next(&frame).ok());
    EXPECT_EQ(frame.index, i);
    EXPECT_DOUBLE_EQ(frame.timestamp_s, i / 30.0);
    ASSERT_EQ(frame.width(), options.width);
    ASSERT_TRUE(frame.hasColor());
    ASSERT_TRUE((*source)->readLabels(i, &labels).ok());
    const hotrack::RgbdFrameView view = frame.view();
    for (int y = 0; y < options.height; ++y) {
      for (int x = 0; x < options.width; ++x) {
        ASSERT_EQ(view.depth.at(x, y), 500 + x + 10 * y + 100 * i);
        ASSERT_EQ(view.color.row(y)[3 * x + 1], y);
        ASSERT_EQ(labels[std::size_t(y) * options.width + x], (x + y) % 9);
      }
    }
  }
  hotrack::Status end = (*source)->next(&frame);
  EXPECT_EQ(end.code(), StatusCode::kEndOfStream);
  EXPECT_EQ((*source)->next(&frame).code(), StatusCode::kEndOfStream);  // and stays there

  auto table = (*source)->readGroundTruth();
  ASSERT_TRUE(table.ok()) << table.status().toString();
  ASSERT_EQ(table->rows.size(), std::size_t(options.frames));
  const hotrack::AnnotatedPoints& row = table->rows[2];
  EXPECT_EQ(row.frame, 2);
  ASSERT_TRUE(row.fingertips[0].has_value());
  EXPECT_NEAR((*row.fingertips[0] - Eigen::Vector3d(3.5, -2.25, 400.125)).norm(), 0, 1e-9);
  EXPECT_FALSE(row.fingertips[1].has_value());
  EXPECT_FALSE(row.corners[1].has_value());
  ASSERT_TRUE(row.corners[0].has_value());
  EXPECT_NEAR((*row.corners[0] - Eigen::Vector3d(10, 20, 502)).norm(), 0, 1e-9);
}

TEST(SequenceRoundTrip, WithoutOptionalFolders) {
  TempDir dir("plain");
  hotrack_test::TestSequenceOptions options;
  options.color = options.labels = options.groundtruth = false;
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path(), options).ok());
  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok());
  EXPECT_FALSE((*source)->hasColor());
  EXPECT_FALSE((*source)->hasLabels());
  EXPECT_FALSE((*source)->hasGroundTruth());
  std::vector<std::uint8_t> labels;
  EXPECT_EQ((*source)->readLabels(0, &labels).code(), StatusCode::kNotFound);
  EXPECT_EQ((*source)->readGroundTruth().status().code(), StatusCode::kNotFound);
  hotrack::RgbdFrame frame;
  ASSERT_TRUE((*source)->next(&frame).ok());
  EXPECT_FALSE(frame.hasColor());
  EXPECT_TRUE(frame.view().color.empty());
}

// The object's colour range with no colour images: refused when the sequence is opened, naming
// the keys and the folder, not at every track() (issue 21 defect 8).
TEST(SequenceReader, AColourRangeWithoutColourImagesIsRefused) {
  TempDir dir("hsv_no_color");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  std::filesystem::remove_all(dir.path() + "/color");
  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(source.status().message().find("hsv_low"), std::string::npos);
  EXPECT_NE(source.status().message().find("/color/ is missing"), std::string::npos)
      << source.status().message();
}

TEST(SequenceReader, EveryBrokenSequenceIsRejectedWithAMessageNamingTheProblem) {
  for (const hotrack_test::BrokenSequenceCase& c : hotrack_test::brokenSequenceCases()) {
    SCOPED_TRACE(c.name);
    TempDir dir("broken-" + c.name);
    ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
    ASSERT_TRUE(readWholeSequence(dir.path()).ok()) << "the sequence must be valid before breaking";
    c.breakIt(dir.path());
    const hotrack::Status status = readWholeSequence(dir.path());
    EXPECT_FALSE(status.ok());
    EXPECT_NE(status.code(), StatusCode::kEndOfStream);
    EXPECT_NE(status.message().find(c.expected_message), std::string::npos)
        << "message: " << status.message() << "\nexpected to contain: " << c.expected_message;
  }
}

TEST(SequenceReader, AcceptsJsonWithTheSameKeysAndIgnoresUnknownKeys) {
  TempDir dir("json");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  fs::remove(dir.file("sequence.yaml"));
  hotrack_test::writeTextFile(dir.file("sequence.json"), R"({
    "format_version": 1, "fps": 15.0, "depth_scale_mm": 0.125,
    "camera": {"width": 32, "height": 24, "fx": 40.0, "fy": 41.0, "cx": 16.0, "cy": 12.0},
    "hand": {"side": "right"},
    "sensor": {"model": "something new"},
    "frames": 4
  })");
  auto info = hotrack::readSequenceInfo(dir.path());
  ASSERT_TRUE(info.ok()) << info.status().toString();
  EXPECT_DOUBLE_EQ(info->fps, 15.0);
  EXPECT_DOUBLE_EQ(info->depth_scale_mm, 0.125);
  EXPECT_EQ(info->hand_side, hotrack::HandSide::kRight);
  EXPECT_DOUBLE_EQ(info->hand_scale, 1.0);  // optional key, default
  EXPECT_EQ(info->object.shape, hotrack::ObjectShape::kNone);
  EXPECT_FALSE(info->has_hsv);
  EXPECT_TRUE(readWholeSequence(dir.path()).ok());
}

TEST(SequenceReader, ObjectKeysAreValidated) {
  struct Case {
    std::string object_yaml;
    std::string expected;
  } cases[] = {
      {"object:\n   shape: box\n   size_mm: [ 60., 40. ]\n", "key 'object.size_mm' has 2 values, expected 3"},
      {"object:\n   shape: cone\n   size_mm: [ 60. ]\n", "key 'object.shape' is 'cone'"},
      {"object:\n   shape: sphere\n", "key 'object.size_mm' is missing"},
      {"object:\n   shape: cylinder\n   size_mm: [ 60., -4. ]\n", "object.size_mm[1]"},
      {"object:\n   hsv_low: [ 1, 2, 3 ]\n", "key 'object.hsv_high' is missing"},
      {"object:\n   hsv_low: [ 1, 2, 3 ]\n   hsv_high: [ 200, 2, 3 ]\n", "object.hsv_high[0] = 200"},
      {"object:\n   hsv_low: [ 1, 2.5, 3 ]\n   hsv_high: [ 20, 2, 3 ]\n", "object.hsv_low[1]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.object_yaml);
    TempDir dir("object-keys");
    hotrack_test::writeTextFile(dir.file("sequence.yaml"),
                                "%YAML:1.0\n---\nformat_version: 1\nfps: 30.\ndepth_scale_mm: 1.\n"
                                "camera:\n   width: 32\n   height: 24\n   fx: 40.\n   fy: 41.\n"
                                "   cx: 16.\n   cy: 12.\nhand:\n   side: left\n" +
                                    c.object_yaml + "frames: 0\n");
    auto info = hotrack::readSequenceInfo(dir.path());
    ASSERT_FALSE(info.ok());
    EXPECT_NE(info.status().message().find(c.expected), std::string::npos)
        << info.status().message();
  }
}

TEST(SequenceReader, NextAfterABadFrameGoesOnToTheNextFrame) {
  TempDir dir("skip");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  hotrack_test::writeTextFile(hotrack::sequenceFramePath(dir.path(), "depth", 1), "broken");
  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok());
  hotrack::RgbdFrame frame;
  EXPECT_TRUE((*source)->next(&frame).ok());
  EXPECT_EQ((*source)->next(&frame).code(), StatusCode::kParseError);
  ASSERT_TRUE((*source)->next(&frame).ok());
  EXPECT_EQ(frame.index, 2);
}

TEST(SequenceReader, SeekAndRandomAccess) {
  TempDir dir("seek");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok());
  hotrack::RgbdFrame frame;
  ASSERT_TRUE((*source)->seek(3).ok());
  ASSERT_TRUE((*source)->next(&frame).ok());
  EXPECT_EQ(frame.index, 3);
  EXPECT_EQ(frame.view().depth.at(0, 0), 800);
  EXPECT_EQ((*source)->read(4, &frame).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*source)->read(-1, &frame).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*source)->read(0, nullptr).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*source)->seek(5).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE((*source)->read(1, &frame).ok());
  EXPECT_EQ(frame.index, 1);
}

TEST(SequenceReader, ReusedFrameKeepsItsBuffers) {
  TempDir dir("reuse");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok());
  hotrack::RgbdFrame frame;
  ASSERT_TRUE((*source)->next(&frame).ok());
  const std::uint16_t* depth = frame.depthData();
  const std::uint8_t* color = frame.colorData();
  ASSERT_TRUE((*source)->next(&frame).ok());
  EXPECT_EQ(frame.depthData(), depth);
  EXPECT_EQ(frame.colorData(), color);
}

TEST(SequenceWriter, RejectsInconsistentFramesAndUseAfterFinish) {
  TempDir dir("writer");
  hotrack_test::TestSequenceOptions options;
  auto writer = hotrack::SequenceWriter::create(dir.path(), hotrack_test::testSequenceInfo(options));
  ASSERT_TRUE(writer.ok());
  hotrack::RgbdFrame small;
  small.resize(10, 10, false);
  hotrack::Status status = (*writer)->write(small.view());
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("expected 32x24"), std::string::npos) << status.message();

  hotrack::RgbdFrame frame;
  frame.resize(32, 24, true);
  ASSERT_TRUE((*writer)->write(frame.view()).ok());
  frame.resize(32, 24, false);
  status = (*writer)->write(frame.view());
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("frame 1"), std::string::npos) << status.message();

  hotrack::PointTable truth;
  truth.rows.resize(1);
  truth.rows[0].frame = 5;
  (*writer)->setGroundTruth(truth);
  status = (*writer)->finish();
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("row for frame 5"), std::string::npos) << status.message();
  truth.rows[0].frame = 0;
  (*writer)->setGroundTruth(truth);
  ASSERT_TRUE((*writer)->finish().ok());
  EXPECT_EQ((*writer)->finish().code(), StatusCode::kFailedPrecondition);
  frame.resize(32, 24, true);
  EXPECT_EQ((*writer)->write(frame.view()).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ((*writer)->framesWritten(), 1);
  EXPECT_TRUE(readWholeSequence(dir.path()).ok());
}

TEST(SequenceReader, UnreadableFilesSayPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file: no permission check to test";
  for (const char* file : {"sequence.yaml", "groundtruth.csv", "depth/000002.png"}) {
    SCOPED_TRACE(file);
    TempDir dir("unreadable");
    ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
    fs::permissions(dir.file(file), fs::perms::none);
    const hotrack::Status status = readWholeSequence(dir.path());
    EXPECT_EQ(status.code(), StatusCode::kIoError);
    EXPECT_NE(status.message().find(dir.file(file) + ": permission denied"), std::string::npos)
        << status.message();
  }
}

TEST(SequenceReader, ADanglingLinkIsNotFoundAndSaysSo) {
  TempDir dir("dangling");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  fs::remove(dir.file("sequence.yaml"));
  fs::create_symlink("elsewhere.yaml", dir.file("sequence.yaml"));
  const hotrack::Status status = readWholeSequence(dir.path());
  EXPECT_EQ(status.code(), StatusCode::kNotFound);
  EXPECT_NE(status.message().find("sequence.yaml: sequence description not found (a symbolic "
                                  "link to a missing file)"),
            std::string::npos)
      << status.message();
}

// The process's virtual size in bytes (VmSize in /proc/self/status), or 0 if unknown.
std::uint64_t virtualSizeBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmSize:", 0) == 0) return std::stoull(line.substr(7)) * 1024;
  return 0;
}

// A PNG that claims a huge image is refused from its header: reading it must not allocate the
// image. In a child limited to 256 MiB more address space than it has, the 1.8 GB a decoder
// would ask for cannot be had (before the header check, the read failed with "cannot decode").
TEST(SequenceReader, AHugeImageHeaderIsRefusedWithoutAllocatingTheImage) {
  TempDir dir("huge-header");
  ASSERT_TRUE(hotrack_test::writeTestSequence(dir.path()).ok());
  const std::string path = hotrack::sequenceFramePath(dir.path(), "depth", 1);
  hotrack_test::patchPngSize(path, 30000, 30000, /*fix_crc=*/true);
  EXPECT_LT(fs::file_size(path), 10000u);
  auto source = hotrack::ImageSequenceSource::open(dir.path());
  ASSERT_TRUE(source.ok()) << source.status().toString();
  hotrack::RgbdFrame frame;
  const hotrack::Status status = (*source)->read(1, &frame);
  EXPECT_EQ(status.code(), StatusCode::kParseError);
  EXPECT_EQ(status.message(), path + ": image is 30000x30000 (PNG header), sequence.yaml says "
                                     "camera 32x24");
  EXPECT_TRUE((*source)->read(2, &frame).ok());  // the other frames read as before

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)  // they reserve huge shadows
  const std::uint64_t size = virtualSizeBytes();
  if (size == 0) GTEST_SKIP() << "no /proc/self/status: the address-space check is left out";
  EXPECT_EXIT(
      {
        const rlim_t limit = rlim_t(size + (std::uint64_t(256) << 20));
        struct rlimit bound;  // (no braced initialiser: its comma would split the macro)
        bound.rlim_cur = limit;
        bound.rlim_max = limit;
        if (::setrlimit(RLIMIT_AS, &bound) != 0) std::_Exit(2);
        const hotrack::Status s = (*source)->read(1, &frame);
        std::_Exit(s.message().find("(PNG header)") != std::string::npos ? 0 : 1);
      },
      testing::ExitedWithCode(0), "");
#endif
}

TEST(SequenceInfo, FrameCountAndObjectSizeHaveFiniteRanges) {
  hotrack::SequenceInfo info = hotrack_test::testSequenceInfo({});
  info.frames = hotrack::kMaxSequenceFrames;
  EXPECT_TRUE(info.validate().ok()) << info.validate().toString();
  info.frames = hotrack::kMaxSequenceFrames + 1;
  EXPECT_EQ(info.validate().message(), "frames = 100000001: must be 0 to 100000000 (10^8)");
  info.frames = -1;
  EXPECT_EQ(info.validate().message(), "frames = -1: must be 0 to 100000000 (10^8)");
  info = hotrack_test::testSequenceInfo({});
  info.object.size_mm.z() = hotrack::kMaxObjectSizeMm;
  EXPECT_TRUE(info.validate().ok()) << info.validate().toString();
  info.object.size_mm.z() = 1e300;
  EXPECT_EQ(info.validate().message(),
            "object.size_mm[2] = 1e+300 for a box: must be a positive length in mm, at most 1e6");
}

TEST(SequenceWriter, RejectsAnInvalidDescription) {
  TempDir dir("writer-info");
  hotrack::SequenceInfo info = hotrack_test::testSequenceInfo({});
  info.camera.fy = 0;
  auto writer = hotrack::SequenceWriter::create(dir.path(), info);
  ASSERT_FALSE(writer.ok());
  EXPECT_NE(writer.status().message().find("camera.fy"), std::string::npos);
  info = hotrack_test::testSequenceInfo({});
  info.hsv_high[2] = 256;
  writer = hotrack::SequenceWriter::create(dir.path(), info);
  ASSERT_FALSE(writer.ok());
  EXPECT_NE(writer.status().message().find("object.hsv_high[2]"), std::string::npos);
}

}  // namespace
