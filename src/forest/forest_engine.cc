#include "forest/forest_engine.h"

namespace hotrack::internal {

Status ForestEngine::build(const Forest& forest, std::shared_ptr<ForestRunner> runner) {
  Expected<ForestEvaluator> evaluator = ForestEvaluator::create(forest);
  if (!evaluator) return evaluator.status();
  evaluator_ = std::move(evaluator).value();
  forearm_frame_ = forest.forearm_frame;
  runner_ = std::move(runner);
  return Status();
}

long long ForestEngine::classify(const ForestDepth& depth, const std::int32_t* xs,
                                 const std::int32_t* ys, int count, float* probs) {
  if (runner_) return runner_->classify(evaluator_, depth, xs, ys, count, probs);
  return evaluator_.classify(depth, xs, ys, count, probs);
}

}  // namespace hotrack::internal
