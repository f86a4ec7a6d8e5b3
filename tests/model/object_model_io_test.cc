// Tests of the object model file (hotrack/object_model.h): round trips, and every kind of
// malformed content rejected with a parse error that names the file and the key, without a
// crash, whatever the bytes.
#include "model/object_model_io.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "hotrack/object_model.h"
#include "support/test_support.h"

namespace {

using hotrack::ObjectFitOptions;
using hotrack::ObjectModel;
using hotrack::ObjectShape;
using hotrack::ObjectShapeSpec;
using hotrack::StatusCode;
using hotrack_test::readTextFile;
using hotrack_test::TempDir;
using hotrack_test::writeTextFile;

ObjectShapeSpec spec(ObjectShape shape, double a, double b = 0, double c = 0) {
  ObjectShapeSpec s;
  s.shape = shape;
  s.size_mm = Eigen::Vector3d(a, b, c);
  return s;
}

ObjectFitOptions options(int n, int seed = 3) {
  ObjectFitOptions o;
  o.n_gaussians = n;
  o.seed = seed;
  o.coverage_quantile = 0.97;  // not the default, so that the round trip must carry it
  return o;
}

std::vector<Eigen::Vector3d> cubeSurface() {
  std::vector<Eigen::Vector3d> points;
  for (int face = 0; face < 6; ++face)
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; j <= 20; ++j) {
        Eigen::Vector3d p;
        p[face / 2] = face % 2 ? 25 : -25;
        p[(face / 2 + 1) % 3] = -25 + 2.5 * i;
        p[(face / 2 + 2) % 3] = -20 + 2.0 * j;
        points.push_back(p);
      }
  return points;
}

TEST(ObjectModelFileTest, SaveThenLoadGivesTheSameModel) {
  TempDir dir("object_io");
  std::vector<ObjectModel> models;
  for (const ObjectShapeSpec& s :
       {spec(ObjectShape::kBox, 60, 40, 100), spec(ObjectShape::kCylinder, 70, 120),
        spec(ObjectShape::kSphere, 80)}) {
    auto m = ObjectModel::fromShape(s, options(12));
    ASSERT_TRUE(m.ok()) << m.status().toString();
    models.push_back(*m);
  }
  auto from_points =
      ObjectModel::fromPoints(cubeSurface(), hotrack::ObjectPointKind::kSurface, options(16));
  ASSERT_TRUE(from_points.ok()) << from_points.status().toString();
  models.push_back(*from_points);

  int index = 0;
  for (const ObjectModel& model : models) {
    for (const char* ext : {".yaml", ".json"}) {
      const std::string path = dir.file("model" + std::to_string(index) + ext);
      ASSERT_TRUE(model.save(path).ok()) << path;
      const auto loaded = ObjectModel::load(path);
      ASSERT_TRUE(loaded.ok()) << loaded.status().toString() << "\n" << readTextFile(path);
      EXPECT_TRUE(*loaded == model) << path << "\n" << readTextFile(path);
      EXPECT_EQ(loaded->fitOptions().coverage_quantile, 0.97);
      // Saving the loaded model writes the same bytes.
      const std::string again = dir.file("again" + std::to_string(index) + ext);
      ASSERT_TRUE(loaded->save(again).ok());
      EXPECT_EQ(readTextFile(again), readTextFile(path));
    }
    ++index;
  }
  // The points model's corners survive; a cylinder's absent c1 stays absent.
  const auto cyl = ObjectModel::load(dir.file("model1.yaml"));
  ASSERT_TRUE(cyl.ok());
  EXPECT_FALSE(cyl->localCorners()[1].has_value());
  const auto pts = ObjectModel::load(dir.file("model3.yaml"));
  ASSERT_TRUE(pts.ok());
  EXPECT_EQ(pts->shape().shape, ObjectShape::kNone);
  EXPECT_TRUE(pts->localCorners()[0] && pts->localCorners()[1] && pts->localCorners()[2]);
}

