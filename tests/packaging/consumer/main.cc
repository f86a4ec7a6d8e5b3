// A user's program: includes the umbrella header, calls the library, checks the answers.
#include <cstdio>
#include <string>

#include <hotrack/hotrack.h>

int main() {
  const std::string version = hotrack::versionString();
  std::printf("hotrack %s (headers %s)\n", version.c_str(), HOTRACK_VERSION_STRING);
  if (version != HOTRACK_VERSION_STRING) return 1;

  hotrack::CameraIntrinsics camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = camera.fy = 230;
  camera.cx = 160;
  camera.cy = 120;
  if (!camera.validate().ok()) return 2;
  const Eigen::Vector2d px = camera.project(camera.backProject(10, 20, 500));
  if ((px - Eigen::Vector2d(10, 20)).norm() > 1e-9) return 3;

  // An error value crosses the library boundary intact.
  auto info = hotrack::readSequenceInfo("/nonexistent-sequence");
  if (info.ok() || info.status().message().find("nonexistent-sequence") == std::string::npos)
    return 4;
  std::printf("error values work: %s\n", info.status().toString().c_str());
  return 0;
}
