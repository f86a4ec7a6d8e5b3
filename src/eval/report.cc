// Reports of an evaluation: the one-line summary and the CSV files.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <locale>
#include <sstream>

#include "hotrack/eval.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {
namespace {

/// A stream whose numbers do not depend on the global locale (a decimal point, never a comma).
std::ostringstream classicStream() {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  return s;
}

std::string fixed(double value, int decimals) {
  std::ostringstream s = classicStream();
  s << std::fixed << std::setprecision(decimals) << value;
  return s.str();
}

std::string optionalMm(const std::optional<double>& value) {
  return value ? fixed(*value, 3) : std::string();
}

std::string statsText(const char* name, const ErrorStats& s) {
  std::string text = name;
  if (!s.mean_mm) {
    text += " n/a (0 frames";
  } else {
    text += " " + fixed(*s.mean_mm, 2) + " mm (sd " + fixed(s.stddev_mm.value_or(0), 2) + ", " +
            std::to_string(s.scored_frames) + (s.scored_frames == 1 ? " frame" : " frames");
  }
  if (s.missing_estimate_frames > 0)
    text += ", " + std::to_string(s.missing_estimate_frames) + " missing estimate";
  return text + ")";
}

/// Writes `text` to `path`; an I/O error names the file.
Status writeWholeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return ioError("cannot open '" + path + "' for writing: " + std::strerror(errno));
  out << text;
  out.flush();
  if (!out) return ioError("cannot write '" + path + "': " + std::strerror(errno));
  out.close();
  if (out.fail()) return ioError("cannot close '" + path + "': " + std::strerror(errno));
  return Status();
}

}  // namespace

std::string evaluationSummary(const SequenceEvaluation& ev) {
  return statsText("combined", ev.combined) + "; " + statsText("fingertips", ev.fingertips) + "; " +
         statsText("corners", ev.corners) + "; " + std::to_string(ev.truth_rows) +
         " truth rows: " + std::to_string(ev.evaluated_frames) + " evaluated, " +
         std::to_string(ev.missing_estimate_rows) + " missing estimate, " +
         std::to_string(ev.skipped_frames) + " without annotation";
}

Status writeFrameErrorsCsv(const std::string& path, const SequenceEvaluation& ev) {
  std::ostringstream csv = classicStream();
  csv << "frame,outcome,fingertips_mm,corners_mm,combined_mm,fingertips,corners,combined,"
         "annotated_fingertips,annotated_corners,corner_symmetry\n";
  for (const FrameError& f : ev.frames) {
    csv << f.frame << ',' << frameOutcomeName(f.outcome) << ',' << optionalMm(f.fingertips_mm)
        << ',' << optionalMm(f.corners_mm) << ',' << optionalMm(f.combined_mm) << ','
        << partOutcomeName(f.fingertips) << ',' << partOutcomeName(f.corners) << ','
        << partOutcomeName(f.combined) << ',' << f.annotated_fingertips << ','
        << f.annotated_corners << ',' << f.corner_symmetry << '\n';
  }
  return writeWholeFile(path, csv.str());
}

Status writeThresholdCurveCsv(const std::string& path, const SequenceEvaluation& ev) {
  std::ostringstream csv = classicStream();
  csv << "threshold_mm,fraction,frames_under,frames_total\n";
  for (const ThresholdPoint& p : ev.curve) {
    csv << fixed(p.threshold_mm, 3) << ',' << fixed(p.fraction, 6) << ',' << p.frames_under << ','
        << p.frames_total << '\n';
  }
  return writeWholeFile(path, csv.str());
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
