// Tests of the forest file (forest/forest_io.h): bit-exact round trips, the documented byte
// layout (pinned by the committed fuzz seed corpus), version-1 files still loading, every
// rejection with its message, and ~20000 seeded corruptions that must each give an error or a
// valid forest, never a crash or a large allocation.
#include "forest/forest_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "support/test_support.h"

// The largest single allocation since the last reset: proves that a corrupt count is refused
// before it is used to allocate. Replacing the global operator new is allowed by the standard.
static std::atomic<std::size_t> g_largest_allocation{0};

void* operator new(std::size_t size) {
  std::size_t seen = g_largest_allocation.load(std::memory_order_relaxed);
  while (size > seen && !g_largest_allocation.compare_exchange_weak(seen, size)) {
  }
  if (void* p = std::malloc(size != 0 ? size : 1)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that this delete pairs with the malloc in the operator new above.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace {

namespace fs = std::filesystem;
using hotrack::StatusCode;
using hotrack_test::TempDir;
using namespace hotrack::internal;  // NOLINT(google-build-using-namespace): the module under test
using Bytes = std::vector<std::uint8_t>;

// ---- forests -------------------------------------------------------------------------------

float bitsToFloat(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

/// Two small part trees with values chosen to catch rounding or byte-order slips: −0, a
/// subnormal, 1/3, and a NaN with a payload in a leaf's (unused, unchecked) offset.
Forest handMadeForest() {
  Forest f;
  f.layer = ForestLayer::kParts;
  f.viewpoint = 2;
  f.provenance.seed = 0x0123456789abcdefull;
  f.provenance.images = 3000;
  f.provenance.samples = 6000000;
  f.provenance.training_set = "synth training --count 3000 --seed 7";
  DecisionTree a;  // root splits into two leaves
  a.ux = {12.5f, 0, bitsToFloat(0x7fc12345u)};
  a.uy = {-0.0f, 0, 0};
  a.vx = {1.0f / 3.0f, 0, 0};
  a.vy = {bitsToFloat(0x00000001u), 0, 0};
  a.threshold = {-40.25f, 0, 0};
  a.child = {1, -2, -1};  // leaf indices need not follow node order
  a.leaf_probs = {1, 0, 0, 0, 0, 0, 0, 0.5f, 0.25f, 0.125f, 0.0625f, 0.03125f, 0.03125f, 0};
  DecisionTree b;  // root → (split → two leaves, leaf)
  b.ux = {100, -100, 0, 0, 0};
  b.uy = {3e-3f, 250, 0, 0, 0};
  b.vx = {0, 0, 0, 0, 0};
  b.vy = {0, -7, 0, 0, 0};
  b.threshold = {10000, 0.5f, 0, 0, 0};
  b.child = {1, 3, -1, -2, -3};
  for (int l = 0; l < 3; ++l)
    for (int c = 0; c < kPartClasses; ++c) b.leaf_probs.push_back(c == l ? 0.4f : 0.1f);
  f.trees = {a, b};
  return f;
}

/// A one-tree hand–arm forest: the smallest kind of valid file.
Forest tinyForest() {
  Forest f;
  f.layer = ForestLayer::kHandArm;
  DecisionTree t;
  t.ux = t.uy = t.vx = t.vy = t.threshold = {0};
  t.child = {-1};
  t.leaf_probs = {0.25f, 0.25f, 0.5f};
  f.trees = {t};
  return f;
}

/// Random offsets in ±250 mm and thresholds in ±600 mm, from the raw engine (the standard
/// distributions differ between libraries, and the seed corpus must not).
float randomValue(std::mt19937& rng, float range) {
  return (static_cast<float>(rng() % 2000001u) / 1000000.0f - 1.0f) * range;
}

DecisionTree randomTree(std::mt19937& rng, int classes, int max_nodes) {
  DecisionTree t;
  std::vector<int> depth{0};
  int leaves = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const bool split =
        depth.size() + 2 <= std::size_t(max_nodes) && rng() % 100 < (depth[i] < 4 ? 100u : 70u);
    t.child.push_back(split ? std::int32_t(depth.size()) : -1 - leaves++);
    t.ux.push_back(split ? randomValue(rng, 250) : 0);
    t.uy.push_back(split ? randomValue(rng, 250) : 0);
    const bool unary = rng() % 4 == 0;
    t.vx.push_back(split && !unary ? randomValue(rng, 250) : 0);
    t.vy.push_back(split && !unary ? randomValue(rng, 250) : 0);
    t.threshold.push_back(split ? randomValue(rng, 600) : 0);
    if (split) depth.insert(depth.end(), 2, depth[i] + 1);
  }
  for (int l = 0; l < leaves; ++l) {
    std::vector<float> w(static_cast<std::size_t>(classes));
    float sum = 0;
    for (float& v : w) sum += v = float(rng() % 1000u) + 1.0f;
    for (float v : w) t.leaf_probs.push_back(v / sum);
  }
  return t;
}

Forest randomForest(std::uint32_t seed, int trees, int max_nodes) {
  std::mt19937 rng(seed);
  Forest f;
  f.layer = rng() % 2 ? ForestLayer::kParts : ForestLayer::kHandArm;
  f.viewpoint = int(rng() % 5) - 1;
  f.provenance.seed = seed;
  f.provenance.images = rng() % 10000;
  f.provenance.samples = std::int64_t(rng()) * 1000;
  f.provenance.training_set = "random forest " + std::to_string(seed);
  for (int i = 0; i < trees; ++i) f.trees.push_back(randomTree(rng, f.classes(), max_nodes));
  return f;
}

template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectIdentical(const Forest& a, const Forest& b) {
  EXPECT_EQ(a.layer, b.layer);
  EXPECT_EQ(a.viewpoint, b.viewpoint);
  EXPECT_EQ(a.forearm_frame, b.forearm_frame);
  EXPECT_EQ(a.provenance.seed, b.provenance.seed);
  EXPECT_EQ(a.provenance.images, b.provenance.images);
  EXPECT_EQ(a.provenance.samples, b.provenance.samples);
  EXPECT_EQ(a.provenance.training_set, b.provenance.training_set);
  ASSERT_EQ(a.trees.size(), b.trees.size());
  for (std::size_t i = 0; i < a.trees.size(); ++i) {
    const DecisionTree &x = a.trees[i], &y = b.trees[i];
    EXPECT_TRUE(sameBits(x.ux, y.ux) && sameBits(x.uy, y.uy) && sameBits(x.vx, y.vx) &&
                sameBits(x.vy, y.vy) && sameBits(x.threshold, y.threshold) &&
                sameBits(x.child, y.child) && sameBits(x.leaf_probs, y.leaf_probs))
        << "tree " << i;
  }
}

// ---- byte surgery --------------------------------------------------------------------------

constexpr std::size_t kVersionAt = 8, kMarkerAt = 12, kSizeAt = 16, kLayerAt = 24,
                      kViewpointAt = 28, kClassesAt = 32, kTreesAt = 36, kImagesAt = 48,
                      kFrameAt = 64, kStringLengthAt = 68, kStringAt = 72;
// Version 1 has no frame field: the string's length and bytes come 4 bytes earlier.
constexpr std::size_t kV1StringLengthAt = 64, kV1StringAt = 68;

std::uint32_t getU32(const Bytes& b, std::size_t at) {
  return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
         std::uint32_t(b[at + 3]) << 24;
}
void setU32(Bytes* b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + std::size_t(i)] = std::uint8_t(v >> (8 * i));
}
void setU64(Bytes* b, std::size_t at, std::uint64_t v) {
  setU32(b, at, std::uint32_t(v));
  setU32(b, at + 4, std::uint32_t(v >> 32));
}
/// Rewrites the size field and the CRC so that a change reaches the content checks.
void reseal(Bytes* b) {
  if (b->size() >= kSizeAt + 8) setU64(b, kSizeAt, b->size());
  if (b->size() >= 4) setU32(b, b->size() - 4, crc32(b->data(), b->size() - 4));
}

bool isVersion1(const Bytes& b) { return b.size() >= kVersionAt + 4 && getU32(b, kVersionAt) == 1; }
std::size_t stringLengthAt(const Bytes& b) {
  return isVersion1(b) ? kV1StringLengthAt : kStringLengthAt;
}
std::size_t stringAt(const Bytes& b) { return isVersion1(b) ? kV1StringAt : kStringAt; }

/// What a version-1 writer made of the forest in version-2 file `v2` (whose frame must be 0):
/// the frame field removed, version 1, and its own size and CRC.
Bytes toVersion1(const Bytes& v2) {
  Bytes b = v2;
  b.erase(b.begin() + std::ptrdiff_t(kFrameAt), b.begin() + std::ptrdiff_t(kFrameAt + 4));
  setU32(&b, kVersionAt, 1);
  reseal(&b);
  return b;
}

/// The offset of each tree's node count (the format walked from the header, as the doc says).
std::vector<std::size_t> treeOffsets(const Bytes& b) {
  std::vector<std::size_t> at;
  std::size_t pos = stringAt(b) + getU32(b, stringLengthAt(b));
  const std::size_t classes = getU32(b, kClassesAt);
  for (std::uint32_t t = 0; t < getU32(b, kTreesAt); ++t) {
    at.push_back(pos);
    pos += 8 + 24 * std::size_t(getU32(b, pos)) + 4 * classes * getU32(b, pos + 4);
  }
  return at;
}

hotrack::Expected<Forest> parse(const Bytes& b) { return parseForest(b.data(), b.size(), "f.htf"); }

/// Parses `b`, expecting failure with `code` and every piece of `pieces` in the message.
void expectRejected(const Bytes& b, StatusCode code, const std::vector<std::string>& pieces) {
  const hotrack::Expected<Forest> r = parse(b);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), code) << r.status().toString();
  EXPECT_EQ(r.status().message().rfind("f.htf: ", 0), 0u) << r.status().message();
  for (const std::string& piece : pieces)
    EXPECT_NE(r.status().message().find(piece), std::string::npos)
        << "'" << piece << "' not in: " << r.status().message();
}

