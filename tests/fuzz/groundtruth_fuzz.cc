// libFuzzer target for the point-table reader, readPointTable (hotrack/groundtruth.h,
// src/io/groundtruth.cc and src/io/csv.cc): the input is the whole of a groundtruth.csv (the
// tracker's output CSV shares the schema). Any bytes must give a parse error whose message
// starts with the file's path, or a table whose frames increase, whose rows have one value per
// extra column and whose points are finite, and which writePointTable writes and readPointTable
// reads back with the same columns, frames and annotated points (values to the writer's
// 0.001 mm; extra columns to its 10 significant digits) — with no crash, leak, out-of-bounds
// access or undefined behaviour (ASan and UBSan).
//
// There is no parse-from-memory entry point, so each input is written to a scratch file
// (fuzz_support.h: under $TMPDIR, else /dev/shm; one per process) and read from there.
//
// Build (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON ..., then
//   cmake --build <dir> --target groundtruth_fuzz
//   <dir>/tests/groundtruth_fuzz -max_total_time=300 -timeout=10 -max_len=4096 \
//       <scratch corpus dir> tests/fuzz/corpus/groundtruth
// (the first directory collects new inputs; the committed seed corpus is only read).
#include <hotrack/groundtruth.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "fuzz_support.h"

namespace {

using hotrack::AnnotatedPoints;
using hotrack::PointTable;

void checkTable(const PointTable& t) {
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const AnnotatedPoints& row = t.rows[i];
    if (row.frame < 0) hotrack_fuzz::fail("a negative frame number accepted");
    if (i > 0 && row.frame <= t.rows[i - 1].frame)
      hotrack_fuzz::fail("frame numbers that do not increase accepted");
    if (row.extra.size() != t.extra_columns.size())
      hotrack_fuzz::fail("a row without one value per extra column");
    for (const auto& p : row.fingertips)
      if (p && !p->allFinite()) hotrack_fuzz::fail("a fingertip that is not finite");
    for (const auto& p : row.corners)
      if (p && !p->allFinite()) hotrack_fuzz::fail("a corner that is not finite");
    for (const auto& v : row.extra)
      if (v && !std::isfinite(*v)) hotrack_fuzz::fail("an extra value that is not finite");
    if (t.find(row.frame) != &row) hotrack_fuzz::fail("find() does not find a row's frame");
  }
}

// The writer's precision: fixed 3 decimals for points (half a unit of the last place, plus the
// rounding of a large value's own digits), 10 significant digits for the extra columns.
bool closePoint(double a, double b) {
  return std::abs(a - b) <=
         0.0005 * (1 + 1e-9) + 4 * std::numeric_limits<double>::epsilon() * std::abs(a);
}
bool closeExtra(double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(a); }

void comparePoints(const std::optional<Eigen::Vector3d>& a, const std::optional<Eigen::Vector3d>& b,
                   const std::string& where) {
  if (a.has_value() != b.has_value()) hotrack_fuzz::fail("a point's presence changed", where);
  if (!a) return;
  for (int k = 0; k < 3; ++k)
    if (!closePoint((*a)[k], (*b)[k]))
      hotrack_fuzz::fail(
          "a point's value changed by more than the writer's precision",
          where + ": " + std::to_string((*a)[k]) + " became " + std::to_string((*b)[k]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = hotrack_fuzz::scratchSubdir("groundtruth");
  const std::string path = dir + "/groundtruth.csv";
  const std::string again = dir + "/written.csv";
  hotrack_fuzz::writeFile(path, data, size);

  const hotrack::Expected<PointTable> table = hotrack::readPointTable(path);
  if (!table.ok()) {
    if (table.status().code() != hotrack::StatusCode::kParseError)
      hotrack_fuzz::fail("an error other than a parse error", table.status().toString());
    if (!hotrack_fuzz::messageStartsWith(table.status(), path))
      hotrack_fuzz::fail("the error does not name the file", table.status().toString());
    return 0;
  }
  checkTable(*table);

  // Written and read back: the same columns, frames and points, to the writer's precision.
  const hotrack::Status written = hotrack::writePointTable(again, *table);
  if (!written.ok()) hotrack_fuzz::fail("an accepted table cannot be written", written.toString());
  const hotrack::Expected<PointTable> reread = hotrack::readPointTable(again);
  if (!reread.ok())
    hotrack_fuzz::fail("the written table cannot be read back", reread.status().toString());
  checkTable(*reread);
  if (reread->extra_columns != table->extra_columns)
    hotrack_fuzz::fail("the extra columns changed on writing and reading back");
  if (reread->rows.size() != table->rows.size())
    hotrack_fuzz::fail("the number of rows changed on writing and reading back");
  for (std::size_t i = 0; i < table->rows.size(); ++i) {
    const AnnotatedPoints& a = table->rows[i];
    const AnnotatedPoints& b = reread->rows[i];
    const std::string where = "frame " + std::to_string(a.frame);
    if (a.frame != b.frame) hotrack_fuzz::fail("a frame number changed", where);
    for (int f = 0; f < hotrack::kNumFingertips; ++f)
      comparePoints(a.fingertips[std::size_t(f)], b.fingertips[std::size_t(f)], where);
    for (int c = 0; c < hotrack::kNumCorners; ++c)
      comparePoints(a.corners[std::size_t(c)], b.corners[std::size_t(c)], where);
    for (std::size_t e = 0; e < a.extra.size(); ++e) {
      const std::optional<double>& x = a.extra[e];
      const std::optional<double>& y = b.extra[e];
      // 10 significant digits can take a value at the ends of the double range out of it
      // (1.797693135e+308 overflows; a value near DBL_MIN rounds to a subnormal, which the
      // reader refuses as out of range): such a value reads back as empty.
      const bool at_the_edge = x && (std::abs(*x) > 1e307 || std::abs(*x) < 1e-306);
      if (x.has_value() != y.has_value() && !(at_the_edge && !y))
        hotrack_fuzz::fail("an extra value's presence changed", where);
      if (x && y && !closeExtra(*x, *y))
        hotrack_fuzz::fail("an extra value changed by more than the writer's precision",
                           where + ": " + std::to_string(*x) + " became " + std::to_string(*y));
    }
  }
  return 0;
}
