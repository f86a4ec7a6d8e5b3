// The tracker's output CSV: groundtruth.csv's columns, then the tracker's own.
#include "hotrack/tracked_table.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

bool isNameChar(char c, bool allow_dash) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         (allow_dash && c == '-');
}

bool isName(const std::string& s, bool allow_dash) {
  if (s.empty()) return false;
  for (char c : s)
    if (!isNameChar(c, allow_dash)) return false;
  return true;
}

Status checkNames(const std::vector<std::string>& names, const char* kind) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!isName(names[i], false))
      return invalidArgument(std::string("tracked table: ") + kind + " name '" + names[i] +
                             "': must be letters, digits and '_', not empty");
    for (std::size_t j = 0; j < i; ++j)
      if (names[j] == names[i])
        return invalidArgument(std::string("tracked table: ") + kind + " name '" + names[i] +
                               "' appears twice");
  }
  return Status();
}

void appendNumber(std::string* line, double v, const char* format) {
  char text[40];
  std::snprintf(text, sizeof(text), format, v);
  *line += ',';
  *line += text;
}

// ",x,y,z" or ",,," for an absent point.
void appendPoint(std::string* line, const std::optional<Eigen::Vector3d>& p) {
  for (int k = 0; k < 3; ++k) {
    if (p) {
      appendNumber(line, (*p)[k], "%.3f");
    } else {
      *line += ',';
    }
  }
}

void appendOptional(std::string* line, const std::optional<double>& v) {
  if (v && std::isfinite(*v)) {
    appendNumber(line, *v, "%.10g");
  } else {
    *line += ',';
  }
}

// The values of `pairs` in the order of `names`; an error for an unknown or repeated name.
Status matchNames(const std::vector<std::pair<std::string, double>>& pairs,
                  const std::vector<std::string>& names, const char* kind, std::int64_t frame,
                  std::vector<std::optional<double>>* values) {
  values->assign(names.size(), std::nullopt);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    // Rows usually come in the layout's order: try the same position first.
    std::size_t i = p < names.size() && names[p] == pairs[p].first ? p : names.size();
    if (i == names.size())
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] == pairs[p].first) i = k;
    if (i == names.size()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      return invalidArgument("tracked table: frame " + std::to_string(frame) + ": " + kind + " '" +
                             pairs[p].first + "' is not in the layout (" +
                             (known.empty() ? "none" : known) + ")");
    }
    if ((*values)[i])
      return invalidArgument("tracked table: frame " + std::to_string(frame) + ": " + kind + " '" +
                             pairs[p].first + "' appears twice");
    (*values)[i] = pairs[p].second;
  }
  return Status();
}

std::vector<std::string> namesOf(const std::vector<std::pair<std::string, double>>& pairs) {
  std::vector<std::string> names;
  for (const auto& p : pairs) names.push_back(p.first);
  return names;
}

Status checkFinite(const TrackedRow& row) {
  const std::string where = "tracked table: frame " + std::to_string(row.frame) + ": ";
  for (int f = 0; f < kNumFingertips; ++f)
    if (row.fingertips[f] && !row.fingertips[f]->allFinite())
      return invalidArgument(where + "fingertips[" + std::to_string(f) + "] is not finite");
  for (int c = 0; c < kNumCorners; ++c)
    if (row.corners[c] && !row.corners[c]->allFinite())
      return invalidArgument(where + "corners[" + std::to_string(c) + "] is not finite");
  if (row.hand_params)
    for (int d = 0; d < kHandNumDofs; ++d)
      if (!std::isfinite((*row.hand_params)[d]))
        return invalidArgument(where + "hand_params[" + std::to_string(d) + "] (" + handDofName(d) +
                               ") is not finite");
  if (row.cam_from_object &&
      (!row.cam_from_object->rotation.allFinite() || !row.cam_from_object->translation.allFinite()))
    return invalidArgument(where + "cam_from_object is not finite");
  return Status();
}

}  // namespace