Bytes readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ---- round trips and layout ----------------------------------------------------------------

TEST(ForestFile, Crc32MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), 0xCBF43926u);
  // Continuing from a partial CRC gives the CRC of the whole.
  const auto* p = reinterpret_cast<const std::uint8_t*>(text.data());
  EXPECT_EQ(crc32(p + 4, 5, crc32(p, 4)), 0xCBF43926u);
}

/// `f` with its offsets in the forearm's frame.
Forest inForearmFrame(Forest f) {
  f.forearm_frame = true;
  return f;
}

TEST(ForestFile, RoundTripIsBitExact) {
  TempDir dir("forest_io_round_trip");
  std::vector<Forest> forests = {handMadeForest(), tinyForest(), randomForest(11, 3, 801),
                                 inForearmFrame(handMadeForest())};
  for (std::size_t i = 0; i < forests.size(); ++i) {
    ASSERT_EQ(checkForest(forests[i]), "") << i;
    const std::string path = dir.file("forest" + std::to_string(i) + ".htf");
    ASSERT_TRUE(saveForest(forests[i], path).ok());
    hotrack::Expected<Forest> loaded = loadForest(path);
    ASSERT_TRUE(loaded.ok()) << loaded.status().toString();
    expectIdentical(forests[i], *loaded);
    // Canonical: the same forest gives the same bytes.
    EXPECT_EQ(serialiseForest(*loaded), readBytes(path));
    EXPECT_EQ(readBytes(path).size(), fs::file_size(path));
  }
  EXPECT_GT(forests[2].trees[0].nodeCount(), 100);  // the random forest is not trivial
}

