// No heap allocation per minimisation in the steady state: this executable replaces the global
// operator new to count allocations, runs each optimiser twice on a rendered frame (the energy
// and the optimiser's scratch reach their sizes), then counts the allocations of further calls
// from other starts. The optimiser's own share must be zero: whatever is counted must be the
// energy's (its evaluations, measured alone, times the number of evaluations).
#include <gtest/gtest.h>
#include <hotrack/energy.h>
#include <hotrack/optimizer.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "support/rendered_scene.h"

#include "support/allocation_counter.h"

namespace {

using namespace hotrack;

TEST(SteadyState, MinimizeAllocatesNothingBeyondTheEnergy) {
  auto scene = internal::makeRenderedOptimScene(0);
  ASSERT_TRUE(scene.ok()) << scene.status().toString();
  const internal::RenderedOptimScene& s = **scene;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    auto energy = CombinedEnergy::create(EnergyKind::kAlign);
    ASSERT_TRUE(energy.ok());
    OptimizerOptions o;
    o.kind = kind;
    o.iterations = 20;
    auto opt = Optimizer::create(o);
    ASSERT_TRUE(opt.ok());
    // The starts and inputs are made before counting.
    ScenePose starts[4];
    EnergyInputs inputs[4];
    for (int i = 0; i < 4; ++i) {
      starts[i] = internal::perturbedStart(s.truth, std::uint64_t(i + 1));
      inputs[i] = s.inputs(starts[i]);
    }
    OptimizerReport report;
    for (int i = 0; i < 2; ++i) {
      ScenePose pose = starts[i];
      ASSERT_TRUE((*opt)->minimize(**energy, inputs[i], &pose, &report).ok());
    }
    // The energy's own allocations per evaluation (0 once the energy keeps its promise).
    double e = 0;
    std::array<double, kSceneNumParams> g{};
    long before = hotrack_test::allocationCount();
    ASSERT_TRUE((*energy)->evaluate(inputs[3], starts[3], &e, g.data()).ok());
    const long per_evaluation = hotrack_test::allocationCount() - before;
    if (per_evaluation != 0) {
      std::printf("note: the energy '%s' allocates %ld time(s) per evaluate\n", (*energy)->name(),
                  per_evaluation);
    }

    long evaluations = 0;
    before = hotrack_test::allocationCount();
    for (int i = 0; i < 4; ++i) {
      ScenePose pose = starts[i];
      const Status status = (*opt)->minimize(**energy, inputs[i], &pose, &report);
      EXPECT_TRUE(status.ok());
      evaluations += report.evaluations;
    }
    const long counted = hotrack_test::allocationCount() - before;
    EXPECT_EQ(counted - per_evaluation * evaluations, 0)
        << optimizerKindName(kind) << ": " << counted << " allocations in " << evaluations
        << " evaluations";
  }
}

}  // namespace
