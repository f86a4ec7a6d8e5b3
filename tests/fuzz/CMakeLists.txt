# libFuzzer targets for every reader of outside data, and for track() on arbitrary frames and
# poses (cmake/HotrackFuzz.cmake: clang with -DHOTRACK_FUZZ=ON; commands in docs/building.md,
# "Fuzz targets"). Each is built with ASan and UBSan; the product sources it checks are compiled
# into it for coverage instrumentation, the rest comes from hotrack_internal. Each has a seed
# corpus in corpus/<name> and a short seeded ctest run, fuzz/<name>, labelled "fuzz" (its -runs
# chosen to take well under 20 s on one core; -timeout makes an input that hangs, as OpenCV's
# YAML parser did on crash-yaml-parser-hang-*, fail the run at once).
#
#   sequence_info_fuzz  sequence.yaml: readSequenceInfo
#   groundtruth_fuzz    groundtruth.csv: readPointTable
#   frame_png_fuzz      depth, colour and label PNGs: ImageSequenceSource's read path and the
#                       PNG header check (-malloc_limit_mb=64: nothing may allocate a claimed size)
#   hand_model_fuzz     hand model files: HandModel::load
#   object_model_fuzz   object model files: parseModelText and ObjectModel::load
#   tracker_fuzz        Tracker::track and setPose on frames and poses made from the bytes
set(_src ${PROJECT_SOURCE_DIR}/src)
set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

hotrack_add_fuzzer(sequence_info_fuzz
  SOURCES sequence_info_fuzz.cc ${_src}/io/sequence_info.cc ${_src}/io/checked_yaml.cc
          ${_src}/io/file_check.cc
  TEST fuzz/sequence_info CORPUS ${_corpus}/sequence_info RUNS 20000 MAX_LEN 4096
  ARGS -timeout=10)

hotrack_add_fuzzer(groundtruth_fuzz
  SOURCES groundtruth_fuzz.cc ${_src}/io/groundtruth.cc ${_src}/io/csv.cc ${_src}/io/file_check.cc
  TEST fuzz/groundtruth CORPUS ${_corpus}/groundtruth RUNS 20000 MAX_LEN 4096
  ARGS -timeout=10)

hotrack_add_fuzzer(frame_png_fuzz
  SOURCES frame_png_fuzz.cc ${_src}/io/image_sequence_source.cc ${_src}/io/png_header.cc
          ${_src}/io/file_check.cc
  TEST fuzz/frame_png CORPUS ${_corpus}/frame_png RUNS 10000 MAX_LEN 4096
  ARGS -malloc_limit_mb=64 -timeout=10)

hotrack_add_fuzzer(hand_model_fuzz
  SOURCES hand_model_fuzz.cc ${_src}/model/hand_model_io.cc ${_src}/model/hand_model.cc
          ${_src}/io/checked_yaml.cc ${_src}/io/file_check.cc
  TEST fuzz/hand_model CORPUS ${_corpus}/hand_model RUNS 5000 MAX_LEN 16384
  ARGS -timeout=10)

hotrack_add_fuzzer(object_model_fuzz
  SOURCES object_model_fuzz.cc ${_src}/model/object_model_io.cc ${_src}/model/object_model.cc
          ${_src}/io/checked_yaml.cc ${_src}/io/file_check.cc
  TEST fuzz/object_model CORPUS ${_corpus}/object_model RUNS 20000 MAX_LEN 8192
  ARGS -timeout=10)

# The input stage's code (frame validation, segmentation, mixtures, the tracker) instrumented;
# the energies and the optimiser come uninstrumented from hotrack_internal.
file(GLOB _tracker_sources CONFIGURE_DEPENDS ${_src}/tracker/*.cc ${_src}/segmentation/*.cc
     ${_src}/gmm/*.cc)
hotrack_add_fuzzer(tracker_fuzz
  SOURCES tracker_fuzz.cc ${_src}/core/frame.cc ${_tracker_sources}
  TEST fuzz/tracker CORPUS ${_corpus}/tracker RUNS 250 MAX_LEN 4096
  ARGS -timeout=60)