void TrackedRow::setHand(const HandPose& pose, const HandKinematics& kinematics) {
  hand_params = pose.toVector();
  for (int f = 0; f < kNumFingertips; ++f) fingertips[f] = kinematics.fingertip(HandFinger(f));
}

void TrackedRow::setObject(
    const RigidPose& pose,
    const std::array<std::optional<Eigen::Vector3d>, kNumCorners>& local_corners) {
  cam_from_object = pose;
  for (int c = 0; c < kNumCorners; ++c)
    corners[c] =
        local_corners[c] ? std::optional<Eigen::Vector3d>(pose * *local_corners[c]) : std::nullopt;
}

Status TrackedTableLayout::validate() const {
  HOTRACK_RETURN_IF_ERROR(checkNames(energies, "energy"));
  return checkNames(stages, "stage");
}

std::vector<std::string> trackedTableColumns(const TrackedTableLayout& layout) {
  std::vector<std::string> columns = pointTableColumns();
  for (const char* name : {"status", "proposal", "confidence"}) columns.push_back(name);
  for (const std::string& e : layout.energies) columns.push_back("energy_" + e);
  for (const std::string& s : layout.stages) columns.push_back("ms_" + s);
  for (const char* name : {"hand_tx", "hand_ty", "hand_tz", "hand_rx", "hand_ry", "hand_rz"})
    columns.push_back(name);
  for (int d = kHandNumGlobalDofs; d < kHandNumDofs; ++d)
    columns.push_back(std::string("hand_") + handDofName(d));
  for (const char* name :
       {"object_tx", "object_ty", "object_tz", "object_rx", "object_ry", "object_rz"})
    columns.push_back(name);
  return columns;
}

struct TrackedTableWriter::Impl {
  std::string path;
  std::ofstream out;
  TrackedTableLayout layout;
  bool header_written = false;
  bool closed = false;
  std::int64_t rows = 0;
  std::int64_t last_frame = -1;
  std::string line;  // reused
  std::vector<std::optional<double>> energy_values, stage_values;

  Status emit(const std::string& text) {
    out << text;
    out.flush();
    if (!out) return ioError(path + ": write failed");
    return Status();
  }

  Status writeHeader() {
    std::string header;
    for (const std::string& c : trackedTableColumns(layout))
      header += (header.empty() ? "" : ",") + c;
    header += '\n';
    HOTRACK_RETURN_IF_ERROR(emit(header));
    header_written = true;
    return Status();
  }
};

TrackedTableWriter::TrackedTableWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

TrackedTableWriter::~TrackedTableWriter() {
  // A destructor cannot report: the header documents that its status is ignored, and a caller
  // that needs to know calls close() itself (the second close() here then does nothing).
  if (impl_) (void)close();
}

Expected<std::unique_ptr<TrackedTableWriter>> TrackedTableWriter::open(
    const std::string& path, std::optional<TrackedTableLayout> layout) {
  if (layout) HOTRACK_RETURN_IF_ERROR(layout->validate());
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->out.open(path, std::ios::binary | std::ios::trunc);
  if (!impl->out) return ioError(path + ": cannot open for writing");
  if (layout) {
    impl->layout = *layout;
    HOTRACK_RETURN_IF_ERROR(impl->writeHeader());
  }
  return std::unique_ptr<TrackedTableWriter>(new TrackedTableWriter(std::move(impl)));
}

