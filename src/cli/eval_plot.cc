#include "cli/eval_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hotrack_cli {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrid(225, 225, 225);

// Matplotlib's "tab10" colours (BGR): distinct for up to ten sequences, then they repeat.
const cv::Scalar kPalette[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                               {34, 189, 188},  {207, 190, 23}};

// The smallest 1, 2 or 5 times a power of ten that splits [0, range] into at most 10 steps, so
// that tick labels never crowd.
double tickStep(double range) {
  double step = std::pow(10.0, std::floor(std::log10(range / 10.0)));
  for (;;) {
    for (double m : {1.0, 2.0, 5.0})
      if (range / (m * step) <= 10.0 + 1e-9) return m * step;
    step *= 10;
  }
}

cv::Size textSize(const std::string& text) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, kFontScale, 1, &baseline);
}

void putText(cv::Mat& image, const std::string& text, cv::Point at) {
  cv::putText(image, text, at, kFont, kFontScale, kBlack, 1, cv::LINE_AA);
}

// Text written bottom to top, its centre at (centre_x, centre_y): the y-axis label.
void putVerticalText(cv::Mat& image, const std::string& text, int centre_x, int centre_y) {
  const cv::Size size = textSize(text);
  cv::Mat strip(size.height + 8, size.width + 4, CV_8UC3, kWhite);
  putText(strip, text, cv::Point(2, size.height + 2));
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect where(centre_x - turned.cols / 2, centre_y - turned.rows / 2, turned.cols, turned.rows);
  where &= cv::Rect(0, 0, image.cols, image.rows);
  if (where.area() == 0) return;
  turned(cv::Rect(0, 0, where.width, where.height)).copyTo(image(where));
}

std::string tickLabel(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

}  // namespace

hotrack::Status ConsistencyPlotOptions::validate() const {
  if (width < 320 || width > 4000)
    return hotrack::invalidArgument("plot width " + std::to_string(width) +
                                    " px: must be 320 to 4000");
  if (height < 240 || height > 4000)
    return hotrack::invalidArgument("plot height " + std::to_string(height) +
                                    " px: must be 240 to 4000");
  if (!std::isfinite(max_threshold_mm) || max_threshold_mm <= 0)
    return hotrack::invalidArgument("plot max threshold " + std::to_string(max_threshold_mm) +
                                    " mm: must be positive and finite");
  return hotrack::Status();
}

