// tracked.csv: written row by row, read back by readPointTable (points to 0.001 mm, the
// tracker's columns as extra columns) and by a plain CSV split of the header.
#include <gtest/gtest.h>
#include <hotrack/groundtruth.h>
#include <hotrack/hand_model.h>
#include <hotrack/scene.h>
#include <hotrack/tracked_table.h>

#include <cmath>
#include <sstream>

#include "support/test_support.h"

using namespace hotrack;
using hotrack_test::TempDir;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

struct Fixture {
  HandModel model;
  HandPose pose;
  HandKinematics kinematics;
  ObjectShapeSpec box, cylinder;
  RigidPose cam_from_object;

  Fixture() {
    pose.rotation =
        Eigen::AngleAxisd(2.5, Eigen::Vector3d(0.2, -0.7, 0.4).normalized()).toRotationMatrix();
    pose.translation = Eigen::Vector3d(12.25, -40.5, 433.125);
    for (int i = 0; i < kHandNumAngles; ++i) pose.angles[i] = 0.01 * (i + 1) * (i % 2 ? -1 : 1);
    EXPECT_TRUE(model.evaluate(pose, &kinematics, false).ok());
    box.shape = ObjectShape::kBox;
    box.size_mm = Eigen::Vector3d(40, 60, 90);
    cylinder.shape = ObjectShape::kCylinder;
    cylinder.size_mm = Eigen::Vector3d(50, 100, 0);
    cam_from_object =
        RigidPose::fromAxisAngle(Eigen::Vector3d(0.3, -1.1, 0.6), Eigen::Vector3d(-30, 15, 390));
  }

  TrackedRow tracked(std::int64_t frame, const ObjectShapeSpec& shape) const {
    TrackedRow row;
    row.frame = frame;
    row.status = "tracked";
    row.proposal = 3;
    row.confidence = 0.875;
    row.energies = {{"total", 12.5}, {"data_hand", 3.25}, {"collision", 0.0}};
    row.stage_ms = {{"segment", 0.8}, {"optimise", 14.125}};
    row.setHand(pose, kinematics);
    row.setObject(cam_from_object, objectCornersLocal(shape));
    return row;
  }
};