Status TrackedTableWriter::write(const TrackedRow& row) {
  Impl& m = *impl_;
  if (m.closed) return Status(StatusCode::kFailedPrecondition, m.path + ": already closed");
  const std::string where = "tracked table: frame " + std::to_string(row.frame);
  if (row.frame < 0) return invalidArgument(where + ": must be >= 0");
  if (m.rows > 0 && row.frame <= m.last_frame)
    return invalidArgument(where + " does not follow frame " + std::to_string(m.last_frame) +
                           " (rows must increase)");
  if (!isName(row.status, true))
    return invalidArgument(where + ": status '" + row.status +
                           "' must be letters, digits, '_' and '-', not empty");
  HOTRACK_RETURN_IF_ERROR(checkFinite(row));
  TrackedTableLayout layout = m.layout;
  if (!m.header_written) {
    layout.energies = namesOf(row.energies);
    layout.stages = namesOf(row.stage_ms);
    HOTRACK_RETURN_IF_ERROR(layout.validate().withContext(where));
  }
  HOTRACK_RETURN_IF_ERROR(
      matchNames(row.energies, layout.energies, "energy", row.frame, &m.energy_values));
  HOTRACK_RETURN_IF_ERROR(
      matchNames(row.stage_ms, layout.stages, "stage", row.frame, &m.stage_values));

  std::string& line = m.line;
  line = std::to_string(row.frame);
  for (const auto& p : row.fingertips) appendPoint(&line, p);
  for (const auto& p : row.corners) appendPoint(&line, p);
  line += ',';
  line += row.status;
  line += ',';
  if (row.proposal >= 0) line += std::to_string(row.proposal);
  appendOptional(&line, row.confidence);
  for (const auto& v : m.energy_values) appendOptional(&line, v);
  for (const auto& v : m.stage_values) appendOptional(&line, v);
  for (int d = 0; d < kHandNumDofs; ++d)
    appendOptional(&line,
                   row.hand_params ? std::optional<double>((*row.hand_params)[d]) : std::nullopt);
  std::optional<Eigen::Vector3d> t, r;
  if (row.cam_from_object) {
    t = row.cam_from_object->translation;
    r = row.cam_from_object->axisAngle();
  }
  for (int k = 0; k < 3; ++k)
    appendOptional(&line, t ? std::optional<double>((*t)[k]) : std::nullopt);
  for (int k = 0; k < 3; ++k)
    appendOptional(&line, r ? std::optional<double>((*r)[k]) : std::nullopt);
  line += '\n';

  if (!m.header_written) {
    m.layout = layout;
    HOTRACK_RETURN_IF_ERROR(m.writeHeader());
  }
  HOTRACK_RETURN_IF_ERROR(m.emit(line));
  m.last_frame = row.frame;
  ++m.rows;
  return Status();
}

Status TrackedTableWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return Status();
  Status status;
  if (!m.header_written) status = m.writeHeader();
  m.out.close();
  m.closed = true;
  if (status.ok() && m.out.fail()) status = ioError(m.path + ": close failed");
  return status;
}

const std::string& TrackedTableWriter::path() const { return impl_->path; }
const TrackedTableLayout& TrackedTableWriter::layout() const { return impl_->layout; }
std::int64_t TrackedTableWriter::rowsWritten() const { return impl_->rows; }

TrackedTableLayout TrackedTableLayout::forTracker() {
  TrackedTableLayout layout;
  for (int k = 0; k < 2; ++k)
    for (const char* name : kProposalEnergyNames)
      layout.energies.push_back("p" + std::to_string(k) + "_" + name);
  for (const char* name : kStageNames) layout.stages.push_back(name);
  return layout;
}

TrackedRow TrackedRow::fromResult(const TrackResult& result, std::int64_t frame) {
  TrackedRow row;
  row.frame = frame;
  row.status = trackStatusName(result.status);
  if (hasPose(result.status)) {
    row.proposal = result.chosen_proposal;
    row.confidence = result.confidence;
    for (int f = 0; f < kHandNumFingers; ++f)
      row.fingertips[std::size_t(f)] = result.fingertips[std::size_t(f)];
    row.hand_params = result.hand_params;
    if (result.has_object) {
      row.cam_from_object = result.object;
      row.corners = result.corners;
    }
    for (int k = 0; k < 2; ++k)
      for (int e = 0; e < int(kProposalEnergyNames.size()); ++e)
        row.energies.emplace_back("p" + std::to_string(k) + "_" + kProposalEnergyNames[e],
                                  proposalEnergy(result.proposals[std::size_t(k)], e));
  }
  for (int s = 0; s < int(kStageNames.size()); ++s)
    row.stage_ms.emplace_back(kStageNames[s], stageTime(result.ms, s));
  return row;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
