# libFuzzer targets for the readers of outside data (tests/fuzz, tests/forest/fuzz; the commands
# are in docs/building.md, "Fuzz targets"). Clang only: configure with
#   -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DHOTRACK_FUZZ=ON
# Off by default; with it off this file only declares the option and the function.
option(HOTRACK_FUZZ "Build the libFuzzer targets of the readers of outside data (clang only)" OFF)
# On when the whole library is compiled with -fsanitize=fuzzer-no-link (scripts/check.sh does,
# with ASan and UBSan on everything): then the fuzz targets do not compile the product sources
# a second time.
option(HOTRACK_FUZZ_INSTRUMENTED_LIBRARY
       "The library is compiled with -fsanitize=fuzzer-no-link: fuzz targets reuse its objects" OFF)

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
  if(NOT HOTRACK_HAVE_LIBFUZZER)
    message(WARNING "HOTRACK_FUZZ: ${CMAKE_CXX_COMPILER_ID} cannot build -fsanitize=fuzzer "
                    "(use clang++ with libFuzzer); no fuzz target is built")
  endif()
endif()

# hotrack_add_fuzzer(<target> SOURCES <files>... TEST <ctest name> CORPUS <dir> RUNS <n>
#                    [MAX_LEN <bytes>] [ARGS <libFuzzer flags>...] [LABELS <labels>...])
# A libFuzzer executable in <build>/tests/, built with ASan and UBSan (every UB report fatal).
# SOURCES: the fuzz target and the product sources it checks, compiled into the target itself so
# that they carry the fuzzer's coverage instrumentation (and the sanitizers); everything else
# comes from hotrack_internal, whose copies of those objects the linker then leaves out.
# The ctest entry <TEST> is a short seeded run (-seed=1 -runs=<RUNS>) over the committed seed
# corpus CORPUS, labelled "fuzz" (and LABELS); the inputs it finds go to a scratch directory in
# the build tree (<target>_corpus), never to the sources. Does nothing unless HOTRACK_FUZZ is on
# and libFuzzer links.
function(hotrack_add_fuzzer target)
  if(NOT HOTRACK_FUZZ OR NOT HOTRACK_HAVE_LIBFUZZER)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TEST;CORPUS;RUNS;MAX_LEN" "SOURCES;ARGS;LABELS" ${ARGN})
  if(HOTRACK_FUZZ_INSTRUMENTED_LIBRARY)
    # The library's own objects carry the coverage already: compile only the target's files.
    list(FILTER ARG_SOURCES EXCLUDE REGEX "^${PROJECT_SOURCE_DIR}/src/")
  endif()
  add_executable(${target} ${ARG_SOURCES})
  target_compile_options(${target} PRIVATE
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE hotrack_internal hotrack_warnings)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  set(_scratch ${CMAKE_CURRENT_BINARY_DIR}/${target}_corpus)
  file(MAKE_DIRECTORY ${_scratch})
  set(_max_len "")
  if(ARG_MAX_LEN)
    set(_max_len -max_len=${ARG_MAX_LEN})
  endif()
  add_test(NAME ${ARG_TEST}
           COMMAND ${target} -seed=1 -runs=${ARG_RUNS} ${_max_len} ${ARG_ARGS} ${_scratch}
                   ${ARG_CORPUS})
  set(_labels fuzz ${ARG_LABELS})
  set_tests_properties(${ARG_TEST} PROPERTIES LABELS "${_labels}")
endfunction()