TEST(TrackedTable, ReadBackWithReadPointTable) {
  TempDir dir("tracked-readback");
  const std::string path = dir.file("tracked.csv");
  const Fixture fx;
  {
    auto writer = TrackedTableWriter::open(path);
    ASSERT_TRUE(writer.ok()) << writer.status().toString();
    ASSERT_TRUE((*writer)->write(fx.tracked(0, fx.box)).ok());
    TrackedRow lost;  // not tracked: every cell but frame and status empty
    lost.frame = 1;
    lost.status = "no_hand";
    ASSERT_TRUE((*writer)->write(lost).ok());
    ASSERT_TRUE((*writer)->write(fx.tracked(5, fx.cylinder)).ok());
    EXPECT_EQ((*writer)->rowsWritten(), 3);
    ASSERT_TRUE((*writer)->close().ok());
  }
  auto table = readPointTable(path);
  ASSERT_TRUE(table.ok()) << table.status().toString();
  ASSERT_EQ(table->rows.size(), 3u);
  EXPECT_EQ(table->rows[0].frame, 0);
  EXPECT_EQ(table->rows[1].frame, 1);
  EXPECT_EQ(table->rows[2].frame, 5);

  // The points.
  for (int r : {0, 2}) {
    const AnnotatedPoints& row = table->rows[r];
    for (int f = 0; f < kNumFingertips; ++f) {
      ASSERT_TRUE(row.fingertips[f]);
      EXPECT_LE((*row.fingertips[f] - fx.kinematics.fingertip(HandFinger(f))).cwiseAbs().maxCoeff(),
                1e-3);
    }
    const auto local = objectCornersLocal(r == 0 ? fx.box : fx.cylinder);
    for (int c = 0; c < kNumCorners; ++c) {
      ASSERT_EQ(row.corners[c].has_value(), local[c].has_value()) << r << " c" << c;
      if (local[c]) {
        EXPECT_LE((*row.corners[c] - fx.cam_from_object * *local[c]).cwiseAbs().maxCoeff(), 1e-3);
      }
    }
  }
  EXPECT_FALSE(table->rows[2].corners[1]) << "a cylinder has no c1";
  for (const auto& p : table->rows[1].fingertips) EXPECT_FALSE(p);
  for (const auto& p : table->rows[1].corners) EXPECT_FALSE(p);

  // The extra columns: the tracker's, in order.
  const TrackedTableLayout layout{{"total", "data_hand", "collision"}, {"segment", "optimise"}};
  const std::vector<std::string> all = trackedTableColumns(layout);
  const std::vector<std::string> extra(all.begin() + 25, all.end());
  ASSERT_EQ(table->extra_columns, extra);
  auto value = [&](int r, const std::string& column) -> std::optional<double> {
    for (std::size_t e = 0; e < extra.size(); ++e)
      if (extra[e] == column) return table->rows[r].extra[e];
    ADD_FAILURE() << "no column " << column;
    return std::nullopt;
  };
  EXPECT_FALSE(value(0, "status")) << "a word, not a number";
  EXPECT_EQ(value(0, "proposal"), 3.0);
  EXPECT_EQ(value(0, "confidence"), 0.875);
  EXPECT_EQ(value(0, "energy_total"), 12.5);
  EXPECT_EQ(value(0, "energy_data_hand"), 3.25);
  EXPECT_EQ(value(0, "energy_collision"), 0.0);
  EXPECT_EQ(value(0, "ms_segment"), 0.8);
  EXPECT_EQ(value(0, "ms_optimise"), 14.125);
  const std::array<double, kHandNumDofs> v = fx.pose.toVector();
  std::array<double, kHandNumDofs> back{};
  for (int d = 0; d < kHandNumDofs; ++d) {
    const std::optional<double> got = value(0, extra[3 + 5 + d]);
    ASSERT_TRUE(got) << extra[3 + 5 + d];
    EXPECT_NEAR(*got, v[d], 1e-8 * std::max(1.0, std::abs(v[d]))) << extra[3 + 5 + d];
    back[d] = *got;
  }
  // The hand columns give the pose back: its fingertips agree with the point columns.
  HandKinematics k;
  ASSERT_TRUE(fx.model.evaluate(HandPose::fromVector(back), &k, false).ok());
  for (int f = 0; f < kNumFingertips; ++f)
    EXPECT_LE((k.fingertip(HandFinger(f)) - *table->rows[0].fingertips[f]).norm(), 2e-3);
  const Eigen::Vector3d aa = fx.cam_from_object.axisAngle();
  const char* object_columns[] = {"object_tx", "object_ty", "object_tz",
                                  "object_rx", "object_ry", "object_rz"};
  for (int k3 = 0; k3 < 6; ++k3) {
    const double want = k3 < 3 ? fx.cam_from_object.translation[k3] : aa[k3 - 3];
    EXPECT_NEAR(*value(0, object_columns[k3]), want, 1e-8 * std::max(1.0, std::abs(want)));
  }
  // The lost frame: only frame (and status) are filled.
  for (std::size_t e = 0; e < extra.size(); ++e) EXPECT_FALSE(table->rows[1].extra[e]) << extra[e];
}

