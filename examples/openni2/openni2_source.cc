// openni2_source.cc — the OpenNI2 frame source (openni2_source.h). OpenNI2 2.2 as Debian ships it
// (libopenni2-dev); the pitfalls it guards against are listed in the header.
#include "openni2_source.h"

#include <OpenNI.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

namespace hotrack_openni2 {

namespace {

namespace fs = std::filesystem;
using hotrack::Status;
using hotrack::StatusCode;
using Clock = std::chrono::steady_clock;

// The ONI file header (OpenNI's RecordingHeader): the magic "NI10", the format version, the
// largest timestamp and the largest node id; 24 bytes.
constexpr char kOniMagic[4] = {'N', 'I', '1', '0'};
constexpr std::size_t kOniHeaderBytes = 24;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string format(const char* fmt, double a) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, a);
  return text;
}

// OpenNI's last error, on one line.
std::string openniError() {
  const char* raw = openni::OpenNI::getExtendedError();
  std::string s = raw ? raw : "";
  for (char& c : s)
    if (c == '\n' || c == '\t' || c == '\r') c = ' ';
  const auto first = s.find_first_not_of(' ');
  if (first == std::string::npos) return "no detail from OpenNI";
  s = s.substr(first, s.find_last_not_of(' ') - first + 1);
  return s;
}

std::string pixelFormatName(openni::PixelFormat f) {
  switch (f) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM: return "1 mm depth";
    case openni::PIXEL_FORMAT_DEPTH_100_UM: return "100 um depth";
    case openni::PIXEL_FORMAT_SHIFT_9_2: return "shift 9.2";
    case openni::PIXEL_FORMAT_SHIFT_9_3: return "shift 9.3";
    case openni::PIXEL_FORMAT_RGB888: return "RGB888";
    case openni::PIXEL_FORMAT_YUV422: return "YUV422";
    case openni::PIXEL_FORMAT_YUYV: return "YUYV";
    case openni::PIXEL_FORMAT_GRAY8: return "gray8";
    case openni::PIXEL_FORMAT_GRAY16: return "gray16";
    case openni::PIXEL_FORMAT_JPEG: return "JPEG";
  }
  return "pixel format " + std::to_string(static_cast<int>(f));
}

std::string modeName(const openni::VideoMode& m) {
  return std::to_string(m.getResolutionX()) + "x" + std::to_string(m.getResolutionY()) + "@" +
         std::to_string(m.getFps()) + " " + pixelFormatName(m.getPixelFormat());
}

std::string listModes(const openni::SensorInfo* info) {
  if (info == nullptr || info->getSupportedVideoModes().getSize() == 0) return "none listed";
  std::string out;
  const auto& modes = info->getSupportedVideoModes();
  for (int i = 0; i < modes.getSize(); ++i) out += (i ? ", " : "") + modeName(modes[i]);
  return out;
}

bool isDepthFormat(openni::PixelFormat f) {
  return f == openni::PIXEL_FORMAT_DEPTH_1_MM || f == openni::PIXEL_FORMAT_DEPTH_100_UM;
}

bool isColorFormat(openni::PixelFormat f) {
  return f == openni::PIXEL_FORMAT_RGB888 || f == openni::PIXEL_FORMAT_YUV422 ||
         f == openni::PIXEL_FORMAT_YUYV;
}

bool sameMode(const openni::VideoMode& a, const openni::VideoMode& b) {
  return a.getResolutionX() == b.getResolutionX() && a.getResolutionY() == b.getResolutionY() &&
         a.getFps() == b.getFps() && a.getPixelFormat() == b.getPixelFormat();
}

// The URIs of libDummyDevice, the test driver in Debian's libopenni2-0. Its stream threads
// outlive VideoStream::stop() by up to one frame and then write into the destroyed stream, so
// a Dummy stream is given time to finish between stop and destroy.
bool isDummyDriverUri(const std::string& uri) {
  return uri == "Dummy" || uri == "Oz" || uri == "PingPong";
}

std::string listDeviceUris() {
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  if (devices.getSize() == 0) return "none";
  std::string out;
  for (int i = 0; i < devices.getSize(); ++i)
    out += std::string(i ? ", " : "") + "\"" + devices[i].getUri() + "\"";
  return out;
}

// The first bytes of a file that is not a recording, for the error message.
std::string shownBytes(const char* bytes, std::size_t n) {
  if (n == 0) return "it is empty";
  std::string text;
  bool printable = true;
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 4); ++i) {
    if (!std::isprint(static_cast<unsigned char>(bytes[i]))) printable = false;
  }
  if (printable) return "it starts with \"" + std::string(bytes, std::min<std::size_t>(n, 4)) + "\"";
  char hex[8];
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 4); ++i) {
    std::snprintf(hex, sizeof hex, "%s%02x", i ? " " : "", static_cast<unsigned char>(bytes[i]));
    text += hex;
  }
  return "its first bytes are " + text;
}

