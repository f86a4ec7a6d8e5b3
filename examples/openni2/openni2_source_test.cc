// Tests of the OpenNI2 frame source: its error paths (no device, a missing file, a file that is
// not a recording, a damaged one), which must end in an error value and never in a crash; a
// live device; and playback of a .oni recording to its end.
//
// No camera is needed. The live device is libDummyDevice, the test driver Debian's libopenni2-0
// installs (URI "Dummy": 320×240 1 mm depth and RGB888 colour at 30 fps, no field of view).
// The recording is made here from it with OpenNI's own Recorder. Its streams report no
// cropping, so the recorder writes none, and OpenNI's file player drops every frame of a stream
// without it (PlayerStream reads the cropping of each frame); the test therefore rewrites two
// property records the player has no use for ("xnSupportedPixelFormats" and
// "xnSupportedMapOutputModes", of every node) in place as "xnCropping" (off) and "xnFOV",
// which a camera's recording carries. The rest of the file — its frames, their 16z-compressed
// depth, the seek tables — is as OpenNI wrote it. Without the Dummy driver these tests skip.
#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenNI.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "openni2_source.h"

namespace {

namespace fs = std::filesystem;
using hotrack::StatusCode;
using hotrack_openni2::OpenNi2Options;
using hotrack_openni2::OpenNi2Source;

constexpr double kDummyHfov = 1.0210176;  // 58.5°, a Kinect's depth field of view
constexpr double kDummyVfov = 0.7958701;  // 45.6°

fs::path g_dir;
// The timestamps (µs) of the Dummy's frames read while its recording was made: the test's own
// view of what the recording holds, independent of the source's code.
std::vector<std::uint64_t> g_depth_stamps, g_color_stamps;
std::string g_recording;        // a patched Dummy recording: plays, with a field of view
std::string g_recording_nofov;  // patched with cropping only: plays, no field of view
std::string g_skip;             // why the Dummy tests skip, when they do

std::vector<char> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

template <typename T>
T load(const std::vector<char>& b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

// A general-property record (type 6) of `size` bytes (the one it replaces), zero padded:
// "NIR\0", type, node id, fields size, payload size, undo position, then the name's length
// (with its NUL), the name, the data's length and the data.
std::vector<char> propertyRecord(std::uint32_t node, std::uint32_t size, const std::string& name,
                                 const std::vector<char>& data) {
  std::vector<char> r(size, 0);
  std::size_t at = 0;
  auto put = [&](const void* p, std::size_t n) {
    std::memcpy(r.data() + at, p, n);
    at += n;
  };
  const std::uint32_t type = 6, payload = 0, name_len = std::uint32_t(name.size() + 1);
  const std::uint32_t data_len = std::uint32_t(data.size());
  const std::uint64_t undo = 0;
  put("NIR\0", 4);
  put(&type, 4);
  put(&node, 4);
  put(&size, 4);
  put(&payload, 4);
  put(&undo, 8);
  put(&name_len, 4);
  put(name.c_str(), name.size() + 1);
  put(&data_len, 4);
  put(data.data(), data.size());
  EXPECT_LE(at, std::size_t(size));
  return r;
}

// Rewrites the records as described at the top; returns how many were rewritten.
int patchRecording(const std::string& path, bool with_fov) {
  std::vector<char> b = readAll(path);
  std::vector<char> cropping(12, 0);  // XnCropping: XnBool enabled = 0, four 16-bit values
  std::vector<char> fov(16);          // XnFieldOfView: two doubles, radians
  std::memcpy(fov.data(), &kDummyHfov, 8);
  std::memcpy(fov.data() + 8, &kDummyVfov, 8);
  int patched = 0;
  std::size_t at = 24;  // after the file header
  while (at + 28 <= b.size() && std::memcmp(b.data() + at, "NIR\0", 4) == 0) {
    const auto type = load<std::uint32_t>(b, at + 4), node = load<std::uint32_t>(b, at + 8);
    const auto size = load<std::uint32_t>(b, at + 12), payload = load<std::uint32_t>(b, at + 16);
    if (type == 6) {
      const auto name_len = load<std::uint32_t>(b, at + 28);
      const std::string name(b.data() + at + 32, name_len ? name_len - 1 : 0);
      std::vector<char> record;
      if (name == "xnSupportedPixelFormats") record = propertyRecord(node, size, "xnCropping", cropping);
      if (name == "xnSupportedMapOutputModes" && with_fov)
        record = propertyRecord(node, size, "xnFOV", fov);
      if (!record.empty()) {
        std::memcpy(b.data() + at, record.data(), record.size());
        ++patched;
      }
    }
    at += std::size_t(size) + payload;
  }
  writeAll(path, b);
  return patched;
}

// Records about `frames` depth frames (and the colour frames in between) from the Dummy device.
std::string recordDummy(const std::string& path, int frames) {
  if (openni::OpenNI::initialize() != openni::STATUS_OK) return "OpenNI does not initialise";
  std::string error;
  {
    openni::Device device;
    if (device.open("Dummy") != openni::STATUS_OK) {
      openni::OpenNI::shutdown();
      return "no Dummy device (libDummyDevice not installed?)";
    }
    openni::VideoStream depth, color;
    openni::Recorder recorder;
    if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
        color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK ||
        recorder.create(path.c_str()) != openni::STATUS_OK ||
        recorder.attach(depth) != openni::STATUS_OK ||
        recorder.attach(color, false) != openni::STATUS_OK || depth.start() != openni::STATUS_OK ||
        color.start() != openni::STATUS_OK || recorder.start() != openni::STATUS_OK) {
      error = std::string("cannot record the Dummy device: ") + openni::OpenNI::getExtendedError();
    }
    openni::VideoStream* streams[2] = {&depth, &color};
    for (int read = 0; error.empty() && read < frames;) {
      int index = 0;
      if (openni::OpenNI::waitForAnyStream(streams, 2, &index, 2000) != openni::STATUS_OK) {
        error = "the Dummy device sends no frames";
        break;
      }
      openni::VideoFrameRef frame;
      if (streams[index]->readFrame(&frame) != openni::STATUS_OK) continue;
      (index == 0 ? g_depth_stamps : g_color_stamps).push_back(frame.getTimestamp());
      if (index == 0) ++read;
    }
    // Streams first, and time for the Dummy threads' last frame: stopping the recorder while
    // frames still arrive can deadlock OpenNI.
    depth.stop();
    color.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    recorder.stop();
    recorder.destroy();
    depth.destroy();
    color.destroy();
    device.close();
  }
  openni::OpenNI::shutdown();
  return error;
}


// Depth frames seen with a colour frame seen within max_skew_ms. The recorder wrote every frame
// the streams sent, and recordDummy may have missed some under load, so the recording holds at
// least these pairs.
std::int64_t pairableDepthFrames(double max_skew_ms) {
  std::int64_t pairable = 0;
  for (std::uint64_t d : g_depth_stamps) {
    for (std::uint64_t c : g_color_stamps) {
      if (std::fabs(double(d) - double(c)) <= max_skew_ms * 1000.0) {
        ++pairable;
        break;
      }
    }
  }
  return pairable;
}

class OpenNi2SourceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_dir = fs::temp_directory_path() / ("hotrack_openni2_test_" + std::to_string(getpid()));
    fs::create_directories(g_dir);
    const std::string raw = (g_dir / "dummy.oni").string();
    g_skip = recordDummy(raw, 20);
    if (!g_skip.empty()) return;
    g_recording = (g_dir / "recording.oni").string();
    g_recording_nofov = (g_dir / "recording_nofov.oni").string();
    fs::copy_file(raw, g_recording);
    fs::copy_file(raw, g_recording_nofov);
    if (patchRecording(g_recording, true) != 4 || patchRecording(g_recording_nofov, false) != 2)
      g_skip = "the Dummy recording does not have the expected property records";
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
  }
  static std::string file(const std::string& name) { return (g_dir / name).string(); }
  static void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
  }
  static OpenNi2Options withSource(const std::string& source) {
    OpenNi2Options o;
    o.source = source;
    return o;
  }
  static hotrack::CameraIntrinsics dummyCamera() {
    hotrack::CameraIntrinsics c;
    c.width = 320;
    c.height = 240;
    c.fx = c.fy = 285;
    c.cx = 159.5;
    c.cy = 119.5;
    return c;
  }
};

