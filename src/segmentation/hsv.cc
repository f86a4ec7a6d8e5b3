// HSV ranges and the colour picker (§3: the object is found by HSV thresholds, so every real
// object needs a range; the picker derives one from pixels the user points at).
#include <algorithm>
#include <array>
#include <string>

#include "hotrack/segmentation.h"
#include "segmentation/color_mask.h"
#include "core/option_check.h"

namespace hotrack {
namespace internal {

Status validateHsvRange(const HsvRange& r, const char* prefix, int index) {
  // Names are built only on failure (this runs every frame): "<prefix>[<index>].<field>".
  auto name = [&](const char* field) {
    std::string n = prefix;
    if (index >= 0) n += "[" + std::to_string(index) + "]";
    return n + "." + field;
  };
  const int* values[6] = {&r.h_low, &r.h_high, &r.s_low, &r.s_high, &r.v_low, &r.v_high};
  const char* fields[6] = {"h_low", "h_high", "s_low", "s_high", "v_low", "v_high"};
  for (int i = 0; i < 6; ++i) {
    const int max = i < 2 ? 179 : 255;
    if (*values[i] < 0 || *values[i] > max)
      return fieldError(name(fields[i]), *values[i], "must be 0 to " + std::to_string(max));
  }
  // Only hue wraps around; a saturation or value range upside down matches nothing, which is
  // surely a typo.
  if (r.s_low > r.s_high)
    return fieldError(name("s_low"), r.s_low,
                      "must be <= s_high = " + std::to_string(r.s_high) + " (only hue wraps)");
  if (r.v_low > r.v_high)
    return fieldError(name("v_low"), r.v_low,
                      "must be <= v_high = " + std::to_string(r.v_high) + " (only hue wraps)");
  return Status();
}

}  // namespace internal

inline namespace HOTRACK_ABI_NAMESPACE {

Status HsvRange::validate() const { return internal::validateHsvRange(*this, "hsv", -1); }

Status HsvPickOptions::validate() const {
  using internal::checkIntRange;
  if (!(outlier_fraction >= 0 && outlier_fraction < 0.5))
    return internal::fieldError("pick.outlier_fraction", outlier_fraction, "must be in [0, 0.5)");
  HOTRACK_RETURN_IF_ERROR(checkIntRange("pick.hue_margin", hue_margin, 0, 89));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("pick.saturation_margin", saturation_margin, 0, 255));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("pick.value_margin", value_margin, 0, 255));
  return Status();
}

namespace {

// [lo, hi] of a 256-bin histogram after dropping `drop` samples from each end.
std::array<int, 2> trimmedRange(const std::array<int, 256>& hist, int drop) {
  int lo = 0, seen = 0;
  while (lo < 255 && seen + hist[std::size_t(lo)] <= drop) seen += hist[std::size_t(lo++)];
  int hi = 255;
  seen = 0;
  while (hi > lo && seen + hist[std::size_t(hi)] <= drop) seen += hist[std::size_t(hi--)];
  return {lo, hi};
}

}  // namespace

Expected<HsvRange> pickHsvRange(const ColorImageView& color, const PixelRect& rect,
                                const HsvPickOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (color.empty() || color.width <= 0 || color.height <= 0)
    return invalidArgument("colour picker: the colour image is empty");
  if (rect.empty() || rect.x < 0 || rect.y < 0 || rect.x + rect.width > color.width ||
      rect.y + rect.height > color.height)
    return invalidArgument("colour picker: rectangle (x " + std::to_string(rect.x) + ", y " +
                           std::to_string(rect.y) + ", " + std::to_string(rect.width) + "x" +
                           std::to_string(rect.height) + ") is empty or not inside the " +
                           std::to_string(color.width) + "x" + std::to_string(color.height) +
                           " image");

  std::array<int, 180> hue{};
  std::array<int, 256> sat{};
  std::array<int, 256> val{};
  const cv::Mat hsv = internal::bgrToHsv(color, rect);
  for (int y = 0; y < hsv.rows; ++y) {
    const std::uint8_t* p = hsv.ptr<std::uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x, p += 3) {
      ++hue[p[0] < 180 ? p[0] : 179];
      ++sat[p[1]];
      ++val[p[2]];
    }
  }
  const int n = rect.area();
  const int outliers = rect.area() > 1 ? static_cast<int>(options.outlier_fraction * n) : 0;

  // The shortest circular hue arc [start, start + length) holding n − outliers pixels.
  const int needed = n - outliers;
  int best_start = 0, best_length = 181;
  for (int start = 0; start < 180; ++start) {
    if (hue[std::size_t(start)] == 0) continue;  // a shortest arc starts on a used bin
    int count = 0;
    for (int length = 1; length <= 180 && length < best_length; ++length) {
      count += hue[std::size_t((start + length - 1) % 180)];
      if (count >= needed) {
        best_start = start;
        best_length = length;
        break;
      }
    }
  }

  HsvRange range;
  const int m = options.hue_margin;
  if (best_length + 2 * m >= 180) {
    range.h_low = 0;
    range.h_high = 179;
  } else {
    range.h_low = (best_start - m + 180) % 180;
    range.h_high = (best_start + best_length - 1 + m) % 180;
  }
  const std::array<int, 2> s = trimmedRange(sat, outliers / 2);
  const std::array<int, 2> v = trimmedRange(val, outliers / 2);
  range.s_low = std::max(0, s[0] - options.saturation_margin);
  range.s_high = std::min(255, s[1] + options.saturation_margin);
  range.v_low = std::max(0, v[0] - options.value_margin);
  range.v_high = std::min(255, v[1] + options.value_margin);
  return range;
}

Expected<HsvRange> pickHsvRange(const ColorImageView& color, int x, int y,
                                const HsvPickOptions& options) {
  return pickHsvRange(color, PixelRect{x, y, 1, 1}, options);
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
