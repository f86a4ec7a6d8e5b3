// tracker/silhouette.h — the signed distance image of the foreground for SilhouetteTerm.
#pragma once

#include <vector>

namespace hotrack::internal {

/// For each pixel of the w × h image, the distance in pixels to the foreground's boundary
/// (foreground: hand_depth > 0 or object_depth > 0), positive inside and negative outside,
/// ±0.5 at the pixels next to it. Chamfer distances (steps 1 and √2), within 8 % of Euclidean.
/// `scratch` is working memory: reused, it allocates only when the image grows.
void foregroundSignedDistance(const float* hand_depth, const float* object_depth, int w, int h,
                              std::vector<float>* scratch, std::vector<float>* out);

}  // namespace hotrack::internal
