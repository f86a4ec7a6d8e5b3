// forest_engine.h — one forest ready to classify pixel lists: the classifier's single entry to
// the SIMD evaluator (forest_inference.h), run on the one or two threads of a shared runner.
#pragma once

#include <cstdint>
#include <memory>

#include "forest/forest.h"
#include "forest/forest_inference.h"
#include "hotrack/status.h"

namespace hotrack::internal {

class ForestEngine {
 public:
  /// Compiles `forest`; `runner` (shared by the classifier's forests: one worker thread in all)
  /// runs its calls. Error when the forest is invalid.
  Status build(const Forest& forest, std::shared_ptr<ForestRunner> runner);
  int classes() const { return evaluator_.classes(); }
  /// The forest's offsets are in the forearm's frame (Forest::forearm_frame).
  bool forearmFrame() const { return forearm_frame_; }
  /// probs[i · classes + c]: the forest's distribution at pixel (xs[i], ys[i]), a foreground
  /// pixel of `depth`. Returns the node visits (as classifyPixel counts them).
  long long classify(const ForestDepth& depth, const std::int32_t* xs, const std::int32_t* ys,
                     int count, float* probs);

 private:
  ForestEvaluator evaluator_;
  bool forearm_frame_ = false;
  std::shared_ptr<ForestRunner> runner_;
};

}  // namespace hotrack::internal
