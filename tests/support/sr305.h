// The real SR305 frames of tests/data/sr305 (README.md there) with their hand annotations: the
// visible fingertips' pixels and the hand and arm regions drawn from them.
#pragma once

#include <hotrack/sequence.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace hotrack_test {

struct Sr305Frame {
  std::string sequence;  ///< open_palm or poses
  int frame = 0;
  std::string source;    ///< the original file
  /// thumb … little, pixels; nullopt when not annotated.
  std::array<std::optional<cv::Point2d>, 5> tips;
  cv::Point wrist_a, wrist_b, arm_a, arm_b;
  std::vector<std::uint16_t> depth;  ///< raw, 0.125 mm units
  hotrack::SequenceInfo info;

  hotrack::RgbdFrameView view() const {
    hotrack::RgbdFrameView v;
    v.depth.data = depth.data();
    v.depth.width = info.camera.width;
    v.depth.height = info.camera.height;
    v.depth_scale_mm = info.depth_scale_mm;
    v.index = frame;
    return v;
  }
  /// 255 inside the hull of the tips and wrist points grown by 12 px (the hand), or also inside
  /// the wrist-to-arm quadrilateral grown by 12 px (with_arm).
  cv::Mat region(bool with_arm) const {
    cv::Mat mask(info.camera.height, info.camera.width, CV_8UC1, cv::Scalar(0));
    std::vector<cv::Point> pts = {wrist_a, wrist_b};
    for (const auto& t : tips)
      if (t) pts.emplace_back(cvRound(t->x), cvRound(t->y));
    std::vector<cv::Point> hull;
    cv::convexHull(pts, hull);
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
    if (with_arm) {
      const std::vector<cv::Point> quad = {wrist_a, wrist_b, arm_b, arm_a};
      std::vector<cv::Point> quad_hull;
      cv::convexHull(quad, quad_hull);
      cv::fillConvexPoly(mask, quad_hull, cv::Scalar(255));
    }
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(25, 25)));
    return mask;
  }
};

/// The 19 annotated frames, read from the project's test data. Empty on any failure (the caller
/// asserts the count).
inline std::vector<Sr305Frame> loadSr305(const std::string& root) {
  std::vector<Sr305Frame> out;
  std::ifstream in(root + "/annotations.csv");
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    while (cells.size() < 21) cells.emplace_back();
    Sr305Frame f;
    f.sequence = cells[0];
    f.frame = std::stoi(cells[1]);
    f.source = cells[2];
    for (int k = 0; k < 5; ++k) {
      const std::string& u = cells[std::size_t(3 + 2 * k)];
      const std::string& v = cells[std::size_t(4 + 2 * k)];
      if (!u.empty() && !v.empty()) f.tips[std::size_t(k)] = cv::Point2d(std::stod(u), std::stod(v));
    }
    auto pt = [&](int i) { return cv::Point(std::stoi(cells[std::size_t(i)]),
                                            std::stoi(cells[std::size_t(i + 1)])); };
    f.wrist_a = pt(13), f.wrist_b = pt(15), f.arm_a = pt(17), f.arm_b = pt(19);
    auto source = hotrack::ImageSequenceSource::open(root + "/" + f.sequence);
    if (!source) return {};
    f.info = (*source)->info();
    hotrack::RgbdFrame frame;
    for (int i = 0; i <= f.frame; ++i)
      if (!(*source)->next(&frame).ok()) return {};
    const hotrack::RgbdFrameView v = frame.view();
    f.depth.assign(v.depth.data, v.depth.data + std::size_t(v.depth.width) * v.depth.height);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace hotrack_test