// One frame read from OpenNI, copied out of the driver's buffer (the pairing holds several).
struct Buffered {
  std::uint64_t timestamp_us = 0;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // tightly packed rows
};

enum class Registration { kOff, kOn, kUnknown };

}  // namespace

Status OpenNi2Options::validate() const {
  if (source.empty()) return hotrack::invalidArgument("openni2.source is empty: give \"any\", a URI or a .oni path");
  if (!((width == 320 && height == 240) || (width == 640 && height == 480))) {
    return hotrack::invalidArgument("openni2.width x height = " + std::to_string(width) + "x" +
                                    std::to_string(height) +
                                    ": the depth mode must be 320x240 or 640x480");
  }
  if (fps != 15 && fps != 30 && fps != 60)
    return hotrack::invalidArgument("openni2.fps = " + std::to_string(fps) + ": must be 15, 30 or 60 (default 30)");
  if (!(max_skew_ms >= 0.1 && max_skew_ms <= 1000.0))
    return hotrack::invalidArgument("openni2.max_skew_ms = " + format("%g", max_skew_ms) + ": must be in [0.1, 1000]");
  if (timeout_ms < 100 || timeout_ms > 60000)
    return hotrack::invalidArgument("openni2.timeout_ms = " + std::to_string(timeout_ms) + ": must be 100 to 60000");
  return Status();
}

bool isRecordingPath(const std::string& source) {
  if (source == "any") return false;
  const std::string l = lower(source);
  if (l.size() >= 4 && l.compare(l.size() - 4, 4, ".oni") == 0) return true;
  std::error_code ec;
  return fs::is_regular_file(source, ec);
}

Status checkRecordingFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return hotrack::notFound(path + ": no such file");
  if (!fs::is_regular_file(st)) return hotrack::ioError(path + ": not a regular file");
  const std::uint64_t size = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return hotrack::ioError(path + ": cannot be opened for reading");
  char header[kOniHeaderBytes] = {};
  in.read(header, sizeof header);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  if (got < sizeof kOniMagic || std::memcmp(header, kOniMagic, sizeof kOniMagic) != 0) {
    return hotrack::parseError(path + " is not an OpenNI recording: " + shownBytes(header, got) +
                               ", and a .oni file starts with \"NI10\"");
  }
  if (got < kOniHeaderBytes) {
    return hotrack::parseError(path + " is not a complete OpenNI recording: " +
                               std::to_string(got) + " bytes, and the header alone has 24");
  }
  // The header: magic, version (u8 major, u8 minor, u16 maintenance, u32 build), largest
  // timestamp (u64), largest node id (u32). OpenNI2 plays versions 1.0.0.4 to 1.0.1.0.
  std::uint16_t maintenance = 0;
  std::uint32_t build = 0, max_node = 0;
  std::memcpy(&maintenance, header + 6, 2);
  std::memcpy(&build, header + 8, 4);
  std::memcpy(&max_node, header + 20, 4);
  const auto version = std::make_tuple(int(std::uint8_t(header[4])), int(std::uint8_t(header[5])),
                                       int(maintenance), std::uint64_t(build));
  if (version < std::make_tuple(1, 0, 0, std::uint64_t(4)) ||
      version > std::make_tuple(1, 0, 1, std::uint64_t(0))) {
    return hotrack::parseError(
        path + ": ONI format version " + std::to_string(std::get<0>(version)) + "." +
        std::to_string(std::get<1>(version)) + "." + std::to_string(std::get<2>(version)) + "." +
        std::to_string(std::get<3>(version)) + " is not one OpenNI2 plays (1.0.0.4 to 1.0.1.0)");
  }
  if (max_node > 1000)
    return hotrack::parseError(path + ": damaged ONI header (largest node id " +
                               std::to_string(max_node) + ")");
  // The records, each "NIR\0", type, node id, size of its fields (header included), size of
  // its payload, then fields and payload; up to the end record. OpenNI's player trusts these
  // sizes (a bad one makes it allocate or read past its buffers), so they are checked here.
  constexpr std::uint32_t kMaxFields = 1u << 20;               // properties, seek tables
  constexpr std::uint32_t kMaxPayload = 1600u * 1200u * 3u;    // the player's largest frame
  std::uint64_t at = kOniHeaderBytes;
  for (std::int64_t n = 0;; ++n) {
    if (at == size) break;  // no end record (a recording cut at a record boundary): OpenNI decides
    char raw[20];
    in.seekg(std::streamoff(at));
    in.read(raw, sizeof raw);
    if (std::size_t(in.gcount()) < sizeof raw)
      return hotrack::parseError(path + " is truncated: record " + std::to_string(n) +
                                 " at byte " + std::to_string(at) + " is cut off");
    std::uint32_t type = 0, fields = 0, payload = 0;
    std::memcpy(&type, raw + 4, 4);
    std::memcpy(&fields, raw + 12, 4);
    std::memcpy(&payload, raw + 16, 4);
    if (std::memcmp(raw, "NIR", 4) != 0 || type < 0x02 || type > 0x0E || fields < 24 ||
        fields > kMaxFields || payload > kMaxPayload) {
      return hotrack::parseError(path + " is damaged: no valid record at byte " +
                                 std::to_string(at) + " (record " + std::to_string(n) + ")");
    }
    if (type == 0x0B) break;  // the end record
    if (at + fields + payload > size)
      return hotrack::parseError(path + " is truncated: record " + std::to_string(n) +
                                 " at byte " + std::to_string(at) + " runs past the end (" +
                                 std::to_string(size) + " bytes)");
    at += std::uint64_t(fields) + payload;
  }
  return Status();
}