TEST_F(OpenNi2SourceTest, OptionsNameTheBadField) {
  OpenNi2Options o;
  o.width = 800;
  o.height = 600;
  auto source = OpenNi2Source::open(o);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(source.status().message().find("320x240 or 640x480"), std::string::npos);
  o = OpenNi2Options();
  o.max_skew_ms = 0;
  EXPECT_NE(OpenNi2Source::open(o).status().message().find("openni2.max_skew_ms"), std::string::npos);
}

TEST_F(OpenNi2SourceTest, AnyWithoutADeviceIsNotFound) {
  ASSERT_EQ(openni::OpenNI::initialize(), openni::STATUS_OK);
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  const int count = devices.getSize();
  openni::OpenNI::shutdown();
  if (count > 0) GTEST_SKIP() << "a camera is connected";
  auto source = OpenNi2Source::open(withSource("any"));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kNotFound);
  EXPECT_NE(source.status().message().find("no OpenNI2 device found"), std::string::npos)
      << source.status().toString();
}

TEST_F(OpenNi2SourceTest, AnUnknownUriIsNotFound) {
  auto source = OpenNi2Source::open(withSource("freenect://7"));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kNotFound);
  EXPECT_NE(source.status().message().find("\"freenect://7\""), std::string::npos);
}

TEST_F(OpenNi2SourceTest, AMissingFileIsNotFound) {
  const std::string path = file("missing.oni");
  auto source = OpenNi2Source::open(withSource(path));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kNotFound);
  EXPECT_NE(source.status().message().find(path + ": no such file"), std::string::npos);
}

