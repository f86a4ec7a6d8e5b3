// Tests of hotrack/scene.h: hand side and object shape names, shape validation, the annotated
// corner points, part labels.
#include <gtest/gtest.h>
#include <hotrack/scene.h>

#include <limits>
#include <string>

namespace {

using hotrack::HandSide;
using hotrack::ObjectShape;
using hotrack::ObjectShapeSpec;
using hotrack::PartLabel;
using hotrack::StatusCode;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ObjectShapeSpec spec(ObjectShape shape, double a, double b, double c) {
  ObjectShapeSpec s;
  s.shape = shape;
  s.size_mm = Eigen::Vector3d(a, b, c);
  return s;
}

TEST(HandSide, Names) {
  EXPECT_STREQ(hotrack::handSideName(HandSide::kLeft), "left");
  EXPECT_STREQ(hotrack::handSideName(HandSide::kRight), "right");
}

TEST(HandSide, ParseAcceptsTheNames) {
  const hotrack::Expected<HandSide> left = hotrack::parseHandSide("left");
  ASSERT_TRUE(left.ok());
  EXPECT_EQ(*left, HandSide::kLeft);
  const hotrack::Expected<HandSide> right = hotrack::parseHandSide("right");
  ASSERT_TRUE(right.ok());
  EXPECT_EQ(*right, HandSide::kRight);
  // Round trip through the name.
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const hotrack::Expected<HandSide> parsed = hotrack::parseHandSide(hotrack::handSideName(side));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, side);
  }
}

TEST(HandSide, ParseRejectsOtherTextNamingIt) {
  for (const char* text : {"Left", "RIGHT", "", "both", "left ", "l"}) {
    SCOPED_TRACE(text);
    const hotrack::Expected<HandSide> parsed = hotrack::parseHandSide(text);
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.status().code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(contains(parsed.status().message(), "'" + std::string(text) + "'"))
        << parsed.status().message();
  }
}

TEST(ObjectShape, Names) {
  EXPECT_STREQ(hotrack::objectShapeName(ObjectShape::kNone), "none");
  EXPECT_STREQ(hotrack::objectShapeName(ObjectShape::kBox), "box");
  EXPECT_STREQ(hotrack::objectShapeName(ObjectShape::kCylinder), "cylinder");
  EXPECT_STREQ(hotrack::objectShapeName(ObjectShape::kSphere), "sphere");
}

TEST(ObjectShape, ParseAcceptsTheNames) {
  for (ObjectShape shape :
       {ObjectShape::kNone, ObjectShape::kBox, ObjectShape::kCylinder, ObjectShape::kSphere}) {
    const std::string name = hotrack::objectShapeName(shape);
    SCOPED_TRACE(name);
    const hotrack::Expected<ObjectShape> parsed = hotrack::parseObjectShape(name);
    ASSERT_TRUE(parsed.ok()) << parsed.status().toString();
    EXPECT_EQ(*parsed, shape);
  }
  EXPECT_EQ(hotrack::parseObjectShape("box").valueOr(ObjectShape::kNone), ObjectShape::kBox);
  EXPECT_EQ(hotrack::parseObjectShape("cylinder").valueOr(ObjectShape::kNone),
            ObjectShape::kCylinder);
  EXPECT_EQ(hotrack::parseObjectShape("sphere").valueOr(ObjectShape::kNone), ObjectShape::kSphere);
}

TEST(ObjectShape, ParseRejectsOtherTextNamingIt) {
  for (const char* text : {"cube", "Box", "", "spheres", " cylinder"}) {
    SCOPED_TRACE(text);
    const hotrack::Expected<ObjectShape> parsed = hotrack::parseObjectShape(text);
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.status().code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(contains(parsed.status().message(), "'" + std::string(text) + "'"))
        << parsed.status().message();
  }
}