TEST(ObjectModelFileTest, SaveErrorsNameTheFile) {
  TempDir dir("object_io");
  const auto model = ObjectModel::fromShape(spec(ObjectShape::kSphere, 80), options(4));
  ASSERT_TRUE(model.ok());
  const std::string bad = dir.file("no/such/dir/model.yaml");
  const hotrack::Status s = model->save(bad);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find(bad), std::string::npos) << s.message();
  EXPECT_EQ(ObjectModel().save(dir.file("empty.yaml")).code(), StatusCode::kFailedPrecondition);
  // XML is neither written nor read (the shared YAML guard cannot vet it).
  const hotrack::Status xml = model->save(dir.file("model.xml"));
  EXPECT_EQ(xml.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(xml.message().find("XML"), std::string::npos) << xml.message();
}

TEST(ObjectModelFileTest, MissingFilesAndDirectoriesAreErrorsNamingThePath) {
  TempDir dir("object_io");
  const std::string missing = dir.file("absent.yaml");
  auto m = ObjectModel::load(missing);
  EXPECT_EQ(m.status().code(), StatusCode::kNotFound);
  EXPECT_NE(m.status().message().find(missing), std::string::npos);
  m = ObjectModel::load(dir.path());
  EXPECT_EQ(m.status().code(), StatusCode::kIoError);
  EXPECT_NE(m.status().message().find(dir.path() + ": is a directory, not an object model file"),
            std::string::npos)
      << m.status().message();
}

TEST(ObjectModelFileTest, AFifoOrLinkLoopIsNamedForWhatItIs) {
  TempDir dir("object_io_not_a_file");
  const std::string fifo = dir.file("fifo.yaml"), loop = dir.file("loop.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("loop.yaml", loop);
  auto m = ObjectModel::load(fifo);  // must not block waiting for a writer
  EXPECT_EQ(m.status().code(), StatusCode::kIoError);
  EXPECT_NE(m.status().message().find(fifo + ": is a FIFO (named pipe), not a regular file"),
            std::string::npos)
      << m.status().message();
  m = ObjectModel::load(loop);
  EXPECT_EQ(m.status().code(), StatusCode::kIoError);
  EXPECT_NE(m.status().message().find(loop + ": symbolic link loop"), std::string::npos)
      << m.status().message();
}

// A valid box model and a valid points model, written by hand so that each case below can
// change exactly one thing.
const char* const kBoxModel = R"(%YAML:1.0
---
format_version: 1
shape: box
size_mm: [ 60., 40., 100. ]
n_gaussians: 2
seed: 1
fit: { samples_per_gaussian: 128, coverage_quantile: 0.98, voxel_mm: 0. }
gaussians:
   - { mean: [ -10., 0., 5. ], sigma: 20. }
   - { mean: [ 10., 0., -5. ], sigma: 21. }
)";

const char* const kPointsModel = R"(%YAML:1.0
---
format_version: 1
shape: none
corners: [ [ -30., -20., -50. ], [ 30., -20., -50. ], [ -30., 20., -50. ] ]
n_gaussians: 2
seed: 1
gaussians:
   - { mean: [ -10., 0., 5. ], sigma: 20. }
   - { mean: [ 10., 0., -5. ], sigma: 21. }
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the base file";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(ObjectModelFileTest, TheBaseFilesAreValid) {
  TempDir dir("object_io");
  for (const char* text : {kBoxModel, kPointsModel}) {
    writeTextFile(dir.file("m.yaml"), text);
    const auto m = ObjectModel::load(dir.file("m.yaml"));
    ASSERT_TRUE(m.ok()) << m.status().toString();
    EXPECT_EQ(m->gaussianCount(), 2);
    EXPECT_EQ(m->localGaussians()[1].sigma, 21.0);
    EXPECT_EQ(m->localGaussians()[0].mean, Eigen::Vector3d(-10, 0, 5));
  }
  // Without the optional fit map, the other fit options are the defaults.
  writeTextFile(dir.file("m.yaml"), kPointsModel);
  EXPECT_EQ(ObjectModel::load(dir.file("m.yaml"))->fitOptions().samples_per_gaussian,
            ObjectFitOptions().samples_per_gaussian);
  // Unknown keys are ignored.
  writeTextFile(dir.file("m.yaml"), replaced(kBoxModel, "seed: 1\n", "seed: 1\ncolour: red\n"));
  EXPECT_TRUE(ObjectModel::load(dir.file("m.yaml")).ok());
}