struct OpenNi2Source::Impl {
  OpenNi2Options options;
  bool recording = false;  // options.source names a file
  std::string uri;         // what was opened

  bool openni_initialised = false;
  openni::Device device;
  bool device_open = false;
  Clock::time_point opened_at;
  bool is_file = false;
  bool dummy = false;
  openni::VideoStream depth, color;
  bool depth_created = false, color_created = false;
  bool depth_started = false, color_started = false;
  bool frame_seen = false;  // a frame has been read: the file player's thread has run

  openni::PixelFormat depth_format = openni::PIXEL_FORMAT_DEPTH_1_MM;
  openni::PixelFormat color_format = openni::PIXEL_FORMAT_RGB888;
  int depth_w = 0, depth_h = 0, color_w = 0, color_h = 0;
  int out_w = 0, out_h = 0;
  double fps = 30.0;
  double depth_scale_mm = 1.0;
  bool mirrored_recording = false;
  Registration registration = Registration::kOff;
  std::int64_t depth_total = -1, color_total = -1;
  hotrack::CameraIntrinsics camera;
  std::string description;

  std::deque<Buffered> depth_queue, color_queue;
  std::vector<std::vector<std::uint8_t>> spare;  // recycled pixel buffers
  bool exhausted = false;  // nothing more will come from the recording
  bool ended = false;      // kEndOfStream has been returned
  int unpaired_run = 0;    // consecutive depth frames dropped for want of colour
  OpenNi2Stats stats;
  cv::Mat color_bgr, color_sized;

  ~Impl() { close(); }

  Status start();
  Status openDevice();
  Status openDepth();
  Status openColor();
  void setRegistration();
  Status findIntrinsics();
  Status startStreams();
  void describe();

  Status readOne(int stream_index);
  bool recordingComplete() const;
  // Pairs the oldest depth frame: 1 emitted into *frame, 0 needs more frames, -1 *error set.
  int decide(hotrack::RgbdFrame* frame, Status* error);
  void emit(const Buffered& depth_frame, const Buffered* color_frame, hotrack::RgbdFrame* out);
  void recycle(Buffered* b) {
    spare.push_back(std::move(b->pixels));
    b->pixels = std::vector<std::uint8_t>();
  }

  void waitForPlayerThread();
  void close();
};

Status OpenNi2Source::Impl::start() {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  recording = isRecordingPath(options.source);
  // A file that is not a recording is refused here, by its first bytes, before OpenNI's
  // drivers are handed it.
  if (recording) HOTRACK_RETURN_IF_ERROR(checkRecordingFile(options.source));
  if (openni::OpenNI::initialize() != openni::STATUS_OK)
    return Status(StatusCode::kUnsupported, "OpenNI2 did not initialise: " + openniError());
  openni_initialised = true;
  HOTRACK_RETURN_IF_ERROR(openDevice());
  if (!device.hasSensor(openni::SENSOR_DEPTH))
    return Status(StatusCode::kUnsupported, "\"" + uri + "\" has no depth sensor");
  HOTRACK_RETURN_IF_ERROR(openDepth());
  if (options.color && device.hasSensor(openni::SENSOR_COLOR)) HOTRACK_RETURN_IF_ERROR(openColor());
  setRegistration();
  HOTRACK_RETURN_IF_ERROR(findIntrinsics());
  HOTRACK_RETURN_IF_ERROR(startStreams());
  describe();
  return Status();
}

