// The point-table CSV (groundtruth.csv and the tracker's output).
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <hotrack/groundtruth.h>

#include "support/test_support.h"

using hotrack_test::TempDir;

namespace {

std::string header() {
  std::string h;
  for (const std::string& c : hotrack::pointTableColumns()) h += (h.empty() ? "" : ",") + c;
  return h;
}

std::string emptyRow(int frame) { return std::to_string(frame) + std::string(24, ','); }

TEST(PointTable, HasTheTwentyFiveColumnsOfTheFormat) {
  const auto& c = hotrack::pointTableColumns();
  ASSERT_EQ(c.size(), 25u);
  EXPECT_EQ(c.front(), "frame");
  EXPECT_EQ(c[1], "thumb_x");
  EXPECT_EQ(c[15], "little_z");
  EXPECT_EQ(c[16], "c0_x");
  EXPECT_EQ(c.back(), "c2_z");
}

TEST(PointTable, RoundTripKeepsPointsEmptiesAndExtraColumns) {
  TempDir dir("table");
  hotrack::PointTable table;
  table.extra_columns = {"status", "energy"};
  for (int f : {0, 1, 5}) {
    hotrack::AnnotatedPoints row;
    row.frame = f;
    row.fingertips[4] = Eigen::Vector3d(f, -1.25, 300.5);
    if (f != 1) row.corners[2] = Eigen::Vector3d(7, 8, 9);
    row.extra = {double(f), std::nullopt};
    table.rows.push_back(row);
  }
  ASSERT_TRUE(hotrack::writePointTable(dir.file("t.csv"), table).ok());
  auto back = hotrack::readPointTable(dir.file("t.csv"));
  ASSERT_TRUE(back.ok()) << back.status().toString();
  EXPECT_EQ(back->extra_columns, table.extra_columns);
  ASSERT_EQ(back->rows.size(), 3u);
  EXPECT_EQ(back->rows[2].frame, 5);
  EXPECT_EQ(*back->rows[2].fingertips[4], Eigen::Vector3d(5, -1.25, 300.5));
  EXPECT_FALSE(back->rows[2].fingertips[0].has_value());
  EXPECT_FALSE(back->rows[1].corners[2].has_value());
  EXPECT_TRUE(back->rows[0].corners[2].has_value());
  ASSERT_EQ(back->rows[2].extra.size(), 2u);
  EXPECT_EQ(back->rows[2].extra[0], 5.0);
  EXPECT_FALSE(back->rows[2].extra[1].has_value());
  EXPECT_EQ(back->find(5), &back->rows[2]);
  EXPECT_EQ(back->find(2), nullptr);
  EXPECT_EQ(back->find(-3), nullptr);
}

TEST(PointTable, ColumnsAreFoundByNameInAnyOrderWithCrLfAndTrailingBlankLines) {
  TempDir dir("order");
  // Put an extra column first and reverse the known ones.
  auto columns = hotrack::pointTableColumns();
  std::string text = "note";
  for (auto it = columns.rbegin(); it != columns.rend(); ++it) text += "," + *it;
  text += "\r\n";
  // Values: c2_z, c2_y, c2_x (the first known after note) = 3, 2, 1; frame (last) = 7.
  text += "hello,3,2,1" + std::string(22, ',') + "7\r\n\r\n\n";
  hotrack_test::writeTextFile(dir.file("t.csv"), text);
  auto table = hotrack::readPointTable(dir.file("t.csv"));
  ASSERT_TRUE(table.ok()) << table.status().toString();
  ASSERT_EQ(table->rows.size(), 1u);
  EXPECT_EQ(table->rows[0].frame, 7);
  ASSERT_TRUE(table->rows[0].corners[2].has_value());
  EXPECT_EQ(*table->rows[0].corners[2], Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(table->rows[0].fingertips[0].has_value());
  EXPECT_TRUE(table->extra_columns == std::vector<std::string>{"note"});
}

TEST(PointTable, MalformedFilesAreRejectedWithFileLineAndColumn) {
  struct Case {
    std::string name, text, expected;
  } cases[] = {
      {"partial", header() + "\n0,1,2" + std::string(22, ',') + "\n", "line 2 point 'thumb' has 2 of x, y, z"},
      {"long_row", header() + "\n" + emptyRow(0) + ",,\n", "line 2: 27 cells, the header has 25"},
      {"frame_text", header() + "\nx" + std::string(24, ',') + "\n", "line 2 column 'frame': 'x'"},
      {"frame_negative", header() + "\n-1" + std::string(24, ',') + "\n", "column 'frame': '-1'"},
      {"frame_fraction", header() + "\n1.5" + std::string(24, ',') + "\n", "column 'frame': '1.5'"},
      {"nan", header() + "\n0,nan,1,1" + std::string(21, ',') + "\n", "column 'thumb_x': 'nan'"},
      {"duplicate_column", header() + ",thumb_x\n", "column 'thumb_x' appears twice"},
      {"empty_column_name", header() + ",\n", "column 26 has an empty name"},
      {"repeated_frame", header() + "\n" + emptyRow(3) + "\n" + emptyRow(3) + "\n",
       "line 3: frame 3 does not follow frame 3"},
      {"blank_line_inside", header() + "\n" + emptyRow(0) + "\n\n" + emptyRow(1) + "\n",
       "line 4: follows an empty line"},
      {"header_only_missing", "frame,thumb_x\n", "missing column 'thumb_y'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir dir("bad-table");
    const std::string path = dir.file(c.name + ".csv");
    hotrack_test::writeTextFile(path, c.text);
    auto table = hotrack::readPointTable(path);
    ASSERT_FALSE(table.ok());
    EXPECT_EQ(table.status().code(), hotrack::StatusCode::kParseError);
    EXPECT_NE(table.status().message().find(path), std::string::npos) << table.status().message();
    EXPECT_NE(table.status().message().find(c.expected), std::string::npos)
        << table.status().message();
  }
}

TEST(PointTable, MissingFileIsNotFound) {
  auto table = hotrack::readPointTable("/nonexistent/groundtruth.csv");
  ASSERT_FALSE(table.ok());
  EXPECT_EQ(table.status().code(), hotrack::StatusCode::kNotFound);
  EXPECT_NE(table.status().message().find("/nonexistent/groundtruth.csv"), std::string::npos);
}

// A directory opened as a file used to read as "file is empty", and a FIFO blocked the reader.
TEST(PointTable, ADirectoryFifoOrLinkLoopIsNamedForWhatItIs) {
  TempDir dir("table_not_a_file");
  const std::string fifo = dir.file("fifo.csv"), loop = dir.file("loop.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("loop.csv", loop);
  const std::pair<std::string, std::string> cases[] = {
      {dir.path(), ": is a directory, not a point table file"},
      {fifo, ": is a FIFO (named pipe), not a regular file"},
      {loop, ": symbolic link loop"},
  };
  for (const auto& [path, expected] : cases) {
    auto table = hotrack::readPointTable(path);
    ASSERT_FALSE(table.ok()) << path;
    EXPECT_EQ(table.status().code(), hotrack::StatusCode::kIoError) << path;
    EXPECT_NE(table.status().message().find(path + expected), std::string::npos)
        << table.status().message();
  }
}

TEST(PointTable, AnUnreadableFileSaysPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file: no permission check to test";
  TempDir dir("table_unreadable");
  const std::string path = dir.file("groundtruth.csv");
  hotrack_test::writeTextFile(path, header() + "\n" + emptyRow(0) + "\n");
  std::filesystem::permissions(path, std::filesystem::perms::none);
  auto table = hotrack::readPointTable(path);
  ASSERT_FALSE(table.ok());
  EXPECT_EQ(table.status().code(), hotrack::StatusCode::kIoError);
  EXPECT_NE(table.status().message().find(path + ": permission denied"), std::string::npos)
      << table.status().message();
}

TEST(PointTable, WriterRejectsRowsWithMoreExtrasThanColumns) {
  TempDir dir("extras");
  hotrack::PointTable table;
  table.rows.resize(1);
  table.rows[0].extra = {1.0};
  EXPECT_EQ(hotrack::writePointTable(dir.file("t.csv"), table).code(),
            hotrack::StatusCode::kInvalidArgument);
  EXPECT_EQ(hotrack::writePointTable("/nonexistent/dir/t.csv", hotrack::PointTable()).code(),
            hotrack::StatusCode::kIoError);
}

}  // namespace
