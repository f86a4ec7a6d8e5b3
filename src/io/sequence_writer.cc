// Writing a sequence in the on-disk format, frame by frame.
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hotrack/sequence.h"

namespace fs = std::filesystem;

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {
Status writePng(const std::string& path, const cv::Mat& image) {
  try {
    if (!cv::imwrite(path, image)) return ioError(path + ": cannot write image");
  } catch (const cv::Exception& e) {
    return ioError(path + ": cannot write image (" + e.msg + ")");
  }
  return Status();
}
}  // namespace

struct SequenceWriter::Impl {
  std::string dir;
  SequenceInfo info;
  std::int64_t frames = 0;
  bool with_color = false;
  bool with_labels = false;
  bool finished = false;
  PointTable groundtruth;
  bool has_groundtruth = false;
  cv::Mat depth_buffer;
};

SequenceWriter::SequenceWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SequenceWriter::~SequenceWriter() = default;

Expected<std::unique_ptr<SequenceWriter>> SequenceWriter::create(const std::string& dir,
                                                                 const SequenceInfo& info) {
  SequenceInfo checked = info;
  checked.frames = 0;
  HOTRACK_RETURN_IF_ERROR(checked.validate());
  std::error_code ec;
  fs::create_directories(dir + "/depth", ec);
  if (ec) return ioError(dir + "/depth: cannot create folder (" + ec.message() + ")");
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  impl->info = checked;
  return std::unique_ptr<SequenceWriter>(new SequenceWriter(std::move(impl)));
}

Status SequenceWriter::write(const RgbdFrameView& frame, const std::uint8_t* labels) {
  Impl& s = *impl_;
  const std::string where = s.dir + " frame " + std::to_string(s.frames);
  if (s.finished) return Status(StatusCode::kFailedPrecondition, where + ": writer is finished");
  Status valid = frame.validate(s.info.camera.width, s.info.camera.height);
  if (!valid.ok()) return valid.withContext(where);
  const bool with_color = !frame.color.empty();
  const bool with_labels = labels != nullptr;
  if (s.frames == 0) {
    s.with_color = with_color;
    s.with_labels = with_labels;
    std::error_code ec;
    if (with_color) fs::create_directories(s.dir + "/color", ec);
    if (with_labels) fs::create_directories(s.dir + "/labels", ec);
    if (ec) return ioError(s.dir + ": cannot create color/ or labels/ (" + ec.message() + ")");
  } else if (with_color != s.with_color || with_labels != s.with_labels) {
    return invalidArgument(where + ": every frame must have colour (and labels) if the first did");
  }
  const int w = frame.depth.width, h = frame.depth.height;
  const cv::Mat depth(h, w, CV_16UC1, const_cast<std::uint16_t*>(frame.depth.data),
                      frame.depth.strideBytes());
  HOTRACK_RETURN_IF_ERROR(writePng(sequenceFramePath(s.dir, "depth", s.frames), depth));
  if (with_color) {
    const cv::Mat color(h, w, CV_8UC3, const_cast<std::uint8_t*>(frame.color.data),
                        frame.color.strideBytes());
    HOTRACK_RETURN_IF_ERROR(writePng(sequenceFramePath(s.dir, "color", s.frames), color));
  }
  if (with_labels) {
    const cv::Mat label_image(h, w, CV_8UC1, const_cast<std::uint8_t*>(labels));
    HOTRACK_RETURN_IF_ERROR(writePng(sequenceFramePath(s.dir, "labels", s.frames), label_image));
  }
  ++s.frames;
  return Status();
}

void SequenceWriter::setGroundTruth(PointTable table) {
  impl_->groundtruth = std::move(table);
  impl_->has_groundtruth = true;
}

Status SequenceWriter::finish() {
  Impl& s = *impl_;
  if (s.finished) return Status(StatusCode::kFailedPrecondition, s.dir + ": already finished");
  SequenceInfo info = s.info;
  info.frames = static_cast<int>(s.frames);
  HOTRACK_RETURN_IF_ERROR(writeSequenceInfo(s.dir, info));
  if (s.has_groundtruth) {
    std::int64_t previous = -1;
    for (const AnnotatedPoints& row : s.groundtruth.rows) {
      if (row.frame <= previous)
        return invalidArgument(s.dir + "/groundtruth.csv: row for frame " +
                               std::to_string(row.frame) + " does not follow frame " +
                               std::to_string(previous) + " (rows must increase)");
      previous = row.frame;
      if (row.frame >= s.frames)
        return invalidArgument(s.dir + "/groundtruth.csv: row for frame " +
                               std::to_string(row.frame) + " but " + std::to_string(s.frames) +
                               " frames were written");
    }
    HOTRACK_RETURN_IF_ERROR(writePointTable(s.dir + "/groundtruth.csv", s.groundtruth));
  }
  s.finished = true;
  return Status();
}

std::int64_t SequenceWriter::framesWritten() const { return impl_->frames; }

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
