// support/generated_sequence.h — a generated benchmark sequence written to a temporary
// directory and read back (frames, sequence info, ground truth), for the tracker's tests.
// Header only, public API only.
#pragma once

#include <gtest/gtest.h>
#include <hotrack/hotrack.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace hotrack_test {

struct GeneratedSequence {
  TempDir dir;
  hotrack::SequenceInfo info;
  std::vector<hotrack::RgbdFrame> frames;
  hotrack::PointTable truth;

  /// `prefix` names the temporary directory; `distractors`: a person and table things.
  GeneratedSequence(const std::string& prefix, hotrack::BenchmarkSequence kind, int count,
                    bool distractors = false, std::uint64_t seed = 1)
      : dir(prefix + hotrack::benchmarkSequenceName(kind)) {
    hotrack::BenchmarkOptions options;
    options.frames = count;
    options.seed = seed;
    options.distractor_person = options.distractor_table = distractors;
    EXPECT_TRUE(hotrack::writeBenchmarkSequence(kind, dir.path(), options).ok());
    auto source = hotrack::ImageSequenceSource::open(dir.path());
    EXPECT_TRUE(source.ok()) << source.status().toString();
    if (!source.ok()) return;
    info = (*source)->info();
    frames.resize(std::size_t(count));
    for (int i = 0; i < count; ++i) EXPECT_TRUE((*source)->read(i, &frames[std::size_t(i)]).ok());
    auto table = (*source)->readGroundTruth();
    EXPECT_TRUE(table.ok());
    if (table.ok()) truth = std::move(table).value();
  }

  /// A tracker for the sequence as `hotrack track` makes it: `options` (forSequence's, say) and
  /// the sequence's object model. Null (with a test failure) when either cannot be made.
  std::unique_ptr<hotrack::Tracker> tracker(const hotrack::TrackerOptions& options) const {
    auto t = hotrack::Tracker::create(options);
    EXPECT_TRUE(t.ok()) << t.status().toString();
    if (!t.ok()) return nullptr;
    auto object = hotrack::ObjectModel::fromShape(info.object);
    EXPECT_TRUE(object.ok());
    if (object.ok()) (*t)->setObjectModel(*object);
    return std::move(t).value();
  }

  /// The true scene pose of frame i from the ground truth's extra columns (synth.h).
  hotrack::ScenePose truePose(int i) const {
    using namespace hotrack;
    const auto& extra = truth.rows[std::size_t(i)].extra;
    std::array<double, kHandNumDofs> hand{};
    for (int k = 0; k < kHandNumDofs; ++k) hand[std::size_t(k)] = extra[std::size_t(k)].value_or(0);
    ScenePose pose;
    pose.hand = HandPose::fromVector(hand);
    const Eigen::Quaterniond q(*extra[26], *extra[27], *extra[28], *extra[29]);
    pose.object = RigidPose::fromQuaternion(q, Eigen::Vector3d(*extra[30], *extra[31], *extra[32]));
    return pose;
  }

  /// Mean distance of the tracked fingertips to the annotated true ones of frame i, mm (NaN
  /// when none is annotated).
  double fingertipError(int i, const hotrack::TrackResult& r) const {
    const hotrack::AnnotatedPoints& t = truth.rows[std::size_t(i)];
    double sum = 0;
    int n = 0;
    for (int f = 0; f < hotrack::kNumFingertips; ++f) {
      if (!t.fingertips[std::size_t(f)]) continue;
      sum += (r.fingertips[std::size_t(f)] - *t.fingertips[std::size_t(f)]).norm();
      ++n;
    }
    return n ? sum / n : std::nan("");
  }
};

}  // namespace hotrack_test
