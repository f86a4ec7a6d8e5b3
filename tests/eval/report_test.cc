// Tests of the evaluation reports: the one-line summary and the two CSV files.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hotrack/eval.h"
#include "support/test_support.h"

namespace {

using Eigen::Vector3d;
using hotrack::AnnotatedPoints;

AnnotatedPoints row(std::int64_t frame) {
  AnnotatedPoints r;
  r.frame = frame;
  return r;
}

// Shape "none" (corners as given), exact integer coordinates:
//  frame 0: thumb off (2,0,0) -> 2; c0 off (0,0,1) -> 1; combined (2 + 1) / 2 = 1.5
//  frame 1: thumb off (0,4,0) -> 4; no corner annotated; combined 4
//  frame 2: thumb off (0,0,9) -> 9; c0 off (0,7,0) -> 7; combined (9 + 7) / 2 = 8
//  frame 3: nothing annotated -> skipped
//  frame 4: thumb annotated, no estimate row -> missing
//  frame 5: thumb annotated, estimate row without thumb -> missing estimate points
// Fingertips 2, 4, 9: mean 5, sd sqrt(26/3) = 2.944.  Corners 1, 7: mean 4, sd 3.
// Combined 1.5, 4, 8: mean 13.5/3 = 4.5, deviations -3, -0.5, 3.5 -> (9+0.25+12.25)/3 =
// 7.1667 -> sd 2.677.
hotrack::SequenceEvaluation sample(const std::vector<double>& thresholds) {
  std::vector<AnnotatedPoints> truth, est;
  const Vector3d tip(0, 0, 400), corner(0, 0, 500);
  const Vector3d tip_off[3] = {Vector3d(2, 0, 0), Vector3d(0, 4, 0), Vector3d(0, 0, 9)};
  for (int f = 0; f < 3; ++f) {
    truth.push_back(row(f));
    est.push_back(row(f));
    truth.back().fingertips[0] = tip;
    est.back().fingertips[0] = tip + tip_off[f];
  }
  truth[0].corners[0] = truth[2].corners[0] = corner;
  est[0].corners[0] = corner + Vector3d(0, 0, 1);
  est[2].corners[0] = corner + Vector3d(0, 7, 0);
  truth.push_back(row(3));
  truth.push_back(row(4));
  truth.back().fingertips[0] = tip;
  truth.push_back(row(5));
  truth.back().fingertips[0] = tip;
  est.push_back(row(5));
  hotrack::EvaluationOptions options;
  options.thresholds_mm = thresholds;
  auto r = hotrack::evaluateSequence(est, truth, hotrack::ObjectShapeSpec(), options);
  EXPECT_TRUE(r.ok()) << r.status().toString();
  return r.ok() ? *r : hotrack::SequenceEvaluation();
}

TEST(EvaluationReport, Summary) {
  EXPECT_EQ(hotrack::evaluationSummary(sample({})),
            "combined 4.50 mm (sd 2.68, 3 frames, 2 missing estimate); "
            "fingertips 5.00 mm (sd 2.94, 3 frames, 2 missing estimate); "
            "corners 4.00 mm (sd 3.00, 2 frames); "
            "6 truth rows: 4 evaluated, 1 missing estimate, 1 without annotation");
  EXPECT_EQ(hotrack::evaluationSummary(hotrack::SequenceEvaluation()),
            "combined n/a (0 frames); fingertips n/a (0 frames); corners n/a (0 frames); "
            "0 truth rows: 0 evaluated, 0 missing estimate, 0 without annotation");
}

TEST(EvaluationReport, FrameErrorsCsv) {
  hotrack_test::TempDir dir("eval-report");
  const std::string path = dir.file("frames.csv");
  const hotrack::Status s = hotrack::writeFrameErrorsCsv(path, sample({}));
  ASSERT_TRUE(s.ok()) << s.toString();
  EXPECT_EQ(hotrack_test::readTextFile(path),
            "frame,outcome,fingertips_mm,corners_mm,combined_mm,fingertips,corners,combined,"
            "annotated_fingertips,annotated_corners,corner_symmetry\n"
            "0,evaluated,2.000,1.000,1.500,scored,scored,scored,1,1,0\n"
            "1,evaluated,4.000,,4.000,scored,not_annotated,scored,1,0,0\n"
            "2,evaluated,9.000,7.000,8.000,scored,scored,scored,1,1,0\n"
            "3,no_annotation,,,,not_annotated,not_annotated,not_annotated,0,0,0\n"
            "4,missing_estimate_row,,,,missing_estimate,not_annotated,missing_estimate,1,0,0\n"
            "5,evaluated,,,,missing_estimate,not_annotated,missing_estimate,1,0,0\n");
}

TEST(EvaluationReport, CurveCsv) {
  // Combined 1.5, 4, 8 over 4 evaluated + 1 missing row = 5 frames.
  hotrack_test::TempDir dir("eval-report");
  const std::string path = dir.file("curve.csv");
  const hotrack::Status s = hotrack::writeThresholdCurveCsv(path, sample({1, 1.5, 4, 100}));
  ASSERT_TRUE(s.ok()) << s.toString();
  EXPECT_EQ(hotrack_test::readTextFile(path),
            "threshold_mm,fraction,frames_under,frames_total\n"
            "1.000,0.000000,0,5\n"
            "1.500,0.200000,1,5\n"
            "4.000,0.400000,2,5\n"
            "100.000,0.600000,3,5\n");
}

TEST(EvaluationReport, WriteErrorsNameTheFile) {
  hotrack_test::TempDir dir("eval-report");
  const std::string path = dir.file("no-such-dir/out.csv");
  for (const hotrack::Status& s : {hotrack::writeFrameErrorsCsv(path, sample({})),
                                   hotrack::writeThresholdCurveCsv(path, sample({1}))}) {
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), hotrack::StatusCode::kIoError);
    EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  }
}

}  // namespace
