// tracker/silhouette.h — the signed distance image of the foreground for SilhouetteTerm.
#pragma once

#include <vector>

#include "hotrack/segmentation.h"

namespace hotrack::internal {

/// For each pixel of the w × h image, the distance in pixels to the foreground's boundary
/// (foreground: hand_depth > 0 or object_depth > 0), positive inside and negative outside,
/// ±0.5 at the pixels next to it. Chamfer distances (steps 1 and √2), within 8 % of Euclidean.
/// Exact (as chamfer distances) within `region` grown by 24 px, which must hold every foreground
/// pixel (the segmentation's roi does); outside it, the value at the nearest pixel of the grown
/// region minus the Euclidean distance to it. An empty region: the whole image.
/// `scratch` is working memory: reused, it allocates only when the region grows.
void foregroundSignedDistance(const float* hand_depth, const float* object_depth, int w, int h,
                              const PixelRect& region, std::vector<float>* scratch,
                              std::vector<float>* out);

}  // namespace hotrack::internal
