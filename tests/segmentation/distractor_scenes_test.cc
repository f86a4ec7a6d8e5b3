// Finding the hand in generated scenes with distractors (issue 18 §1): a person 150–400 mm
// behind the hand (torso, head, the other arm) and things on a table 100–300 mm from it, drawn
// by `hotrack synth benchmark --distractors person,table`. The finder's rules were set on the
// SR305 frames, the plain sequences and seed 21 of these scenes; seed 11 is the one reported
// (docs/accuracy.md). Each frame is searched from the frame alone (no hint): the hardest case,
// the tracker's first frame.
#include <gtest/gtest.h>
#include <hotrack/forest_classifier.h>
#include <hotrack/input_overlay.h>
#include <hotrack/input_pipeline.h>
#include <hotrack/render.h>
#include <hotrack/sequence.h>
#include <hotrack/synth.h>
#include <hotrack/tracker.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>
#include <string>
#include <vector>

namespace {

using hotrack::PartLabel;

std::string tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hotrack_distractors_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

// The tracker's input options for the sequence (its object colour), as `hotrack track` uses.
hotrack::InputOptions inputOptions(const hotrack::SequenceInfo& info, bool find_hand) {
  hotrack::InputOptions options = hotrack::TrackerOptions::forSequence(info).input;
  options.hand_region.enabled = find_hand;
  return options;
}

struct Score {
  long kept = 0, wrong = 0, hand = 0, hand_kept = 0;
  double wrongShare() const { return kept ? double(wrong) / double(kept) : 1.0; }
  double handShare() const { return hand ? double(hand_kept) / double(hand) : 0.0; }
};

// Kept pixels (hand or object depth) whose label is background: the person, the table, the
// things on it, the wall. Hand pixels: the parts' labels with a depth reading.
void scoreFrame(const hotrack::RgbdFrame& frame, const std::vector<std::uint8_t>& labels,
                const hotrack::SegmentedFrame& seg, Score* s) {
  const std::size_t n = labels.size();
  for (std::size_t i = 0; i < n; ++i) {
    const bool kept = seg.handDepthMm()[i] > 0 || seg.objectDepthMm()[i] > 0;
    const std::uint8_t label = labels[i];
    const bool hand = label >= std::uint8_t(PartLabel::kPalm) &&
                      label <= std::uint8_t(PartLabel::kLittle) && frame.depthData()[i] > 0;
    s->hand += hand;
    s->hand_kept += hand && kept;
    s->kept += kept;
    s->wrong += kept && label == std::uint8_t(PartLabel::kBackground);
  }
}

Score run(hotrack::BenchmarkSequence kind, bool find_hand, const std::string& dir,
          hotrack::HandLikelihood* likelihood = nullptr) {
  auto source = hotrack::ImageSequenceSource::open(dir);
  EXPECT_TRUE(source.ok()) << source.status().toString();
  Score score;
  if (!source.ok()) return score;
  hotrack::InputPipeline pipeline;
  pipeline.setHandLikelihood(likelihood);
  const hotrack::InputOptions options = inputOptions((*source)->info(), find_hand);
  hotrack::HandRegionHint hint;  // the hand's size only, as on the tracker's first frame
  hint.scale = (*source)->info().hand_scale;
  for (std::int64_t i = 0; i < (*source)->frameCount(); i += 6) {
    hotrack::RgbdFrame frame;
    std::vector<std::uint8_t> labels;
    EXPECT_TRUE((*source)->read(i, &frame).ok());
    EXPECT_TRUE((*source)->readLabels(i, &labels).ok());
    const hotrack::Status s = pipeline.segment(frame.view(), (*source)->intrinsics(), options, hint);
    EXPECT_TRUE(s.ok()) << hotrack::benchmarkSequenceName(kind) << " frame " << i << ": "
                        << s.toString();
    Score one;
    scoreFrame(frame, labels, pipeline.segmented(), &one);
    if (std::getenv("HOTRACK_TEST_VERBOSE"))
      std::printf("  %s frame %lld: kept %ld, background %ld, hand %ld of %ld\n",
                  hotrack::benchmarkSequenceName(kind), static_cast<long long>(i), one.kept,
                  one.wrong, one.hand_kept, one.hand);
    if (const char* pictures = std::getenv("HOTRACK_TEST_PICTURES")) {  // for looking at
      std::vector<std::uint8_t> classes;
      if (pipeline.regionClasses(frame.view(), nullptr, &classes).ok()) {
        auto picture = hotrack::drawInputRegions(classes, frame.width(), frame.height(),
                                                 pipeline.handRegion(), (*source)->intrinsics());
        if (picture.ok())
          cv::imwrite(std::string(pictures) + "/" + hotrack::benchmarkSequenceName(kind) + "_" +
                          (!find_hand ? "off_" : likelihood ? "forest_" : "on_") + std::to_string(i) + ".png",
                      *picture);
      }
    }
    score.kept += one.kept, score.wrong += one.wrong, score.hand += one.hand;
    score.hand_kept += one.hand_kept;
  }
  return score;
}

TEST(DistractorScenes, TheHandIsFoundInFrontOfAPersonAndBesideATable) {
  using hotrack::BenchmarkSequence;
  hotrack::BenchmarkOptions options;
  options.frames = 60;
  // Seed 11 is the reported one; rules are worked out on another seed (21, through
  // HOTRACK_DISTRACTOR_SEED), never on this one. Neither is a seed the accuracy figures use.
  options.seed = 11;
  if (const char* seed = std::getenv("HOTRACK_DISTRACTOR_SEED")) options.seed = std::stoull(seed);
  options.distractor_person = true;
  options.distractor_table = true;
  options.write_color = true;
  // The forests' layer one scores the candidates too, as in the tracker with forests
  // (HOTRACK_FOREST_DIR picks other forests).
  hotrack::ForestClassifierOptions forest_options;
  auto forest = hotrack::ForestClassifier::load(forest_options);
  ASSERT_TRUE(forest.ok()) << forest.status().toString();
  Score on_all, off_all, forest_all;
  auto add = [](const Score& s, Score* all) {
    all->kept += s.kept, all->wrong += s.wrong, all->hand += s.hand;
    all->hand_kept += s.hand_kept;
  };
  for (BenchmarkSequence kind : hotrack::allBenchmarkSequences()) {
    const std::string name = hotrack::benchmarkSequenceName(kind);
    const std::string dir = tempDir(name);
    ASSERT_TRUE(hotrack::writeBenchmarkSequence(kind, dir, options).ok());
    const Score on = run(kind, true, dir), off = run(kind, false, dir);
    const Score with_forest = run(kind, true, dir, forest->get());
    std::printf("%-9s background kept / hand kept: finder %5.1f %% / %5.1f %%, with layer one "
                "%5.1f %% / %5.1f %%, no finder %5.1f %% / %5.1f %%\n",
                name.c_str(), 100 * on.wrongShare(), 100 * on.handShare(),
                100 * with_forest.wrongShare(), 100 * with_forest.handShare(),
                100 * off.wrongShare(), 100 * off.handShare());
    add(on, &on_all), add(off, &off_all), add(with_forest, &forest_all);
    std::filesystem::remove_all(dir);
  }
  std::printf("all six   background kept / hand kept: finder %5.1f %% / %5.1f %%, with layer one "
              "%5.1f %% / %5.1f %%, no finder %5.1f %% / %5.1f %%\n",
              100 * on_all.wrongShare(), 100 * on_all.handShare(), 100 * forest_all.wrongShare(),
              100 * forest_all.handShare(), 100 * off_all.wrongShare(), 100 * off_all.handShare());
  // The scene does put distractors in the depth cut: without the finder they are kept.
  EXPECT_GT(off_all.wrongShare(), 0.5);
  // Issue 18's goal is at most 5 % background and the whole hand; from the frame alone the
  // finder is far from it here (seed 11, 2026-12-25: 52.2 % background, 51.6 % of the hand;
  // without it 72.2 %, 100 %). These bounds only keep it from getting worse than that.
  EXPECT_LT(on_all.wrongShare(), off_all.wrongShare() - 0.15);
  EXPECT_GE(on_all.handShare(), 0.45);
}

}  // namespace