Status OpenNi2Source::Impl::openDevice() {
  if (options.source == "any") {
    openni::Array<openni::DeviceInfo> devices;
    openni::OpenNI::enumerateDevices(&devices);
    if (devices.getSize() == 0) {
      return hotrack::notFound(
          "no OpenNI2 device found for \"any\": OpenNI lists none. Is the camera plugged in, "
          "readable by this user (udev rules) and its driver installed in OpenNI2/Drivers "
          "(docs/openni2.md)?");
    }
    uri = devices[0].getUri();
  } else {
    uri = options.source;
  }
  openni::Status opened = openni::STATUS_ERROR;
  try {
    opened = device.open(uri.c_str());
  } catch (const std::exception& e) {  // OpenNI's file player throws on some damaged files
    return hotrack::parseError(uri + ": OpenNI failed on this recording: " + e.what());
  }
  if (opened != openni::STATUS_OK) {
    if (recording)
      return hotrack::parseError(uri + ": OpenNI cannot play this recording (damaged or "
                                       "truncated?): " + openniError());
    return hotrack::notFound("no OpenNI2 device \"" + uri + "\" (OpenNI lists: " +
                             listDeviceUris() + "): " + openniError());
  }
  device_open = true;
  opened_at = Clock::now();
  is_file = device.isFile();
  dummy = !is_file && isDummyDriverUri(uri);
  if (is_file) {
    openni::PlaybackControl* playback = device.getPlaybackControl();
    if (playback == nullptr)
      return Status(StatusCode::kInternal, uri + ": a file device without playback control");
    // No silent looping: the end of the recording is the end of the stream.
    if (playback->setRepeatEnabled(false) != openni::STATUS_OK)
      return hotrack::ioError(uri + ": cannot disable repeat: " + openniError());
    // Manual speed (-1): the player reads the next frame when asked (waitForAnyStream asks),
    // so every frame arrives however slow the caller; 1 is the recorded speed.
    const float speed = options.realtime_playback ? 1.0f : -1.0f;
    if (playback->setSpeed(speed) != openni::STATUS_OK)
      return hotrack::ioError(uri + ": cannot set the playback speed: " + openniError());
  }
  return Status();
}

Status OpenNi2Source::Impl::openDepth() {
  if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK)
    return hotrack::ioError("cannot create the depth stream of \"" + uri + "\": " + openniError());
  depth_created = true;
  if (!is_file) {
    const openni::SensorInfo* info = device.getSensorInfo(openni::SENSOR_DEPTH);
    const openni::VideoMode* chosen = nullptr;
    if (info != nullptr) {
      const auto& modes = info->getSupportedVideoModes();
      for (int i = 0; i < modes.getSize(); ++i) {
        const openni::VideoMode& m = modes[i];
        if (m.getResolutionX() != options.width || m.getResolutionY() != options.height ||
            m.getFps() != options.fps || !isDepthFormat(m.getPixelFormat()))
          continue;
        // 1 mm depth is preferred: hotrack's depth is millimetres at scale 1.
        if (chosen == nullptr || m.getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_1_MM) chosen = &m;
      }
    }
    if (chosen == nullptr) {
      return Status(StatusCode::kUnsupported,
                    "depth mode " + std::to_string(options.width) + "x" +
                        std::to_string(options.height) + " at " + std::to_string(options.fps) +
                        " fps is not supported by \"" + uri + "\"; its depth modes: " +
                        listModes(info) + " (choose 320x240 or 640x480 among them)");
    }
    if (!sameMode(depth.getVideoMode(), *chosen) && depth.setVideoMode(*chosen) != openni::STATUS_OK)
      return hotrack::ioError("cannot set depth mode " + modeName(*chosen) + " on \"" + uri +
                              "\": " + openniError());
    depth.setMirroringEnabled(false);  // not every driver has the property: best effort
  }
  const openni::VideoMode m = depth.getVideoMode();
  depth_format = m.getPixelFormat();
  if (!isDepthFormat(depth_format)) {
    return Status(StatusCode::kUnsupported, "\"" + uri + "\" gives depth as " +
                                                pixelFormatName(depth_format) +
                                                "; this adapter reads 1 mm and 100 um depth");
  }
  depth_w = m.getResolutionX();
  depth_h = m.getResolutionY();
  if (depth_w <= 1 || depth_h <= 1)
    return hotrack::ioError("\"" + uri + "\" reports a depth mode of " + modeName(m));
  fps = m.getFps() > 0 ? m.getFps() : 30.0;
  depth_scale_mm = depth_format == openni::PIXEL_FORMAT_DEPTH_100_UM ? 0.1 : 1.0;
  if (is_file) mirrored_recording = depth.getMirroringEnabled();
  out_w = options.half_resolution ? depth_w / 2 : depth_w;
  out_h = options.half_resolution ? depth_h / 2 : depth_h;
  return Status();
}

