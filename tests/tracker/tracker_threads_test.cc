// The threading contract of tracker.h (issue 21 §14): one tracker per thread, and separate
// trackers run in parallel give exactly the results they give one after the other, with the
// tracker's own worker thread (two_threads) on and off. Built and run under ThreadSanitizer by
// scripts/check.sh, where a data race between trackers, or between a tracker and its
// proposal worker or forest worker, fails the run.
#include <gtest/gtest.h>
#include <hotrack/hotrack.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "support/generated_sequence.h"

namespace {

using hotrack::BenchmarkSequence;
using hotrack::TrackerOptions;
using hotrack::TrackResult;
using hotrack_test::GeneratedSequence;

constexpr int kFrames = 8;

// What a run leaves to compare: every frame's status, hand pose vector, object pose and
// fingertips, bit for bit.
struct TrackRun {
  std::vector<int> status;
  std::vector<double> numbers;
  std::string error;
};

TrackRun track(const GeneratedSequence& s, bool two_threads) {
  TrackRun run;
  TrackerOptions options = TrackerOptions::forSequence(s.info);
  options.two_threads = two_threads;
  auto tracker = hotrack::Tracker::create(options);
  if (!tracker.ok()) {
    run.error = tracker.status().toString();
    return run;
  }
  auto object = hotrack::ObjectModel::fromShape(s.info.object);
  if (object.ok()) (*tracker)->setObjectModel(*object);
  TrackResult r;
  for (const hotrack::RgbdFrame& frame : s.frames) {
    const hotrack::Status st = (*tracker)->track(frame.view(), &r);
    if (!st.ok()) {
      run.error = st.toString();
      return run;
    }
    run.status.push_back(int(r.status));
    for (double v : r.hand_params) run.numbers.push_back(v);
    for (int i = 0; i < 9; ++i) run.numbers.push_back(r.object.rotation.data()[i]);
    for (int k = 0; k < 3; ++k) run.numbers.push_back(r.object.translation[k]);
    for (const Eigen::Vector3d& tip : r.fingertips)
      for (int k = 0; k < 3; ++k) run.numbers.push_back(tip[k]);
  }
  return run;
}

// Rotate, and Grasp1 with a person and table things.
const std::array<const GeneratedSequence*, 2>& sequences() {
  static const GeneratedSequence rotate("threads_", BenchmarkSequence::kRotate, kFrames);
  static const GeneratedSequence grasp("threads_", BenchmarkSequence::kGrasp1, kFrames,
                                       /*distractors=*/true);
  static const std::array<const GeneratedSequence*, 2> s = {&rotate, &grasp};
  return s;
}

void expectSame(const TrackRun& a, const TrackRun& b, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(a.error.empty()) << a.error;
  ASSERT_TRUE(b.error.empty()) << b.error;
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.numbers.size(), b.numbers.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.numbers.size(); ++i) differ += a.numbers[i] != b.numbers[i];
  EXPECT_EQ(differ, 0) << "of " << a.numbers.size() << " numbers";
}

TEST(TrackerThreads, SeparateTrackersInParallelGiveTheSequentialResults) {
  const auto& seqs = sequences();
  ASSERT_EQ(seqs.size(), 2u);
  for (bool two_threads : {true, false}) {
    SCOPED_TRACE(two_threads ? "two_threads on" : "two_threads off");
    std::vector<TrackRun> alone;
    for (const GeneratedSequence* s : seqs) alone.push_back(track(*s, two_threads));
    // Four trackers at once: each sequence twice, so that two trackers also read the same frames.
    std::vector<TrackRun> together(4);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < together.size(); ++i)
      threads.emplace_back([&, i] { together[i] = track(*seqs[i % 2], two_threads); });
    for (std::thread& t : threads) t.join();
    for (std::size_t i = 0; i < together.size(); ++i)
      expectSame(alone[i % 2], together[i], i % 2 ? "Grasp1 with distractors" : "Rotate");
    std::printf("%s: %zu frames a tracker, 4 trackers in parallel, identical to sequential\n",
                two_threads ? "two_threads on" : "two_threads off", alone[0].status.size());
  }
}

// The tracker's own worker gives the calling thread's results (tracker_test checks the error
// measure; this checks every number).
TEST(TrackerThreads, TheProposalWorkerComputesWhatTheCallerWould) {
  for (const GeneratedSequence* s : sequences()) {
    SCOPED_TRACE(s->dir.path());
    expectSame(track(*s, true), track(*s, false), "two_threads on against off");
  }
}

}  // namespace
