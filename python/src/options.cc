// The tracker's options and every option struct nested in them (tracker.h, input_pipeline.h,
// segmentation.h, hand_region.h, data_mixture.h, visibility.h, energy.h, optimizer.h,
// forest_classifier.h, part_classifier.h). Every field is readable and writable by name;
// nested structs are returned by reference, so `opts.weights.semantic = 1e-7` changes `opts`.
#include <type_traits>

#include "common.h"
#include "fields.h"

namespace hotrack_py {

namespace {}  // namespace

#define RW(field, doc) def_readwrite(#field, &T::field, doc)

void bindOptions(py::module_& m) {
  // ---- enums ----
  checkedEnum(
      py::enum_<hotrack::ProposalMode>(m, "ProposalMode",
                                       "Which proposals run (§6). BOTH is the paper's method.")
          .value("BOTH", hotrack::ProposalMode::kBoth, "E_align and E_label, selected by E_val")
          .value("ALIGN_ONLY", hotrack::ProposalMode::kAlignOnly, "proposal 0 only")
          .value("LABEL_ONLY", hotrack::ProposalMode::kLabelOnly, "proposal 1 only"));
  checkedEnum(py::enum_<hotrack::PartClassifierChoice>(
                  m, "PartClassifierChoice", "Which part classifier Tracker.create makes.")
                  .value("FOREST", hotrack::PartClassifierChoice::kForest, "the shipped forests")
                  .value("NONE", hotrack::PartClassifierChoice::kNone, "none (or one set later)"));
  checkedEnum(
      py::enum_<hotrack::OptimizerKind>(m, "OptimizerKind")
          .value("GRADIENT_DESCENT", hotrack::OptimizerKind::kGradientDescent,
                 "the paper's, adaptive step length")
          .value("LBFGS", hotrack::OptimizerKind::kLbfgs, "L-BFGS with an Armijo line search"));
  checkedEnum(
      py::enum_<hotrack::ParameterScaling>(m, "ParameterScaling", "The metric of the parameters.")
          .value("MODEL", hotrack::ParameterScaling::kModel,
                 "from the model's Jacobians at the start pose")
          .value("LEVERS", hotrack::ParameterScaling::kLevers, "fixed levers"));
  checkedEnum(py::enum_<hotrack::EnergyPrecision>(m, "EnergyPrecision",
                                                  "How the pair loops of E_a and E_s are computed.")
                  .value("FAST", hotrack::EnergyPrecision::kFast, "single-precision SIMD kernels")
                  .value("REFERENCE", hotrack::EnergyPrecision::kReference,
                         "plain double-precision loops"));
  checkedEnum(py::enum_<hotrack::OcclusionPriorOccluders>(m, "OcclusionPriorOccluders",
                                                          "What occludes a hand Gaussian in f̂_i.")
                  .value("OBJECT", hotrack::OcclusionPriorOccluders::kObject)
                  .value("ALL", hotrack::OcclusionPriorOccluders::kAll));
  checkedEnum(py::enum_<hotrack::DepthSpreadMeasure>(
                  m, "DepthSpreadMeasure", "What QuadtreeOptions.cluster_threshold measures.")
                  .value("STANDARD_DEVIATION", hotrack::DepthSpreadMeasure::kStandardDeviation)
                  .value("VARIANCE", hotrack::DepthSpreadMeasure::kVariance));

  // ---- segmentation.h ----
  {
    using T = hotrack::HsvRange;
    py::class_<T> c(m, "HsvRange",
                    "One colour range of the object (OpenCV HSV: H 0–179, S and V 0–255). A "
                    "pixel matches when S and V lie in [low, high] and H in [h_low, h_high]; "
                    "h_low > h_high wraps around red.");
    c.def(py::init<>())
        .def(py::init([](int h_low, int h_high, int s_low, int s_high, int v_low, int v_high) {
               return T{h_low, h_high, s_low, s_high, v_low, v_high};
             }),
             py::arg("h_low"), py::arg("h_high"), py::arg("s_low") = 0, py::arg("s_high") = 255,
             py::arg("v_low") = 0, py::arg("v_high") = 255)
        .RW(h_low, "0 to 179.")
        .RW(h_high, "0 to 179; < h_low means the range wraps through 179 → 0.")
        .RW(s_low, "0 to 255, <= s_high.")
        .RW(s_high, "0 to 255.")
        .RW(v_low, "0 to 255, <= v_high.")
        .RW(v_high, "0 to 255.")
        .def("contains", &T::contains, py::arg("h"), py::arg("s"), py::arg("v"))
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::HsvPickOptions;
    py::class_<T> c(m, "HsvPickOptions", "How pick_hsv_range widens what it sees.");
    c.def(py::init<>())
        .RW(outlier_fraction,
            "Fraction of the picked pixels that may fall outside the range; [0, 0.5), default "
            "0.02.")
        .RW(hue_margin, "Added on each side of the hue arc; 0 to 89, default 6.")
        .RW(saturation_margin, "Added on each side of S; 0 to 255, default 50.")
        .RW(value_margin, "Added on each side of V; 0 to 255, default 150.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  m.def(
      "pick_hsv_range",
      [](const py::object& color, int x, int y, int width, int height,
         const hotrack::HsvPickOptions& options) {
        // Check the colour image with the frame checks (a 1×1 depth stands in for its size).
        auto c = py::array::ensure(color);
        if (!c || c.ndim() != 3) {
          PyErr_Clear();
          throwInvalid(
              "color: expected a 3-D numpy array of dtype uint8, shape (height, width, "
              "3), BGR");
        }
        py::array_t<std::uint16_t> depth({c.shape(0), c.shape(1)});
        FrameArrays fa = frameFromArrays(depth, c, 1.0, 0.0, -1, nullptr);
        if (width <= 1 && height <= 1)
          return unwrap(hotrack::pickHsvRange(fa.view.color, x, y, options));
        return unwrap(
            hotrack::pickHsvRange(fa.view.color, hotrack::PixelRect{x, y, width, height}, options));
      },
      py::arg("color"), py::arg("x"), py::arg("y"), py::arg("width") = 1, py::arg("height") = 1,
      py::arg("options") = hotrack::HsvPickOptions(),
      "The HSV range covering the pixels of the rectangle (x, y, width, height) of a BGR image "
      "(uint8, (height, width, 3)), widened by the options' margins; width = height = 1: the "
      "single pixel (x, y).");

  {
    using T = hotrack::DepthRangeOptions;
    py::class_<T> c(m, "DepthRangeOptions", "The depth range cut and the region of interest.");
    c.def(py::init<>())
        .RW(near_mm, "Readings nearer than this are dropped; mm, > 0, default 150.")
        .RW(far_mm, "Readings farther than this are dropped; mm, > near_mm, default 1000.")
        .RW(roi_margin_px, "Pixels added around the kept pixels' box; 0 to 1024, default 8.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::SupportPlaneOptions;
    py::class_<T> c(m, "SupportPlaneOptions",
                    "Removal of a supporting plane (a table under the hand) after the depth cut: "
                    "RANSAC in (x, y, 1/depth), removed only when large and hiding nothing.");
    c.def(py::init<>())
        .RW(enabled, "Look for the plane (the tracker's default: on).")
        .RW(tolerance_mm, "A pixel within this depth of the plane is on it; mm, 1 to 100, 10.")
        .RW(min_area_fraction, "Least share of the image's pixels; 0 to 1, default 0.15.")
        .RW(min_inlier_fraction, "Least share of the hand's kept pixels; 0 to 1, default 0.25.")
        .RW(min_front_fraction,
            "Least share of the image's pixels in front of it; 0 to 1, default 0.005.")
        .RW(max_behind_fraction,
            "Most off-plane pixels behind it, relative to those in front; 0 to 1, default 0.1.")
        .RW(iterations, "RANSAC draws; 1 to 10000, default 64.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::ObjectSegmentationOptions;
    py::class_<T> c(m, "ObjectSegmentationOptions", "Colour-based object segmentation (§3).");
    c.def(py::init<>())
        .RW(colors,
            "The object's colour ranges (at most 8), a list of HsvRange; empty: no object is "
            "segmented. A copy: assign a new list to change it.")
        .RW(open_radius_px, "Opening radius against speckle; px, 0 (off) to 15, default 1.")
        .RW(close_radius_px, "Closing radius filling small holes; px, 0 to 15, default 2.")
        .RW(min_blob_pixels, "Object blobs with fewer pixels are dropped; >= 0, default 40.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::HandRegionOptions;
    py::class_<T> c(m, "HandRegionOptions",
                    "Finding the hand before anything else reads the frame (hand_region.h). "
                    "Lengths and areas are of the default hand, scaled by the hand's scale.");
    c.def(py::init<>())
        .RW(enabled, "Find the hand and drop the rest of the foreground; default True.")
        .RW(depth_jump_mm, "Neighbours farther apart in depth are not connected; 1 to 500, 30.")
        .RW(min_area_mm2, "Smaller components are no candidates; mm², 0 to 1e6, default 1500.")
        .RW(hand_area_mm2, "Expected visible hand and wrist area; mm², 100 to 1e6, 12000.")
        .RW(slice_depth_mm, "Depth of a component's near slice; mm, 20 to 2000, default 220.")
        .RW(hand_length_mm, "Fingertip to wrist along the arm's walk; mm, 20 to 1000, 190.")
        .RW(keep_radius_mm, "Radius of the kept ball around the hand; mm, 20 to 2000, 170.")
        .RW(window_front_mm, "Kept pixels lie at most this much nearer; mm, 0 to 2000, 200.")
        .RW(window_back_mm, "... and at most this much farther; mm, 0 to 2000, default 130.")
        .RW(hint_reach_mm, "Reach of the previous frame's hand centre; mm, 1 to 2000, 150.")
        .RW(max_candidates, "Components tried without a hint; 1 to 16, default 4.")
        .RW(min_object_area_mm2, "Smaller object-coloured components are specks; mm², 400.")
        .RW(score_by_classifier,
            "Score candidates also by the classifier's hand probability; default False.")
        .def("validate", [](const T& t) { check(t.validate()); });
    c.def_readwrite(
        "held_object_bonus", &T::held_object_bonus,
        "Added to a frame-alone candidate's score when object-coloured pixels lie within a "
        "hand length of its extremity (the hand holds the object); 0 to 10.");
    c.def_readwrite(
        "arm_bonus", &T::arm_bonus,
        "Added to a frame-alone candidate's score when an arm leads to it (its walk starts at "
        "the image's border or where the component goes on deeper, longer than "
        "hand_length_mm); 0 to 10.");
    addCopy(c);
  }
  {
    using T = hotrack::QuadtreeOptions;
    py::class_<T> c(m, "QuadtreeOptions", "The quadtree data mixtures (§5).");
    c.def(py::init<>())
        .RW(max_depth, "Levels of the tree; 1 to 4, default 4.")
        .RW(cluster_threshold, "ε_cluster: merge while the depth spread is below; > 0, 30.")
        .RW(spread_measure, "What cluster_threshold measures.")
        .RW(min_valid_fraction, "Share of a node's pixels that must be valid; (0, 1], 1.")
        .def("validate", [](const T& t) { check(t.validate()); });
    c.def_readwrite("max_leaves", &T::max_leaves,
                    "The most leaves a mixture keeps (a larger one is thinned to "
                    "evenly spaced leaves); 16 to 10^6, default 3000.");
    addCopy(c);
  }
  {
    using T = hotrack::InputOptions;
    py::class_<T> c(m, "InputOptions",
                    "The per-frame input stage: depth cut, table plane, object colours, hand "
                    "finding, quadtree.");
    c.def(py::init<>())
        .RW(depth, "DepthRangeOptions.")
        .RW(plane, "SupportPlaneOptions (on by default here).")
        .RW(object, "ObjectSegmentationOptions.")
        .RW(hand_region, "HandRegionOptions (on by default).")
        .RW(quadtree, "QuadtreeOptions.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }

  // ---- visibility.h, energy.h, optimizer.h ----
  {
    using T = hotrack::VisibilityOptions;
    py::class_<T> c(m, "VisibilityOptions", "The occlusion map of f_i and f̂_i (§5, §7).");
    c.def(py::init<>())
        .RW(resolution_scale, "The map's resolution relative to the camera; (0, 1], default 1.")
        .RW(prior_occluders, "What occludes a hand Gaussian in f̂_i; default OBJECT.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::EnergyWeights;
    py::class_<T> c(m, "EnergyWeights",
                    "The weights of Eq. (3)–(4) and §6; each finite, in [0, 10^6]; 0 leaves a "
                    "term out. The defaults are the tracker's; paper() gives the paper's.");
    c.def(py::init<>())
        .def_static("paper", &T::paper, "The paper's weights: w_s = 3e-7, 0 for E_f, E_fh and E_d.")
        .RW(limits, "w_p; default 0.1.")
        .RW(temporal, "w_t; default 0.1.")
        .RW(semantic, "w_s; default 1e-7 (the paper's: 3e-7).")
        .RW(contact, "w_c; default 5e-7.")
        .RW(occlusion, "w_o; default 1.0.")
        .RW(silhouette, "w_f of the object's silhouette term, mm⁻²; default 0.002.")
        .RW(hand_silhouette, "w_fh of the hand's silhouette term, mm⁻²; default 0 (off).")
        .RW(coverage, "w_d of the data-coverage term, mm⁻²; default 0.015 (not in the paper).")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::EnergyOptions;
    py::class_<T> c(m, "EnergyOptions",
                    "The options of the individual terms. The defaults are the tracker's; "
                    "paper() gives Eq. 5 as written.");
    c.def(py::init<>())
        .def_static("paper", &T::paper, "Eq. 5 as written: beta = 1, E_a not normalised.")
        .RW(semantic_cutoff_mm, "r_max of E_s (Eq. 7); mm, (0, 10^5], default 300.")
        .RW(precision, "FAST (SIMD, default) or REFERENCE (double loops).")
        .RW(self_overlap_weight,
            "β, the weight of E_a's model–model part; [0, 1], default 0.7 (the paper's: 1).")
        .RW(object_self_overlap_weight,
            "β for the object's model–model part; [0, 1] or -1 (= self_overlap_weight); "
            "default 0.3 (the paper's: -1).")
        .RW(normalize_alignment,
            "Divide E_a by the data's self-overlap ∫M_d²; default True (the paper's: False).")
        .RW(coverage_softness_mm, "τ of E_d's soft minimum; mm, (0, 100], default 2.")
        .RW(coverage_outlier_mm, "c of E_d's Geman–McClure loss; mm, (0, 1000], default 15.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::TouchOptions;
    py::class_<T> c(m, "TouchOptions", "The contact set of E_c (§7).");
    c.def(py::init<>())
        .RW(release_factor,
            "δ_R / t_d: a contact is released beyond this times t_d; (1, 10], default 1.25.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  {
    using T = hotrack::OptimizerOptions;
    py::class_<T> c(m, "OptimizerOptions",
                    "The pose optimiser; the defaults are the tracker's (L-BFGS, 10 evaluations), "
                    "paper() the paper's (gradient descent).");
    c.def(py::init<>())
        .def_static("paper", &T::paper, "The paper's optimiser: gradient descent.")
        .RW(kind, "LBFGS (default) or GRADIENT_DESCENT (the paper's).")
        .RW(iterations, "Energy-and-gradient evaluations; 1 to 100000, default 10.")
        .RW(initial_step_mm, "First step length, mm of point motion; default 4.")
        .RW(grow_factor, "Step growth after a success; [1, 10], default 1.5.")
        .RW(shrink_factor, "Step shrink / backtracking factor; (0, 1), default 0.5.")
        .RW(max_step_mm, "Longest step, mm of point motion; (0, 1000], default 20.")
        .RW(min_step_mm, "Stop when the step falls below this; [0, initial_step_mm], 0.01.")
        .RW(block_steps, "Gradient descent: hand and object steps each h mm long; default False.")
        .RW(lbfgs_memory, "L-BFGS curvature pairs; 1 to 64, default 5.")
        .RW(armijo_c1, "L-BFGS Armijo constant; (0, 0.5), default 1e-4.")
        .RW(scaling, "The parameter metric; default MODEL.")
        .RW(hand_rotation_lever_mm, "LEVERS: hand rotation lever, mm per rad; [1, 1000], 80.")
        .RW(joint_angle_lever_mm, "LEVERS: joint angle lever, mm per rad; [1, 1000], 40.")
        .RW(object_rotation_lever_mm, "LEVERS: object rotation lever; [1, 1000], 50.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  m.def("tracker_energy_defaults", &hotrack::trackerEnergyDefaults,
        "EnergyOptions(): since 0.2 the class defaults are the tracker's.");
  m.def("tracker_weight_defaults", &hotrack::trackerWeightDefaults,
        "EnergyWeights(): since 0.2 the class defaults are the tracker's.");
  m.def("tracker_optimizer_defaults", &hotrack::trackerOptimizerDefaults,
        "OptimizerOptions(): since 0.2 the class defaults are the tracker's.");

  // ---- classifiers' options ----
  {
    using T = hotrack::ForestClassifierOptions;
    py::class_<T> c(m, "ForestClassifierOptions", "The two-layer part forests (§3).");
    c.def(py::init<>())
        .RW(model_dir,
            "A directory in the shipped layout; '' (default): "
            "default_forest_directory().")
        .RW(viewpoint_selection, "Pick the part forest by the previous rotation; default True.")
        .RW(threads, "Threads of the per-pixel traversal: 1 or 2, default 2.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }
  m.def("default_forest_directory", &hotrack::defaultForestDirectory,
        "Where the shipped forests are: $HOTRACK_FOREST_DIR when set, else the installed "
        "<prefix>/share/hotrack/forest when it exists, else the source tree's models/forest.");
  {
    using T = hotrack::OracleLabelOptions;
    py::class_<T> c(m, "OracleLabelOptions", "How the oracle degrades the true labels.");
    c.def(py::init<>())
        .RW(confidence, "Probability on the (possibly flipped) label; (1/9, 1], default 1.")
        .RW(flip_fraction, "Share of hand pixels given a wrong part; [0, 1], default 0.")
        .RW(seed, "Seed of the flips; default 1.")
        .def("validate", [](const T& t) { check(t.validate()); });
    addCopy(c);
  }

  // ---- tracker.h ----
  {
    using T = hotrack::InitOptions;
    py::class_<T> c(m, "InitOptions",
                    "How the tracker starts (first frame, after a loss) from the frame alone.");
    c.def(py::init<>())
        .RW(hypotheses, "Hand orientations tried; 1 to 64, default 8.")
        .RW(iterations, "Optimiser iterations per hypothesis; 1 to 1000, default 30.")
        .RW(refine_iterations, "Iterations of the best hypothesis; 0 to 1000, default 60.")
        .RW(min_hand_gaussians, "Fewest hand data Gaussians showing a hand; 1 to 10000, 12.")
        .def("validate", [](const T& t) { check(t.validate()); });
    c.def_readwrite(
        "screen_iterations", &T::screen_iterations,
        "Iterations each hypothesis gets first, before they are ranked by E_val; 0 to 1000, "
        "default 0 (no screening).");
    c.def_readwrite("finalists", &T::finalists,
                    "With screening, the best this many get `iterations` more; 1 to "
                    "64, default 4.");
    addCopy(c);
  }
  {
    using T = hotrack::TrackerOptions;
    py::class_<T> c(
        m, "TrackerOptions",
        "Everything Tracker.create takes. Nested option structs are returned by reference: "
        "`opts.weights.semantic = 1e-7` changes `opts`. get('a.b.c') / set('a.b.c', v) reach a "
        "field by its dotted name; to_dict() lists them all.");
    c.def(py::init<>())
        .RW(camera, "The depth camera; required (CameraIntrinsics).")
        .RW(hand_side,
            "The hand tracked when no model is set (the default model of this side); "
            "also the forests' side.")
        .RW(hand_scale, "Its scale; [0.3, 3], default 1.")
        .RW(input, "InputOptions: depth cut, table plane, object colours, quadtree.")
        .RW(visibility, "VisibilityOptions: the occlusion map of f_i and f̂_i.")
        .RW(weights, "EnergyWeights; default EnergyWeights().")
        .RW(energy, "EnergyOptions; default EnergyOptions().")
        .RW(touch, "TouchOptions: δ_R of the contact set.")
        .RW(optimizer, "OptimizerOptions per proposal; default tracker_optimizer_defaults().")
        .RW(init, "InitOptions: the automatic initialisation.")
        .RW(proposals, "ProposalMode; default BOTH.")
        .RW(label_preference,
            "λ of Eq. (2): the label proposal wins when E_val(X1) < λ E_val(X0); [0.5, 2], "
            "default 1.003.")
        .RW(object_turns,
            "Try the object turned a quarter turn about each axis after the selection; default "
            "True.")
        .RW(object_turn_margin, "The relative E_val gain a turn needs; [0, 1], default 0.05.")
        .RW(object_turn_min_difference,
            "A turn is tried only when the exchanged edges differ by this share; [0, 1], 0.2.")
        .RW(two_threads, "Run the two proposals on two threads; default True.")
        .RW(lost_confidence, "Confidence below which a frame is poorly explained; [0, 1], 0.35.")
        .RW(lost_frames, "Poorly explained frames before tracking is lost; 1 to 1000, 5.")
        .RW(recheck_every,
            "Every this many tracked frames, switch to a frame-alone hand candidate elsewhere "
            "that outscores the followed hand; frames, 0 (off, default) to 1000.")
        .RW(recheck_margin, "The score points the other candidate must win by; 0 to 10, 1.")
        .RW(part_classifier, "FOREST (default: the shipped forests) or NONE.")
        .RW(forest, "ForestClassifierOptions (the forests are for the hand of hand_side).")
        .RW(object,
            "ObjectShapeSpec of the object create() fits; shape NONE (default): hand alone.")
        .RW(estimate_hand_scale, "Estimate the hand's size from the data; default False.")
        .RW(hand_scale_step, "The most a frame moves the estimate, relative; (0, 0.2], 0.05.")
        .RW(hand_scale_min_confidence, "Least confidence of a measured frame; [0, 1], 0.5.")
        .def_static("paper", &T::paper,
                    "The paper's method as written where the defaults depart from it: E_a of "
                    "Eq. 5 as written, w_s = 3e-7, no E_d or E_f, gradient descent, no quarter "
                    "turns.")
        .def_static("for_sequence", &T::forSequence, py::arg("info"),
                    "The defaults for a recorded sequence (SequenceInfo): its camera, hand side "
                    "and scale, its object, and the object's colour range when given; "
                    "estimate_hand_scale when sequence.yaml gives no hand.scale.")
        .def(
            "validate", [](const T& t) { check(t.validate()); },
            "Raises InvalidArgumentError naming the first bad option "
            "('tracker.label_preference = 0: must be in [0.5, 2]').");
    c.def_readwrite(
        "working_width", &T::working_width,
        "The widest image the input stage works on, px: a wider frame is reduced first by the "
        "smallest whole factor that brings it to this width or less (640×480 → 320×240); "
        "results stay in the full camera's mm. 0 works at the full resolution. 0 or [64, "
        "8192], default 320.");
    c.def_readwrite(
        "full_resolution_init", &T::full_resolution_init,
        "When frames are reduced, the frame an initialisation starts from also goes through the "
        "input stage at the full resolution, and the initialisation reads that; default True.");
    addCopy(c);
  }
}

#undef RW

}  // namespace hotrack_py
