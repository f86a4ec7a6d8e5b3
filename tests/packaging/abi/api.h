// The ABI checker's own test (tests/packaging/CMakeLists.txt, packaging/abi_checker): a
// one-struct library built three times, as the release, as a changed library under the same
// SONAME, and as the changed library with a bumped SONAME.
#pragma once

struct __attribute__((visibility("default"))) Options {
  int frames = 1;
#ifdef ABI_CHANGED
  double scale = 1.0;  // a new field: the struct grows, which breaks every caller's layout
#endif
};

__attribute__((visibility("default"))) int countFrames(const Options& options);
#ifdef ABI_GREW
__attribute__((visibility("default"))) int countFramesTwice(const Options& options);  // new
#endif
