// libFuzzer target for the sequence description reader, readSequenceInfo (hotrack/sequence.h,
// src/io/sequence_info.cc, with the guarded YAML reading of src/io/checked_yaml.cc): the input
// is the whole of a sequence directory's sequence.yaml (YAML, or JSON when it starts with '{').
// Any bytes must give a parse error whose message starts with the file's path, or a
// SequenceInfo that passes validate() and that writeSequenceInfo writes and readSequenceInfo
// reads back unchanged — with no crash, stack overflow, leak, out-of-bounds access or undefined
// behaviour (ASan and UBSan).
//
// There is no parse-from-memory entry point for sequence.yaml, so each input is written to a
// scratch directory (fuzz_support.h: under $TMPDIR, else /dev/shm; one per process) and read
// from there.
//
// Build (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON ..., then
//   cmake --build <dir> --target sequence_info_fuzz
//   <dir>/tests/sequence_info_fuzz -max_total_time=300 -timeout=10 -max_len=4096 \
//       <scratch corpus dir> tests/fuzz/corpus/sequence_info
// (the first directory collects new inputs; the committed seed corpus is only read).
#include <hotrack/sequence.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"

namespace {

using hotrack::SequenceInfo;

std::string describe(const SequenceInfo& s) {
  return "fps " + std::to_string(s.fps) + ", depth_scale_mm " + std::to_string(s.depth_scale_mm) +
         ", camera " + std::to_string(s.camera.width) + "x" + std::to_string(s.camera.height) +
         ", frames " + std::to_string(s.frames);
}

bool same(const SequenceInfo& a, const SequenceInfo& b) {
  if (a.format_version != b.format_version || a.fps != b.fps ||
      a.depth_scale_mm != b.depth_scale_mm || !(a.camera == b.camera) ||
      a.hand_side != b.hand_side || a.hand_scale != b.hand_scale ||
      a.has_hand_scale != b.has_hand_scale || a.object.shape != b.object.shape ||
      a.has_hsv != b.has_hsv || a.hsv_low != b.hsv_low || a.hsv_high != b.hsv_high ||
      a.frames != b.frames)
    return false;
  for (int i = 0; i < a.object.sizeCount(); ++i)
    if (a.object.size_mm[i] != b.object.size_mm[i]) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = hotrack_fuzz::scratchSubdir("sequence");
  static const std::string again = hotrack_fuzz::scratchSubdir("written");
  const std::string path = dir + "/sequence.yaml";
  hotrack_fuzz::writeFile(path, data, size);

  const hotrack::Expected<SequenceInfo> info = hotrack::readSequenceInfo(dir);
  if (!info.ok()) {
    // The file is there and readable: whatever is wrong is its content.
    if (info.status().code() != hotrack::StatusCode::kParseError)
      hotrack_fuzz::fail("an error other than a parse error", info.status().toString());
    if (!hotrack_fuzz::messageStartsWith(info.status(), path))
      hotrack_fuzz::fail("the error does not name the file", info.status().toString());
    return 0;
  }
  // What the reader accepts is valid, and the writer keeps all of it.
  const hotrack::Status valid = info->validate();
  if (!valid.ok())
    hotrack_fuzz::fail("an accepted description does not validate", valid.toString());
  const hotrack::Status written = hotrack::writeSequenceInfo(again, *info);
  if (!written.ok())
    hotrack_fuzz::fail("an accepted description cannot be written", written.toString());
  const hotrack::Expected<SequenceInfo> reread = hotrack::readSequenceInfo(again);
  if (!reread.ok())
    hotrack_fuzz::fail("the written description cannot be read back", reread.status().toString());
  if (!same(*info, *reread))
    hotrack_fuzz::fail("the description changed on writing and reading back",
                       describe(*info) + " became " + describe(*reread));
  return 0;
}