TEST(ObjectShapeSpec, SizeCount) {
  EXPECT_EQ(spec(ObjectShape::kBox, 1, 1, 1).sizeCount(), 3);
  EXPECT_EQ(spec(ObjectShape::kCylinder, 1, 1, 1).sizeCount(), 2);
  EXPECT_EQ(spec(ObjectShape::kSphere, 1, 1, 1).sizeCount(), 1);
  EXPECT_EQ(spec(ObjectShape::kNone, 1, 1, 1).sizeCount(), 0);
  EXPECT_EQ(ObjectShapeSpec().sizeCount(), 0);
}

TEST(ObjectShapeSpec, DefaultIsNoneAndValid) {
  const ObjectShapeSpec s;
  EXPECT_EQ(s.shape, ObjectShape::kNone);
  EXPECT_EQ(s.size_mm, Eigen::Vector3d::Zero());
  EXPECT_TRUE(s.validate().ok());
}

TEST(ObjectShapeSpec, ValidateAcceptsPositiveSizes) {
  EXPECT_TRUE(spec(ObjectShape::kBox, 60, 40, 20).validate().ok());
  EXPECT_TRUE(spec(ObjectShape::kCylinder, 70, 120, 0).validate().ok());
  EXPECT_TRUE(spec(ObjectShape::kSphere, 65, 0, 0).validate().ok());
}

TEST(ObjectShapeSpec, ValidateIgnoresUnusedComponents) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(spec(ObjectShape::kCylinder, 70, 120, -5).validate().ok());
  EXPECT_TRUE(spec(ObjectShape::kCylinder, 70, 120, nan).validate().ok());
  EXPECT_TRUE(spec(ObjectShape::kSphere, 65, -1, nan).validate().ok());
  EXPECT_TRUE(spec(ObjectShape::kNone, nan, -1, 0).validate().ok());
}

TEST(ObjectShapeSpec, ValidateRejectsBadSizesNamingTheIndex) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    ObjectShapeSpec spec;
    int index;
  };
  const Case cases[] = {
      {spec(ObjectShape::kBox, 0, 40, 20), 0},        {spec(ObjectShape::kBox, 60, -40, 20), 1},
      {spec(ObjectShape::kBox, 60, 40, nan), 2},      {spec(ObjectShape::kBox, 60, 40, inf), 2},
      {spec(ObjectShape::kCylinder, -70, 120, 0), 0}, {spec(ObjectShape::kCylinder, 70, 0, 0), 1},
      {spec(ObjectShape::kCylinder, 70, nan, 0), 1},  {spec(ObjectShape::kSphere, 0, 0, 0), 0},
      {spec(ObjectShape::kSphere, nan, 1, 1), 0},
      // Above 10^6 mm (what ObjectModel::fromShape accepts): 1e300 used to pass `hotrack info`.
      {spec(ObjectShape::kBox, 60, 1e300, 20), 1},
      {spec(ObjectShape::kSphere, 1e6 + 1, 0, 0), 0},
  };
  for (const Case& c : cases) {
    const std::string label =
        std::string(hotrack::objectShapeName(c.spec.shape)) + " index " + std::to_string(c.index);
    SCOPED_TRACE(label);
    const hotrack::Status s = c.spec.validate();
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(contains(s.message(), "size_mm[" + std::to_string(c.index) + "]")) << s.message();
    EXPECT_TRUE(contains(s.message(), hotrack::objectShapeName(c.spec.shape))) << s.message();
  }
  EXPECT_TRUE(spec(ObjectShape::kBox, 1e6, 1e6, 1e6).validate().ok());
  EXPECT_EQ(spec(ObjectShape::kBox, 60, 1e300, 20).validate().message(),
            "object.size_mm[1] = 1e+300 for a box: must be a positive length in mm, at most 1e6");
}

TEST(ObjectCornersLocal, Box) {
  const auto corners = hotrack::objectCornersLocal(spec(ObjectShape::kBox, 60, 40, 20));
  ASSERT_TRUE(corners[0].has_value());
  ASSERT_TRUE(corners[1].has_value());
  ASSERT_TRUE(corners[2].has_value());
  EXPECT_EQ(*corners[0], Eigen::Vector3d(-30, -20, -10));
  EXPECT_EQ(*corners[1], Eigen::Vector3d(+30, -20, -10));
  EXPECT_EQ(*corners[2], Eigen::Vector3d(-30, +20, -10));
  // c0→c1 is edge a along x, c0→c2 is edge b along y.
  EXPECT_DOUBLE_EQ((*corners[1] - *corners[0]).norm(), 60.0);
  EXPECT_DOUBLE_EQ((*corners[2] - *corners[0]).norm(), 40.0);
}

