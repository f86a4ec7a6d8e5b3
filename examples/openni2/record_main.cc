// openni2_record — writes what an OpenNI2 device sees, or a .oni recording, in the hotrack
// sequence format (docs/sequence-format.md), so that it can be tracked, evaluated or annotated
// later with `hotrack track`, `hotrack eval`, or any FrameSource user.
//
//   openni2_record SOURCE OUT_DIR [--frames N] [--half] [--hand right] [--object box:40x60x90]
//                  [--hsv-low H,S,V --hsv-high H,S,V] ...
//
// SOURCE is "any" (the first device), a device URI, or a .oni file. A live device records until
// --frames frames or Ctrl-C; a recording until its end. sequence.yaml gets the camera's
// intrinsics, frame rate and depth scale from the source, and the hand, object and colour range
// from the flags (docs/openni2.md).
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include <hotrack/frame.h>
#include <hotrack/sequence.h>
#include <hotrack/status.h>

#include "openni2_source.h"
#include "source_flags.h"

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

int fail(const hotrack::Status& status) {
  std::fprintf(stderr, "openni2_record: %s\n", status.toString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Write an OpenNI2 device or .oni recording in the hotrack sequence format"};
  std::string source, out;
  int frames = 0;
  bool quiet = false;
  hotrack_openni2::SourceFlags source_flags;
  hotrack_openni2::SceneFlags scene_flags;
  app.add_option("source", source, "\"any\", a device URI, or a .oni recording")->required();
  app.add_option("out_dir", out, "The sequence directory to write")->required();
  app.add_option("--frames", frames,
                 "Stop after N frames; 0: at the end of a recording, or at Ctrl-C for a device")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  app.add_flag("--quiet", quiet, "No progress lines");
  source_flags.add(app);
  scene_flags.add(app);
  CLI11_PARSE(app, argc, argv);

  auto opened = source_flags.open(source);
  if (!opened) return fail(opened.status());
  hotrack_openni2::OpenNi2Source& src = **opened;
  std::printf("openni2_record: %s\n", src.description().c_str());

  auto described = scene_flags.describe(src);
  if (!described) return fail(described.status());
  const hotrack::SequenceInfo& info = *described;
  auto writer = hotrack::SequenceWriter::create(out, info);
  if (!writer) return fail(writer.status());

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  hotrack::RgbdFrame frame;
  hotrack::Status status, read_error;
  while (!g_stop && (frames == 0 || (*writer)->framesWritten() < frames)) {
    status = src.next(&frame);
    if (status.code() == hotrack::StatusCode::kEndOfStream) break;
    if (!status.ok()) {
      read_error = status;  // keep what was written: finish the sequence, then report
      break;
    }
    status = (*writer)->write(frame.view());
    if (!status.ok()) return fail(status);
    const std::int64_t n = (*writer)->framesWritten();
    if (!quiet && n % 30 == 0) std::fprintf(stderr, "openni2_record: %lld frames\n", (long long)n);
  }
  status = (*writer)->finish();
  if (!status.ok()) return fail(status);
  const hotrack_openni2::OpenNi2Stats stats = src.stats();
  std::printf("openni2_record: wrote %lld frames to %s (depth frames read %lld, dropped %lld "
              "without a colour frame within %g ms; colour frames passed over %lld; largest "
              "depth-colour skew %.1f ms)\n",
              (long long)(*writer)->framesWritten(), out.c_str(), (long long)stats.depth_read,
              (long long)stats.depth_dropped, source_flags.max_skew_ms, (long long)stats.color_dropped,
              stats.max_skew_ms);
  if (!read_error.ok()) return fail(read_error);
  return 0;
}
