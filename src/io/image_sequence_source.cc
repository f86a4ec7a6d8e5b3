// A FrameSource over a sequence directory in the on-disk format.
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hotrack/sequence.h"
#include "io/file_check.h"
#include "io/png_header.h"

namespace fs = std::filesystem;

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

FrameSource::~FrameSource() = default;

std::string sequenceFramePath(const std::string& dir, const std::string& folder,
                              std::int64_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06lld.png", static_cast<long long>(index));
  return dir + "/" + folder + "/" + name;
}

namespace {

std::string describeType(const cv::Mat& m) {
  const int depth = m.depth();
  const char* bits = depth == CV_8U    ? "8-bit unsigned"
                     : depth == CV_16U ? "16-bit unsigned"
                     : depth == CV_8S  ? "8-bit signed"
                     : depth == CV_16S ? "16-bit signed"
                     : depth == CV_32F ? "32-bit float"
                                       : "other";
  return std::string(bits) + ", " + std::to_string(m.channels()) + " channel(s)";
}

// Whether a PNG whose header says `h` can decode (cv::IMREAD_UNCHANGED) to `type`: the check
// before decoding. It refuses only what would fail the check after decoding anyway (which
// stays, e.g. for a palette with transparency, which decodes to 4 channels).
bool headerCanGive(const internal::PngHeader& h, int type) {
  switch (type) {
    case CV_16UC1: return h.color_type == 0 && h.bit_depth == 16;
    case CV_8UC1: return h.color_type == 0 && h.bit_depth <= 8;
    case CV_8UC3: return (h.color_type == 2 && h.bit_depth == 8) || h.color_type == 3;
    default: return true;
  }
}

// Reads one PNG and checks its type and size; errors name the file. The header is checked
// before decoding, so that a file claiming a huge image (30000 × 30000 at 16 bits is 1.8 GB)
// is refused without allocating it; the file is read into memory once, so the bytes checked
// are the bytes decoded.
Status readImage(const std::string& path, int expected_type, const char* expected_text,
                 const CameraIntrinsics& camera, cv::Mat* image) {
  HOTRACK_RETURN_IF_ERROR(internal::checkReadableFile(path, "file"));
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) return ioError(path + ": cannot read its size (" + ec.message() + ")");
  // A generous bound on a PNG of the camera's size: 16 times the raw pixels (row filter bytes
  // included; deflate's stored blocks and many small IDAT chunks stay well below it) plus
  // 4 MiB for ancillary chunks such as an ICC profile.
  const std::uintmax_t raw = std::uintmax_t(camera.width) * std::uintmax_t(camera.height) *
                                 CV_ELEM_SIZE(expected_type) +
                             std::uintmax_t(camera.height);
  const std::uintmax_t max_bytes = 16 * raw + (std::uintmax_t(4) << 20);
  if (bytes > max_bytes)
    return parseError(path + ": file is " + std::to_string(bytes) + " bytes, more than a PNG of " +
                      std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                      " (sequence.yaml's camera) can need (at most " + std::to_string(max_bytes) +
                      ")");
  std::vector<std::uint8_t> data(static_cast<std::size_t>(bytes));
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return ioError(path + ": cannot be opened for reading (" + std::strerror(errno) + ")");
    in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != bytes)
      return ioError(path + ": read failed (" + std::to_string(in.gcount()) + " of " +
                     std::to_string(bytes) + " bytes read)");
  }
  auto header = internal::parsePngHeader(data.data(), data.size(), path);
  if (!header) return header.status();
  if (!headerCanGive(*header, expected_type))
    return parseError(path + ": image is " + header->describe() + ", expected " + expected_text);
  if (header->width != std::uint32_t(camera.width) ||
      header->height != std::uint32_t(camera.height))
    return parseError(path + ": image is " + std::to_string(header->width) + "x" +
                      std::to_string(header->height) + " (PNG header), sequence.yaml says camera " +
                      std::to_string(camera.width) + "x" + std::to_string(camera.height));
  try {
    *image = cv::imdecode(data, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return parseError(path + ": cannot decode image (" + e.msg + ")");
  }
  if (image->empty()) return parseError(path + ": cannot decode image (corrupt or not a PNG)");
  if (image->type() != expected_type)
    return parseError(path + ": image is " + describeType(*image) + ", expected " + expected_text);
  if (image->cols != camera.width || image->rows != camera.height)
    return parseError(path + ": image is " + std::to_string(image->cols) + "x" +
                      std::to_string(image->rows) + ", sequence.yaml says camera " +
                      std::to_string(camera.width) + "x" + std::to_string(camera.height));
  return Status();
}