TEST(TrackedTable, HeaderAsPlainCsv) {
  TempDir dir("tracked-header");
  const std::string path = dir.file("tracked.csv");
  const Fixture fx;
  {
    auto writer = TrackedTableWriter::open(path);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->write(fx.tracked(0, fx.box)).ok());
  }  // closed by the destructor
  const std::vector<std::string> text = lines(hotrack_test::readTextFile(path));
  ASSERT_EQ(text.size(), 2u);
  const std::vector<std::string> header = split(text[0]);
  const std::vector<std::string>& points = pointTableColumns();
  ASSERT_GE(header.size(), points.size());
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 25), points);
  std::vector<std::string> expected = points;
  for (const char* c : {"status", "proposal", "confidence", "energy_total", "energy_data_hand",
                        "energy_collision", "ms_segment", "ms_optimise", "hand_tx", "hand_ty",
                        "hand_tz", "hand_rx", "hand_ry", "hand_rz"})
    expected.push_back(c);
  for (int d = 6; d < kHandNumDofs; ++d) expected.push_back(std::string("hand_") + handDofName(d));
  for (const char* c :
       {"object_tx", "object_ty", "object_tz", "object_rx", "object_ry", "object_rz"})
    expected.push_back(c);
  EXPECT_EQ(header, expected);
  EXPECT_EQ(header.size(), 25u + 3 + 3 + 2 + 26 + 6);
  EXPECT_EQ(header[33 + 6], "hand_thumb_cmc_flexion");
  const std::vector<std::string> row = split(text[1]);
  ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(row[25], "tracked");
  EXPECT_EQ(row[26], "3");
}

TEST(TrackedTable, LayoutAtOpenAndMatchingByName) {
  TempDir dir("tracked-layout");
  const std::string path = dir.file("tracked.csv");
  const Fixture fx;
  auto writer = TrackedTableWriter::open(path, TrackedTableLayout{{"total", "data_hand"}, {"all"}});
  ASSERT_TRUE(writer.ok());
  // The header is on disk before any row.
  EXPECT_EQ(lines(hotrack_test::readTextFile(path)).size(), 1u);
  TrackedRow row = fx.tracked(2, fx.box);
  row.energies = {{"data_hand", 4.0}};  // out of order, "total" missing: empty
  row.stage_ms = {{"all", 9.5}};
  ASSERT_TRUE((*writer)->write(row).ok());
  // Flushed per row: readable while the writer is open.
  EXPECT_EQ(lines(hotrack_test::readTextFile(path)).size(), 2u);
  row.frame = 3;
  row.energies = {{"data_hand", 1.0}, {"total", NAN}};  // not finite: empty
  ASSERT_TRUE((*writer)->write(row).ok());
  auto table = readPointTable(path);
  ASSERT_TRUE(table.ok()) << table.status().toString();
  ASSERT_EQ(table->extra_columns[3], "energy_total");
  ASSERT_EQ(table->extra_columns[4], "energy_data_hand");
  ASSERT_EQ(table->extra_columns[5], "ms_all");
  EXPECT_FALSE(table->rows[0].extra[3]);
  EXPECT_EQ(table->rows[0].extra[4], 4.0);
  EXPECT_EQ(table->rows[0].extra[5], 9.5);
  EXPECT_FALSE(table->rows[1].extra[3]);
  EXPECT_EQ(table->rows[1].extra[4], 1.0);

  // A name outside the layout: an error naming it, nothing written.
  const std::string before = hotrack_test::readTextFile(path);
  row.frame = 4;
  row.energies = {{"contact", 1.0}};
  Status s = (*writer)->write(row);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'contact' is not in the layout (total, data_hand)"),
            std::string::npos)
      << s.message();
  row.energies = {{"total", 1.0}, {"total", 2.0}};
  s = (*writer)->write(row);
  EXPECT_NE(s.message().find("appears twice"), std::string::npos) << s.message();
  row.energies.clear();
  row.stage_ms = {{"segment", 1.0}};
  EXPECT_FALSE((*writer)->write(row).ok());
  EXPECT_EQ(hotrack_test::readTextFile(path), before);
  EXPECT_EQ((*writer)->layout().energies, (std::vector<std::string>{"total", "data_hand"}));
}