TEST(ForestFile, RoundTripPreservesTheFrame) {
  for (const bool forearm : {false, true}) {
    SCOPED_TRACE(forearm ? "forearm frame" : "image axes");
    Forest f = tinyForest();
    f.forearm_frame = forearm;
    const Bytes b = serialiseForest(f);
    EXPECT_EQ(getU32(b, kFrameAt), forearm ? 1u : 0u);
    const hotrack::Expected<Forest> r = parse(b);
    ASSERT_TRUE(r.ok()) << r.status().toString();
    EXPECT_EQ(r->forearm_frame, forearm);
    expectIdentical(f, *r);
    EXPECT_EQ(serialiseForest(*r), b);
  }
}

TEST(ForestFile, HeaderFollowsTheDocumentedLayout) {
  const Forest f = handMadeForest();
  const Bytes b = serialiseForest(f);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 8), "HTRKFRST");
  EXPECT_EQ(Bytes(b.begin() + 8, b.begin() + 24),
            Bytes({2, 0, 0, 0, 4, 3, 2, 1, std::uint8_t(b.size()), std::uint8_t(b.size() >> 8), 0,
                   0, 0, 0, 0, 0}));
  EXPECT_EQ(getU32(b, kLayerAt), 1u);
  EXPECT_EQ(getU32(b, kViewpointAt), 2u);
  EXPECT_EQ(getU32(b, kClassesAt), 7u);
  EXPECT_EQ(getU32(b, kTreesAt), 2u);
  EXPECT_EQ(getU32(b, 40), 0x89abcdefu);  // seed, low word first
  EXPECT_EQ(getU32(b, 44), 0x01234567u);
  EXPECT_EQ(getU32(b, kImagesAt), 3000u);
  EXPECT_EQ(getU32(b, kFrameAt), 0u);  // image axes
  EXPECT_EQ(getU32(b, kStringLengthAt), f.provenance.training_set.size());
  EXPECT_EQ(std::string(b.begin() + kStringAt, b.begin() + 76), "synt");
  const std::vector<std::size_t> trees = treeOffsets(b);
  ASSERT_EQ(trees.size(), 2u);
  EXPECT_EQ(trees[0], kStringAt + f.provenance.training_set.size());
  EXPECT_EQ(getU32(b, trees[0]), 3u);                            // nodes
  EXPECT_EQ(getU32(b, trees[0] + 4), 2u);                        // leaves
  EXPECT_EQ(getU32(b, trees[0] + 8), 0x41480000u);               // ux[0] = 12.5f
  EXPECT_EQ(getU32(b, trees[0] + 8 + 5 * 12 + 4), 0xfffffffeu);  // child[1] = -2
  EXPECT_EQ(trees[1] + 8 + 24 * 5 + 4 * 3 * 7 + 4, b.size());
  EXPECT_EQ(getU32(b, b.size() - 4), crc32(b.data(), b.size() - 4));
}