Status OpenNi2Source::Impl::openColor() {
  if (color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK)
    return hotrack::ioError("cannot create the colour stream of \"" + uri + "\": " + openniError());
  color_created = true;
  if (!is_file) {
    // The colour mode: the depth's size if the device has it, else the same aspect ratio (it
    // is resized to the depth's size); RGB888 before YUV.
    const openni::SensorInfo* info = device.getSensorInfo(openni::SENSOR_COLOR);
    const openni::VideoMode* chosen = nullptr;
    auto rank = [&](const openni::VideoMode& m) {
      if (m.getFps() != options.fps || !isColorFormat(m.getPixelFormat())) return -1;
      if (std::int64_t(m.getResolutionX()) * depth_h != std::int64_t(m.getResolutionY()) * depth_w)
        return -1;
      int r = m.getPixelFormat() == openni::PIXEL_FORMAT_RGB888 ? 2 : 0;
      if (m.getResolutionX() == depth_w) r += 4;
      return r;
    };
    if (info != nullptr) {
      const auto& modes = info->getSupportedVideoModes();
      for (int i = 0; i < modes.getSize(); ++i)
        if (rank(modes[i]) >= 0 && (chosen == nullptr || rank(modes[i]) > rank(*chosen)))
          chosen = &modes[i];
    }
    if (chosen == nullptr) {
      return Status(StatusCode::kUnsupported,
                    "no colour mode at " + std::to_string(options.fps) + " fps with the depth's " +
                        "aspect ratio on \"" + uri + "\"; its colour modes: " + listModes(info) +
                        " (or read depth alone: --no-color)");
    }
    if (!sameMode(color.getVideoMode(), *chosen) && color.setVideoMode(*chosen) != openni::STATUS_OK)
      return hotrack::ioError("cannot set colour mode " + modeName(*chosen) + " on \"" + uri +
                              "\": " + openniError());
    color.setMirroringEnabled(false);
  }
  const openni::VideoMode m = color.getVideoMode();
  color_format = m.getPixelFormat();
  color_w = m.getResolutionX();
  color_h = m.getResolutionY();
  if (!isColorFormat(color_format)) {
    return Status(StatusCode::kUnsupported, "\"" + uri + "\" gives colour as " +
                                                pixelFormatName(color_format) +
                                                "; this adapter reads RGB888 and YUV422 (or "
                                                "read depth alone: --no-color)");
  }
  if (color_w <= 1 || color_h <= 1 ||
      std::int64_t(color_w) * depth_h != std::int64_t(color_h) * depth_w) {
    return Status(StatusCode::kUnsupported, "\"" + uri + "\": colour " + modeName(m) +
                                                " does not have the aspect ratio of depth " +
                                                std::to_string(depth_w) + "x" +
                                                std::to_string(depth_h) + " (--no-color)");
  }
  return Status();
}

void OpenNi2Source::Impl::setRegistration() {
  if (!color_created) return;
  if (is_file) {
    // A recording is registered or not as it was recorded; the device property tells when the
    // recorder kept it.
    openni::ImageRegistrationMode mode = openni::IMAGE_REGISTRATION_OFF;
    if (device.getProperty(openni::DEVICE_PROPERTY_IMAGE_REGISTRATION, &mode) == openni::STATUS_OK)
      registration = mode == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR ? Registration::kOn
                                                                         : Registration::kOff;
    else
      registration = Registration::kUnknown;
    return;
  }
  registration = Registration::kOff;
  if (options.registration &&
      device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) &&
      device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) ==
          openni::STATUS_OK) {
    registration = Registration::kOn;
  }
  // Hardware frame sync where the driver has it (PrimeSense); the timestamp pairing below
  // works with or without it.
  if (!dummy) device.setDepthColorSyncEnabled(true);
}

Status OpenNi2Source::Impl::findIntrinsics() {
  if (options.camera) {
    camera = *options.camera;
    if (camera.width == 0 && camera.height == 0) camera.width = out_w, camera.height = out_h;
    HOTRACK_RETURN_IF_ERROR(camera.validate().withContext("openni2.camera"));
    if (camera.width != out_w || camera.height != out_h) {
      return hotrack::invalidArgument(
          "openni2.camera is " + std::to_string(camera.width) + "x" +
          std::to_string(camera.height) + " but the frames of \"" + uri + "\" are " +
          std::to_string(out_w) + "x" + std::to_string(out_h));
    }
    return Status();
  }
  // Registration warps depth into the colour camera, so its field of view is the colour's.
  openni::VideoStream& stream = registration == Registration::kOn ? color : depth;
  const double h = stream.getHorizontalFieldOfView(), v = stream.getVerticalFieldOfView();
  if (!(h > 0.1 && h < 3.0 && v > 0.1 && v < 3.0)) {
    return Status(StatusCode::kUnsupported,
                  "\"" + uri + "\" reports no field of view (horizontal " + format("%g", h) +
                      ", vertical " + format("%g", v) + " rad): give the intrinsics of the " +
                      std::to_string(out_w) + "x" + std::to_string(out_h) +
                      " frames (--fx --fy --cx --cy)");
  }
  camera.width = depth_w;
  camera.height = depth_h;
  camera.fx = 0.5 * depth_w / std::tan(0.5 * h);
  camera.fy = 0.5 * depth_h / std::tan(0.5 * v);
  // Pixel centres are at integer coordinates (camera.h): the image centre is (w − 1) / 2.
  camera.cx = 0.5 * (depth_w - 1);
  camera.cy = 0.5 * (depth_h - 1);
  if (options.half_resolution) camera = camera.scaled(0.5);
  camera.width = out_w;  // scaled() rounds the same way; keep the delivered size exact
  camera.height = out_h;
  return camera.validate().withContext("intrinsics from the field of view");
}

