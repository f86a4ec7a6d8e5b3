// Small CSV helpers shared by the point-table reader and the tracker's output.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hotrack::internal {

/// Splits one line at commas (no quoting: the format has none), trimming spaces and a CR.
std::vector<std::string> splitCsvLine(const std::string& line);
/// The cell as a finite double, or nullopt if it is not entirely one.
std::optional<double> parseCsvNumber(const std::string& cell);
/// The cell as an integer, or nullopt if it is not entirely one.
std::optional<std::int64_t> parseCsvInteger(const std::string& cell);

}  // namespace hotrack::internal
