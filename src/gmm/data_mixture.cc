// The data mixture container and the checked entry point of the quadtree (§5).
#include "hotrack/data_mixture.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/option_check.h"
#include "gmm/quadtree.h"
#include "gmm/unchecked.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

Status QuadtreeOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(internal::checkIntRange("quadtree.max_depth", max_depth, 1, 4));
  HOTRACK_RETURN_IF_ERROR(internal::checkPositive("quadtree.cluster_threshold", cluster_threshold));
  if (spread_measure != DepthSpreadMeasure::kStandardDeviation &&
      spread_measure != DepthSpreadMeasure::kVariance)
    return internal::fieldError("quadtree.spread_measure", static_cast<int>(spread_measure),
                                "must be kStandardDeviation or kVariance");
  if (!(min_valid_fraction > 0 && min_valid_fraction <= 1))
    return internal::fieldError("quadtree.min_valid_fraction", min_valid_fraction,
                                "must be in (0, 1]");
  return internal::checkIntRange("quadtree.max_leaves", max_leaves, 16, 1000000);
}

namespace {
int roundUp(int n, int multiple) { return (n + multiple - 1) / multiple * multiple; }
}  // namespace

DataGaussian DataMixture::at(int i) const {
  const auto k = std::size_t(i);
  DataGaussian g;
  g.gaussian.mean = Eigen::Vector3d(x_[k], y_[k], z_[k]);
  g.gaussian.sigma = sigma_[k];
  g.gaussian.weight = weight_[k];
  g.label = label_[k];
  g.probability = probability_[k];
  return g;
}

void DataMixture::toGaussians(std::vector<IsotropicGaussian>* out) const {
  out->clear();
  out->reserve(std::size_t(size_));
  for (int i = 0; i < size_; ++i) out->push_back(at(i).gaussian);
}

void DataMixture::clear() {
  size_ = 0;
  padded_size_ = 0;
}

void DataMixture::reserve(int count) {
  const int needed = roundUp(std::max(count, 0), kPadding);
  if (needed <= capacity_) return;
  // Grow by half again at least, so a slowly growing region of interest settles quickly.
  capacity_ = std::max(needed, roundUp(capacity_ + capacity_ / 2, kPadding));
  const auto n = std::size_t(capacity_);
  for (auto* v : {&x_, &y_, &z_, &sigma_, &sigma2_, &weight_, &probability_, &u_, &v_})
    v->resize(n);
  for (auto* v : {&label_, &side_px_, &pixel_count_}) v->resize(n);
}

void DataMixture::push(float x, float y, float z, float sigma, std::uint8_t label,
                       float probability, float u, float v, int side_px, int pixel_count) {
  const auto k = std::size_t(size_++);
  x_[k] = x;
  y_[k] = y;
  z_[k] = z;
  sigma_[k] = sigma;
  sigma2_[k] = sigma * sigma;
  weight_[k] = 1.0f;  // §5: "uniform weights w_i = 1"
  label_[k] = label;
  probability_[k] = probability;
  u_[k] = u;
  v_[k] = v;
  side_px_[k] = static_cast<std::uint8_t>(side_px);
  pixel_count_[k] = static_cast<std::uint8_t>(pixel_count);
}

void DataMixture::thinTo(int count) {
  if (count <= 0 || size_ <= count) return;
  // Entry j of the kept ones is entry floor(j · size / count): evenly spaced, in order, so
  // each kept leaf moves only forward and the copy can be made in place.
  const double step = double(size_) / double(count);
  for (int j = 0; j < count; ++j) {
    const auto from = std::size_t(double(j) * step), to = std::size_t(j);
    x_[to] = x_[from];
    y_[to] = y_[from];
    z_[to] = z_[from];
    sigma_[to] = sigma_[from];
    sigma2_[to] = sigma2_[from];
    weight_[to] = weight_[from];
    label_[to] = label_[from];
    probability_[to] = probability_[from];
    u_[to] = u_[from];
    v_[to] = v_[from];
    side_px_[to] = side_px_[from];
    pixel_count_[to] = pixel_count_[from];
  }
  size_ = count;
}

void DataMixture::finish() {
  padded_size_ = roundUp(size_, kPadding);
  for (auto k = std::size_t(size_); k < std::size_t(padded_size_); ++k) {
    x_[k] = y_[k] = z_[k] = 0.0f;
    sigma_[k] = sigma2_[k] = 1.0f;
    weight_[k] = 0.0f;
    label_[k] = static_cast<std::uint8_t>(PartLabel::kBackground);
    probability_[k] = 0.0f;
    u_[k] = v_[k] = 0.0f;
    side_px_[k] = pixel_count_[k] = 0;
  }
}

namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

Status buildDataMixture(const DepthMmView& depth, const PixelRect& roi,
                        const CameraIntrinsics& camera, const QuadtreeOptions& options,
                        const PartHistogramView* histograms, std::uint8_t default_label,
                        DataMixture* mixture) {
  if (mixture == nullptr) return invalidArgument("buildDataMixture: mixture is null");
  Status valid = options.validate();
  if (valid.ok()) valid = camera.validate();
  if (!valid.ok()) {
    mixture->clear();
    return valid;
  }
  return internal::buildDataMixtureUnchecked(depth, roi, camera, options, histograms, default_label,
                                             mixture);
}

}  // namespace HOTRACK_ABI_NAMESPACE

namespace internal {

Status buildDataMixtureUnchecked(const DepthMmView& depth, const PixelRect& roi,
                                 const CameraIntrinsics& camera, const QuadtreeOptions& options,
                                 const PartHistogramView* histograms, std::uint8_t default_label,
                                 DataMixture* mixture) {
  mixture->clear();
  if (depth.data == nullptr || depth.width <= 0 || depth.height <= 0)
    return invalidArgument("depth map is empty (" + sizeText(depth.width, depth.height) + ")");
  if (depth.width != camera.width || depth.height != camera.height)
    return invalidArgument("depth map is " + sizeText(depth.width, depth.height) +
                           " but the camera is " + sizeText(camera.width, camera.height));
  if (histograms != nullptr && (histograms->data == nullptr || histograms->width != depth.width ||
                                histograms->height != depth.height))
    return invalidArgument("part histograms are " +
                           sizeText(histograms->width, histograms->height) +
                           (histograms->data == nullptr ? " with no data" : "") +
                           " but the depth map is " + sizeText(depth.width, depth.height));
  if (default_label > kDataLabelHand)
    return invalidArgument("default_label = " + std::to_string(default_label) +
                           ": must be a PartLabel (0 to 8) or kDataLabelHand (9)");
  if (roi.empty()) return Status();
  if (roi.x < 0 || roi.y < 0 || roi.x + roi.width > depth.width ||
      roi.y + roi.height > depth.height)
    return invalidArgument("region of interest (x " + std::to_string(roi.x) + ", y " +
                           std::to_string(roi.y) + ", " + sizeText(roi.width, roi.height) +
                           ") is not inside the " + sizeText(depth.width, depth.height) +
                           " depth map");
  // A leaf holds at least one valid pixel, so the image's area bounds the leaf count. Reserving
  // for the whole image (not the roi) means a moving hand never makes a later frame allocate.
  mixture->reserve(depth.width * depth.height);
  internal::appendQuadtreeLeaves(depth, roi, camera, options, histograms, default_label, mixture);
  mixture->thinTo(options.max_leaves);
  mixture->finish();
  return Status();
}

}  // namespace internal
}  // namespace hotrack