Status OpenNi2Source::Impl::startStreams() {
  // Both streams are started before any frame is read: a colour stream started after the
  // depth stream has reached the end of a file would get no frames.
  if (color_created) {
    if (color.start() != openni::STATUS_OK)
      return hotrack::ioError("cannot start the colour stream of \"" + uri + "\": " + openniError());
    color_started = true;
  }
  if (depth.start() != openni::STATUS_OK)
    return hotrack::ioError("cannot start the depth stream of \"" + uri + "\": " + openniError());
  depth_started = true;
  if (is_file) {
    openni::PlaybackControl* playback = device.getPlaybackControl();
    depth_total = playback->getNumberOfFrames(depth);
    if (color_started) color_total = playback->getNumberOfFrames(color);
  }
  return Status();
}

void OpenNi2Source::Impl::describe() {
  std::string d = is_file ? "recording " + uri : "device \"" + uri + "\"";
  if (is_file) {
    d += " (" + std::to_string(depth_total) + " depth frames";
    if (color_started) d += ", " + std::to_string(color_total) + " colour";
    d += mirrored_recording ? ", mirrored: flipped back)" : ")";
  }
  d += ": depth " + std::to_string(depth_w) + "x" + std::to_string(depth_h) + "@" +
       format("%g", fps) + " " + pixelFormatName(depth_format);
  if (color_started) {
    d += ", colour " + std::to_string(color_w) + "x" + std::to_string(color_h) + " " +
         pixelFormatName(color_format);
    d += registration == Registration::kOn    ? ", registered"
         : registration == Registration::kOff ? ", NOT registered (colour is offset from depth)"
                                              : ", registration as recorded";
  } else {
    d += ", no colour";
  }
  if (options.half_resolution) d += ", delivered at half size";
  char cam[160];
  std::snprintf(cam, sizeof cam, "; %dx%d fx %.1f fy %.1f cx %.1f cy %.1f (%s)", camera.width,
                camera.height, camera.fx, camera.fy, camera.cx, camera.cy,
                options.camera ? "given"
                : registration == Registration::kOn ? "from the colour field of view"
                                                    : "from the depth field of view");
  description = d + cam;
}

bool OpenNi2Source::Impl::recordingComplete() const {
  if (depth_total <= 0) return false;  // unknown: wait for the timeout instead
  if (stats.depth_read < depth_total) return false;
  return !color_started || color_total <= 0 || stats.color_read >= color_total;
}

Status OpenNi2Source::Impl::readOne(int which) {
  openni::VideoStream& stream = which == 0 ? depth : color;
  openni::VideoFrameRef ref;
  if (stream.readFrame(&ref) != openni::STATUS_OK || !ref.isValid())
    return hotrack::ioError("cannot read a frame from \"" + uri + "\": " + openniError());
  frame_seen = true;
  const int bytes_per_pixel = which == 0 ? 2
                              : color_format == openni::PIXEL_FORMAT_RGB888 ? 3
                                                                             : 2;
  const int w = ref.getWidth(), h = ref.getHeight();
  const int expected_w = which == 0 ? depth_w : color_w, expected_h = which == 0 ? depth_h : color_h;
  if (w != expected_w || h != expected_h || ref.getData() == nullptr ||
      ref.getStrideInBytes() < w * bytes_per_pixel) {
    return hotrack::ioError("\"" + uri + "\" sent a " + std::to_string(w) + "x" +
                            std::to_string(h) + " " + (which == 0 ? "depth" : "colour") +
                            " frame, expected " + std::to_string(expected_w) + "x" +
                            std::to_string(expected_h));
  }
  Buffered b;
  b.timestamp_us = ref.getTimestamp();
  b.width = w;
  b.height = h;
  if (!spare.empty()) {
    b.pixels = std::move(spare.back());
    spare.pop_back();
  }
  const std::size_t row = std::size_t(w) * bytes_per_pixel;
  b.pixels.resize(row * h);
  const auto* src = static_cast<const std::uint8_t*>(ref.getData());
  for (int y = 0; y < h; ++y)
    std::memcpy(b.pixels.data() + row * y, src + std::size_t(ref.getStrideInBytes()) * y, row);
  if (which == 0) {
    ++stats.depth_read;
    depth_queue.push_back(std::move(b));
  } else {
    ++stats.color_read;
    color_queue.push_back(std::move(b));
    // Colour far ahead of depth (depth stalled): keep the newest few.
    while (color_queue.size() > 8) {
      recycle(&color_queue.front());
      color_queue.pop_front();
      ++stats.color_dropped;
    }
  }
  return Status();
}

