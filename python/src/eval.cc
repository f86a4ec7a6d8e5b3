// The error measure (eval.h): per-frame and per-sequence errors, the Fig. 4b curve.
#include "common.h"
#include "fields.h"

namespace hotrack_py {

namespace {

py::object optionalValue(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

}  // namespace

void bindEval(py::module_& m) {
  checkedEnum(py::enum_<hotrack::PartOutcome>(m, "PartOutcome",
                                  "How one part (fingertips, corners, combined) of a frame came out.")
      .value("NOT_ANNOTATED", hotrack::PartOutcome::kNotAnnotated)
      .value("SCORED", hotrack::PartOutcome::kScored)
      .value("MISSING_ESTIMATE", hotrack::PartOutcome::kMissingEstimate));
  checkedEnum(py::enum_<hotrack::FrameOutcome>(m, "FrameOutcome", "How one truth frame came out.")
      .value("EVALUATED", hotrack::FrameOutcome::kEvaluated)
      .value("NO_ANNOTATION", hotrack::FrameOutcome::kNoAnnotation)
      .value("MISSING_ESTIMATE_ROW", hotrack::FrameOutcome::kMissingEstimateRow));

  m.def(
      "object_symmetries",
      [](const hotrack::ObjectShapeSpec& spec) {
        std::vector<py::array_t<double>> out;
        for (const Eigen::Matrix3d& g : hotrack::objectSymmetries(spec)) out.push_back(mat3Copy(g));
        return out;
      },
      py::arg("spec"),
      "The rotations (object frame) that map the object onto itself indistinguishably, identity "
      "first: a list of 3×3 arrays.");

  py::class_<hotrack::FrameError>(m, "FrameError",
                                  "The error of one frame, mm; each error is None unless scored.")
      .def_readonly("frame", &hotrack::FrameError::frame)
      .def_readonly("outcome", &hotrack::FrameError::outcome)
      .def_property_readonly("fingertips_mm",
                             [](const hotrack::FrameError& e) { return optionalValue(e.fingertips_mm); },
                             "Mean distance over the annotated fingertips, or None.")
      .def_property_readonly("corners_mm",
                             [](const hotrack::FrameError& e) { return optionalValue(e.corners_mm); },
                             "Mean over the annotated corners (best symmetry), or None.")
      .def_property_readonly("combined_mm",
                             [](const hotrack::FrameError& e) { return optionalValue(e.combined_mm); },
                             "Mean over all annotated points of the frame, or None.")
      .def_readonly("fingertips", &hotrack::FrameError::fingertips, "PartOutcome.")
      .def_readonly("corners", &hotrack::FrameError::corners, "PartOutcome.")
      .def_readonly("combined", &hotrack::FrameError::combined, "PartOutcome.")
      .def_readonly("annotated_fingertips", &hotrack::FrameError::annotated_fingertips)
      .def_readonly("annotated_corners", &hotrack::FrameError::annotated_corners)
      .def_readonly("corner_symmetry", &hotrack::FrameError::corner_symmetry,
                    "Index into object_symmetries(spec) of the symmetry chosen.");

  py::class_<hotrack::ErrorStats>(m, "ErrorStats",
                                  "Mean and spread of one kind of per-frame error over a sequence.")
      .def_readonly("scored_frames", &hotrack::ErrorStats::scored_frames)
      .def_readonly("missing_estimate_frames", &hotrack::ErrorStats::missing_estimate_frames)
      .def_property_readonly("mean_mm",
                             [](const hotrack::ErrorStats& s) { return optionalValue(s.mean_mm); })
      .def_property_readonly("stddev_mm",
                             [](const hotrack::ErrorStats& s) { return optionalValue(s.stddev_mm); },
                             "Population standard deviation, or None.");

  py::class_<hotrack::ThresholdPoint>(m, "ThresholdPoint",
                                      "One point of the curve: the fraction of frames whose "
                                      "combined error is <= threshold_mm.")
      .def_readonly("threshold_mm", &hotrack::ThresholdPoint::threshold_mm)
      .def_readonly("frames_under", &hotrack::ThresholdPoint::frames_under)
      .def_readonly("frames_total", &hotrack::ThresholdPoint::frames_total)
      .def_readonly("fraction", &hotrack::ThresholdPoint::fraction);

  py::class_<hotrack::SequenceEvaluation>(m, "SequenceEvaluation",
                                          "The result of evaluate_sequence.")
      .def_readonly("frames", &hotrack::SequenceEvaluation::frames, "FrameError per truth row.")
      .def_readonly("fingertips", &hotrack::SequenceEvaluation::fingertips)
      .def_readonly("corners", &hotrack::SequenceEvaluation::corners)
      .def_readonly("combined", &hotrack::SequenceEvaluation::combined)
      .def_readonly("truth_rows", &hotrack::SequenceEvaluation::truth_rows)
      .def_readonly("evaluated_frames", &hotrack::SequenceEvaluation::evaluated_frames)
      .def_readonly("skipped_frames", &hotrack::SequenceEvaluation::skipped_frames)
      .def_readonly("missing_estimate_rows", &hotrack::SequenceEvaluation::missing_estimate_rows)
      .def_readonly("unmatched_estimate_rows",
                    &hotrack::SequenceEvaluation::unmatched_estimate_rows)
      .def_readonly("curve", &hotrack::SequenceEvaluation::curve,
                    "ThresholdPoint per threshold, in their order.")
      .def(
          "curve_arrays",
          [](const hotrack::SequenceEvaluation& e) {
            py::array_t<double> t(py::ssize_t(e.curve.size()));
            py::array_t<double> f(py::ssize_t(e.curve.size()));
            for (std::size_t i = 0; i < e.curve.size(); ++i) {
              t.mutable_at(py::ssize_t(i)) = e.curve[i].threshold_mm;
              f.mutable_at(py::ssize_t(i)) = e.curve[i].fraction;
            }
            return py::make_tuple(t, f);
          },
          "(thresholds_mm, fractions) as two arrays: the paper's Fig. 4b.")
      .def(
          "frame_errors",
          [](const hotrack::SequenceEvaluation& e) {
            const py::ssize_t n = py::ssize_t(e.frames.size());
            py::array_t<std::int64_t> frame(n);
            py::array_t<double> tips(n), corners(n), combined(n);
            const double nan = std::numeric_limits<double>::quiet_NaN();
            for (py::ssize_t i = 0; i < n; ++i) {
              const auto& f = e.frames[std::size_t(i)];
              frame.mutable_at(i) = f.frame;
              tips.mutable_at(i) = f.fingertips_mm.value_or(nan);
              corners.mutable_at(i) = f.corners_mm.value_or(nan);
              combined.mutable_at(i) = f.combined_mm.value_or(nan);
            }
            py::dict d;
            d["frame"] = frame;
            d["fingertips_mm"] = tips;
            d["corners_mm"] = corners;
            d["combined_mm"] = combined;
            return d;
          },
          "Per-frame errors as arrays {'frame', 'fingertips_mm', 'corners_mm', 'combined_mm'}; "
          "NaN where not scored.")
      .def("summary", &hotrack::evaluationSummary, "One line, as evaluation_summary().");

  m.def(
      "evaluate_frame",
      [](const hotrack::AnnotatedPoints& estimate, const hotrack::AnnotatedPoints& truth,
         const hotrack::ObjectShapeSpec& spec) {
        return unwrap(hotrack::evaluateFrame(estimate, truth, spec));
      },
      py::arg("estimate"), py::arg("truth"), py::arg("spec"),
      "Scores one frame (rows of the same frame) under the error measure of "
      "docs/sequence-format.md.");
  m.def("default_error_thresholds", &hotrack::defaultErrorThresholds, "0, 1, 2, …, 100 mm.");
  m.def(
      "evaluate_sequence",
      [](const hotrack::PointTable& estimate, const hotrack::PointTable& truth,
         const hotrack::ObjectShapeSpec& spec, const py::object& thresholds) {
        hotrack::EvaluationOptions options;
        if (!thresholds.is_none()) options.thresholds_mm = thresholds.cast<std::vector<double>>();
        py::gil_scoped_release nogil;
        return unwrap(hotrack::evaluateSequence(estimate, truth, spec, options));
      },
      py::arg("estimate"), py::arg("truth"), py::arg("spec"), py::arg("thresholds_mm") = py::none(),
      "Scores every truth row (PointTable) against the estimate row of the same frame. "
      "thresholds_mm: the curve's thresholds (finite, non-decreasing); None: 0 … 100 mm.");
  m.def("evaluation_summary", &hotrack::evaluationSummary, py::arg("evaluation"),
        "One line: 'combined 4.25 mm (sd 2.56, 3 frames, …); fingertips …; corners …'.");
  m.def(
      "write_frame_errors_csv",
      [](const std::string& path, const hotrack::SequenceEvaluation& e) {
        check(hotrack::writeFrameErrorsCsv(path, e));
      },
      py::arg("path"), py::arg("evaluation"), "Writes the per-frame errors as CSV.");
  m.def(
      "write_threshold_curve_csv",
      [](const std::string& path, const hotrack::SequenceEvaluation& e) {
        check(hotrack::writeThresholdCurveCsv(path, e));
      },
      py::arg("path"), py::arg("evaluation"),
      "Writes the curve as CSV (threshold_mm,fraction,frames_under,frames_total).");
}

}  // namespace hotrack_py