/// The committed seed corpus of the fuzz target doubles as golden files: if the format
/// changes, this fails until the version is bumped and the corpus rewritten (set
/// HOTRACK_WRITE_FOREST_CORPUS=1 and run this test once).
TEST(ForestFile, CommittedCorpusIsTheCurrentFormat) {
  const std::string dir = std::string(HOTRACK_TEST_SOURCE_DIR) + "/tests/forest/fuzz/corpus";
  const std::map<std::string, Forest> golden = {
      {"hand_made_parts.htf", handMadeForest()},
      {"tiny_hand_arm.htf", tinyForest()},
      {"random_parts.htf", inForearmFrame(randomForest(2, 2, 41))}};
  const char* write = std::getenv("HOTRACK_WRITE_FOREST_CORPUS");
  for (const auto& [name, forest] : golden) {
    const std::string path = dir + "/" + name;
    if (write != nullptr && std::string(write) == "1") {
      ASSERT_TRUE(saveForest(forest, path).ok());
    }
    const Bytes bytes = readBytes(path);
    ASSERT_FALSE(bytes.empty()) << path << " is missing";
    EXPECT_EQ(bytes, serialiseForest(forest)) << path;
    EXPECT_TRUE(parse(bytes).ok()) << name;
  }
}

// ---- rejections ----------------------------------------------------------------------------

TEST(ForestFile, RejectsWhatIsNotAForestFile) {
  expectRejected({}, StatusCode::kParseError, {"not a forest file", "empty"});
  const std::string png = "\x89PNG\r\n\x1a\n and more bytes than a header's worth......";
  expectRejected(Bytes(png.begin(), png.end()), StatusCode::kParseError,
                 {"not a forest file", "HTRKFRST"});
  expectRejected({'H', 'T', 'X'}, StatusCode::kParseError, {"not a forest file"});
  // A prefix of the magic is a truncated forest file, not some other file.
  expectRejected({'H', 'T', 'R'}, StatusCode::kParseError, {"truncated: 3 bytes present"});
}

// ---- version 1 ---------------------------------------------------------------------------

TEST(ForestFile, ReadsAVersion1File) {
  for (const Forest& f : {handMadeForest(), tinyForest(), randomForest(11, 3, 801)}) {
    const Bytes v2 = serialiseForest(f);
    const Bytes v1 = toVersion1(v2);
    ASSERT_EQ(v1.size(), v2.size() - 4);
    EXPECT_EQ(getU32(v1, kVersionAt), 1u);
    EXPECT_EQ(getU32(v1, kV1StringLengthAt), f.provenance.training_set.size());
    const hotrack::Expected<Forest> r = parse(v1);
    ASSERT_TRUE(r.ok()) << r.status().toString();
    EXPECT_FALSE(r->forearm_frame);
    expectIdentical(f, *r);
    // It is written back as version 2, never as version 1.
    EXPECT_EQ(serialiseForest(*r), v2);
  }
}

