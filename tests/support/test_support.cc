#include "support/test_support.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <stdexcept>

#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace hotrack_test {

TempDir::TempDir(const std::string& name) {
  static std::atomic<int> counter{0};
  path_ = std::string(HOTRACK_TEST_BINARY_DIR) + "/tests/tmp/" + name + "-" +
          std::to_string(::getpid()) + "-" + std::to_string(counter++);
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

std::string TempDir::file(const std::string& relative) const { return path_ + "/" + relative; }

void writeTextFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace {
// CRC-32 of PNG chunks, written here independently of the library's (src/io/png_header.cc).
std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t table[256];
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xffu] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

void putBigEndian32(std::string* bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) (*bytes)[at + std::size_t(i)] = char((v >> (24 - 8 * i)) & 0xffu);
}
}  // namespace

void patchPngSize(const std::string& path, std::uint32_t width, std::uint32_t height,
                  bool fix_crc) {
  std::string bytes = readTextFile(path);
  // Signature (8 bytes), IHDR length (4), "IHDR" (4), width (4), height (4), 5 more bytes, CRC.
  if (bytes.size() < 33 || bytes.compare(1, 3, "PNG") != 0 || bytes.compare(12, 4, "IHDR") != 0)
    throw std::runtime_error("patchPngSize: " + path + " is not a PNG");
  putBigEndian32(&bytes, 16, width);
  putBigEndian32(&bytes, 20, height);
  if (fix_crc) putBigEndian32(&bytes, 29, crc32(bytes.substr(12, 17)));
  writeTextFile(path, bytes);
}

}  // namespace hotrack_test

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace hotrack_test {

namespace {

void replaceInFile(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = readTextFile(path);
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("replaceInFile: '" + from + "' not in " + path);
  text.replace(at, from.size(), to);
  writeTextFile(path, text);
}

// Removes the whole line that contains `needle` (and, for a map, nothing else).
void removeLineWith(const std::string& path, const std::string& needle) {
  std::istringstream in(readTextFile(path));
  std::string out, line;
  bool removed = false;
  while (std::getline(in, line)) {
    if (!removed && line.find(needle) != std::string::npos) {
      removed = true;
      continue;
    }
    out += line + "\n";
  }
  if (!removed) throw std::runtime_error("removeLineWith: '" + needle + "' not in " + path);
  writeTextFile(path, out);
}

void writeImage(const std::string& path, const cv::Mat& image) { cv::imwrite(path, image); }

}  // namespace

hotrack::SequenceInfo testSequenceInfo(const TestSequenceOptions& options) {
  hotrack::SequenceInfo info;
  info.fps = 30;
  info.depth_scale_mm = 1;
  info.camera.width = options.width;
  info.camera.height = options.height;
  info.camera.fx = 40;
  info.camera.fy = 41;
  info.camera.cx = options.width / 2.0;
  info.camera.cy = options.height / 2.0;
  info.hand_side = hotrack::HandSide::kLeft;
  info.hand_scale = 1.1;
  info.object.shape = hotrack::ObjectShape::kBox;
  info.object.size_mm = Eigen::Vector3d(60, 40, 100);
  info.has_hsv = options.color;  // a colour range needs the colour images
  info.hsv_low = {100, 120, 60};
  info.hsv_high = {130, 255, 255};
  return info;
}

hotrack::Status writeTestSequence(const std::string& dir, const TestSequenceOptions& options) {
  auto writer = hotrack::SequenceWriter::create(dir, testSequenceInfo(options));
  if (!writer) return writer.status();
  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels(std::size_t(options.width) * options.height);
  hotrack::PointTable truth;
  for (int i = 0; i < options.frames; ++i) {
    frame.resize(options.width, options.height, options.color);
    for (int y = 0; y < options.height; ++y) {
      for (int x = 0; x < options.width; ++x) {
        const std::size_t p = std::size_t(y) * options.width + x;
        frame.depthData()[p] = static_cast<std::uint16_t>(500 + x + 10 * y + 100 * i);
        if (options.color) {
          frame.colorData()[3 * p + 0] = static_cast<std::uint8_t>(x);
          frame.colorData()[3 * p + 1] = static_cast<std::uint8_t>(y);
          frame.colorData()[3 * p + 2] = static_cast<std::uint8_t>(i);
        }
        labels[p] = static_cast<std::uint8_t>((x + y) % 9);
      }
    }
    frame.index = i;
    hotrack::Status status =
        (*writer)->write(frame.view(), options.labels ? labels.data() : nullptr);
    if (!status.ok()) return status;
    hotrack::AnnotatedPoints row;
    row.frame = i;
    row.fingertips[0] = Eigen::Vector3d(1.5 + i, -2.25, 400.125);
    row.corners[0] = Eigen::Vector3d(10, 20, 500 + i);
    truth.rows.push_back(row);
  }
  if (options.groundtruth) (*writer)->setGroundTruth(truth);
  return (*writer)->finish();
}

std::vector<BrokenSequenceCase> brokenSequenceCases() {
  auto yaml = [](const std::string& dir) { return dir + "/sequence.yaml"; };
  auto gt = [](const std::string& dir) { return dir + "/groundtruth.csv"; };
  std::vector<BrokenSequenceCase> cases = {
      {"missing_sequence_yaml", [=](const std::string& d) { fs::remove(yaml(d)); },
       "sequence.yaml: file not found"},
      {"missing_directory", [](const std::string& d) { fs::remove_all(d); },
       "no such sequence directory"},
      {"wrong_format_version",
       [=](const std::string& d) { replaceInFile(yaml(d), "format_version: 1", "format_version: 2"); },
       "'format_version'"},
      {"missing_fps", [=](const std::string& d) { removeLineWith(yaml(d), "fps:"); },
       "key 'fps' is missing"},
      {"missing_camera_fx", [=](const std::string& d) { removeLineWith(yaml(d), "fx:"); },
       "key 'camera.fx' is missing"},
      {"missing_frames", [=](const std::string& d) { removeLineWith(yaml(d), "frames:"); },
       "key 'frames' is missing"},
      {"missing_hand_side", [=](const std::string& d) { removeLineWith(yaml(d), "side:"); },
       "key 'hand.side' is missing"},
      {"text_for_number",
       [=](const std::string& d) { replaceInFile(yaml(d), "fps: 30.", "fps: fast"); },
       "key 'fps' must be a number"},
      {"bad_hand_side",
       [=](const std::string& d) { replaceInFile(yaml(d), "side: left", "side: middle"); },
       "hand.side"},
      {"negative_fx",
       [=](const std::string& d) { replaceInFile(yaml(d), "fx: 40.", "fx: -40."); }, "camera.fx"},
      {"malformed_yaml",
       [=](const std::string& d) { writeTextFile(yaml(d), "%YAML:1.0\n---\ncamera: [ {\n"); },
       "sequence.yaml"},
      {"garbage_yaml",
       [=](const std::string& d) { writeTextFile(yaml(d), std::string("\x01\x02\xff\xfe garbage", 12)); },
       "sequence.yaml"},
      {"empty_yaml", [=](const std::string& d) { writeTextFile(yaml(d), ""); }, "sequence.yaml"},
      // OpenCV's parser recurses per level: without the guard this overflows the stack.
      {"deeply_nested_yaml",
       [=](const std::string& d) {
         std::string text = "%YAML:1.0\n---\n";
         for (int i = 0; i < 200000; ++i) text += "a: ";
         writeTextFile(yaml(d), text + "1\n");
       },
       "nested too deep"},
      // OpenCV reads integers into 32 bits and wraps: 4294967300 would read as 4.
      {"oversized_integer",
       [=](const std::string& d) { replaceInFile(yaml(d), "frames: 4", "frames: 4294967300"); },
       "integer 4294967300 does not fit 32 bits"},
      {"deeply_nested_json",
       [=](const std::string& d) {
         fs::remove(yaml(d));
         writeTextFile(d + "/sequence.json", std::string(100000, '[') + std::string(100000, ']'));
       },
       "nested more than 64 brackets deep"},
      {"depth_wrong_size",
       [](const std::string& d) {
         writeImage(hotrack::sequenceFramePath(d, "depth", 2), cv::Mat(10, 10, CV_16UC1, cv::Scalar(500)));
       },
       "depth/000002.png: image is 10x10"},
      {"depth_8bit",
       [](const std::string& d) {
         writeImage(hotrack::sequenceFramePath(d, "depth", 1), cv::Mat(24, 32, CV_8UC1, cv::Scalar(50)));
       },
       "depth/000001.png: image is 8-bit unsigned, 1 channel(s)"},
      {"depth_3_channels",
       [](const std::string& d) {
         writeImage(hotrack::sequenceFramePath(d, "depth", 0), cv::Mat(24, 32, CV_16UC3, cv::Scalar(500, 1, 1)));
       },
       "depth/000000.png: image is 16-bit unsigned, 3 channel(s)"},
      {"depth_corrupt",
       [](const std::string& d) { writeTextFile(hotrack::sequenceFramePath(d, "depth", 3), "not a png"); },
       "depth/000003.png: cannot decode image"},
      {"depth_truncated",
       [](const std::string& d) {
         const std::string p = hotrack::sequenceFramePath(d, "depth", 1);
         const std::string bytes = readTextFile(p);
         writeTextFile(p, bytes.substr(0, bytes.size() / 2));
       },
       "depth/000001.png: cannot decode image"},
      // The header claims 30000 x 30000 at 16 bits (1.8 GB decoded) in a file of a few hundred
      // bytes: refused from the header, before anything is decoded or allocated.
      {"depth_header_claims_huge_image",
       [](const std::string& d) {
         patchPngSize(hotrack::sequenceFramePath(d, "depth", 2), 30000, 30000, /*fix_crc=*/true);
       },
       "depth/000002.png: image is 30000x30000 (PNG header), sequence.yaml says camera 32x24"},
      {"labels_header_claims_huge_image",
       [](const std::string& d) {
         patchPngSize(hotrack::sequenceFramePath(d, "labels", 1), 32, 30000, /*fix_crc=*/true);
       },
       "labels/000001.png: image is 32x30000 (PNG header), sequence.yaml says camera 32x24"},
      {"depth_header_with_a_wrong_crc",
       [](const std::string& d) {
         patchPngSize(hotrack::sequenceFramePath(d, "depth", 0), 30000, 30000, /*fix_crc=*/false);
       },
       "depth/000000.png: cannot decode image: the IHDR chunk's CRC does not match"},
      {"depth_truncated_in_the_header",
       [](const std::string& d) {
         const std::string p = hotrack::sequenceFramePath(d, "depth", 3);
         writeTextFile(p, readTextFile(p).substr(0, 20));
       },
       "depth/000003.png: cannot decode image: truncated (20 bytes"},
      {"color_is_a_jpeg",
       [](const std::string& d) {
         std::vector<std::uint8_t> jpeg;
         cv::imencode(".jpg", cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3)), jpeg);
         writeTextFile(hotrack::sequenceFramePath(d, "color", 2),
                       std::string(jpeg.begin(), jpeg.end()));
       },
       "color/000002.png: cannot decode image: not a PNG file"},
      {"depth_frame_is_a_directory",
       [](const std::string& d) {
         const std::string p = hotrack::sequenceFramePath(d, "depth", 1);
         fs::remove(p);
         fs::create_directory(p);
       },
       "depth/000001.png: is a directory, not a file"},
      {"depth_frame_is_a_fifo",
       [](const std::string& d) {
         const std::string p = hotrack::sequenceFramePath(d, "depth", 1);
         fs::remove(p);
         if (::mkfifo(p.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + p);
       },
       "depth/000001.png: is a FIFO (named pipe), not a regular file"},
      {"depth_frame_is_a_symlink_loop",
       [](const std::string& d) {
         const std::string p = hotrack::sequenceFramePath(d, "depth", 2);
         fs::remove(p);
         fs::create_symlink("000002.png", p);
       },
       "depth/000002.png: symbolic link loop"},
      {"color_folder_is_a_file",
       [](const std::string& d) {
         fs::remove_all(d + "/color");
         writeTextFile(d + "/color", "not a folder");
       },
       "/color: is not a folder"},
      {"sequence_yaml_is_a_directory",
       [=](const std::string& d) {
         fs::remove(yaml(d));
         fs::create_directory(yaml(d));
       },
       "sequence.yaml: is a directory, not a sequence description"},
      {"sequence_yaml_is_a_fifo",
       [=](const std::string& d) {
         fs::remove(yaml(d));
         if (::mkfifo(yaml(d).c_str(), 0600) != 0) throw std::runtime_error("mkfifo");
       },
       "sequence.yaml: is a FIFO (named pipe), not a regular file"},
      {"sequence_yaml_is_a_symlink_loop",
       [=](const std::string& d) {
         fs::remove(yaml(d));
         fs::create_symlink("sequence.yaml", yaml(d));
       },
       "sequence.yaml: symbolic link loop"},
      {"groundtruth_is_a_directory",
       [=](const std::string& d) {
         fs::remove(gt(d));
         fs::create_directory(gt(d));
       },
       "groundtruth.csv: is a directory, not a ground-truth file"},
      {"groundtruth_is_a_fifo",
       [=](const std::string& d) {
         fs::remove(gt(d));
         if (::mkfifo(gt(d).c_str(), 0600) != 0) throw std::runtime_error("mkfifo");
       },
       "groundtruth.csv: is a FIFO (named pipe), not a regular file"},
      // 2^31 - 1 fits 32 bits (so the YAML guard passes it) but is no plausible frame count.
      {"frames_beyond_the_range",
       [=](const std::string& d) { replaceInFile(yaml(d), "frames: 4", "frames: 2147483647"); },
       "key 'frames' is 2147483647: must be 0 to 100000000"},
      {"object_size_beyond_the_range",
       [=](const std::string& d) { replaceInFile(yaml(d), "60.", "1e300"); },
       "object.size_mm[0] = 1e+300 for a box: must be a positive length in mm, at most 1e6"},
      {"gap_in_numbering",
       [](const std::string& d) { fs::remove(hotrack::sequenceFramePath(d, "depth", 2)); },
       "depth/000002.png: file not found"},
      {"more_files_than_frames",
       [](const std::string& d) {
         fs::copy_file(hotrack::sequenceFramePath(d, "depth", 0), hotrack::sequenceFramePath(d, "depth", 4));
       },
       "holds 5 numbered frame files but sequence.yaml says frames: 4"},
      {"missing_depth_folder", [](const std::string& d) { fs::remove_all(d + "/depth"); },
       "depth/: folder not found"},
      {"color_missing_frame",
       [](const std::string& d) { fs::remove(hotrack::sequenceFramePath(d, "color", 3)); },
       "color/000003.png: file not found"},
      {"color_one_channel",
       [](const std::string& d) {
         writeImage(hotrack::sequenceFramePath(d, "color", 1), cv::Mat(24, 32, CV_8UC1, cv::Scalar(5)));
       },
       "color/000001.png: image is 8-bit unsigned, 1 channel(s)"},
      {"label_out_of_range",
       [](const std::string& d) {
         writeImage(hotrack::sequenceFramePath(d, "labels", 2), cv::Mat(24, 32, CV_8UC1, cv::Scalar(12)));
       },
       "labels/000002.png: pixel (0, 0) has label 12"},
      {"groundtruth_short_row",
       [=](const std::string& d) {
         std::string text = readTextFile(gt(d));
         const auto line3 = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);
         writeTextFile(gt(d), text.substr(0, line3) + "\n2,1,2\n");
       },
       "groundtruth.csv line 4: 3 cells, the header has 25"},
      {"groundtruth_bad_number",
       [=](const std::string& d) { replaceInFile(gt(d), "400.125", "4o0.125"); },
       "column 'thumb_z': '4o0.125' is not a finite number"},
      {"groundtruth_partial_point",
       [=](const std::string& d) { replaceInFile(gt(d), "-2.250,400.125", "-2.250,"); },
       "point 'thumb' has 2 of x, y, z filled"},
      {"groundtruth_missing_column",
       [=](const std::string& d) { replaceInFile(gt(d), "c2_z", "c2_w"); },
       "missing column 'c2_z'"},
      {"groundtruth_frame_out_of_order",
       [=](const std::string& d) { replaceInFile(gt(d), "\n2,", "\n0,"); },
       "frame 0 does not follow frame 1"},
      {"groundtruth_frame_beyond_sequence",
       [=](const std::string& d) { replaceInFile(gt(d), "\n3,", "\n9,"); },
       "row for frame 9 but the sequence has 4 frames"},
      {"groundtruth_empty", [=](const std::string& d) { writeTextFile(gt(d), ""); },
       "groundtruth.csv: file is empty"},
  };
  return cases;
}

}  // namespace hotrack_test