// The frame numbers of the 6-digit PNG files in a folder, and whether a name is odd.
std::int64_t countFrameFiles(const std::string& folder) {
  std::int64_t count = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() == 10 && name.compare(6, 4, ".png") == 0 &&
        name.find_first_not_of("0123456789") == 6)
      ++count;
  }
  return count;
}

// Every frame file 0 … frames−1 exists in `folder`, and no more numbered files than that.
Status checkNumbering(const std::string& dir, const std::string& folder, int frames) {
  for (int i = 0; i < frames; ++i) {
    const std::string path = sequenceFramePath(dir, folder, i);
    const Status usable = internal::checkReadableFile(path, "file");
    if (usable.code() == StatusCode::kNotFound)
      return notFound(usable.message() + " (frames are numbered 000000 to " +
                      sequenceFramePath(dir, folder, frames - 1).substr(dir.size() + 1) +
                      " with no gaps)");
    HOTRACK_RETURN_IF_ERROR(usable);  // a directory, FIFO, link loop, no permission
  }
  const std::int64_t found = countFrameFiles(dir + "/" + folder);
  if (found != frames)
    return parseError(dir + "/" + folder + "/: holds " + std::to_string(found) +
                      " numbered frame files but sequence.yaml says frames: " +
                      std::to_string(frames));
  return Status();
}

// Whether the frame folder `name` is in the sequence. Absent is fine unless required; anything
// else there that is not a readable folder is an error naming it.
Status checkFolder(const std::string& dir, const std::string& name, bool required, bool* present) {
  const std::string path = dir + "/" + name;
  *present = false;
  std::error_code ec;
  if (!internal::pathExists(path)) {
    if (required) return notFound(path + "/: folder not found (" + name + " images are required)");
    return Status();
  }
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found)
    return notFound(path + ": a symbolic link to a missing folder");
  if (ec) {
    if (ec == std::errc::too_many_symbolic_link_levels)
      return ioError(path + ": symbolic link loop (too many levels of symbolic links)");
    return ioError(path + ": cannot be read (" + ec.message() + ")");
  }
  if (status.type() != fs::file_type::directory)
    return ioError(path + ": is not a folder (" + name + "/ holds the frame PNGs)");
  *present = true;
  return Status();
}

}  // namespace

struct ImageSequenceSource::Impl {
  std::string dir;
  SequenceInfo info;
  bool has_color = false;
  bool has_labels = false;
  bool has_groundtruth = false;
  std::int64_t cursor = 0;
};

ImageSequenceSource::ImageSequenceSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ImageSequenceSource::~ImageSequenceSource() = default;

Expected<std::unique_ptr<ImageSequenceSource>> ImageSequenceSource::open(const std::string& dir) {
  auto info = readSequenceInfo(dir);
  if (!info) return info.status();
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  impl->info = *info;
  bool has_depth = false;
  HOTRACK_RETURN_IF_ERROR(checkFolder(dir, "depth", /*required=*/true, &has_depth));
  HOTRACK_RETURN_IF_ERROR(checkNumbering(dir, "depth", info->frames));
  HOTRACK_RETURN_IF_ERROR(checkFolder(dir, "color", /*required=*/false, &impl->has_color));
  if (impl->has_color) HOTRACK_RETURN_IF_ERROR(checkNumbering(dir, "color", info->frames));
  // The object is found by its colour: a colour range with no colour images would fail every
  // frame at track() instead of here (issue 21 defect 8).
  if (info->has_hsv && !impl->has_color) {
    return invalidArgument(dir + "/sequence.yaml: object.hsv_low and hsv_high are given but " +
                           dir + "/color/ is missing: the object is found by its colour; add "
                           "the colour images or remove the colour range");
  }
  HOTRACK_RETURN_IF_ERROR(checkFolder(dir, "labels", /*required=*/false, &impl->has_labels));
  if (impl->has_labels) HOTRACK_RETURN_IF_ERROR(checkNumbering(dir, "labels", info->frames));
  // groundtruth.csv is optional, but one that is there and cannot be read (a directory, a FIFO,
  // no permission) is an error, not "no ground truth": an evaluation would silently have none.
  const std::string groundtruth = dir + "/groundtruth.csv";
  impl->has_groundtruth = internal::pathExists(groundtruth);
  if (impl->has_groundtruth)
    HOTRACK_RETURN_IF_ERROR(internal::checkReadableFile(groundtruth, "ground-truth file"));
  return std::unique_ptr<ImageSequenceSource>(new ImageSequenceSource(std::move(impl)));
}

