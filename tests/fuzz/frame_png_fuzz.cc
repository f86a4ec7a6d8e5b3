// libFuzzer target for the frame readers of ImageSequenceSource (hotrack/sequence.h,
// src/io/image_sequence_source.cc): the PNG header check (src/io/png_header.cc) and the read
// path around OpenCV's decoder, for depth (16-bit grey), colour (8-bit BGR) and labels (8-bit
// grey, values below kNumPartLabels). The input's first byte picks the file (its value mod 3:
// depth/, color/, labels/); the rest is that file's bytes, in a one-frame 16x12 sequence whose
// other files are valid.
//
// Every read must give an error naming the file, or an image of the camera's size (labels in
// range); a file whose header does not parse must fail with the header's own error, and one
// whose header gives another size than the camera must be refused before it is decoded (the
// error is the header's, not the decoder's). Run with -malloc_limit_mb=64 (as the ctest does):
// nothing the reader does for a 16x12 frame needs a large allocation, so a header that made
// OpenCV allocate its claimed size would be reported as an out-of-memory crash. No crash,
// leak, out-of-bounds access or undefined behaviour (ASan and UBSan) in our code; OpenCV and
// libpng are not instrumented, so the fuzzer is guided by our code's coverage only.
//
// Each input is tried three times: as it is, "resealed" (the IHDR chunk's CRC recomputed: a
// random mutation almost never keeps it right, and without it the fuzzer would hardly ever get
// past the header check), and resealed with the camera's width and height written into the
// header (so that mutated pixel data reaches the decoder and the checks after it).
//
// Build (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON ..., then
//   cmake --build <dir> --target frame_png_fuzz
//   <dir>/tests/frame_png_fuzz -max_total_time=300 -timeout=10 -max_len=4096 \
//       -malloc_limit_mb=64 <scratch corpus dir> tests/fuzz/corpus/frame_png
// (the first directory collects new inputs; the committed seed corpus is only read).
#include <hotrack/frame.h>
#include <hotrack/scene.h>
#include <hotrack/sequence.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "io/png_header.h"

namespace {

using hotrack::Status;
using Bytes = std::vector<std::uint8_t>;

constexpr int kWidth = 16;
constexpr int kHeight = 12;
const char* const kFolders[3] = {"depth", "color", "labels"};

struct Sequence {
  std::string dir;
  std::unique_ptr<hotrack::ImageSequenceSource> source;
  std::array<std::string, 3> paths;
  std::array<Bytes, 3> valid;  // each file as SequenceWriter wrote it
  int dirty = -1;              // the file that holds fuzz bytes now, or -1
};

Bytes readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Sequence& sequence() {
  static Sequence* s = [] {
    auto* seq = new Sequence;
    seq->dir = hotrack_fuzz::scratchDir() + "/frames";
    hotrack::SequenceInfo info;
    info.camera.width = kWidth;
    info.camera.height = kHeight;
    info.camera.fx = info.camera.fy = 12;
    info.camera.cx = kWidth / 2.0;
    info.camera.cy = kHeight / 2.0;
    auto writer = hotrack::SequenceWriter::create(seq->dir, info);
    if (!writer.ok()) hotrack_fuzz::fail("cannot create the sequence", writer.status().toString());
    hotrack::RgbdFrame frame;
    frame.resize(kWidth, kHeight, true);
    std::vector<std::uint8_t> labels(kWidth * kHeight);
    for (int i = 0; i < kWidth * kHeight; ++i) {
      frame.depthData()[i] = std::uint16_t(400 + 7 * i);
      for (int c = 0; c < 3; ++c) frame.colorData()[3 * i + c] = std::uint8_t(i * (c + 1));
      labels[std::size_t(i)] = std::uint8_t(i % hotrack::kNumPartLabels);
    }
    Status st = (*writer)->write(frame.view(), labels.data());
    if (st.ok()) st = (*writer)->finish();
    if (!st.ok()) hotrack_fuzz::fail("cannot write the sequence", st.toString());
    auto source = hotrack::ImageSequenceSource::open(seq->dir);
    if (!source.ok()) hotrack_fuzz::fail("cannot open the sequence", source.status().toString());
    seq->source = std::move(source).value();
    for (int f = 0; f < 3; ++f) {
      seq->paths[std::size_t(f)] = hotrack::sequenceFramePath(seq->dir, kFolders[f], 0);
      seq->valid[std::size_t(f)] = readBytes(seq->paths[std::size_t(f)]);
      if (seq->valid[std::size_t(f)].size() < hotrack::internal::kPngHeaderBytes)
        hotrack_fuzz::fail("the written PNG is too short", seq->paths[std::size_t(f)]);
    }
    return seq;
  }();
  return *s;
}

void putBigEndian32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (24 - 8 * i));
}

