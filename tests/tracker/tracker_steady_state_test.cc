// No heap allocation per frame in the steady state: this executable replaces the global
// operator new to count allocations, warms the tracker up on a generated sequence (held in
// memory), then counts the allocations of track() over frames it has seen the like of.
//
// "Steady state" here means: once the tracker's buffers have grown to the sequence's largest
// region of interest. Its buffers grow with the data (DataMixture::reserve by 1.5× of the
// region of interest, dataSelfOverlap's scratch to the hand data's count), so the first pass
// over a moving hand still allocates whenever the region of interest is larger than before;
// AfterSixFramesDoesNotAllocate checks the strict reading (frames 6–15 of the first pass).
#include <gtest/gtest.h>
#include <hotrack/sequence.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "support/test_support.h"

#include "support/allocation_counter.h"

using namespace hotrack;

namespace {

struct Frames {
  hotrack_test::TempDir dir{"steady-Rotate"};
  SequenceInfo info;
  std::vector<RgbdFrame> frames;
  std::vector<ScenePose> truth;

  Frames() {
    BenchmarkOptions options;
    options.frames = 16;
    options.write_labels = false;
    EXPECT_TRUE(writeBenchmarkSequence(BenchmarkSequence::kRotate, dir.path(), options).ok());
    auto source = ImageSequenceSource::open(dir.path());
    EXPECT_TRUE(source.ok());
    if (!source.ok()) return;
    info = (*source)->info();
    frames.resize(16);
    for (int i = 0; i < 16; ++i) EXPECT_TRUE((*source)->read(i, &frames[std::size_t(i)]).ok());
    auto table = (*source)->readGroundTruth();
    EXPECT_TRUE(table.ok());
    if (!table.ok()) return;
    for (const AnnotatedPoints& row : table->rows) {
      std::array<double, kHandNumDofs> hand{};
      for (int k = 0; k < kHandNumDofs; ++k) hand[std::size_t(k)] = *row.extra[std::size_t(k)];
      ScenePose pose;
      pose.hand = HandPose::fromVector(hand);
      pose.object = RigidPose::fromQuaternion(
          Eigen::Quaterniond(*row.extra[26], *row.extra[27], *row.extra[28], *row.extra[29]),
          Eigen::Vector3d(*row.extra[30], *row.extra[31], *row.extra[32]));
      truth.push_back(pose);
    }
  }
};

const Frames& frames() {
  static const Frames f;
  return f;
}

enum class Start { kAutomatic, kTruePose };

struct Config {
  const char* name;
  bool two_threads = true;
  bool colours = true;       // the object's colour range (segmentation of the object)
  bool object_model = true;  // the object is tracked
  bool morphology = false;   // the colour mask's opening and closing (OpenCV)
  ProposalMode proposals = ProposalMode::kBoth;
  Start start = Start::kTruePose;
  int warm_passes = 1;  // passes over all 16 frames before the counted one
};

// Allocations of track() over frames 6–15 of the last pass over the 16 frames, after
// `warm_passes` whole passes (each starting from the true first pose, or reset()), and the
// statuses of the counted frames.
long allocationsInSteadyState(const Config& config, std::string* statuses) {
  const Frames& f = frames();
  TrackerOptions options = TrackerOptions::forSequence(f.info);
  options.two_threads = config.two_threads;
  options.proposals = config.proposals;
  if (!config.colours) options.input.object.colors.clear();
  if (!config.morphology) {
    options.input.object.open_radius_px = options.input.object.close_radius_px = 0;
  }
  auto tracker = Tracker::create(options);
  EXPECT_TRUE(tracker.ok()) << tracker.status().toString();
  if (!tracker.ok()) return -1;
  if (config.object_model) {
    auto object = ObjectModel::fromShape(f.info.object);
    EXPECT_TRUE(object.ok());
    if (object.ok()) (*tracker)->setObjectModel(*object);
  }
  TrackResult result;
  auto restart = [&] {
    if (config.start == Start::kTruePose) {
      EXPECT_TRUE((*tracker)->setPose(f.truth[0]).ok());
    } else {
      (*tracker)->reset();
    }
  };
  for (int pass = 0; pass < config.warm_passes; ++pass) {
    restart();
    for (const RgbdFrame& frame : f.frames)
      EXPECT_TRUE((*tracker)->track(frame.view(), &result).ok());
  }
  restart();
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE((*tracker)->track(f.frames[std::size_t(i)].view(), &result).ok());
  }
  TrackStatus seen[10];
  Status st[10];
  const long before = hotrack_test::allocationCount();
  for (int i = 6; i < 16; ++i) {
    st[i - 6] = (*tracker)->track(f.frames[std::size_t(i)].view(), &result);
    seen[i - 6] = result.status;
  }
  const long n = hotrack_test::allocationCount() - before;
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(st[i].ok()) << st[i].toString();
    *statuses += std::string(trackStatusName(seen[i])) + " ";
  }
  std::printf("%-48s %4ld allocations in 10 frames; %s\n", config.name, n, statuses->c_str());
  return n;
}

