// hotrack_py_bench_cpp — the C++ side of python/bench_overhead.py: times Tracker::track() on
// a sequence's frames (preloaded into memory) exactly as the Python side does, so that the two
// loops differ only in the call.
//
//   hotrack_py_bench_cpp SEQUENCE_DIR [--frames N] [--repeat R] [--threads 1|2] [--empty N]
//
// Prints one line per call, "frame wall_ms inner_ms status": wall_ms is the wall time of the
// track() call measured around it, inner_ms the tracker's own TrackResult::ms.total. With
// --empty N it then tracks N all-zero depth frames of the camera's size (no hand: the cheapest
// call) and prints them as "empty wall_ms inner_ms status". Options: forSequence(info) with
// two_threads and forest.threads from --threads (default 2), the object fitted as `hotrack track`
// fits it.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <hotrack/hotrack.h>

namespace {

int fail(const hotrack::Status& s) {
  std::fprintf(stderr, "hotrack_py_bench_cpp: %s\n", s.toString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: hotrack_py_bench_cpp SEQUENCE_DIR [--frames N] [--repeat R] "
                 "[--threads 1|2] [--empty N]\n");
    return 2;
  }
  const std::string dir = argv[1];
  int frames = 0, repeat = 1, threads = 2, empty = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const int value = std::atoi(argv[i + 1]);
    if (flag == "--frames") frames = value;
    else if (flag == "--repeat") repeat = value;
    else if (flag == "--threads") threads = value;
    else if (flag == "--empty") empty = value;
    else {
      std::fprintf(stderr, "hotrack_py_bench_cpp: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  auto source = hotrack::ImageSequenceSource::open(dir);
  if (!source) return fail(source.status());
  const hotrack::SequenceInfo info = (*source)->info();
  std::vector<hotrack::RgbdFrame> loaded;
  const std::int64_t n = frames > 0 ? std::min<std::int64_t>(frames, (*source)->frameCount())
                                    : (*source)->frameCount();
  loaded.resize(std::size_t(n));
  for (std::int64_t i = 0; i < n; ++i) {
    hotrack::Status s = (*source)->read(i, &loaded[std::size_t(i)]);
    if (!s.ok()) return fail(s);
  }
  hotrack::TrackerOptions options = hotrack::TrackerOptions::forSequence(info);
  options.two_threads = threads == 2;
  options.forest.threads = threads;
  auto tracker = hotrack::Tracker::create(options);
  if (!tracker) return fail(tracker.status());
  if (info.object.shape != hotrack::ObjectShape::kNone) {
    auto object = hotrack::ObjectModel::fromShape(info.object);
    if (!object) return fail(object.status());
    (*tracker)->setObjectModel(*object);
  }
  hotrack::TrackResult result;
  using Clock = std::chrono::steady_clock;
  for (int r = 0; r < repeat; ++r) {
    (*tracker)->reset();
    for (std::int64_t i = 0; i < n; ++i) {
      const hotrack::RgbdFrameView view = loaded[std::size_t(i)].view();
      const auto t0 = Clock::now();
      const hotrack::Status s = (*tracker)->track(view, &result);
      const auto t1 = Clock::now();
      if (!s.ok()) return fail(s);
      std::printf("%lld %.6f %.6f %s\n", static_cast<long long>(i),
                  std::chrono::duration<double, std::milli>(t1 - t0).count(), result.ms.total,
                  hotrack::trackStatusName(result.status));
    }
  }
  if (empty > 0) {
    hotrack::RgbdFrame zero;
    zero.resize(info.camera.width, info.camera.height, true);
    std::memset(zero.depthData(), 0, std::size_t(zero.width()) * zero.height() * 2);
    std::memset(zero.colorData(), 0, std::size_t(zero.width()) * zero.height() * 3);
    for (int i = 0; i < empty; ++i) {
      const auto t0 = Clock::now();
      const hotrack::Status s = (*tracker)->track(zero.view(), &result);
      const auto t1 = Clock::now();
      if (!s.ok()) return fail(s);
      std::printf("empty %.6f %.6f %s\n",
                  std::chrono::duration<double, std::milli>(t1 - t0).count(), result.ms.total,
                  hotrack::trackStatusName(result.status));
    }
  }
  return 0;
}
