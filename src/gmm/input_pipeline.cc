// One frame through the input stage: §3 segmentation, then the §5 mixtures M_dh and M_do.
#include "hotrack/input_pipeline.h"

#include <string>

#include "core/option_check.h"
#include "gmm/unchecked.h"
#include "segmentation/unchecked.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

// §3, first layer: is the pixel with these bins the hand's? The hand's probability is the sum
// over its parts (layer two splits layer one's P(hand) among them): a pixel at P(hand) 0.7
// spread over two parts is still hand.
bool layerOneHand(const float* bins) {
  float hand = 0.0f;
  for (int k = int(PartLabel::kPalm); k <= int(PartLabel::kLittle); ++k) hand += bins[k];
  return bins[int(PartLabel::kBackground)] < hand && bins[int(PartLabel::kArm)] < hand;
}

}  // namespace

Status InputOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(depth.validate());
  HOTRACK_RETURN_IF_ERROR(plane.validate());
  HOTRACK_RETURN_IF_ERROR(object.validate());
  HOTRACK_RETURN_IF_ERROR(hand_region.validate());
  return quadtree.validate();
}

Status InputPipeline::segment(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                              const InputOptions& options, const HandRegionHint& hint) {
  Status valid = options.validate();
  if (valid.ok()) valid = camera.validate();
  if (valid.ok()) valid = frame.validate(camera.width, camera.height);
  if (!valid.ok()) {
    segmented_ok_ = false;
    region_ = HandRegion();
    hand_.clear();
    object_.clear();
    return valid;
  }
  return segmentUnchecked(frame, camera, options, hint);
}

Status InputPipeline::segmentUnchecked(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                                       const InputOptions& options, const HandRegionHint& hint) {
  segmented_ok_ = false;
  region_ = HandRegion();
  hand_.clear();
  object_.clear();
  HOTRACK_RETURN_IF_ERROR(internal::SegmentationAccess::compute(segmented_, frame, options.depth,
                                                                options.object, options.plane));
  HOTRACK_RETURN_IF_ERROR(internal::SegmentationAccess::keepHandRegion(
      segmented_, finder_, camera, options.hand_region, hint, &region_));
  camera_ = camera;
  options_.depth = options.depth;  // the object colours are not needed after segmentation
  options_.quadtree = options.quadtree;
  segmented_ok_ = true;
  return Status();
}

Status InputPipeline::buildMixtures(const PartHistogramView* histograms) {
  hand_.clear();
  object_.clear();
  if (!segmented_ok_)
    return Status(StatusCode::kFailedPrecondition,
                  "buildMixtures needs a successful segment() of the frame first");
  const int w = segmented_.width(), h = segmented_.height();
  DepthMmView hand_depth{segmented_.handDepthMm(), w, h};
  const DepthMmView object_depth{segmented_.objectDepthMm(), w, h};
  if (histograms != nullptr) {
    if (histograms->data == nullptr || histograms->width != w || histograms->height != h)
      return invalidArgument("part histograms are " + std::to_string(histograms->width) + "x" +
                             std::to_string(histograms->height) + ", expected " +
                             std::to_string(w) + "x" + std::to_string(h));
    // §3, first layer: pixels the classifier calls background or arm are not the hand.
    filtered_hand_depth_.assign(segmented_.handDepthMm(), segmented_.handDepthMm() + w * h);
    const PixelRect& roi = segmented_.roi();
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
      for (int x = roi.x; x < roi.x + roi.width; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
        if (filtered_hand_depth_[i] <= 0.0f) continue;
        if (!layerOneHand(histograms->data + i * kNumPartLabels)) filtered_hand_depth_[i] = 0.0f;
      }
    }
    hand_depth.data = filtered_hand_depth_.data();
  }
  // The options and camera were validated with the frame that segment() took.
  HOTRACK_RETURN_IF_ERROR(internal::buildDataMixtureUnchecked(hand_depth, segmented_.roi(), camera_,
                                                              options_.quadtree, histograms,
                                                              kDataLabelHand, &hand_)
                              .withContext("hand mixture"));
  // §3: object pixels have object class probability 1, whatever the classifier says.
  HOTRACK_RETURN_IF_ERROR(internal::buildDataMixtureUnchecked(
                              object_depth, segmented_.roi(), camera_, options_.quadtree, nullptr,
                              static_cast<std::uint8_t>(PartLabel::kObject), &object_)
                              .withContext("object mixture"));
  if (hand_.empty() && object_.empty())
    return notFound("no depth reading in [" + internal::numberText(options_.depth.near_mm) + ", " +
                    internal::numberText(options_.depth.far_mm) +
                    "] mm: the data mixtures are empty");
  return Status();
}

Status InputPipeline::regionClasses(const RgbdFrameView& frame, const PartHistogramView* histograms,
                                    std::vector<std::uint8_t>* out) const {
  if (out == nullptr) return invalidArgument("regionClasses: the output is null");
  if (!segmented_ok_)
    return Status(StatusCode::kFailedPrecondition, "regionClasses needs a successful segment()");
  const int w = segmented_.width(), h = segmented_.height();
  HOTRACK_RETURN_IF_ERROR(frame.validate(w, h).withContext("regionClasses"));
  if (histograms != nullptr &&
      (histograms->data == nullptr || histograms->width != w || histograms->height != h))
    return invalidArgument("regionClasses: part histograms are " +
                           std::to_string(histograms->width) + "x" +
                           std::to_string(histograms->height) + ", expected " + std::to_string(w) +
                           "x" + std::to_string(h));
  out->assign(std::size_t(w) * std::size_t(h), std::uint8_t(InputRegionClass::kNone));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      InputRegionClass c = InputRegionClass::kNone;
      const double d = frame.depthMm(x, y);
      if (d > 0 && d >= options_.depth.near_mm && d <= options_.depth.far_mm)
        c = InputRegionClass::kRest;
      if (segmented_.objectMask()[i] != 0) {
        c = InputRegionClass::kObject;
      } else if (segmented_.handDepthMm()[i] > 0) {
        c = InputRegionClass::kHand;
        if (histograms != nullptr && !layerOneHand(histograms->data + i * kNumPartLabels))
          c = InputRegionClass::kArm;
      }
      (*out)[i] = std::uint8_t(c);
    }
  }
  return Status();
}

Status InputPipeline::process(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                              const InputOptions& options) {
  HOTRACK_RETURN_IF_ERROR(segment(frame, camera, options));
  return buildMixtures(nullptr);
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
