// Hand model files: save → load round trips, every malformed file is rejected with a message
// naming the key, and no content (truncated, garbage, empty, deeply nested) crashes the reader.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include "hotrack/hand_model.h"
#include "support/test_support.h"

namespace hotrack {
namespace {

using hotrack_test::readTextFile;
using hotrack_test::TempDir;
using hotrack_test::writeTextFile;

std::string savedDefault(const TempDir& dir) {
  const std::string path = dir.file("default.yaml");
  EXPECT_TRUE(HandModel().save(path).ok());
  return readTextFile(path);
}

TEST(HandModelFile, RoundTripIsExact) {
  TempDir dir("hand_model_round_trip");
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    for (double scale : {0.8, 1.0, 1.2}) {
      // Values with all 17 significant digits, to prove nothing is rounded on the way.
      HandModelSpec spec = HandModelSpec::defaults(side, scale);
      spec.bones[5].length_mm = 100.0 / 3.0;
      spec.gaussians[17].offset_mm = Eigen::Vector3d(1.0 / 7.0, 2.0 / 3.0, -1e-9);
      spec.limits[3].upper = 1.0 / 3.0;
      Expected<HandModel> model = HandModel::create(spec);
      ASSERT_TRUE(model.ok()) << model.status().toString();
      for (const char* name : {"hand.yaml", "hand.json"}) {
        const std::string path = dir.file(name);
        ASSERT_TRUE(model->save(path).ok());
        Expected<HandModel> loaded = HandModel::load(path);
        ASSERT_TRUE(loaded.ok()) << loaded.status().toString();
        EXPECT_TRUE(loaded->spec() == model->spec()) << name;
        EXPECT_FALSE(loaded->spec() == HandModelSpec::defaults(side, scale));
        // The same kinematics, bit for bit.
        HandKinematics a, b;
        HandPose pose;
        pose.angles[5] = 0.4;
        ASSERT_TRUE(model->evaluate(pose, &a, false).ok());
        ASSERT_TRUE(loaded->evaluate(pose, &b, false).ok());
        EXPECT_EQ(a.keypoints, b.keypoints);
      }
    }
  }
}

// Whatever the name ends in, save() writes what load() reads (YAML, or JSON for .json):
// "hand.xml" was written as XML, which load() refuses (issue 21 defect 8).
TEST(HandModelFile, AnyFileNameSavesAFileTheLoaderReads) {
  TempDir dir("hand_model_names");
  for (const char* name : {"hand.xml", "hand.txt", "hand", "hand.yml", "hand.JSON"}) {
    const std::string path = dir.file(name);
    ASSERT_TRUE(HandModel().save(path).ok()) << name;
    Expected<HandModel> loaded = HandModel::load(path);
    EXPECT_TRUE(loaded.ok()) << name << ": " << loaded.status().toString();
  }
}

TEST(HandModelFile, SaveToAnUnwritablePathFails) {
  const Status s = HandModel().save("/nonexistent-dir/hand.yaml");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent-dir/hand.yaml"), std::string::npos) << s.message();
}

TEST(HandModelFile, MissingFileIsNotFound) {
  Expected<HandModel> m = HandModel::load("/nonexistent-dir/hand.yaml");
  EXPECT_EQ(m.status().code(), StatusCode::kNotFound);
  EXPECT_NE(m.status().message().find("hand model file not found"), std::string::npos)
      << m.status().message();
}

// Something is there but it is no file to read: each says what it is, not "not found".
TEST(HandModelFile, ADirectoryFifoOrLinkLoopIsNamedForWhatItIs) {
  TempDir dir("hand_model_not_a_file");
  const std::string fifo = dir.file("fifo.yaml"), loop = dir.file("loop.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("loop.yaml", loop);
  const std::pair<std::string, std::string> cases[] = {
      {dir.path(), ": is a directory, not a hand model file"},
      {fifo, ": is a FIFO (named pipe), not a regular file"},
      {loop, ": symbolic link loop"},
  };
  for (const auto& [path, expected] : cases) {
    Expected<HandModel> m = HandModel::load(path);  // a FIFO must not block
    ASSERT_FALSE(m.ok()) << path;
    EXPECT_EQ(m.status().code(), StatusCode::kIoError) << path;
    EXPECT_NE(m.status().message().find(path + expected), std::string::npos)
        << m.status().message();
  }
}

TEST(HandModelFile, AnUnreadableFileSaysPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file: no permission check to test";
  TempDir dir("hand_model_unreadable");
  const std::string path = dir.file("hand.yaml");
  ASSERT_TRUE(HandModel().save(path).ok());
  std::filesystem::permissions(path, std::filesystem::perms::none);
  Expected<HandModel> m = HandModel::load(path);
  EXPECT_EQ(m.status().code(), StatusCode::kIoError);
  EXPECT_NE(m.status().message().find(path + ": permission denied"), std::string::npos)
      << m.status().message();
}

struct BrokenFile {
  const char* name;
  const char* from;  // text of the saved default file, replaced once
  const char* to;
  const char* expected;  // a piece of the error: the key
};

// Each case edits the default file as save() writes it; `from` must occur in it (checked, so a
// change of the writer's layout fails here instead of silently testing nothing).
const BrokenFile kBrokenFiles[] = {
    {"negative length", "name: index_middle\n      parent: index_proximal\n      length_mm: 27.",
     "name: index_middle\n      parent: index_proximal\n      length_mm: -27.",
     "bones[5].length_mm = -27"},
    {"zero width", "width_mm: 82.", "width_mm: 0.", "bones[0].width_mm = 0"},
    {"lower above upper", "index_pip_flexion: [ 0., 1.9198621771937625e+00 ]",
     "index_pip_flexion: [ 2., 1. ]", "limits.index_pip_flexion: lower 2 > upper 1"},
    {"unknown parent", "parent: index_proximal", "parent: index_knuckle",
     "bones[5].parent: unknown parent bone 'index_knuckle'"},
    {"wrong parent", "parent: index_proximal", "parent: ring_proximal",
     "bones[5].parent: 'index_middle' hangs from 'index_proximal'"},
    {"unknown bone", "name: ring_middle", "name: ring_centre",
     "bones[11].name: unknown bone 'ring_centre'"},
    {"29 gaussians",
     "   - { bone:palm, offset_mm:[ 22., 64., 0. ], sigma_mm:11., part:palm,\n       fingertip:0 "
     "}\n",
     "", "key 'gaussians' has 29 Gaussians, expected 30"},
    {"unknown part label", "part:palm", "part:wrist", "gaussians[0].part' is 'wrist'"},
    {"object part on the hand", "part:palm", "part:object",
     "gaussians[0].part: 'object' is not a hand part"},
    {"part of another finger",
     "bone:thumb_metacarpal, offset_mm:[ 0., 11., 0. ], sigma_mm:12.,\n       part:thumb",
     "bone:thumb_metacarpal, offset_mm:[ 0., 11., 0. ], sigma_mm:12.,\n       part:index",
     "gaussians[9].part: 'index' but its bone 'thumb_metacarpal' belongs to 'thumb'"},
    {"gaussian on an unknown bone", "bone:palm", "bone:forearm",
     "gaussians[0].bone: unknown bone 'forearm'"},
    {"negative sigma", "sigma_mm:11.", "sigma_mm:-11.", "gaussians[0].sigma_mm = -11"},
    // Finite but absurd values used to load and fail only at track() ("internal error … -nan").
    {"huge length", "length_mm: 84.", "length_mm: 1e300",
     "bones[0].length_mm = 1e+300 ('palm'): must be a length in [1, 500] mm"},
    {"tiny length", "length_mm: 84.", "length_mm: 0.5",
     "bones[0].length_mm = 0.5 ('palm'): must be a length in [1, 500] mm"},
    {"huge width", "width_mm: 82.", "width_mm: 1e300",
     "bones[0].width_mm = 1e+300 ('palm'): must be a width in [1, 500] mm"},
    {"huge sigma", "sigma_mm:11.", "sigma_mm:1e300",
     "gaussians[0].sigma_mm = 1e+300: must be a length in [0.1, 200] mm"},
    {"tiny sigma", "sigma_mm:11.", "sigma_mm:0.01",
     "gaussians[0].sigma_mm = 0.01: must be a length in [0.1, 200] mm"},
    {"huge offset", "offset_mm:[ 22., 64., 0. ]", "offset_mm:[ 22., 1e300, 0. ]",
     "gaussians[0].offset_mm: each coordinate must be within ±500 mm"},
    {"huge origin", "origin_mm: [ 23., 80., 0. ]", "origin_mm: [ 23., 1e300, 0. ]",
     "bones[4].origin_mm: each coordinate must be within ±500 mm"},
    {"fingertip on the palm", "fingertip:0", "fingertip:1",
     "gaussians[0].fingertip: only a Gaussian on a distal bone"},
    {"fingertip not 0 or 1", "fingertip:0", "fingertip:2",
     "gaussians[0].fingertip' must be 0 or 1"},
    {"missing width", "      width_mm: 82.\n", "", "key 'bones[0].width_mm' is missing"},
    {"missing scale", "scale: 1.\n", "", "key 'scale' is missing"},
    {"missing side", "side: right\n", "", "key 'side' is missing"},
    {"missing origin on a palm bone", "      origin_mm: [ 23., 80., 0. ]\n", "",
     "key 'bones[4].origin_mm' is missing"},
    {"missing limit", "   index_pip_flexion: [ 0., 1.9198621771937625e+00 ]\n", "",
     "key 'limits.index_pip_flexion' is missing"},
    {"missing bones", "bones:", "bone_list:", "key 'bones' is missing"},
    {"missing gaussian key", "sigma_mm:11., ", "", "key 'gaussians[0].sigma_mm' is missing"},
    {"text for a number", "length_mm: 84.", "length_mm: long",
     "key 'bones[0].length_mm' must be a number"},
    {"text in a vector", "origin_mm: [ 23., 80., 0. ]", "origin_mm: [ 23., eighty, 0. ]",
     "key 'bones[4].origin_mm[1]' must be a number"},
    {"short vector", "origin_mm: [ 23., 80., 0. ]", "origin_mm: [ 23., 80. ]",
     "key 'bones[4].origin_mm' has 2 values, expected 3"},
    {"number for a name", "name: palm", "name: 7", "key 'bones[0].name' must be a string"},
    {"not a number", "length_mm: 84.", "length_mm: .nan",
     "key 'bones[0].length_mm' must be a finite number"},
    {"origin on a phalanx",
     "name: index_middle\n      parent: index_proximal\n      length_mm: 27.\n",
     "name: index_middle\n      parent: index_proximal\n      origin_mm: [ 1., 0., 0. ]\n      "
     "length_mm: 27.\n",
     "bones[5].origin_mm: must be zero"},
    {"unknown limit", "limits:\n", "limits:\n   index_twist: [ 0., 1. ]\n",
     "key 'limits.index_twist' is not a joint angle"},
    {"bad side", "side: right", "side: both", "key 'side' is 'both'"},
    {"scale out of range", "scale: 1.", "scale: 5.", "scale = 5: must be in [0.3, 3]"},
    {"future version", "format_version: 1", "format_version: 2", "key 'format_version' is 2"},
    {"bones not a sequence", "bones:\n", "bones: 3\nold_bones:\n",
     "key 'bones' must be a sequence of 16 bones"},
    {"limits not a map", "limits:\n", "limits: [ 1, 2 ]\nold_limits:\n",
     "key 'limits' must be a map"},
};

TEST(HandModelFile, MalformedFilesAreRejectedNamingTheKey) {
  TempDir dir("hand_model_broken");
  const std::string good = savedDefault(dir);
  ASSERT_FALSE(good.empty());
  for (const BrokenFile& c : kBrokenFiles) {
    std::string text = good;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.name << ": '" << c.from << "' is not in the saved file";
    text.replace(at, std::string(c.from).size(), c.to);
    const std::string path = dir.file(std::string("broken.yaml"));
    writeTextFile(path, text);
    Expected<HandModel> m = HandModel::load(path);
    ASSERT_FALSE(m.ok()) << c.name << " was accepted";
    EXPECT_EQ(m.status().code(), StatusCode::kParseError) << c.name;
    EXPECT_NE(m.status().message().find(path), std::string::npos)
        << c.name << ": the message does not name the file: " << m.status().message();
    EXPECT_NE(m.status().message().find(c.expected), std::string::npos)
        << c.name << ": '" << m.status().message() << "' does not contain '" << c.expected << "'";
  }
}

// Whatever the bytes, load returns (an error or a valid model) and never crashes.
void expectLoadReturns(const std::string& path, const std::string& what) {
  Expected<HandModel> m = HandModel::load(path);
  if (m.ok()) {
    EXPECT_TRUE(m->spec().validate().ok()) << what;
  } else {
    EXPECT_NE(m.status().message().find(path), std::string::npos) << what;
  }
}

TEST(HandModelFile, EmptyGarbageAndNestedFilesAreErrors) {
  TempDir dir("hand_model_garbage");
  const std::string path = dir.file("hand.yaml");
  const std::string cases[] = {
      "",
      "\n\n\n",
      "%YAML:1.0\n---\n",
      std::string("\x01\x02\xff\xfe\x00garbage\x00", 14),
      "%YAML:1.0\n---\nbones: [ {\n",
      "{ \"format_version\": 1, \"side\": ",
      "%YAML:1.0\n---\n" + std::string(5000, '[') + "\n",
      "%YAML:1.0\n---\n- 1\n- 2\n",
      "format_version: 1\nside: right\nscale: 1e999\n",
      "just some text",
  };
  for (const std::string& text : cases) {
    writeTextFile(path, text);
    Expected<HandModel> m = HandModel::load(path);
    EXPECT_FALSE(m.ok()) << "accepted: " << text.substr(0, 40);
    EXPECT_EQ(m.status().code(), StatusCode::kParseError) << text.substr(0, 40);
    EXPECT_NE(m.status().message().find(path), std::string::npos) << m.status().message();
  }
}

// OpenCV's parsers recurse once per nesting level without a limit: ~10⁵ levels overflow the
// stack (a crash, not an exception). load() bounds the nesting before parsing.
TEST(HandModelFile, DeeplyNestedFilesAreRejectedWithoutCrashing) {
  TempDir dir("hand_model_nested");
  const int n = 200000;
  std::string brackets, maps, keys;
  for (int i = 0; i < n; ++i) {
    brackets += '[';
    maps += "{a: ";
    keys += "a: ";
  }
  const std::string close_brackets(n, ']'), close_maps(n, '}');
  struct Case {
    const char* file;
    std::string text;
    const char* expected;
  };
  const Case cases[] = {
      {"brackets.yaml", "%YAML:1.0\n---\nbones: " + brackets + "1" + close_brackets + "\n",
       "nested more than 64 brackets deep"},
      {"maps.yaml", "%YAML:1.0\n---\nbones: " + maps + "1" + close_maps + "\n",
       "nested more than 64 brackets deep"},
      {"keys.yaml", "%YAML:1.0\n---\n" + keys + "1\n", "nested too deep"},
      {"brackets.json", "{\"bones\": " + brackets + "1" + close_brackets + "}", "64 brackets"},
      {"after_a_quote.yaml", "%YAML:1.0\n---\nname: it's " + brackets + "\n", "64 brackets"},
      {"model.xml", "<?xml version=\"1.0\"?>\n<opencv_storage></opencv_storage>\n", "XML"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.file(c.file);
    writeTextFile(path, c.text);
    Expected<HandModel> m = HandModel::load(path);
    ASSERT_FALSE(m.ok()) << c.file;
    EXPECT_EQ(m.status().code(), StatusCode::kParseError) << c.file;
    EXPECT_NE(m.status().message().find(c.expected), std::string::npos)
        << c.file << ": " << m.status().message();
  }
}

// OpenCV 4.6's YAML parser loops forever when the first document ends before the text and a
// '-' that does not start "---" follows (found by tests/fuzz/hand_model_fuzz.cc; regression
// inputs tests/fuzz/corpus/*/crash-yaml-parser-hang-*). load() refuses such text unparsed.
TEST(HandModelFile, FilesThatWouldHangTheYamlParserAreRejected) {
  TempDir dir("hand_model_hang");
  struct Case {
    const char* file;
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"indent.yaml", "%YAML:1.0\n m: 1\n-}\n-", "line 3: indented less than the first line"},
      {"percent.yaml", "%YAML:1.0\n a: 1\n%xy\n - b\n", "line 3: indented less"},
      {"end.yaml", "%YAML:1.0\nformat_version: 1\n...\n-", "line 4: content after the end"},
      {"end_first.yaml", "%YAML:1.0\n---\n...%0.5,{\n-- '", "line 4: content after the end"},
      {"second.yaml", "%YAML:1.0\n - a\n---\n - x\n", "line 3: a second document"},
      {"dashes.yaml", "%YAML:1.0\n---  a: 1\n-x\n-", "line 2: content on the '---' line"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.file(c.file);
    writeTextFile(path, c.text);
    Expected<HandModel> m = HandModel::load(path);
    ASSERT_FALSE(m.ok()) << c.file;
    EXPECT_EQ(m.status().code(), StatusCode::kParseError) << c.file;
    EXPECT_NE(m.status().message().find(c.expected), std::string::npos)
        << c.file << ": " << m.status().message();
  }
}

TEST(HandModelFile, TheNestingBoundAcceptsRealFiles) {
  TempDir dir("hand_model_bound");
  // A JSON model on one line (minified) and a YAML model with brackets in comments and quotes.
  const std::string json_path = dir.file("pretty.json");
  ASSERT_TRUE(HandModel().save(json_path).ok());
  // OpenCV writes a "// comment" first line: drop it, then join the other lines.
  std::istringstream json(readTextFile(json_path));
  std::string one_line, line;
  while (std::getline(json, line))
    if (line.find("//") == std::string::npos) one_line += line;
  ASSERT_GT(one_line.size(), 5000u);
  const std::string minified = dir.file("minified.json");
  writeTextFile(minified, one_line);
  Expected<HandModel> m = HandModel::load(minified);
  ASSERT_TRUE(m.ok()) << m.status().toString();
  EXPECT_TRUE(m->spec() == HandModelSpec::defaults());

  std::string yaml = savedDefault(dir);
  const std::string comment = "# " + std::string(100, '[') + " a: a: a: \" \n";
  yaml.insert(yaml.find("side:"), comment);
  yaml.replace(yaml.find("name: palm"), 10, "name: \"palm\"");
  const std::string commented = dir.file("commented.yaml");
  writeTextFile(commented, yaml);
  m = HandModel::load(commented);
  ASSERT_TRUE(m.ok()) << m.status().toString();
  EXPECT_TRUE(m->spec() == HandModelSpec::defaults());
}

TEST(HandModelFile, AFileOverOneMebibyteIsRejected) {
  TempDir dir("hand_model_big");
  std::string yaml = savedDefault(dir);
  while (yaml.size() <= (1u << 20)) yaml += "# padding padding padding padding padding padding\n";
  const std::string path = dir.file("big.yaml");
  writeTextFile(path, yaml);
  Expected<HandModel> m = HandModel::load(path);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("too large"), std::string::npos) << m.status().message();
}

TEST(HandModelFile, EveryTruncationIsRejected) {
  TempDir dir("hand_model_truncated");
  const std::string good = savedDefault(dir);
  const std::string path = dir.file("truncated.yaml");
  int rejected = 0;
  for (std::size_t length = 0; length + 1 < good.size(); length += 53) {
    writeTextFile(path, good.substr(0, length));
    Expected<HandModel> m = HandModel::load(path);
    EXPECT_FALSE(m.ok()) << "a truncation to " << length << " bytes was accepted";
    if (!m.ok()) ++rejected;
  }
  EXPECT_GT(rejected, 100);
}

TEST(HandModelFile, RandomByteDamageNeverCrashes) {
  TempDir dir("hand_model_damaged");
  const std::string good = savedDefault(dir);
  const std::string path = dir.file("damaged.yaml");
  std::mt19937_64 rng(2016);
  std::uniform_int_distribution<std::size_t> where(0, good.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = good;
    const int edits = 1 + trial % 5;
    for (int e = 0; e < edits; ++e) text[where(rng)] = static_cast<char>(byte(rng));
    writeTextFile(path, text);
    expectLoadReturns(path, "trial " + std::to_string(trial));
  }
}

}  // namespace
}  // namespace hotrack
