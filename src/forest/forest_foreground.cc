#include "hotrack/forest_classifier.h"
#include "hotrack/scene.h"
#include "segmentation/depth_cut.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

int labelledForeground(const RgbdFrameView& frame, const std::uint8_t* labels,
                       const DepthRangeOptions& range, std::vector<float>* depth_mm,
                       std::vector<std::uint8_t>* object_mask) {
  const int w = frame.depth.width, h = frame.depth.height;
  depth_mm->assign(std::size_t(w) * h, 0.0f);
  object_mask->assign(std::size_t(w) * h, 0);
  int count = 0;
  // The segmentation's depth cut, on raw values (SegmentedFrame::compute).
  const internal::RawDepthCut cut = internal::rawDepthCut(range, frame.depth_scale_mm);
  if (cut.empty()) return 0;
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* row = frame.depth.row(y);
    for (int x = 0; x < w; ++x) {
      if (!cut.keeps(row[x])) continue;
      const double d = frame.depthMm(x, y);
      const std::size_t i = std::size_t(y) * w + x;
      if (labels[i] == static_cast<std::uint8_t>(PartLabel::kObject)) {
        (*object_mask)[i] = 255;
        continue;
      }
      (*depth_mm)[i] = static_cast<float>(d);
      ++count;
    }
  }
  return count;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