TEST(TrackedTable, FirstRowFixesTheLayout) {
  TempDir dir("tracked-first");
  const std::string path = dir.file("tracked.csv");
  const Fixture fx;
  auto writer = TrackedTableWriter::open(path);
  ASSERT_TRUE(writer.ok());
  EXPECT_EQ(hotrack_test::readTextFile(path), "") << "no header before the first row";
  TrackedRow row = fx.tracked(0, fx.box);
  ASSERT_TRUE((*writer)->write(row).ok());
  EXPECT_EQ((*writer)->layout().stages, (std::vector<std::string>{"segment", "optimise"}));
  row.frame = 1;
  row.energies.push_back({"new_term", 1.0});
  EXPECT_FALSE((*writer)->write(row).ok());
}

TEST(TrackedTable, NoRowsStillGivesAHeader) {
  TempDir dir("tracked-empty");
  const std::string path = dir.file("tracked.csv");
  {
    auto writer = TrackedTableWriter::open(path);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->close().ok());
    TrackedRow row;
    const Status s = (*writer)->write(row);
    EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  }
  auto table = readPointTable(path);
  ASSERT_TRUE(table.ok()) << table.status().toString();
  EXPECT_TRUE(table->rows.empty());
  EXPECT_EQ(table->extra_columns.size(), 3u + 26 + 6);
}

TEST(TrackedTable, BadRowsAreErrors) {
  TempDir dir("tracked-bad");
  const std::string path = dir.file("tracked.csv");
  const Fixture fx;
  auto writer = TrackedTableWriter::open(path, TrackedTableLayout{});
  ASSERT_TRUE(writer.ok());
  TrackedRow good;
  good.frame = 4;
  good.status = "no_hand";
  ASSERT_TRUE((*writer)->write(good).ok());
  struct Case {
    std::function<void(TrackedRow*)> breakIt;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {[](TrackedRow* r) { r->frame = 4; }, "does not follow frame 4"},
      {[](TrackedRow* r) { r->frame = -2; }, "must be >= 0"},
      {[](TrackedRow* r) { r->status = "lost,badly"; }, "status 'lost,badly'"},
      {[](TrackedRow* r) { r->status = ""; }, "status ''"},
      {[](TrackedRow* r) { r->fingertips[2] = Eigen::Vector3d(0, NAN, 1); }, "fingertips[2]"},
      {[](TrackedRow* r) { r->corners[1] = Eigen::Vector3d(INFINITY, 0, 1); }, "corners[1]"},
      {[](TrackedRow* r) {
         r->hand_params.emplace();
         (*r->hand_params)[7] = NAN;
       },
       "hand_params[7] (thumb_cmc_abduction)"},
      {[](TrackedRow* r) {
         r->cam_from_object.emplace();
         r->cam_from_object->translation.x() = NAN;
       },
       "cam_from_object"},
      {[](TrackedRow* r) {
         r->energies = {{"total", 1}};
       },
       "'total' is not in the layout (none)"},
  };
  const std::string before = hotrack_test::readTextFile(path);
  for (const Case& c : cases) {
    TrackedRow row = good;
    row.frame = 5;
    c.breakIt(&row);
    const Status s = (*writer)->write(row);
    ASSERT_FALSE(s.ok()) << c.needle;
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find(c.needle), std::string::npos) << s.message();
  }
  EXPECT_EQ(hotrack_test::readTextFile(path), before);
  good.frame = 5;
  EXPECT_TRUE((*writer)->write(good).ok());
}

TEST(TrackedTable, BadLayoutsAndPaths) {
  TempDir dir("tracked-open");
  for (const TrackedTableLayout& layout :
       {TrackedTableLayout{{"a", "a"}, {}}, TrackedTableLayout{{"a b"}, {}},
        TrackedTableLayout{{}, {""}}, TrackedTableLayout{{}, {"x,y"}}}) {
    auto writer = TrackedTableWriter::open(dir.file("t.csv"), layout);
    ASSERT_FALSE(writer.ok());
    EXPECT_EQ(writer.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(writer.status().message().find("name"), std::string::npos);
  }
  auto writer = TrackedTableWriter::open(dir.file("no/such/dir/t.csv"));
  ASSERT_FALSE(writer.ok());
  EXPECT_EQ(writer.status().code(), StatusCode::kIoError);
  EXPECT_NE(writer.status().message().find("no/such/dir/t.csv"), std::string::npos);
  // A first row with a bad energy name.
  auto w2 = TrackedTableWriter::open(dir.file("t2.csv"));
  ASSERT_TRUE(w2.ok());
  TrackedRow row;
  row.energies = {{"bad name", 1}};
  EXPECT_FALSE((*w2)->write(row).ok());
  row.energies = {{"good", 1}};
  EXPECT_TRUE((*w2)->write(row).ok());
}

}  // namespace