TEST(ForestFile, LoadsAVersion1FileAndSavesItAsVersion2) {
  TempDir dir("forest_io_version1");
  const std::string path = dir.file("old.htf");
  const Bytes v2 = serialiseForest(handMadeForest());
  const Bytes v1 = toVersion1(v2);
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(v1.data()), std::streamsize(v1.size()));
  }
  hotrack::Expected<Forest> loaded = loadForest(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().toString();
  expectIdentical(handMadeForest(), *loaded);
  ASSERT_TRUE(saveForest(*loaded, path).ok());
  EXPECT_EQ(readBytes(path), v2);
}

TEST(ForestFile, RejectsABrokenVersion1FileSayingWhat) {
  const Bytes v1 = toVersion1(serialiseForest(handMadeForest()));
  const std::vector<std::size_t> trees = treeOffsets(v1);
  ASSERT_EQ(trees.size(), 2u);
  EXPECT_EQ(trees[0], kV1StringAt + handMadeForest().provenance.training_set.size());
  Bytes b = v1;
  setU32(&b, kV1StringLengthAt, 4097);
  reseal(&b);
  expectRejected(b, StatusCode::kParseError, {"invalid forest file", "4097 bytes (at most 4096)"});
  b = v1;
  setU32(&b, trees[0] + 4, 4);
  reseal(&b);
  expectRejected(b, StatusCode::kParseError, {"tree 0: 4 leaves (1 … its 3 nodes)"});
  b = v1;
  b[100] ^= 0x10;
  expectRejected(b, StatusCode::kParseError, {"checksum mismatch"});
  expectRejected(Bytes(v1.begin(), v1.end() - 1), StatusCode::kParseError,
                 {"truncated: " + std::to_string(v1.size() - 1) + " bytes present"});
  // A version-2 file relabelled as version 1 is read in version 1's layout, and fails.
  b = serialiseForest(handMadeForest());
  setU32(&b, kVersionAt, 1);
  reseal(&b);
  expectRejected(b, StatusCode::kParseError, {"invalid forest file"});
}

// ---- rejections, continued -----------------------------------------------------------------

TEST(ForestFile, RejectsAnotherVersionSayingWhichAndWhatThisBuildReads) {
  Bytes b = serialiseForest(tinyForest());
  setU32(&b, kVersionAt, 3);
  reseal(&b);
  expectRejected(b, StatusCode::kUnsupported,
                 {"wrong version", "version 3", "reads versions 1 and 2"});
  setU32(&b, kVersionAt, 0);
  expectRejected(b, StatusCode::kUnsupported, {"version 0", "reads versions 1 and 2"});
  setU32(&b, kVersionAt, 0xffffffffu);
  expectRejected(b, StatusCode::kUnsupported, {"version 4294967295", "reads versions 1 and 2"});
}

TEST(ForestFile, RejectsABigEndianFile) {
  Bytes b = serialiseForest(handMadeForest());
  // What a big-endian writer would put in the fixed fields.
  for (std::size_t at : {kVersionAt, kMarkerAt, kSizeAt, kSizeAt + 4})
    std::reverse(b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + 4));
  std::swap_ranges(b.begin() + kSizeAt, b.begin() + kSizeAt + 4, b.begin() + kSizeAt + 4);
  EXPECT_EQ(Bytes(b.begin() + 8, b.begin() + 16), Bytes({0, 0, 0, 2, 1, 2, 3, 4}));
  expectRejected(b, StatusCode::kUnsupported, {"big-endian file", "wrong endianness"});
  // Any other marker is a corrupt header.
  b[kMarkerAt] = 0x55;
  expectRejected(b, StatusCode::kParseError, {"byte-order marker 0x04030255"});
}

TEST(ForestFile, RejectsATruncatedFileSayingHowMuchIsThere) {
  const Bytes full = serialiseForest(handMadeForest());
  const std::string expected = std::to_string(full.size()) + " expected";
  for (std::size_t keep : {full.size() - 1, full.size() - 100, std::size_t(30)}) {
    expectRejected(Bytes(full.begin(), full.begin() + std::ptrdiff_t(keep)),
                   StatusCode::kParseError,
                   {"truncated: " + std::to_string(keep) + " bytes present", expected});
  }
  expectRejected(Bytes(full.begin(), full.begin() + 20), StatusCode::kParseError,
                 {"truncated: 20 bytes present"});
}