int OpenNi2Source::Impl::decide(hotrack::RgbdFrame* frame, Status* error) {
  while (!depth_queue.empty()) {
    Buffered& d = depth_queue.front();
    if (!color_started) {
      emit(d, nullptr, frame);
      recycle(&d);
      depth_queue.pop_front();
      return 1;
    }
    // The colour frame nearest in time. It is known to be the nearest once a colour frame at
    // or after the depth frame has arrived (later ones are farther), when nothing more will
    // come, or when depth has run three frames ahead of colour. A recording made on a busy
    // machine can hold colour frames well after the depth frames of their time, so from a file
    // depth may run 30 frames ahead: every frame will come, and waiting costs only memory.
    const double d_us = double(d.timestamp_us);
    int best = -1;
    double best_gap = 0;
    bool later_seen = false;
    for (std::size_t i = 0; i < color_queue.size(); ++i) {
      const double gap = std::abs(double(color_queue[i].timestamp_us) - d_us);
      if (best < 0 || gap < best_gap) best = int(i), best_gap = gap;
      if (double(color_queue[i].timestamp_us) >= d_us) later_seen = true;
    }
    const std::size_t ahead = is_file ? 30 : 3;
    if (!later_seen && !exhausted && depth_queue.size() < ahead) return 0;
    if (best >= 0 && best_gap <= options.max_skew_ms * 1000.0) {
      stats.max_skew_ms = std::max(stats.max_skew_ms, best_gap / 1000.0);
      emit(d, &color_queue[std::size_t(best)], frame);
      // The colour frames before the one taken are stale; the one taken is used up.
      for (int i = 0; i <= best; ++i) {
        if (i < best) ++stats.color_dropped;
        recycle(&color_queue.front());
        color_queue.pop_front();
      }
      recycle(&d);
      depth_queue.pop_front();
      unpaired_run = 0;
      return 1;
    }
    // No colour frame close enough: the depth frame is dropped, and so are colour frames
    // older than it by more than the skew (they cannot pair with a later depth frame).
    ++stats.depth_dropped;
    ++unpaired_run;
    recycle(&d);
    depth_queue.pop_front();
    while (!color_queue.empty() &&
           double(color_queue.front().timestamp_us) < d_us - options.max_skew_ms * 1000.0) {
      recycle(&color_queue.front());
      color_queue.pop_front();
      ++stats.color_dropped;
    }
    const int limit = std::max(10, int(2 * fps));
    if (!is_file && unpaired_run >= limit) {
      *error = hotrack::ioError(
          "\"" + uri + "\": no colour frame within " + format("%g", options.max_skew_ms) +
          " ms of the last " + std::to_string(unpaired_run) +
          " depth frames: depth and colour are not in step (raise --max-skew-ms, or --no-color)");
      unpaired_run = 0;
      return -1;
    }
  }
  return 0;
}

void OpenNi2Source::Impl::emit(const Buffered& d, const Buffered* c, hotrack::RgbdFrame* out) {
  out->resize(out_w, out_h, c != nullptr);
  const auto* src = reinterpret_cast<const std::uint16_t*>(d.pixels.data());
  std::uint16_t* dst = out->depthData();
  const int step = options.half_resolution ? 2 : 1;
  for (int y = 0; y < out_h; ++y) {
    const std::uint16_t* row = src + std::size_t(y) * step * d.width;
    std::uint16_t* to = dst + std::size_t(y) * out_w;
    if (mirrored_recording) {
      for (int x = 0; x < out_w; ++x) to[x] = row[std::size_t(out_w - 1 - x) * step];
    } else if (step == 1) {
      std::memcpy(to, row, sizeof(std::uint16_t) * out_w);
    } else {
      for (int x = 0; x < out_w; ++x) to[x] = row[std::size_t(x) * 2];
    }
  }
  if (c != nullptr) {
    const int type = color_format == openni::PIXEL_FORMAT_RGB888 ? CV_8UC3 : CV_8UC2;
    const cv::Mat src_color(c->height, c->width, type, const_cast<std::uint8_t*>(c->pixels.data()));
    cv::Mat out_color(out_h, out_w, CV_8UC3, out->colorData());
    const bool same_size = c->width == out_w && c->height == out_h;
    cv::Mat& bgr = same_size && !mirrored_recording ? out_color : color_bgr;
    const int code = color_format == openni::PIXEL_FORMAT_RGB888 ? cv::COLOR_RGB2BGR
                     : color_format == openni::PIXEL_FORMAT_YUYV ? cv::COLOR_YUV2BGR_YUY2
                                                                  : cv::COLOR_YUV2BGR_UYVY;
    cv::cvtColor(src_color, bgr, code);
    cv::Mat* sized = &bgr;
    if (!same_size) {
      cv::Mat& target = mirrored_recording ? color_sized : out_color;
      cv::resize(bgr, target, cv::Size(out_w, out_h), 0, 0,
                 c->width > out_w ? cv::INTER_AREA : cv::INTER_LINEAR);
      sized = &target;
    }
    if (mirrored_recording) cv::flip(*sized, out_color, 1);
  }
  out->depth_scale_mm = depth_scale_mm;
  out->timestamp_s = double(d.timestamp_us) * 1e-6;
  out->index = stats.frames++;
}