TEST_F(OpenNi2SourceTest, ATextFileRenamedOniIsNotARecording) {
  const std::string path = file("notes.oni");
  writeText(path, "this is a text file\n");
  auto source = OpenNi2Source::open(withSource(path));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kParseError);
  EXPECT_NE(source.status().message().find("is not an OpenNI recording: it starts with \"this\""),
            std::string::npos)
      << source.status().toString();
}

TEST_F(OpenNi2SourceTest, AnEmptyFileAndADirectoryAreRefused) {
  const std::string empty = file("empty.oni");
  writeText(empty, "");
  auto source = OpenNi2Source::open(withSource(empty));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kParseError);
  EXPECT_NE(source.status().message().find("it is empty"), std::string::npos);
  const std::string dir = file("folder.oni");
  fs::create_directories(dir);
  source = OpenNi2Source::open(withSource(dir));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kIoError);
}

TEST_F(OpenNi2SourceTest, ADamagedRecordingIsAnErrorNotACrash) {
  // The magic and a header, then noise. Handed to OpenNI, this makes its player throw
  // std::bad_alloc (it sizes a table by the header's node count); it never gets that far.
  std::string bytes("NI10", 4);
  bytes += std::string("\x01\x00\x01\x00\x00\x00\x00\x00", 8);
  for (int i = 0; i < 4000; ++i) bytes.push_back(char(i * 7919 % 251));
  const std::string noise = file("noise.oni");
  writeText(noise, bytes);
  auto source = OpenNi2Source::open(withSource(noise));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kParseError);
  EXPECT_NE(source.status().message().find("damaged ONI header"), std::string::npos)
      << source.status().toString();

  bytes.replace(20, 4, std::string("\x02\x00\x00\x00", 4));  // a sane node count
  writeText(noise, bytes);
  source = OpenNi2Source::open(withSource(noise));
  ASSERT_FALSE(source.ok());
  EXPECT_NE(source.status().message().find("is damaged: no valid record at byte 24"),
            std::string::npos)
      << source.status().toString();

  bytes[4] = 2;  // format version 2.0.1.0
  writeText(noise, bytes);
  EXPECT_NE(OpenNi2Source::open(withSource(noise)).status().message().find("ONI format version 2.0.1.0"),
            std::string::npos);

  const std::string header_only = file("header_only.oni");
  writeText(header_only, bytes.substr(0, 20));
  EXPECT_EQ(OpenNi2Source::open(withSource(header_only)).status().code(), StatusCode::kParseError);

  if (!g_skip.empty()) return;
  // A real recording cut in the middle of a frame.
  std::vector<char> cut = readAll(g_recording);
  cut.resize(cut.size() / 3);
  const std::string truncated = file("truncated.oni");
  writeAll(truncated, cut);
  for (int i = 0; i < 3; ++i) {
    source = OpenNi2Source::open(withSource(truncated));
    ASSERT_FALSE(source.ok());
    EXPECT_EQ(source.status().code(), StatusCode::kParseError);
    EXPECT_NE(source.status().message().find("is truncated"), std::string::npos)
        << source.status().toString();
  }
}

