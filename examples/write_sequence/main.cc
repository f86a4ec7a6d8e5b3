// write_sequence — writes a small synthetic sequence in the hotrack format through the public
// SequenceWriter, then reads it back through ImageSequenceSource and prints what it read.
//
// The scene: a wall 800 mm away and a blue ball (the "object", diameter 80 mm) moving along a
// circle in front of it. Ground truth: the ball's centre as corner c0 (a sphere's only point).
//
//   write_sequence OUT_DIR [FRAMES]
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <hotrack/hotrack.h>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWallMm = 800.0;
constexpr double kBallRadiusMm = 40.0;

hotrack::SequenceInfo makeInfo() {
  hotrack::SequenceInfo info;
  info.fps = 30.0;
  info.depth_scale_mm = 1.0;
  info.camera.width = 320;
  info.camera.height = 240;
  info.camera.fx = 224.502;
  info.camera.fy = 230.494;
  info.camera.cx = 160.0;
  info.camera.cy = 120.0;
  info.hand_side = hotrack::HandSide::kRight;
  info.object.shape = hotrack::ObjectShape::kSphere;
  info.object.size_mm = Eigen::Vector3d(2 * kBallRadiusMm, 0, 0);
  info.has_hsv = true;
  info.hsv_low = {100, 120, 60};
  info.hsv_high = {130, 255, 255};
  return info;
}

// Ray-casts the wall and the ball for every pixel.
void renderFrame(const hotrack::CameraIntrinsics& camera, const Eigen::Vector3d& ball,
                 hotrack::RgbdFrame* frame, std::vector<std::uint8_t>* labels) {
  frame->resize(camera.width, camera.height, /*with_color=*/true);
  labels->assign(std::size_t(camera.width) * camera.height, 0);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = camera.backProject(u, v, 1.0);  // z = 1
      double z = kWallMm;
      bool on_ball = false;
      // Ray p = s·ray meets the sphere |p − ball| = r where a s² − 2 b s + c = 0.
      const double a = ray.squaredNorm(), b = ray.dot(ball);
      const double c = ball.squaredNorm() - kBallRadiusMm * kBallRadiusMm;
      const double disc = b * b - a * c;
      if (disc >= 0) {
        const double s = (b - std::sqrt(disc)) / a;
        if (s > 0 && s < z) {
          z = s;
          on_ball = true;
        }
      }
      const std::size_t i = std::size_t(v) * camera.width + u;
      frame->depthData()[i] = static_cast<std::uint16_t>(std::lround(z));
      std::uint8_t* bgr = frame->colorData() + 3 * i;
      if (on_ball) {
        bgr[0] = 200, bgr[1] = 60, bgr[2] = 30;  // blue in BGR: H ≈ 115 in OpenCV HSV
        (*labels)[i] = static_cast<std::uint8_t>(hotrack::PartLabel::kObject);
      } else {
        bgr[0] = bgr[1] = bgr[2] = 150;
      }
    }
  }
}

int check(const hotrack::Status& status) {
  if (status.ok()) return 0;
  std::fprintf(stderr, "write_sequence: %s\n", status.toString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes a small synthetic sequence in the hotrack format (a blue ball circling in "
               "front of a wall, 320x240, 30 fps) and reads it back through the library."};
  std::string dir;
  int frames = 30;
  app.add_option("OUT_DIR", dir, "The sequence directory to write (created if missing)")
      ->required();
  app.add_option("FRAMES", frames, "Frames to write; 1 to 100000, default 30")
      ->check(CLI::Range(1, 100000));
  CLI11_PARSE(app, argc, argv);

  const hotrack::SequenceInfo info = makeInfo();
  auto writer = hotrack::SequenceWriter::create(dir, info);
  if (!writer) return check(writer.status());
  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  hotrack::PointTable truth;
  for (int i = 0; i < frames; ++i) {
    const double phase = 2 * kPi * i / frames;
    const Eigen::Vector3d ball(80 * std::cos(phase), 50 * std::sin(phase), 550);
    renderFrame(info.camera, ball, &frame, &labels);
    frame.index = i;
    if (check((*writer)->write(frame.view(), labels.data()))) return 1;
    hotrack::AnnotatedPoints row;
    row.frame = i;
    row.corners[0] = ball;
    truth.rows.push_back(row);
  }
  (*writer)->setGroundTruth(truth);
  if (check((*writer)->finish())) return 1;
  std::printf("wrote %d frames to %s\n", frames, dir.c_str());

  // Read it back through the library, as the tracker will.
  auto source = hotrack::ImageSequenceSource::open(dir);
  if (!source) return check(source.status());
  auto table = (*source)->readGroundTruth();
  if (!table) return check(table.status());
  double largest_error = 0;
  for (std::int64_t i = 0;; ++i) {
    hotrack::Status status = (*source)->next(&frame);
    if (status.code() == hotrack::StatusCode::kEndOfStream) break;
    if (check(status)) return 1;
    // The ray through the ball's centre meets its surface at centre · (1 − r/|centre|); its depth
    // is that point's z. The pixel's own ray is up to half a pixel off, and depth is whole mm.
    const Eigen::Vector3d ball = *table->find(i)->corners[0];
    const Eigen::Vector2d px = info.camera.project(ball);
    const double depth = frame.view().depthMm(int(std::lround(px.x())), int(std::lround(px.y())));
    const double expected = ball.z() * (1.0 - kBallRadiusMm / ball.norm());
    largest_error = std::max(largest_error, std::abs(depth - expected));
  }
  std::printf("read %lld frames of %dx%d back; ball surface depth agrees with the ground truth "
              "to %.2f mm\n",
              static_cast<long long>((*source)->frameCount()), info.camera.width,
              info.camera.height, largest_error);
  return largest_error <= 1.0 ? 0 : 1;
}