TEST(ObjectCornersLocal, BoxWithUnequalOddSizes) {
  const auto corners = hotrack::objectCornersLocal(spec(ObjectShape::kBox, 7, 3, 5));
  ASSERT_TRUE(corners[0] && corners[1] && corners[2]);
  EXPECT_EQ(*corners[0], Eigen::Vector3d(-3.5, -1.5, -2.5));
  EXPECT_EQ(*corners[1], Eigen::Vector3d(3.5, -1.5, -2.5));
  EXPECT_EQ(*corners[2], Eigen::Vector3d(-3.5, 1.5, -2.5));
}

TEST(ObjectCornersLocal, Cylinder) {
  // (diameter, height): the corners are the centres of the bottom and top faces.
  const auto corners = hotrack::objectCornersLocal(spec(ObjectShape::kCylinder, 70, 120, 999));
  ASSERT_TRUE(corners[0].has_value());
  EXPECT_FALSE(corners[1].has_value());
  ASSERT_TRUE(corners[2].has_value());
  EXPECT_EQ(*corners[0], Eigen::Vector3d(0, 0, -60));
  EXPECT_EQ(*corners[2], Eigen::Vector3d(0, 0, +60));
}

TEST(ObjectCornersLocal, Sphere) {
  const auto corners = hotrack::objectCornersLocal(spec(ObjectShape::kSphere, 65, 10, 20));
  ASSERT_TRUE(corners[0].has_value());
  EXPECT_EQ(*corners[0], Eigen::Vector3d::Zero());
  EXPECT_FALSE(corners[1].has_value());
  EXPECT_FALSE(corners[2].has_value());
}

TEST(ObjectCornersLocal, None) {
  const auto corners = hotrack::objectCornersLocal(spec(ObjectShape::kNone, 10, 20, 30));
  EXPECT_FALSE(corners[0].has_value());
  EXPECT_FALSE(corners[1].has_value());
  EXPECT_FALSE(corners[2].has_value());
}

TEST(PartLabel, ValuesAndNames) {
  EXPECT_EQ(static_cast<int>(PartLabel::kBackground), 0);
  EXPECT_EQ(static_cast<int>(PartLabel::kArm), 1);
  EXPECT_EQ(static_cast<int>(PartLabel::kPalm), 2);
  EXPECT_EQ(static_cast<int>(PartLabel::kThumb), 3);
  EXPECT_EQ(static_cast<int>(PartLabel::kIndex), 4);
  EXPECT_EQ(static_cast<int>(PartLabel::kMiddle), 5);
  EXPECT_EQ(static_cast<int>(PartLabel::kRing), 6);
  EXPECT_EQ(static_cast<int>(PartLabel::kLittle), 7);
  EXPECT_EQ(static_cast<int>(PartLabel::kObject), 8);
  EXPECT_EQ(hotrack::kNumPartLabels, 9);
  static_assert(sizeof(PartLabel) == 1, "labels are stored as 8-bit values");

  const char* const expected[] = {"background", "arm",  "palm",   "thumb", "index",
                                  "middle",     "ring", "little", "object"};
  for (int i = 0; i < hotrack::kNumPartLabels; ++i) {
    SCOPED_TRACE(i);
    EXPECT_STREQ(hotrack::partLabelName(static_cast<PartLabel>(i)), expected[i]);
  }
  EXPECT_STREQ(hotrack::partLabelName(static_cast<PartLabel>(200)), "unknown");
}

TEST(IsotropicGaussian, Defaults) {
  const hotrack::IsotropicGaussian g;
  EXPECT_EQ(g.mean, Eigen::Vector3d::Zero());
  EXPECT_EQ(g.sigma, 1.0);
  EXPECT_EQ(g.weight, 1.0);
}

}  // namespace
