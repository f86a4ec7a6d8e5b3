// Reading and writing the per-frame point tables (groundtruth.csv and tracker output).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "hotrack/groundtruth.h"
#include "io/csv.h"
#include "io/file_check.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

const char* const kFingerNames[kNumFingertips] = {"thumb", "index", "middle", "ring", "little"};
const char* const kCornerNames[kNumCorners] = {"c0", "c1", "c2"};

std::vector<std::string> makeColumns() {
  std::vector<std::string> columns{"frame"};
  auto add = [&](const char* point) {
    for (const char* axis : {"_x", "_y", "_z"}) columns.push_back(std::string(point) + axis);
  };
  for (const char* finger : kFingerNames) add(finger);
  for (const char* corner : kCornerNames) add(corner);
  return columns;
}

// Reads the three cells of one point: all empty (absent) or all numbers.
Status readPoint(const std::vector<std::string>& cells, const std::vector<int>& index, int first,
                 const std::string& where, std::optional<Eigen::Vector3d>* point) {
  const std::vector<std::string>& names = pointTableColumns();
  int empty = 0;
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    const std::string& cell = cells[index[first + k]];
    if (cell.empty()) {
      ++empty;
      continue;
    }
    auto value = internal::parseCsvNumber(cell);
    if (!value) {
      return parseError(where + " column '" + names[first + k] + "': '" + cell +
                        "' is not a finite number");
    }
    p[k] = *value;
  }
  if (empty == 3) {
    point->reset();
    return Status();
  }
  if (empty != 0) {
    return parseError(where + " point '" + names[first].substr(0, names[first].size() - 2) +
                      "' has " + std::to_string(3 - empty) +
                      " of x, y, z filled: fill all three or leave all three empty");
  }
  *point = p;
  return Status();
}

}  // namespace

const std::vector<std::string>& pointTableColumns() {
  static const std::vector<std::string> columns = makeColumns();
  return columns;
}

const AnnotatedPoints* PointTable::find(std::int64_t frame) const {
  // Rows are sorted by frame (the reader enforces it); binary search.
  std::size_t lo = 0, hi = rows.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (rows[mid].frame < frame) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo < rows.size() && rows[lo].frame == frame ? &rows[lo] : nullptr;
}

Expected<PointTable> readPointTable(const std::string& path) {
  // First: an ifstream opens a directory without complaint (and then reads nothing), and
  // blocks on a FIFO until something writes to it.
  HOTRACK_RETURN_IF_ERROR(internal::checkReadableFile(path, "point table file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) return ioError(path + ": cannot open file (" + std::strerror(errno) + ")");
  const std::vector<std::string>& known = pointTableColumns();

  std::string line;
  int line_number = 0;
  if (!std::getline(in, line)) return parseError(path + ": file is empty, expected a header line");
  ++line_number;
  const std::vector<std::string> header = internal::splitCsvLine(line);

  // Where each known column is in this file, and which columns are extra.
  std::map<std::string, int> position;
  for (int i = 0; i < static_cast<int>(header.size()); ++i) {
    if (header[i].empty())
      return parseError(path + " line 1: column " + std::to_string(i + 1) + " has an empty name");
    if (!position.emplace(header[i], i).second)
      return parseError(path + " line 1: column '" + header[i] + "' appears twice");
  }
  std::vector<int> index(known.size());
  for (std::size_t k = 0; k < known.size(); ++k) {
    auto it = position.find(known[k]);
    if (it == position.end())
      return parseError(path + " line 1: missing column '" + known[k] + "'");
    index[k] = it->second;
  }
  PointTable table;
  std::vector<int> extra_index;
  for (int i = 0; i < static_cast<int>(header.size()); ++i) {
    bool is_known = false;
    for (int k : index) is_known |= (k == i);
    if (!is_known) {
      table.extra_columns.push_back(header[i]);
      extra_index.push_back(i);
    }
  }

  int blank_lines = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) {
      ++blank_lines;  // allowed only at the end of the file
      continue;
    }
    const std::string where = path + " line " + std::to_string(line_number);
    if (blank_lines > 0) return parseError(where + ": follows an empty line");
    const std::vector<std::string> cells = internal::splitCsvLine(line);
    if (cells.size() != header.size())
      return parseError(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                        std::to_string(header.size()));
    AnnotatedPoints row;
    const std::string& frame_cell = cells[index[0]];
    auto frame = internal::parseCsvInteger(frame_cell);
    if (!frame || *frame < 0)
      return parseError(where + " column 'frame': '" + frame_cell +
                        "' is not a non-negative integer");
    row.frame = *frame;
    if (!table.rows.empty() && row.frame <= table.rows.back().frame)
      return parseError(where + ": frame " + std::to_string(row.frame) + " does not follow frame " +
                        std::to_string(table.rows.back().frame) + " (rows must increase)");
    for (int f = 0; f < kNumFingertips; ++f)
      HOTRACK_RETURN_IF_ERROR(readPoint(cells, index, 1 + 3 * f, where, &row.fingertips[f]));
    for (int c = 0; c < kNumCorners; ++c)
      HOTRACK_RETURN_IF_ERROR(
          readPoint(cells, index, 1 + 3 * kNumFingertips + 3 * c, where, &row.corners[c]));
    row.extra.reserve(extra_index.size());
    for (std::size_t e = 0; e < extra_index.size(); ++e) {
      const std::string& cell = cells[extra_index[e]];
      if (cell.empty()) {
        row.extra.emplace_back();
        continue;
      }
      auto value = internal::parseCsvNumber(cell);
      // Extra columns are other tools' business: a non-numeric one is kept as empty rather
      // than rejected, since a reader ignores what it does not know.
      row.extra.push_back(value);
    }
    table.rows.push_back(std::move(row));
  }
  if (in.bad()) return ioError(path + ": read error after line " + std::to_string(line_number));
  return table;
}

Status writePointTable(const std::string& path, const PointTable& table) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return ioError(path + ": cannot open for writing");
  const std::vector<std::string>& known = pointTableColumns();
  for (std::size_t k = 0; k < known.size(); ++k) out << (k ? "," : "") << known[k];
  for (const std::string& extra : table.extra_columns) out << "," << extra;
  out << "\n" << std::fixed << std::setprecision(3);
  auto writePoint = [&](const std::optional<Eigen::Vector3d>& p) {
    for (int k = 0; k < 3; ++k) {
      out << ",";
      if (p) out << (*p)[k];
    }
  };
  for (const AnnotatedPoints& row : table.rows) {
    if (row.extra.size() > table.extra_columns.size())
      return invalidArgument(path + ": frame " + std::to_string(row.frame) + " has " +
                             std::to_string(row.extra.size()) + " extra values for " +
                             std::to_string(table.extra_columns.size()) + " extra columns");
    out << row.frame;
    for (const auto& p : row.fingertips) writePoint(p);
    for (const auto& p : row.corners) writePoint(p);
    // Extra columns keep full precision: they may hold angles in radians.
    out << std::defaultfloat << std::setprecision(10);
    for (std::size_t e = 0; e < table.extra_columns.size(); ++e) {
      out << ",";
      if (e < row.extra.size() && row.extra[e]) out << *row.extra[e];
    }
    out << std::fixed << std::setprecision(3) << "\n";
  }
  out.flush();
  if (!out) return ioError(path + ": write failed");
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