hotrack::Status writeConsistencyPlot(const std::string& path,
                                     const std::vector<ConsistencyCurve>& curves,
                                     const ConsistencyPlotOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  for (const ConsistencyCurve& c : curves) {
    if (c.thresholds_mm.size() != c.fractions.size())
      return hotrack::invalidArgument(
          "plot curve '" + c.label + "': " + std::to_string(c.thresholds_mm.size()) +
          " thresholds but " + std::to_string(c.fractions.size()) + " fractions");
    for (std::size_t i = 0; i < c.fractions.size(); ++i)
      if (!std::isfinite(c.thresholds_mm[i]) || !std::isfinite(c.fractions[i]))
        return hotrack::invalidArgument("plot curve '" + c.label + "': point " + std::to_string(i) +
                                        " is not finite");
  }

  cv::Mat image(options.height, options.width, CV_8UC3, kWhite);
  // Margins leave room for the title (top), tick labels and axis labels (left, bottom).
  const int left = 80, right = 25, top = options.title.empty() ? 20 : 40, bottom = 60;
  const cv::Rect plot(left, top, options.width - left - right, options.height - top - bottom);
  const double max_mm = options.max_threshold_mm;
  auto toPixel = [&](double mm, double fraction) {
    const double x = plot.x + std::clamp(mm / max_mm, 0.0, 1.0) * plot.width;
    const double y = plot.y + (1.0 - std::clamp(fraction, 0.0, 1.0)) * plot.height;
    return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
  };

  // Grid and ticks: x every tickStep(max) mm, y every 10 %.
  const double step = tickStep(max_mm);
  for (int i = 0; i * step <= max_mm + 1e-9; ++i) {
    const double mm = i * step;
    const cv::Point bottom_point = toPixel(mm, 0), top_point = toPixel(mm, 1);
    cv::line(image, top_point, bottom_point, kGrid, 1);
    cv::line(image, bottom_point, bottom_point + cv::Point(0, 5), kBlack, 1);
    const std::string label = tickLabel(mm);
    const cv::Size size = textSize(label);
    putText(image, label, bottom_point + cv::Point(-size.width / 2, 8 + size.height));
  }
  for (int percent = 0; percent <= 100; percent += 10) {
    const cv::Point left_point = toPixel(0, percent / 100.0),
                    right_point = toPixel(max_mm, percent / 100.0);
    cv::line(image, left_point, right_point, kGrid, 1);
    cv::line(image, left_point - cv::Point(5, 0), left_point, kBlack, 1);
    const std::string label = std::to_string(percent) + "%";
    const cv::Size size = textSize(label);
    putText(image, label, left_point + cv::Point(-9 - size.width, size.height / 2));
  }
  cv::rectangle(image, plot, kBlack, 1);

  // Axis labels and title.
  const std::string x_label = "error threshold (mm)";
  const cv::Size x_size = textSize(x_label);
  putText(image, x_label,
          cv::Point(plot.x + (plot.width - x_size.width) / 2, plot.br().y + 28 + x_size.height));
  putVerticalText(image, "frames with combined error <= threshold", 16, plot.y + plot.height / 2);
  if (!options.title.empty()) {
    const cv::Size t_size = textSize(options.title);
    putText(image, options.title,
            cv::Point(plot.x + (plot.width - t_size.width) / 2, (top + t_size.height) / 2));
  }

  // Curves: the emphasised one last, so that it stays visible on top of the others.
  std::vector<cv::Scalar> colours(curves.size());
  std::vector<std::size_t> order;
  for (std::size_t i = 0, coloured = 0; i < curves.size(); ++i) {
    colours[i] = curves[i].emphasised ? kBlack : kPalette[coloured++ % std::size(kPalette)];
    if (!curves[i].emphasised) order.push_back(i);
  }
  for (std::size_t i = 0; i < curves.size(); ++i)
    if (curves[i].emphasised) order.push_back(i);
  for (std::size_t i : order) {
    const ConsistencyCurve& c = curves[i];
    std::vector<cv::Point> points;
    for (std::size_t k = 0; k < c.fractions.size(); ++k)
      if (c.thresholds_mm[k] <= max_mm + 1e-9)
        points.push_back(toPixel(c.thresholds_mm[k], c.fractions[k]));
    if (points.empty()) continue;
    cv::polylines(image, points, false, colours[i], c.emphasised ? 3 : 2, cv::LINE_AA);
  }

  if (curves.empty()) {
    const std::string note = "no scored frames";
    const cv::Size size = textSize(note);
    putText(image, note,
            cv::Point(plot.x + (plot.width - size.width) / 2, plot.y + plot.height / 2));
  }

  // Legend in the lower right corner, which a rising curve leaves empty.
  int legend_text = 0;
  for (const ConsistencyCurve& c : curves)
    legend_text = std::max(legend_text, textSize(c.label).width);
  const int row = 20, swatch = 24;
  const cv::Rect legend(plot.br().x - legend_text - swatch - 30,
                        plot.br().y - static_cast<int>(curves.size()) * row - 20,
                        legend_text + swatch + 20, static_cast<int>(curves.size()) * row + 10);
  if (!curves.empty()) {
    cv::rectangle(image, legend, kWhite, cv::FILLED);
    cv::rectangle(image, legend, kBlack, 1);
  }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const int y = legend.y + 5 + static_cast<int>(i) * row + row / 2;
    cv::line(image, cv::Point(legend.x + 6, y), cv::Point(legend.x + 6 + swatch, y), colours[i],
             curves[i].emphasised ? 3 : 2, cv::LINE_AA);
    putText(image, curves[i].label, cv::Point(legend.x + 12 + swatch, y + 5));
  }

  try {
    if (!cv::imwrite(path, image)) return hotrack::ioError(path + ": cannot write the plot");
  } catch (const cv::Exception& e) {
    return hotrack::ioError(path + ": cannot write the plot (" + e.msg + ")");
  }
  return hotrack::Status();
}

}  // namespace hotrack_cli
