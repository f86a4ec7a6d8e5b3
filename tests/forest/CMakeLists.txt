hotrack_add_module_tests(forest LINK hotrack_fixtures)

# The forest file loader's fuzz target (fuzz/forest_loader_fuzz.cc), for clang's libFuzzer:
# configure with -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON (cmake/HotrackFuzz.cmake). The
# loader's sources are compiled into the target itself, so that they carry the fuzzer's
# coverage instrumentation (and ASan/UBSan).
hotrack_add_fuzzer(forest_loader_fuzz
  SOURCES fuzz/forest_loader_fuzz.cc ${PROJECT_SOURCE_DIR}/src/forest/forest_io.cc
          ${PROJECT_SOURCE_DIR}/src/forest/forest.cc
  TEST forest/loader_fuzz_smoke
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
  RUNS 50000 MAX_LEN 4096
  LABELS forest)