TEST(ForestFile, RejectsTrailingGarbage) {
  Bytes b = serialiseForest(handMadeForest());
  const std::size_t size = b.size();
  b.insert(b.end(), {'x', 'y', 'z'});
  expectRejected(b, StatusCode::kParseError,
                 {"trailing garbage: 3 bytes after the " + std::to_string(size) + " bytes"});
}

TEST(ForestFile, RejectsAChecksumMismatch) {
  const Bytes good = serialiseForest(handMadeForest());
  for (std::size_t at :
       {std::size_t(kTreesAt), std::size_t(100), good.size() - 5, good.size() - 1}) {
    Bytes b = good;
    b[at] ^= 0x10;
    expectRejected(b, StatusCode::kParseError, {"checksum mismatch"});
  }
}

TEST(ForestFile, RejectsStructurallyInvalidContentSayingWhat) {
  const Bytes good = serialiseForest(handMadeForest());
  const std::vector<std::size_t> trees = treeOffsets(good);
  struct Case {
    std::size_t at;
    std::uint32_t value;
    std::string message;
  };
  const std::size_t child1 = trees[1] + 8 + 5 * 4 * 5;  // tree 1's child array
  const std::size_t probs0 = trees[0] + 8 + 3 * 4 * 6;  // tree 0's leaf values
  const std::vector<Case> cases = {
      {kLayerAt, 5, "unknown layer 5"},
      {kViewpointAt, 9, "unknown viewpoint 9"},
      {kViewpointAt, 0xfffffffeu, "unknown viewpoint -2"},
      {kClassesAt, 3, "3 classes, but the layer has 7"},
      {kTreesAt, 0, "0 trees (1 … 64)"},
      {kTreesAt, 65, "65 trees (1 … 64)"},
      {kTreesAt, 3, "tree 2: its node and leaf counts run past the end"},
      {kTreesAt, 1, "unused bytes between the last tree and the checksum"},
      {kImagesAt + 4, 0x80000000u, "negative provenance"},
      {kFrameAt, 2, "unknown frame 2 (0 or 1)"},
      {kFrameAt, 7, "unknown frame 7 (0 or 1)"},
      {kFrameAt, 0xffffffffu, "unknown frame 4294967295 (0 or 1)"},
      {kStringLengthAt, 4097, "4097 bytes (at most 4096)"},
      {kStringLengthAt, 4000, "runs past the end"},
      {trees[0], 0, "tree 0: 0 nodes"},
      {trees[0], (1u << 25) + 1, "tree 0: 33554433 nodes (1 … 33554432)"},
      {trees[0], 1u << 25, "only"},  // within the cap, but not in the file
      {trees[0] + 4, 0, "tree 0: 0 leaves"},
      {trees[0] + 4, 4, "4 leaves (1 … its 3 nodes)"},
      {trees[1] + 4, 2, "tree 1: declares 2 leaves, its nodes have 3"},
      {child1, 0, "tree 1 node 0 has children 0, 1 outside"},
      {child1 + 4, 4, "tree 1 node 1 has children 4, 5 outside"},
      {child1 + 8, 0xfffffff0u, "tree 1 node 2 names leaf 15 of 3"},
      {probs0, 0x3f000000u, "tree 0 leaf 0 sums to 0.5"},
      {probs0 + 4, 0xbf800000u, "tree 0 leaf 0 has an invalid probability"},
      {probs0, 0x7f800000u, "tree 0 leaf 0 has an invalid probability"},
      {trees[0] + 8 + 3 * 4 * 4, 0x7fc00000u, "tree 0 node 0 has a non-finite offset"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    Bytes b = good;
    setU32(&b, c.at, c.value);
    reseal(&b);
    expectRejected(b, StatusCode::kParseError, {"invalid forest file", c.message});
  }
}

TEST(ForestFile, ACorruptCountDoesNotAllocateMoreThanTheFileHolds) {
  const Bytes good = serialiseForest(tinyForest());
  const std::size_t tree = treeOffsets(good)[0];
  for (std::uint32_t nodes : {1u << 25, (1u << 25) - 1, 1u << 24}) {
    for (std::uint32_t leaves : {1u, nodes}) {
      Bytes b = good;
      setU32(&b, tree, nodes);
      setU32(&b, tree + 4, leaves);
      reseal(&b);
      g_largest_allocation = 0;
      EXPECT_FALSE(parse(b).ok());
      EXPECT_LT(g_largest_allocation.load(), 64u * 1024u) << nodes << " nodes";
    }
  }
}

// ---- files ---------------------------------------------------------------------------------

TEST(ForestFile, LoadNamesAMissingFileAndADirectory) {
  TempDir dir("forest_io_load_errors");
  hotrack::Expected<Forest> r = loadForest(dir.file("missing.htf"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("missing.htf: no such forest file"), std::string::npos);

  r = loadForest(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  EXPECT_NE(r.status().message().find("is a directory"), std::string::npos);

  // A FIFO is named as one, and not read (which would block).
  const std::string fifo = dir.file("fifo.htf");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  r = loadForest(fifo);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("FIFO"), std::string::npos) << r.status().message();
}

TEST(ForestFile, LoadNamesAnUnreadableFile) {
  TempDir dir("forest_io_unreadable");
  const std::string path = dir.file("locked.htf");
  ASSERT_TRUE(saveForest(tinyForest(), path).ok());
  fs::permissions(path, fs::perms::none);
  if (std::ifstream(path).good()) {
    fs::permissions(path, fs::perms::owner_all);
    GTEST_SKIP() << "running with permission to read any file (root?)";
  }
  const hotrack::Expected<Forest> r = loadForest(path);
  fs::permissions(path, fs::perms::owner_all);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  EXPECT_NE(r.status().message().find("locked.htf: cannot be opened"), std::string::npos)
      << r.status().message();
}

TEST(ForestFile, LoadReportsTheFileNameInContentErrors) {
  TempDir dir("forest_io_load_content");
  const std::string path = dir.file("broken.htf");
  hotrack_test::writeTextFile(path, "HTRKFRST but then nothing of the kind");
  hotrack::Expected<Forest> r = loadForest(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind(path + ": ", 0), 0u) << r.status().message();
}

TEST(ForestFile, SaveReplacesTheFileAtomicallyAndLeavesNoTemporaryFile) {
  TempDir dir("forest_io_save");
  const std::string path = dir.file("forest.htf");
  ASSERT_TRUE(saveForest(handMadeForest(), path).ok());
  ASSERT_TRUE(saveForest(tinyForest(), path).ok());  // over an existing file
  expectIdentical(*loadForest(path), tinyForest());
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"forest.htf"});
}