TEST_F(OpenNi2SourceTest, ALiveDeviceGivesSynchronisedFrames) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  // A mode it does not have (the default, 640x480): the message lists those it has.
  OpenNi2Options o = withSource("Dummy");
  auto source = OpenNi2Source::open(o);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(source.status().message().find("its depth modes: 320x240@30 1 mm depth"),
            std::string::npos)
      << source.status().toString();

  // The Dummy device reports no field of view: without intrinsics that is an error.
  o.width = 320;
  o.height = 240;
  source = OpenNi2Source::open(o);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(source.status().message().find("reports no field of view"), std::string::npos)
      << source.status().toString();

  o.camera = dummyCamera();
  source = OpenNi2Source::open(o);
  ASSERT_TRUE(source.ok()) << source.status().toString();
  EXPECT_FALSE((*source)->isRecording());
  EXPECT_TRUE((*source)->hasColor());
  EXPECT_EQ((*source)->intrinsics(), dummyCamera());
  hotrack::RgbdFrame frame;
  double last = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE((*source)->next(&frame).ok());
    EXPECT_EQ(frame.index, i);
    EXPECT_GT(frame.timestamp_s, last);
    last = frame.timestamp_s;
    ASSERT_TRUE(frame.view().validate(320, 240).ok());
    EXPECT_EQ(frame.view().depth.at(5, 0), 2000);  // the Dummy's top row is at 2 m
    const std::uint8_t* bgr = frame.colorData();  // its pixel (0, 0) is pure blue
    EXPECT_EQ(bgr[0], 255);
    EXPECT_EQ(bgr[1], 0);
    EXPECT_EQ(bgr[2], 0);
  }
  EXPECT_LE((*source)->stats().max_skew_ms, 20.0);
}

