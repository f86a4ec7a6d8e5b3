hotrack_add_module_tests(forest LINK hotrack_fixtures)

# The forest file loader's fuzz target (fuzz/forest_loader_fuzz.cc), for clang's libFuzzer:
# configure with -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON. The loader's sources are
# compiled into the target itself, so that they carry the fuzzer's coverage instrumentation
# (and ASan/UBSan); the rest comes from hotrack_internal, whose copies of those two objects the
# linker then leaves out.
option(HOTRACK_FUZZ "Build the forest file loader's libFuzzer target (clang only)" OFF)
if(HOTRACK_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]] HOTRACK_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(HOTRACK_HAVE_LIBFUZZER)
    add_executable(forest_loader_fuzz fuzz/forest_loader_fuzz.cc
                   ${PROJECT_SOURCE_DIR}/src/forest/forest_io.cc
                   ${PROJECT_SOURCE_DIR}/src/forest/forest.cc)
    target_compile_options(forest_loader_fuzz PRIVATE
      -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(forest_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(forest_loader_fuzz PRIVATE hotrack_internal hotrack_warnings)
    set_target_properties(forest_loader_fuzz PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    # A short seeded run in the suite; new inputs go to the build tree, never to the sources.
    set(_fuzz_scratch ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
    file(MAKE_DIRECTORY ${_fuzz_scratch})
    add_test(NAME forest/loader_fuzz_smoke
             COMMAND forest_loader_fuzz -seed=1 -runs=50000 -max_len=4096 ${_fuzz_scratch}
                     ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
    set_tests_properties(forest/loader_fuzz_smoke PROPERTIES LABELS "forest;fuzz")
  else()
    message(WARNING "HOTRACK_FUZZ: ${CMAKE_CXX_COMPILER_ID} cannot build -fsanitize=fuzzer "
                    "(use clang++ with libFuzzer); forest_loader_fuzz is not built")
  endif()
endif()