TEST(ForestFile, SaveFailsWithAMessageAndWritesNothing) {
  TempDir dir("forest_io_save_errors");
  hotrack::Status s = saveForest(tinyForest(), dir.file("no/such/dir/forest.htf"));
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find("does not exist"), std::string::npos) << s.message();

  s = saveForest(tinyForest(), dir.path());
  EXPECT_NE(s.message().find("is a directory"), std::string::npos) << s.message();

  Forest bad = tinyForest();
  bad.trees[0].leaf_probs[0] = 2;
  s = saveForest(bad, dir.file("bad.htf"));
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("invalid forest: tree 0 leaf 0 sums to"), std::string::npos)
      << s.message();

  Forest many = tinyForest();
  many.trees.assign(65, tinyForest().trees[0]);
  EXPECT_NE(saveForest(many, dir.file("many.htf")).message().find("65 trees"), std::string::npos);
  Forest chatty = tinyForest();
  chatty.provenance.training_set.assign(4097, 'x');
  EXPECT_NE(saveForest(chatty, dir.file("chatty.htf")).message().find("4097 bytes"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

// ---- corruption ----------------------------------------------------------------------------

/// One seeded corruption of a valid file: bit flips, byte changes, truncation, insertion,
/// deletion, counts overwritten with edge values, counts swapped, fields set to special floats.
Bytes corrupt(const Bytes& good, std::mt19937& rng) {
  Bytes b = good;
  const auto at = [&](std::size_t n) { return std::size_t(rng() % n); };
  const std::vector<std::size_t> trees = treeOffsets(good);
  std::vector<std::size_t> counts = {kTreesAt, stringLengthAt(good), kClassesAt, kLayerAt};
  if (!isVersion1(good)) counts.push_back(kFrameAt);
  for (std::size_t t : trees) counts.insert(counts.end(), {t, t + 4});
  static const std::uint32_t kEdges[] = {
      0,          1,           2,          3, 7, 64, 65, 4096, 4097, 1u << 25, (1u << 25) + 1,
      0x7fffffff, 0x80000000u, 0xffffffffu};
  static const std::uint32_t kFloats[] = {0x7fc00000u, 0x7f800000u, 0xff800000u, 0x80000000u,
                                          0x3f800000u, 0xbf800000u, 0x00000001u};
  const int edits = 1 + int(rng() % 3);
  for (int e = 0; e < edits && !b.empty(); ++e) {
    switch (rng() % 8) {
      case 0: b[at(b.size())] ^= std::uint8_t(1u << (rng() % 8)); break;
      case 1: b[at(b.size())] = std::uint8_t(rng()); break;
      case 2: b.resize(at(b.size())); break;
      case 3: {
        const std::size_t pos = at(b.size() + 1);
        Bytes extra(1 + at(16));
        for (auto& x : extra) x = std::uint8_t(rng());
        b.insert(b.begin() + std::ptrdiff_t(pos), extra.begin(), extra.end());
        break;
      }
      case 4: {
        const std::size_t pos = at(b.size());
        b.erase(b.begin() + std::ptrdiff_t(pos),
                b.begin() + std::ptrdiff_t(std::min(b.size(), pos + 1 + at(16))));
        break;
      }
      case 5: {
        const std::size_t c = counts[at(counts.size())];
        if (c + 4 <= b.size()) setU32(&b, c, kEdges[at(std::size(kEdges))] + rng() % 2);
        break;
      }
      case 6: {
        const std::size_t x = counts[at(counts.size())], y = counts[at(counts.size())];
        if (x + 4 <= b.size() && y + 4 <= b.size()) {
          const std::uint32_t vx = getU32(b, x);
          setU32(&b, x, getU32(b, y));
          setU32(&b, y, vx);
        }
        break;
      }
      default: {
        const std::size_t pos = at(b.size()) & ~std::size_t(3);
        if (pos + 4 <= b.size()) setU32(&b, pos, kFloats[at(std::size(kFloats))]);
        break;
      }
    }
  }
  return b;
}

TEST(ForestFile, EveryCorruptionGivesAnErrorOrAValidForest) {
  const std::vector<Bytes> bases = {serialiseForest(handMadeForest()),
                                    serialiseForest(inForearmFrame(randomForest(5, 3, 31))),
                                    toVersion1(serialiseForest(randomForest(6, 2, 31)))};
  std::mt19937 rng(20240601);
  constexpr int kRuns = 20000;
  std::map<std::string, int> outcomes;  // the message's kind: up to the first ':' after the name
  int accepted = 0, structural = 0;
  for (int i = 0; i < kRuns; ++i) {
    const Bytes& good = bases[std::size_t(i) % bases.size()];
    Bytes b = corrupt(good, rng);
    const bool resealed = i % 4 >= 2;  // half of them reach the content checks
    if (resealed) reseal(&b);
    g_largest_allocation = 0;
    const hotrack::Expected<Forest> r = parse(b);
    ASSERT_LE(g_largest_allocation.load(), std::max<std::size_t>(64 * 1024, 2 * b.size()))
        << "run " << i;
    if (r.ok()) {
      ++accepted;
      ASSERT_EQ(checkForest(*r), "") << "run " << i;
      // Canonical: a version-2 file is what the writer makes; a version-1 file what it makes
      // less the frame field.
      const Bytes again = serialiseForest(*r);
      ASSERT_EQ(isVersion1(b) ? toVersion1(again) : again, b)
          << "run " << i << ": accepted bytes are not canonical";
      continue;
    }
    const std::string& m = r.status().message();
    ASSERT_EQ(m.rfind("f.htf: ", 0), 0u) << m;
    const std::string kind = m.substr(7, m.find_first_of(":(", 7) - 7);
    ++outcomes[kind];
    if (resealed && kind == "invalid forest file") ++structural;
  }
  for (const auto& [kind, n] : outcomes) std::printf("  %6d  %s\n", n, kind.c_str());
  std::printf("  %6d  accepted (valid forests)\n", accepted);
  // The resealed half mostly gets past the checksum; the other half almost never does.
  EXPECT_GT(structural, kRuns / 5);
  EXPECT_GT(outcomes["checksum mismatch"], kRuns / 10);
  EXPECT_GT(outcomes["truncated"], 100);
  EXPECT_GT(accepted, 50);  // changed float values that are still valid
}

}  // namespace