// Recomputes the CRC of the 13-byte chunk at offset 8 (the IHDR's place).
void reseal(Bytes* png) {
  putBigEndian32(png->data() + 29, hotrack::internal::pngCrc32(png->data() + 12, 17));
}

// Reads file `which` (0 depth, 1 colour, 2 labels) holding `png`, and checks the outcome.
void readAndCheck(int which, const Bytes& png) {
  Sequence& s = sequence();
  if (s.dirty >= 0 && s.dirty != which)
    hotrack_fuzz::writeFile(s.paths[std::size_t(s.dirty)], s.valid[std::size_t(s.dirty)].data(),
                            s.valid[std::size_t(s.dirty)].size());
  const std::string& path = s.paths[std::size_t(which)];
  hotrack_fuzz::writeFile(path, png.data(), png.size());
  s.dirty = which;

  const hotrack::Expected<hotrack::internal::PngHeader> header =
      hotrack::internal::parsePngHeader(png.data(), png.size(), path);
  if (header.ok()) {
    (void)header->describe();
    if (header->channels() < 1 || header->channels() > 4)
      hotrack_fuzz::fail("a header with an impossible channel count");
  }

  Status st;
  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  if (which < 2) {
    st = s.source->read(0, &frame);
  } else {
    st = s.source->readLabels(0, &labels);
  }
  if (st.ok()) {
    if (!header.ok()) hotrack_fuzz::fail("a file whose header does not parse was read", path);
    if (header->width != kWidth || header->height != kHeight)
      hotrack_fuzz::fail("a file whose header gives another size was read", path);
    if (which < 2) {
      if (frame.width() != kWidth || frame.height() != kHeight || !frame.hasColor())
        hotrack_fuzz::fail("a frame of the wrong size or without colour", path);
    } else {
      if (labels.size() != std::size_t(kWidth * kHeight))
        hotrack_fuzz::fail("labels of the wrong size", path);
      for (std::uint8_t l : labels)
        if (l >= hotrack::kNumPartLabels) hotrack_fuzz::fail("a label out of range", path);
    }
    return;
  }
  if (!hotrack_fuzz::messageStartsWith(st, path))
    hotrack_fuzz::fail("the error does not name the file", st.toString());
  if (st.code() != hotrack::StatusCode::kParseError)
    hotrack_fuzz::fail("an error other than a parse error", st.toString());
  if (!header.ok()) {
    if (st.message() != header.status().message())
      hotrack_fuzz::fail("a bad header gave another error than the header's",
                         st.toString() + " / " + header.status().toString());
  } else if (header->width != kWidth || header->height != kHeight) {
    // Refused from the header, never handed to the decoder.
    if (st.message().find("cannot decode image (") != std::string::npos)
      hotrack_fuzz::fail("a file of another size reached the decoder", st.toString());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int which = data[0] % 3;
  Bytes png(data + 1, data + size);
  readAndCheck(which, png);
  if (png.size() < hotrack::internal::kPngHeaderBytes) return 0;
  reseal(&png);
  readAndCheck(which, png);
  putBigEndian32(png.data() + 16, kWidth);
  putBigEndian32(png.data() + 20, kHeight);
  reseal(&png);
  readAndCheck(which, png);
  return 0;
}
