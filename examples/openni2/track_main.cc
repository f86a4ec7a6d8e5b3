// track_openni2 — tracks the hand and the object live from an OpenNI2 camera, or from a .oni
// recording, and shows the tracking overlay in a window (when there is a display) or writes it
// as PNG pictures (--out DIR).
//
//   track_openni2 [SOURCE] [--out DIR] [--display auto|on|off] [--frames N] [--every N]
//                 [--object box:40x60x90 --hsv-low H,S,V --hsv-high H,S,V] [--half] ...
//
// SOURCE is "any" (default: the first device), a device URI, or a .oni file. The window shows
// the colour image and the colourised depth with the tracked skeleton and object; q or Esc
// quits, as does Ctrl-C. The flow is the `hotrack track` command's, over a live FrameSource.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include <hotrack/hand_model.h>
#include <hotrack/object_model.h>
#include <hotrack/tracker.h>
#include <hotrack/tracking_overlay.h>

#include "openni2_source.h"
#include "source_flags.h"

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

int fail(const hotrack::Status& status) {
  std::fprintf(stderr, "track_openni2: %s\n", status.toString().c_str());
  return 1;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "track_openni2: %s\n", message.c_str());
  return 1;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Track a hand and an object live from an OpenNI2 camera or from a .oni file"};
  std::string source = "any", out, display = "auto";
  std::string labels = "forest", forest_dir;
  int frames = 0, every = 1, threads = 2;
  hotrack_openni2::SourceFlags source_flags;
  hotrack_openni2::SceneFlags scene_flags;
  app.add_option("source", source, "\"any\", a device URI, or a .oni recording")
      ->capture_default_str();
  app.add_option("--out", out, "Write the overlay pictures here (DIR/NNNNNN.png)");
  app.add_option("--display", display,
                 "Show the overlay in a window: auto (when DISPLAY is set), on, off")
      ->capture_default_str();
  app.add_option("--frames", frames, "Stop after N frames; 0: at the end, q, Esc or Ctrl-C")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  app.add_option("--every", every, "Write the overlay of every N-th frame to --out")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--threads", threads, "1 or 2 (the tracker's two proposals in parallel)")
      ->capture_default_str()
      ->check(CLI::Range(1, 2));
  app.add_option("--labels", labels,
                 "Part labels for E_s: forest (the shipped forests, default) or none")
      ->capture_default_str();
  app.add_option("--forest", forest_dir, "Forest directory; default: the shipped forests");
  source_flags.add(app);
  scene_flags.add(app);
  CLI11_PARSE(app, argc, argv);

  const char* display_env = std::getenv("DISPLAY");
  const bool have_display = display_env != nullptr && display_env[0] != '\0';
  if (display != "auto" && display != "on" && display != "off")
    return fail("--display " + display + ": must be auto, on or off");
  if (display == "on" && !have_display)
    return fail("--display on: DISPLAY is not set (no X display); use --out DIR instead");
  const bool show = display == "on" || (display == "auto" && have_display);

  auto opened = source_flags.open(source);
  if (!opened) return fail(opened.status());
  hotrack_openni2::OpenNi2Source& src = **opened;
  std::printf("track_openni2: %s\n", src.description().c_str());

  // The tracker's options are those of a recorded sequence with this camera and scene.
  auto described = scene_flags.describe(src);
  if (!described) return fail(described.status());
  const hotrack::SequenceInfo& info = *described;
  if (info.has_hsv && !src.hasColor())
    return fail("--hsv-low/--hsv-high need colour, and this source gives none");
  hotrack::TrackerOptions tracker_options = hotrack::TrackerOptions::forSequence(info);
  tracker_options.two_threads = threads == 2;
  if (labels == "forest") {
    tracker_options.part_classifier = hotrack::PartClassifierChoice::kForest;
    tracker_options.forest.model_dir = forest_dir;
  } else if (labels == "none") {
    tracker_options.part_classifier = hotrack::PartClassifierChoice::kNone;
  } else {
    return fail("--labels " + labels + ": must be forest or none");
  }
  auto tracker = hotrack::Tracker::create(tracker_options);
  if (!tracker) {
    return fail(tracker.status().toString() +
                (labels == "forest" ? " (--forest DIR, or --labels none to track without part "
                                      "labels)"
                                    : ""));
  }
  if (info.object.shape != hotrack::ObjectShape::kNone) {
    auto model = hotrack::ObjectModel::fromShape(info.object);
    if (!model) return fail(model.status().withContext("--object"));
    (*tracker)->setObjectModel(*model);
  }
  if (!out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) return fail("cannot create " + out + ": " + ec.message());
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  hotrack::TrackingOverlayOptions overlay_options;
  overlay_options.scale = info.camera.width < 480 ? 2 : 1;
  const hotrack::HandModel& hand_model = (*tracker)->handModel();
  hotrack::HandKinematics kinematics;
  hotrack::RgbdFrame frame;
  hotrack::TrackResult result;
  std::map<std::string, int> counts;
  std::vector<double> ms;
  int errors = 0;
  hotrack::Status status, read_error;
  cv::Mat colour, depth, both;
  for (std::int64_t i = 0; !g_stop && (frames == 0 || i < frames); ++i) {
    status = src.next(&frame);
    if (status.code() == hotrack::StatusCode::kEndOfStream) break;
    if (!status.ok()) {
      read_error = status;
      break;
    }
    status = (*tracker)->track(frame.view(), &result);
    if (!status.ok()) {  // bad input: the tracker stays usable, the next frame may be fine
      ++errors;
      std::fprintf(stderr, "track_openni2: frame %lld: %s\n", (long long)frame.index,
                   status.toString().c_str());
      continue;
    }
    const char* name = hotrack::trackStatusName(result.status);
    ++counts[name];
    ms.push_back(result.ms.total);
    const bool tracked = result.status != hotrack::TrackStatus::kNoHand;
    if (i % 30 == 0) {
      std::printf("frame %lld: %s, confidence %.2f, %.1f ms\n", (long long)frame.index, name,
                  result.confidence, result.ms.total);
    }

    const bool write = !out.empty() && i % every == 0;
    if (!show && !write) continue;
    hotrack::TrackingOverlayInput in;
    if (tracked) {
      in.hand_keypoints = result.keypoints;
      if (hand_model.evaluate(result.hand, &kinematics, false).ok()) {
        in.hand_gaussians.assign(kinematics.gaussians.begin(), kinematics.gaussians.end());
        for (int g = 0; g < hotrack::kHandNumGaussians; ++g)
          in.hand_gaussian_parts.push_back(hand_model.gaussian(g).part);
      }
      if (result.has_object) {
        in.object_shape = info.object;
        in.cam_from_object = result.object;
      }
    }
    char text[160];
    std::snprintf(text, sizeof text, "frame %lld  %s  conf %.2f  %.1f ms", (long long)frame.index,
                  name, result.confidence, result.ms.total);
    in.text = text;
    status = hotrack::drawTrackingOverlay(frame.view(), info.camera, in, overlay_options, &colour,
                                          &depth);
    if (!status.ok()) return fail(status.withContext("overlay"));
    cv::hconcat(colour, depth, both);
    if (write) {
      char file[32];
      std::snprintf(file, sizeof file, "/%06lld.png", (long long)frame.index);
      if (!cv::imwrite(out + file, both)) return fail("cannot write " + out + file);
    }
    if (show) {
      cv::imshow("track_openni2", both);
      const int key = cv::waitKey(1);
      if (key == 'q' || key == 27) break;
    }
  }
  const hotrack_openni2::OpenNi2Stats stats = src.stats();
  std::printf("track_openni2: %lld frames, median %.1f ms per frame;", (long long)stats.frames,
              median(ms));
  for (const auto& [name, n] : counts) std::printf(" %s %d", name.c_str(), n);
  std::printf("; %d tracker errors; depth frames dropped for want of colour: %lld\n", errors,
              (long long)stats.depth_dropped);
  if (!read_error.ok()) return fail(read_error);
  return 0;
}