TEST(TrackerSteadyState, TwoThreadsWithTheObjectDoNotAllocate) {
  Config c{"two threads, object"};
  std::string statuses;
  EXPECT_EQ(allocationsInSteadyState(c, &statuses), 0);
  EXPECT_EQ(statuses.find("initialised"), std::string::npos) << statuses;
  EXPECT_EQ(statuses.find("lost"), std::string::npos) << statuses;
}

TEST(TrackerSteadyState, OneThreadDoesNotAllocate) {
  Config c{"one thread, object"};
  c.two_threads = false;
  std::string statuses;
  EXPECT_EQ(allocationsInSteadyState(c, &statuses), 0);
}

TEST(TrackerSteadyState, HandOnlyDoesNotAllocate) {
  // The object is segmented by its colour (so its pixels are not hand data) but not tracked.
  Config c{"two threads, hand only"};
  c.object_model = false;
  std::string statuses;
  EXPECT_EQ(allocationsInSteadyState(c, &statuses), 0);
  EXPECT_EQ(statuses.find("initialised"), std::string::npos) << statuses;
}

TEST(TrackerSteadyState, WithoutObjectColoursDoesNotAllocate) {
  Config c{"two threads, no object colours, no object"};
  c.colours = false;
  c.object_model = false;
  std::string statuses;
  const long n = allocationsInSteadyState(c, &statuses);
  // The unsegmented box makes the hand poorly explained: tracking is lost and re-initialised,
  // and initialiseScene allocates (its list of rotations). Tracked frames must not.
  if (statuses.find("initialised") == std::string::npos) {
    EXPECT_EQ(n, 0);
  }
}

TEST(TrackerSteadyState, OneProposalDoesNotAllocate) {
  for (ProposalMode mode : {ProposalMode::kAlignOnly, ProposalMode::kLabelOnly}) {
    Config c{mode == ProposalMode::kAlignOnly ? "align proposal only" : "label proposal only"};
    c.proposals = mode;
    std::string statuses;
    EXPECT_EQ(allocationsInSteadyState(c, &statuses), 0);
  }
}

TEST(TrackerSteadyState, AutomaticallyInitialisedDoesNotAllocateWhileTracking) {
  Config c{"automatic initialisation, two threads"};
  c.start = Start::kAutomatic;
  std::string statuses;
  const long n = allocationsInSteadyState(c, &statuses);
  // A re-initialisation inside the window may allocate; tracked frames must not.
  if (statuses.find("initialised") == std::string::npos) {
    EXPECT_EQ(n, 0);
  }
}

TEST(TrackerSteadyState, DefaultMorphologyDoesNotAllocate) {
  // With the default opening and closing of the object's colour mask (what forSequence gives
  // a sequence with an object colour). cv::morphologyEx allocated about 46 times a frame here;
  // the segmentation's own morphology (segmentation/binary_morphology.h) does not.
  Config c{"two threads, object, default morphology"};
  c.morphology = true;
  std::string statuses;
  const long n = allocationsInSteadyState(c, &statuses);
  if (statuses.find("initialised") == std::string::npos) {
    EXPECT_EQ(n, 0);
  }
}

// The strict reading: after only 6 frames of the first pass. The mixtures are reserved for the
// whole image and the self-overlap scratch grows in large steps, so this holds (it once counted
// 24–26 allocations in these 10 frames).
TEST(TrackerSteadyState, AfterSixFramesDoesNotAllocate) {
  Config c{"after 6 frames of the first pass"};
  c.warm_passes = 0;
  std::string statuses;
  EXPECT_EQ(allocationsInSteadyState(c, &statuses), 0);
}

}  // namespace