Status ImageSequenceSource::read(std::int64_t index, RgbdFrame* frame) const {
  if (frame == nullptr) return invalidArgument("read: frame is null");
  if (index < 0 || index >= impl_->info.frames)
    return invalidArgument(impl_->dir + ": frame " + std::to_string(index) +
                           " is out of range (the sequence has " +
                           std::to_string(impl_->info.frames) + " frames)");
  const CameraIntrinsics& camera = impl_->info.camera;
  cv::Mat depth, color;
  HOTRACK_RETURN_IF_ERROR(readImage(sequenceFramePath(impl_->dir, "depth", index), CV_16UC1,
                                    "16-bit unsigned, 1 channel", camera, &depth));
  if (impl_->has_color)
    HOTRACK_RETURN_IF_ERROR(readImage(sequenceFramePath(impl_->dir, "color", index), CV_8UC3,
                                      "8-bit unsigned, 3 channel(s) (BGR)", camera, &color));
  frame->resize(camera.width, camera.height, impl_->has_color);
  std::memcpy(frame->depthData(), depth.ptr(), depth.total() * depth.elemSize());
  if (impl_->has_color) std::memcpy(frame->colorData(), color.ptr(), color.total() * 3);
  frame->depth_scale_mm = impl_->info.depth_scale_mm;
  frame->timestamp_s = static_cast<double>(index) / impl_->info.fps;
  frame->index = index;
  return Status();
}

Status ImageSequenceSource::next(RgbdFrame* frame) {
  if (impl_->cursor >= impl_->info.frames)
    return endOfStream(impl_->dir + ": end of sequence after " +
                       std::to_string(impl_->info.frames) + " frames");
  Status status = read(impl_->cursor, frame);
  ++impl_->cursor;  // an unreadable frame is skipped, so the caller can go on past it
  return status;
}

Status ImageSequenceSource::readLabels(std::int64_t index, std::vector<std::uint8_t>* labels) const {
  if (!impl_->has_labels) return notFound(impl_->dir + "/labels/: the sequence has no labels");
  if (labels == nullptr) return invalidArgument("readLabels: labels is null");
  if (index < 0 || index >= impl_->info.frames)
    return invalidArgument(impl_->dir + ": frame " + std::to_string(index) + " is out of range");
  const std::string path = sequenceFramePath(impl_->dir, "labels", index);
  cv::Mat image;
  HOTRACK_RETURN_IF_ERROR(
      readImage(path, CV_8UC1, "8-bit unsigned, 1 channel", impl_->info.camera, &image));
  double max_value = 0;
  cv::Point where;
  cv::minMaxLoc(image, nullptr, &max_value, nullptr, &where);
  if (max_value >= kNumPartLabels)
    return parseError(path + ": pixel (" + std::to_string(where.x) + ", " +
                      std::to_string(where.y) + ") has label " +
                      std::to_string(static_cast<int>(max_value)) + ", labels are 0 to " +
                      std::to_string(kNumPartLabels - 1));
  labels->assign(image.datastart, image.dataend);
  return Status();
}

Status ImageSequenceSource::seek(std::int64_t index) {
  if (index < 0 || index > impl_->info.frames)
    return invalidArgument(impl_->dir + ": cannot seek to frame " + std::to_string(index));
  impl_->cursor = index;
  return Status();
}

CameraIntrinsics ImageSequenceSource::intrinsics() const { return impl_->info.camera; }
const SequenceInfo& ImageSequenceSource::info() const { return impl_->info; }
const std::string& ImageSequenceSource::directory() const { return impl_->dir; }
std::int64_t ImageSequenceSource::frameCount() const { return impl_->info.frames; }
bool ImageSequenceSource::hasColor() const { return impl_->has_color; }
bool ImageSequenceSource::hasLabels() const { return impl_->has_labels; }
bool ImageSequenceSource::hasGroundTruth() const { return impl_->has_groundtruth; }

Expected<PointTable> ImageSequenceSource::readGroundTruth() const {
  const std::string path = impl_->dir + "/groundtruth.csv";
  if (!impl_->has_groundtruth) return notFound(path + ": the sequence has no ground truth");
  auto table = readPointTable(path);
  if (!table) return table.status();
  for (const AnnotatedPoints& row : table->rows) {
    if (row.frame >= impl_->info.frames)
      return parseError(path + ": row for frame " + std::to_string(row.frame) +
                        " but the sequence has " + std::to_string(impl_->info.frames) + " frames");
  }
  return table;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