// Every byte of a string literal, embedded NULs included (not the terminating one).
template <std::size_t N>
std::string bytes(const char (&literal)[N]) {
  return std::string(literal, N - 1);
}

std::string repeated(const std::string& piece, int times) {
  std::string out;
  out.reserve(piece.size() * static_cast<std::size_t>(times));
  for (int i = 0; i < times; ++i) out += piece;
  return out;
}

struct BadFile {
  const char* name;
  std::string text;
  const char* key;  // must appear in the message ("" = only the file name is required)
};

std::vector<BadFile> badFiles() {
  const std::string b = kBoxModel;
  const std::string p = kPointsModel;
  const std::string g0 = "{ mean: [ -10., 0., 5. ], sigma: 20. }";
  const std::string g1 = "{ mean: [ 10., 0., -5. ], sigma: 21. }";
  return {
      {"empty", "", ""},
      {"blank", "  \n\n \t\n", ""},
      {"garbage", bytes("\x01\x02\xff\xfe{{{[[[:::"), ""},
      {"nul_bytes", bytes("%YAML:1.0\n---\nshape: box\0\0"), ""},
      {"no_yaml_header", replaced(b, "%YAML:1.0\n---\n", ""), ""},
      {"top_level_list", "%YAML:1.0\n---\n- 1\n- 2\n", "map"},
      {"only_header", "%YAML:1.0\n", "map"},
      {"truncated", b.substr(0, b.size() / 2), ""},
      {"bad_indentation", replaced(b, "seed: 1", "  seed: 1\n x: [}"), ""},
      {"bad_json", "{\"format_version\": 1, \"shape\": \"box\"", ""},
      {"xml",
       "<?xml version=\"1.0\"?>\n<opencv_storage>\n<format_version>1</format_version>\n"
       "</opencv_storage>\n",
       "XML"},
      // OpenCV's parsers recurse per nesting level: unguarded, these overflow the stack.
      {"deeply_nested_yaml", "%YAML:1.0\n---\n" + repeated("a: ", 200000) + "1\n", "nested"},
      {"deeply_nested_json", std::string(100000, '[') + std::string(100000, ']'), "nested"},
      {"deeply_nested_gaussians",
       replaced(b, g0, "{ mean: " + std::string(5000, '[') + std::string(5000, ']') + " }"),
       "nested"},
      {"too_large", b + "# " + std::string(2 << 20, 'x') + "\n", "too large"},
      {"missing_format_version", replaced(b, "format_version: 1\n", ""), "format_version"},
      {"format_version_2", replaced(b, "format_version: 1", "format_version: 2"), "format_version"},
      {"format_version_text", replaced(b, "format_version: 1", "format_version: one"),
       "format_version"},
      {"missing_shape", replaced(b, "shape: box\n", ""), "shape"},
      {"unknown_shape", replaced(b, "shape: box", "shape: cube"), "shape"},
      {"shape_number", replaced(b, "shape: box", "shape: 3"), "shape"},
      {"missing_size", replaced(b, "size_mm: [ 60., 40., 100. ]\n", ""), "size_mm"},
      {"size_too_short", replaced(b, "[ 60., 40., 100. ]", "[ 60., 40. ]"), "size_mm"},
      {"size_too_long", replaced(b, "[ 60., 40., 100. ]", "[ 60., 40., 100., 1. ]"), "size_mm"},
      {"sphere_with_three_sizes",
       replaced(replaced(b, "shape: box", "shape: sphere"), "[ 60., 40., 100. ]",
                "[ 60., 40., 100. ]"),
       "size_mm"},
      {"size_negative", replaced(b, "[ 60., 40., 100. ]", "[ 60., -40., 100. ]"), "size_mm[1]"},
      {"size_zero", replaced(b, "[ 60., 40., 100. ]", "[ 0., 40., 100. ]"), "size_mm[0]"},
      {"size_nan", replaced(b, "[ 60., 40., 100. ]", "[ 60., 40., .nan ]"), "size_mm[2]"},
      {"size_text", replaced(b, "[ 60., 40., 100. ]", "[ 60., abc, 100. ]"), "size_mm[1]"},
      {"size_not_a_list", replaced(b, "[ 60., 40., 100. ]", "60."), "size_mm"},
      {"missing_n_gaussians", replaced(b, "n_gaussians: 2\n", ""), "n_gaussians"},
      {"zero_n_gaussians", replaced(b, "n_gaussians: 2", "n_gaussians: 0"), "n_gaussians"},
      {"too_many_n_gaussians", replaced(b, "n_gaussians: 2", "n_gaussians: 257"), "n_gaussians"},
      {"real_n_gaussians", replaced(b, "n_gaussians: 2", "n_gaussians: 2.5"), "n_gaussians"},
      {"n_gaussians_beyond_32_bits", replaced(b, "n_gaussians: 2", "n_gaussians: 4294967298"),
       "4294967298"},
      {"n_gaussians_mismatch", replaced(b, "n_gaussians: 2", "n_gaussians: 3"), "gaussians"},
      {"missing_seed", replaced(b, "seed: 1\n", ""), "seed"},
      {"negative_seed", replaced(b, "seed: 1", "seed: -1"), "seed"},
      {"seed_beyond_32_bits", replaced(b, "seed: 1", "seed: 99999999999"), "99999999999"},
      {"fit_not_a_map",
       replaced(b,
                "fit: { samples_per_gaussian: 128, coverage_quantile: 0.98, "
                "voxel_mm: 0. }",
                "fit: 3"),
       "fit"},
      {"fit_quantile", replaced(b, "coverage_quantile: 0.98", "coverage_quantile: 2."),
       "fit.coverage_quantile"},
      {"fit_quantile_text", replaced(b, "coverage_quantile: 0.98", "coverage_quantile: high"),
       "fit.coverage_quantile"},
      {"fit_samples", replaced(b, "samples_per_gaussian: 128", "samples_per_gaussian: 1"),
       "fit.samples_per_gaussian"},
      {"fit_voxel", replaced(b, "voxel_mm: 0.", "voxel_mm: -4."), "fit.voxel_mm"},
      {"missing_gaussians", b.substr(0, b.find("gaussians:\n")), "gaussians"},
      {"gaussians_not_a_list", b.substr(0, b.find("gaussians:\n")) + "gaussians: 5\n", "gaussians"},
      {"gaussian_not_a_map", replaced(b, g0, "1"), "gaussians[0]"},
      {"missing_mean", replaced(b, g0, "{ sigma: 20. }"), "gaussians[0].mean"},
      {"short_mean", replaced(b, g0, "{ mean: [ 1., 2. ], sigma: 20. }"), "gaussians[0].mean"},
      {"nan_mean", replaced(b, g0, "{ mean: [ 1., .nan, 3. ], sigma: 20. }"),
       "gaussians[0].mean[1]"},
      {"mean_not_a_list", replaced(b, g0, "{ mean: 4., sigma: 20. }"), "gaussians[0].mean"},
      {"missing_sigma", replaced(b, g1, "{ mean: [ 10., 0., -5. ] }"), "gaussians[1].sigma"},
      {"zero_sigma", replaced(b, "sigma: 21.", "sigma: 0."), "gaussians[1].sigma"},
      {"negative_sigma", replaced(b, "sigma: 21.", "sigma: -2."), "gaussians[1].sigma"},
      {"infinite_sigma", replaced(b, "sigma: 21.", "sigma: .inf"), "gaussians[1].sigma"},
      {"text_sigma", replaced(b, "sigma: 21.", "sigma: wide"), "gaussians[1].sigma"},
      {"points_missing_corners",
       replaced(p, "corners: [ [ -30., -20., -50. ], [ 30., -20., -50. ], [ -30., 20., -50. ] ]\n",
                ""),
       "corners"},
      {"points_two_corners", replaced(p, ", [ -30., 20., -50. ] ]", " ]"), "corners"},
      {"points_short_corner", replaced(p, "[ 30., -20., -50. ]", "[ 30., -20. ]"), "corners[1]"},
      {"points_text_corner", replaced(p, "[ 30., -20., -50. ]", "[ 30., x, -50. ]"),
       "corners[1][1]"},
      {"points_corners_not_a_list",
       replaced(p,
                "corners: [ [ -30., -20., -50. ], [ 30., -20., "
                "-50. ], [ -30., 20., -50. ] ]",
                "corners: 7"),
       "corners"},
  };
}

