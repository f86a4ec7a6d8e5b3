// libFuzzer target for the forest file loader (forest/forest_io.h): any bytes must give an
// error or a forest that passes checkForest and serialises back to the same bytes (for a
// version-1 input: to the version-2 file of the same forest, which less its frame field is
// the input), with no crash, leak, out-of-bounds read or undefined behaviour (built with ASan
// and UBSan).
//
// Each input is parsed twice: as it is, and "resealed" (its size field set to its length and
// its CRC recomputed), because a random mutation almost never keeps the checksum right, and
// without the second parse the fuzzer would hardly ever reach the content checks.
//
// Build (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON ..., then
//   cmake --build <dir> --target forest_loader_fuzz
//   <dir>/tests/forest_loader_fuzz -max_total_time=120 -max_len=4096 \
//       <scratch corpus dir> tests/forest/fuzz/corpus
// (the first directory collects new inputs; the committed seed corpus is only read).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "forest/forest_io.h"

namespace {

using hotrack::internal::Forest;

void putU32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}

// Version 2's bytes as version 1 has them: without the frame field at 64 (which must be 0),
// version 1, and the size and CRC of the shorter file.
void toVersion1(std::vector<std::uint8_t>* b) {
  constexpr std::size_t kFrameAt = 64;
  if (b->size() < kFrameAt + 8 || (*b)[kFrameAt] != 0) std::abort();
  b->erase(b->begin() + kFrameAt, b->begin() + kFrameAt + 4);
  putU32(b->data() + 8, 1);
  putU32(b->data() + 16, std::uint32_t(b->size()));
  putU32(b->data() + 20, std::uint32_t(std::uint64_t(b->size()) >> 32));
  putU32(b->data() + b->size() - 4, hotrack::internal::crc32(b->data(), b->size() - 4));
}

void check(const std::uint8_t* data, std::size_t size) {
  const hotrack::Expected<Forest> forest = hotrack::internal::parseForest(data, size, "fuzz input");
  if (forest.ok()) {
    // The loader's promise: what it accepts is valid, and the format is canonical.
    if (!hotrack::internal::checkForest(*forest).empty()) std::abort();
    std::vector<std::uint8_t> again = hotrack::internal::serialiseForest(*forest);
    if (data[8] == 1) {  // an accepted file is at least a header long: a version-1 file
      if (forest->forearm_frame) std::abort();
      toVersion1(&again);
    }
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  } else if (forest.status().message().rfind("fuzz input: ", 0) != 0) {
    std::abort();  // every message names the file
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check(data, size);
  if (size < 28) return 0;  // no room for the size field and a checksum
  std::vector<std::uint8_t> resealed(data, data + size);
  putU32(resealed.data() + 16, std::uint32_t(size));  // the u64 size field, little-endian
  putU32(resealed.data() + 20, std::uint32_t(std::uint64_t(size) >> 32));
  putU32(resealed.data() + size - 4, hotrack::internal::crc32(resealed.data(), size - 4));
  check(resealed.data(), size);
  return 0;
}
