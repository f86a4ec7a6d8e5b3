// `hotrack info <sequence>`: describes a sequence after reading every frame and the ground
// truth through the library, so a zero exit means the whole sequence is readable.
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "hotrack/hotrack.h"

namespace hotrack_cli {

namespace {

struct InfoOptions {
  std::string sequence;
};

int fail(const hotrack::Status& status) {
  std::cerr << "hotrack info: " << status.toString() << "\n";
  return 1;
}

int runInfo(const InfoOptions& options) {
  auto opened = hotrack::ImageSequenceSource::open(options.sequence);
  if (!opened) return fail(opened.status());
  hotrack::ImageSequenceSource& source = **opened;
  const hotrack::SequenceInfo& info = source.info();

  // Read everything first: any error makes the command fail before printing a summary.
  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  std::int64_t valid_pixels = 0, total_pixels = 0;
  double min_mm = std::numeric_limits<double>::infinity(), max_mm = 0;
  for (std::int64_t i = 0;; ++i) {
    hotrack::Status status = source.next(&frame);
    if (status.code() == hotrack::StatusCode::kEndOfStream) break;
    if (!status.ok()) return fail(status);
    if (source.hasLabels()) {
      status = source.readLabels(i, &labels);
      if (!status.ok()) return fail(status);
    }
    const hotrack::RgbdFrameView view = frame.view();
    for (int y = 0; y < view.depth.height; ++y) {
      for (int x = 0; x < view.depth.width; ++x) {
        const double mm = view.depthMm(x, y);
        ++total_pixels;
        if (mm <= 0) continue;
        ++valid_pixels;
        min_mm = std::min(min_mm, mm);
        max_mm = std::max(max_mm, mm);
      }
    }
  }
  std::size_t groundtruth_rows = 0;
  if (source.hasGroundTruth()) {
    auto table = source.readGroundTruth();
    if (!table) return fail(table.status());
    groundtruth_rows = table->rows.size();
  }

  const hotrack::CameraIntrinsics& c = info.camera;
  std::printf("sequence     %s\n", options.sequence.c_str());
  std::printf("frames       %d at %.3g fps\n", info.frames, info.fps);
  std::printf("image        %dx%d, depth scale %.4g mm/unit\n", c.width, c.height,
              info.depth_scale_mm);
  std::printf("intrinsics   fx %.3f  fy %.3f  cx %.3f  cy %.3f\n", c.fx, c.fy, c.cx, c.cy);
  std::printf("hand         %s, scale %.3g\n", hotrack::handSideName(info.hand_side),
              info.hand_scale);
  if (info.object.shape == hotrack::ObjectShape::kNone) {
    std::printf("object       none\n");
  } else {
    std::printf("object       %s, size_mm", hotrack::objectShapeName(info.object.shape));
    for (int i = 0; i < info.object.sizeCount(); ++i) std::printf(" %.4g", info.object.size_mm[i]);
    std::printf("\n");
  }
  if (info.has_hsv)
    std::printf("object hsv   [%d %d %d] .. [%d %d %d]\n", info.hsv_low[0], info.hsv_low[1],
                info.hsv_low[2], info.hsv_high[0], info.hsv_high[1], info.hsv_high[2]);
  std::printf("color        %s\n", source.hasColor() ? "yes" : "no");
  std::printf("labels       %s\n", source.hasLabels() ? "yes" : "no");
  if (source.hasGroundTruth()) {
    std::printf("groundtruth  yes, %zu rows\n", groundtruth_rows);
  } else {
    std::printf("groundtruth  no\n");
  }
  if (valid_pixels > 0) {
    std::printf("depth        %.1f %% valid pixels, %.0f to %.0f mm\n",
                100.0 * double(valid_pixels) / double(total_pixels), min_mm, max_mm);
  } else {
    std::printf("depth        no valid pixels\n");
  }
  return 0;
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand(
      "info", "Read a whole sequence through the library and describe it; non-zero exit if any "
              "part of it is malformed");
  sub->add_option("sequence", options->sequence, "Sequence directory")->required();
  return [options] { return runInfo(*options); };
}

}  // namespace hotrack_cli