TEST(ObjectModelFileTest, MalformedFilesAreRejectedNamingTheFileAndTheKey) {
  TempDir dir("object_io");
  for (const BadFile& bad : badFiles()) {
    const std::string path = dir.file(std::string(bad.name) + ".yaml");
    writeTextFile(path, bad.text);
    const auto m = ObjectModel::load(path);
    ASSERT_FALSE(m.ok()) << bad.name << " was accepted:\n" << bad.text;
    EXPECT_EQ(m.status().code(), StatusCode::kParseError)
        << bad.name << ": " << m.status().toString();
    EXPECT_NE(m.status().message().find(path), std::string::npos)
        << bad.name << ": " << m.status().message();
    EXPECT_NE(m.status().message().find(bad.key), std::string::npos)
        << bad.name << ": the message should name '" << bad.key << "': " << m.status().message();
  }
}

TEST(ObjectModelFileTest, NoTruncationOrMutationCrashes) {
  // Every prefix of a real model file, and 5000 random byte mutations of it, parse to a Status;
  // whatever parses is a usable model. In memory (the parser behind load()), so that the
  // thousands of cases cost no file I/O; a stride of the prefixes also goes through files.
  TempDir dir("object_io");
  const auto model = ObjectModel::fromShape(spec(ObjectShape::kBox, 60, 40, 100), options(2));
  ASSERT_TRUE(model.ok());
  const std::string path = dir.file("full.yaml");
  ASSERT_TRUE(model->save(path).ok());
  const std::string text = readTextFile(path);
  ASSERT_GT(text.size(), 100u);
  int accepted = 0;
  auto check = [&](const std::string& content) {
    const auto parsed = hotrack::object_io::parseModelText(content, "fuzz.yaml");
    if (!parsed.ok()) {
      EXPECT_EQ(parsed.status().code(), StatusCode::kParseError);
      EXPECT_EQ(parsed.status().message().rfind("fuzz.yaml", 0), 0u) << parsed.status().message();
      return;
    }
    ++accepted;
    EXPECT_EQ(static_cast<int>(parsed->gaussians.size()), parsed->options.n_gaussians);
    EXPECT_TRUE(parsed->options.validate().ok());
    for (const auto& g : parsed->gaussians) EXPECT_GT(g.sigma, 0);
  };
  for (std::size_t n = 0; n < text.size(); ++n) check(text.substr(0, n));
  std::mt19937_64 rng(17);
  const char alphabet[] = "0123456789.-+e[]{}:, \n#\"'abcxyz%\t\x7f\x80\xff";
  for (int i = 0; i < 5000; ++i) {
    std::string mutated = text;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % mutated.size();
      const char c = alphabet[rng() % (sizeof(alphabet) - 1)];
      switch (rng() % 3) {
        case 0: mutated[at] = c; break;
        case 1: mutated.insert(mutated.begin() + static_cast<std::ptrdiff_t>(at), c); break;
        default: mutated.erase(at, 1); break;
      }
    }
    check(mutated);
  }
  RecordProperty("accepted_variants", accepted);
  const int accepted_mutations = accepted;
  check(text);  // and the original parses
  EXPECT_EQ(accepted, accepted_mutations + 1);
  // Through files: prefixes at a stride, each a parse error or a model.
  const std::string probe = dir.file("probe.yaml");
  for (std::size_t n = 0; n < text.size(); n += 37) {
    writeTextFile(probe, text.substr(0, n));
    const auto loaded = ObjectModel::load(probe);
    if (!loaded.ok()) {
      EXPECT_EQ(loaded.status().code(), StatusCode::kParseError);
      EXPECT_NE(loaded.status().message().find(probe), std::string::npos);
    }
  }
}

}  // namespace
