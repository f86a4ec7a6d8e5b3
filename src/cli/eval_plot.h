// The tracking-consistency plot of `hotrack eval --plot` (the paper's Fig. 4b): for each error
// threshold, the fraction of frames whose combined error is at most that threshold, one curve
// per sequence, drawn with OpenCV into a PNG.
#pragma once

#include <string>
#include <vector>

#include "hotrack/status.h"

namespace hotrack_cli {

/// One curve: fractions (0..1) at increasing thresholds (mm); both vectors the same length.
struct ConsistencyCurve {
  std::string label;  ///< the legend text
  std::vector<double> thresholds_mm;
  std::vector<double> fractions;
  bool emphasised = false;  ///< drawn thicker and in black (the "overall" curve)
};

struct ConsistencyPlotOptions {
  int width = 800;                             ///< image width in pixels; 320 to 4000
  int height = 560;                            ///< image height in pixels; 240 to 4000
  double max_threshold_mm = 50;                ///< right end of the x axis in mm; > 0 and finite
  std::string title = "Tracking consistency";  ///< drawn above the plot; may be empty

  hotrack::Status validate() const;
};

/// Draws the curves (points beyond max_threshold_mm are cut off) on a white background with
/// axes, ticks, grid, axis labels and a legend, and writes the image to `path` (the format
/// follows the file extension, normally .png). No curve gives the bare axes with a note.
/// Errors: invalid options, a curve
/// whose vectors differ in length or whose values are not finite (invalid argument); the file
/// cannot be written (I/O error naming the file).
hotrack::Status writeConsistencyPlot(const std::string& path,
                                     const std::vector<ConsistencyCurve>& curves,
                                     const ConsistencyPlotOptions& options);

}  // namespace hotrack_cli