// The row and layout `hotrack track` and the Python bindings write come from one place.
TEST(TrackedTable, RowFromResult) {
  const TrackedTableLayout layout = TrackedTableLayout::forTracker();
  ASSERT_TRUE(layout.validate().ok());
  ASSERT_EQ(layout.energies.size(), 2 * kProposalEnergyNames.size());
  EXPECT_EQ(layout.energies.front(), "p0_align");
  EXPECT_EQ(layout.energies.back(), "p1_coverage");
  ASSERT_EQ(layout.stages.size(), kStageNames.size());
  EXPECT_EQ(layout.stages.back(), "total");

  TrackResult result;
  result.status = TrackStatus::kTracked;
  result.chosen_proposal = 1;
  result.confidence = 0.75;
  result.fingertips[2] = Eigen::Vector3d(1, 2, 3);
  result.hand_params[4] = 0.5;
  result.proposals[1].coverage = 7;
  result.proposals[0].align = 3;
  result.ms.visibility = 2.5;
  result.has_object = true;
  result.object.translation = Eigen::Vector3d(0, 0, 400);
  result.corners[0] = Eigen::Vector3d(10, 0, 400);
  TrackedRow row = TrackedRow::fromResult(result, 12);
  EXPECT_EQ(row.frame, 12);
  EXPECT_EQ(row.status, "tracked");
  EXPECT_EQ(row.proposal, 1);
  EXPECT_EQ(row.confidence, 0.75);
  ASSERT_TRUE(row.fingertips[2].has_value());
  EXPECT_EQ(*row.fingertips[2], Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(row.hand_params.has_value());
  EXPECT_EQ((*row.hand_params)[4], 0.5);
  ASSERT_TRUE(row.cam_from_object.has_value());
  EXPECT_EQ(row.cam_from_object->translation.z(), 400);
  ASSERT_EQ(row.energies.size(), layout.energies.size());
  for (std::size_t i = 0; i < row.energies.size(); ++i)
    EXPECT_EQ(row.energies[i].first, layout.energies[i]);
  EXPECT_EQ(row.energies.front().second, 3);
  EXPECT_EQ(row.energies.back().second, 7);
  ASSERT_EQ(row.stage_ms.size(), kStageNames.size());
  EXPECT_EQ(row.stage_ms[3].first, "visibility");
  EXPECT_EQ(row.stage_ms[3].second, 2.5);

  // Without a pose: the status and the stage times only.
  result.status = TrackStatus::kNoHand;
  row = TrackedRow::fromResult(result, 13);
  EXPECT_EQ(row.status, "no_hand");
  EXPECT_EQ(row.proposal, -1);
  EXPECT_FALSE(row.fingertips[2].has_value());
  EXPECT_FALSE(row.cam_from_object.has_value());
  EXPECT_TRUE(row.energies.empty());
  EXPECT_EQ(row.stage_ms.size(), kStageNames.size());

  EXPECT_TRUE(std::isnan(proposalEnergy(result.proposals[0], -1)));
  EXPECT_TRUE(std::isnan(proposalEnergy(result.proposals[0], 12)));
  EXPECT_TRUE(std::isnan(stageTime(result.ms, 7)));
  EXPECT_FALSE(hasPose(TrackStatus::kNoHand));
  EXPECT_TRUE(hasPose(TrackStatus::kLost));
}