TEST_F(OpenNi2SourceTest, ARecordingPlaysEveryFrameThenEnds) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  auto source = OpenNi2Source::open(withSource(g_recording));
  ASSERT_TRUE(source.ok()) << source.status().toString();
  OpenNi2Source& s = **source;
  EXPECT_TRUE(s.isRecording());
  const std::int64_t total = s.recordingFrames();
  EXPECT_GE(total, 10);  // the recorder starts after the first frames were read
  // Intrinsics from the recorded field of view.
  const hotrack::CameraIntrinsics c = s.intrinsics();
  EXPECT_EQ(c.width, 320);
  EXPECT_NEAR(c.fx, 160.0 / std::tan(kDummyHfov / 2), 1e-3);
  EXPECT_NEAR(c.fy, 120.0 / std::tan(kDummyVfov / 2), 1e-3);
  EXPECT_DOUBLE_EQ(c.cx, 159.5);
  hotrack::RgbdFrame frame;
  std::int64_t frames = 0;
  hotrack::Status status;
  while ((status = s.next(&frame)).ok()) {
    EXPECT_EQ(frame.index, frames++);
    EXPECT_TRUE(frame.hasColor());
    EXPECT_EQ(frame.view().depth.at(100, 0), 2000);
    EXPECT_EQ(frame.colorData()[0], 255);
  }
  EXPECT_EQ(status.code(), StatusCode::kEndOfStream) << status.toString();
  // Every depth frame was read; each was delivered unless no colour frame was recorded near it.
  EXPECT_EQ(s.stats().depth_read, total);
  EXPECT_EQ(frames + s.stats().depth_dropped, total);
  // How many can pair depends on how the Dummy's two threads fell when the recording was made
  // (a loaded machine shifts them), so the bound comes from the frames seen while recording:
  // each depth frame with a colour frame in reach is delivered, give or take a colour frame
  // taken by a neighbour.
  const std::int64_t pairable = pairableDepthFrames(OpenNi2Options().max_skew_ms);
  EXPECT_GE(frames, pairable - 2) << "of " << total << " depth frames";
  // The end stays the end: no looping.
  EXPECT_EQ(s.next(&frame).code(), StatusCode::kEndOfStream);
  EXPECT_EQ(s.next(&frame).code(), StatusCode::kEndOfStream);
}

TEST_F(OpenNi2SourceTest, ASlowReaderStillGetsEveryFrame) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  OpenNi2Options o = withSource(g_recording);
  o.color = false;
  o.half_resolution = true;
  auto source = OpenNi2Source::open(o);
  ASSERT_TRUE(source.ok()) << source.status().toString();
  EXPECT_FALSE((*source)->hasColor());
  EXPECT_EQ((*source)->intrinsics().width, 160);
  hotrack::RgbdFrame frame;
  std::int64_t frames = 0;
  while ((*source)->next(&frame).ok()) {
    ++frames;
    EXPECT_EQ(frame.width(), 160);
    EXPECT_FALSE(frame.hasColor());
    std::this_thread::sleep_for(std::chrono::milliseconds(40));  // slower than 30 fps
  }
  EXPECT_EQ(frames, (*source)->recordingFrames());
}

TEST_F(OpenNi2SourceTest, ClosingARecordingEarlyIsSafe) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  // Closed before any frame was read: the guard lets the player thread run first.
  for (int i = 0; i < 4; ++i) {
    auto source = OpenNi2Source::open(withSource(g_recording));
    ASSERT_TRUE(source.ok()) << source.status().toString();
  }
  // An error after the device was opened (no field of view, no intrinsics) closes it the same
  // way; with intrinsics it plays.
  for (int i = 0; i < 3; ++i) {
    auto source = OpenNi2Source::open(withSource(g_recording_nofov));
    ASSERT_FALSE(source.ok());
    EXPECT_EQ(source.status().code(), StatusCode::kUnsupported);
  }
  OpenNi2Options o = withSource(g_recording_nofov);
  o.camera = hotrack::CameraIntrinsics();  // 0x0: the frames' size
  o.camera->fx = o.camera->fy = 285;
  o.camera->cx = 159.5;
  o.camera->cy = 119.5;
  auto source = OpenNi2Source::open(o);
  ASSERT_TRUE(source.ok()) << source.status().toString();
  EXPECT_EQ((*source)->intrinsics(), dummyCamera());
  hotrack::RgbdFrame frame;
  EXPECT_TRUE((*source)->next(&frame).ok());
}

}  // namespace