void OpenNi2Source::Impl::waitForPlayerThread() {
  // OpenNI2 2.2's file device starts its player thread when opened; closing the device before
  // that thread has run leaves it running, and close() kills it after 3 s and crashes. A frame
  // proves it ran; without one (an empty recording, an error before the streams started) the
  // thread is given time instead.
  openni::VideoStream probe;
  openni::VideoStream* stream = depth_started ? &depth : color_started ? &color : nullptr;
  bool own = false;
  if (stream == nullptr && device.hasSensor(openni::SENSOR_DEPTH) &&
      probe.create(device, openni::SENSOR_DEPTH) == openni::STATUS_OK) {
    own = true;
    if (probe.start() == openni::STATUS_OK) stream = &probe;
  }
  bool got = false;
  if (stream != nullptr) {
    int index = 0;
    got = openni::OpenNI::waitForAnyStream(&stream, 1, &index, 500) == openni::STATUS_OK;
  }
  if (!got) std::this_thread::sleep_until(opened_at + std::chrono::milliseconds(300));
  if (own) {
    probe.stop();
    probe.destroy();
  }
}

void OpenNi2Source::Impl::close() {
  if (device_open) {
    if (is_file && !frame_seen) waitForPlayerThread();
    if (depth_started) depth.stop();
    if (color_started) color.stop();
    if (dummy && (depth_started || color_started)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } else if (is_file && (depth_started || color_started)) {
      // A frame the file player's thread is delivering when the streams stop lands in them
      // after stop() returns: time for it to land.
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
    }
    // A file device is closed before its streams are destroyed. Its player thread walks its
    // list of streams without a lock, in a tight loop once the file has ended, and crashed on
    // a stream being destroyed (a sleep before destroying was not enough on a loaded machine);
    // closing joins that thread first.
    if (is_file) device.close();
    if (depth_created) depth.destroy();
    if (color_created) color.destroy();
    depth_started = color_started = depth_created = color_created = false;
    if (!is_file) device.close();
    device_open = false;
  }
  if (openni_initialised) {
    openni::OpenNI::shutdown();
    openni_initialised = false;
  }
}

OpenNi2Source::OpenNi2Source(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenNi2Source::~OpenNi2Source() = default;

hotrack::Expected<std::unique_ptr<OpenNi2Source>> OpenNi2Source::open(
    const OpenNi2Options& options) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  Status status = impl->start();
  if (!status.ok()) return status;  // ~Impl closes what was opened, with the guards
  return std::unique_ptr<OpenNi2Source>(new OpenNi2Source(std::move(impl)));
}

Status OpenNi2Source::next(hotrack::RgbdFrame* frame) {
  Impl& m = *impl_;
  if (frame == nullptr) return hotrack::invalidArgument("OpenNi2Source::next: frame is null");
  auto endMessage = [&] {
    return hotrack::endOfStream("end of recording " + m.uri + ": " +
                                std::to_string(m.stats.frames) + " frames delivered of " +
                                std::to_string(m.stats.depth_read) + " depth frames read");
  };
  if (m.ended) return endMessage();
  openni::VideoStream* streams[2] = {&m.depth, &m.color};
  const int count = m.color_started ? 2 : 1;
  while (true) {
    Status error;
    const int decided = m.decide(frame, &error);
    if (decided > 0) return Status();
    if (decided < 0) return error;
    if (m.exhausted) {
      m.ended = true;
      return endMessage();
    }
    if (m.is_file && m.recordingComplete()) {
      m.exhausted = true;
      continue;
    }
    int index = 0;
    if (openni::OpenNI::waitForAnyStream(streams, count, &index, m.options.timeout_ms) !=
        openni::STATUS_OK) {
      if (m.is_file) {  // a recording that holds fewer frames than it says: its end
        m.exhausted = true;
        continue;
      }
      return hotrack::ioError("no frame from \"" + m.uri + "\" for " +
                              std::to_string(m.options.timeout_ms) + " ms: " + openniError());
    }
    HOTRACK_RETURN_IF_ERROR(m.readOne(index));
  }
}

hotrack::CameraIntrinsics OpenNi2Source::intrinsics() const { return impl_->camera; }
bool OpenNi2Source::isRecording() const { return impl_->is_file; }
std::int64_t OpenNi2Source::recordingFrames() const { return impl_->is_file ? impl_->depth_total : -1; }
bool OpenNi2Source::hasColor() const { return impl_->color_started; }
bool OpenNi2Source::registered() const { return impl_->registration == Registration::kOn; }
double OpenNi2Source::fps() const { return impl_->fps; }
double OpenNi2Source::depthScaleMm() const { return impl_->depth_scale_mm; }
const std::string& OpenNi2Source::description() const { return impl_->description; }
OpenNi2Stats OpenNi2Source::stats() const { return impl_->stats; }

}  // namespace hotrack_openni2
