// A FrameSource over a sequence directory in the on-disk format.
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hotrack/sequence.h"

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

// Reads one PNG and checks its type and size; errors name the file.
Status readImage(const std::string& path, int expected_type, const char* expected_text,
                 const CameraIntrinsics& camera, cv::Mat* image) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return notFound(path + ": file not found");
  try {
    *image = cv::imread(path, cv::IMREAD_UNCHANGED);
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
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      return notFound(path + ": file not found (frames are numbered 000000 to " +
                      sequenceFramePath(dir, folder, frames - 1).substr(dir.size() + 1) +
                      " with no gaps)");
  }
  const std::int64_t found = countFrameFiles(dir + "/" + folder);
  if (found != frames)
    return parseError(dir + "/" + folder + "/: holds " + std::to_string(found) +
                      " numbered frame files but sequence.yaml says frames: " +
                      std::to_string(frames));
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
  std::error_code ec;
  if (!fs::is_directory(dir + "/depth", ec))
    return notFound(dir + "/depth/: folder not found (depth images are required)");
  HOTRACK_RETURN_IF_ERROR(checkNumbering(dir, "depth", info->frames));
  impl->has_color = fs::is_directory(dir + "/color", ec);
  if (impl->has_color) HOTRACK_RETURN_IF_ERROR(checkNumbering(dir, "color", info->frames));
  impl->has_labels = fs::is_directory(dir + "/labels", ec);
  if (impl->has_labels) HOTRACK_RETURN_IF_ERROR(checkNumbering(dir, "labels", info->frames));
  impl->has_groundtruth = fs::is_regular_file(dir + "/groundtruth.csv", ec);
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
