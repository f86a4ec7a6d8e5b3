// Tests of hotrack/pose.h: RigidPose composition, inverse, axis-angle and quaternion
// conversions, and rotationDistance.
#include <gtest/gtest.h>
#include <hotrack/pose.h>

#include <cmath>
#include <random>

namespace {

using hotrack::RigidPose;

constexpr double kPi = 3.14159265358979323846;

class RandomPoses {
 public:
  explicit RandomPoses(unsigned seed) : rng_(seed) {}

  Eigen::Quaterniond unitQuaternion() {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Quaterniond q(n(rng_), n(rng_), n(rng_), n(rng_));
    q.normalize();
    return q;
  }
  Eigen::Vector3d unitAxis() {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d a(n(rng_), n(rng_), n(rng_));
    return a.normalized();
  }
  Eigen::Vector3d vector(double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return {u(rng_), u(rng_), u(rng_)};
  }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  RigidPose pose() { return RigidPose::fromQuaternion(unitQuaternion(), vector(1000.0)); }

 private:
  std::mt19937 rng_;
};

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_LE((a - b).norm(), tol) << "a = " << a.transpose() << "\nb = " << b.transpose();
}

void expectNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol) {
  EXPECT_LE((a - b).norm(), tol) << "a =\n" << a << "\nb =\n" << b;
}

void expectNear(const RigidPose& a, const RigidPose& b, double tol) {
  expectNear(a.rotation, b.rotation, tol);
  expectNear(a.translation, b.translation, tol);
}

void expectRotation(const Eigen::Matrix3d& r, double tol) {
  EXPECT_LE((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), tol) << r;
  EXPECT_NEAR(r.determinant(), 1.0, tol) << r;
}

TEST(RigidPose, DefaultAndIdentity) {
  const RigidPose def;
  EXPECT_EQ(def.rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(def.translation, Eigen::Vector3d::Zero());
  const RigidPose id = RigidPose::identity();
  EXPECT_EQ(id.rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(id.translation, Eigen::Vector3d::Zero());
  const Eigen::Vector3d p(1.5, -2.0, 300.0);
  EXPECT_EQ(id * p, p);
}

TEST(RigidPose, ApplyIsRotationThenTranslation) {
  // 90° about z: x → y, y → -x.
  const RigidPose pose =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, kPi / 2), Eigen::Vector3d(10, 20, 30));
  expectNear(pose * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(10, 21, 30), 1e-12);
  expectNear(pose * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(9, 20, 30), 1e-12);
  expectNear(pose * Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(10, 20, 31), 1e-12);
}

TEST(RigidPose, CompositionMapsThroughBothTransforms) {
  RandomPoses rnd(1);
  for (int i = 0; i < 100; ++i) {
    const RigidPose a_from_b = rnd.pose();
    const RigidPose b_from_c = rnd.pose();
    const Eigen::Vector3d p_c = rnd.vector(500.0);
    expectNear((a_from_b * b_from_c) * p_c, a_from_b * (b_from_c * p_c), 1e-9);
  }
}

TEST(RigidPose, CompositionIsAssociative) {
  RandomPoses rnd(2);
  for (int i = 0; i < 100; ++i) {
    const RigidPose a = rnd.pose();
    const RigidPose b = rnd.pose();
    const RigidPose c = rnd.pose();
    expectNear((a * b) * c, a * (b * c), 1e-9);
  }
}

TEST(RigidPose, IdentityIsNeutral) {
  RandomPoses rnd(3);
  for (int i = 0; i < 50; ++i) {
    const RigidPose a = rnd.pose();
    expectNear(a * RigidPose::identity(), a, 1e-12);
    expectNear(RigidPose::identity() * a, a, 1e-12);
  }
}

TEST(RigidPose, CompositionIsNotCommutative) {
  const RigidPose rx =
      RigidPose::fromAxisAngle(Eigen::Vector3d(kPi / 2, 0, 0), Eigen::Vector3d::Zero());
  const RigidPose rz =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, kPi / 2), Eigen::Vector3d::Zero());
  EXPECT_GT(((rx * rz).rotation - (rz * rx).rotation).norm(), 0.5);
  // A pure translation then a rotation differs from the other order.
  RigidPose t;
  t.translation = Eigen::Vector3d(1, 0, 0);
  expectNear((rz * t).translation, Eigen::Vector3d(0, 1, 0), 1e-12);
  expectNear((t * rz).translation, Eigen::Vector3d(1, 0, 0), 1e-12);
}

TEST(RigidPose, Inverse) {
  RandomPoses rnd(4);
  for (int i = 0; i < 100; ++i) {
    const RigidPose pose = rnd.pose();
    const RigidPose inv = pose.inverse();
    const Eigen::Vector3d p = rnd.vector(800.0);
    expectNear(inv * (pose * p), p, 1e-9);
    expectNear(pose * (inv * p), p, 1e-9);
    expectNear(pose * inv, RigidPose::identity(), 1e-9);
    expectNear(inv * pose, RigidPose::identity(), 1e-9);
    expectNear(inv.inverse(), pose, 1e-9);
    expectRotation(inv.rotation, 1e-12);
  }
}

TEST(RigidPose, InverseOfAKnownPose) {
  const RigidPose pose =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, kPi / 2), Eigen::Vector3d(10, 0, 0));
  const RigidPose inv = pose.inverse();
  // pose maps (0,0,0) to (10,0,0); inv maps it back.
  expectNear(inv * Eigen::Vector3d(10, 0, 0), Eigen::Vector3d::Zero(), 1e-12);
  // inv.translation = -R^T t = -(rotation by -90° of (10,0,0)) = -(0,-10,0).
  expectNear(inv.translation, Eigen::Vector3d(0, 10, 0), 1e-12);
}

TEST(RigidPose, FromAxisAngleOfAKnownRotation) {
  const RigidPose pose =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, kPi / 2), Eigen::Vector3d(1, 2, 3));
  Eigen::Matrix3d expected;
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  expectNear(pose.rotation, expected, 1e-12);
  EXPECT_EQ(pose.translation, Eigen::Vector3d(1, 2, 3));
}

TEST(RigidPose, FromAxisAngleOfZeroIsIdentity) {
  const RigidPose pose =
      RigidPose::fromAxisAngle(Eigen::Vector3d::Zero(), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(pose.rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(pose.translation, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(pose.axisAngle(), Eigen::Vector3d::Zero());
}

TEST(RigidPose, AxisAngleRoundTripAtRandomRotations) {
  RandomPoses rnd(5);
  for (int i = 0; i < 500; ++i) {
    const double angle = rnd.uniform(0.0, kPi - 1e-3);
    const Eigen::Vector3d aa = rnd.unitAxis() * angle;
    const RigidPose pose = RigidPose::fromAxisAngle(aa, Eigen::Vector3d::Zero());
    expectRotation(pose.rotation, 1e-12);
    const Eigen::Vector3d back = pose.axisAngle();
    expectNear(back, aa, 1e-9);
    EXPECT_LE(back.norm(), kPi + 1e-12);
  }
}

TEST(RigidPose, AxisAngleRoundTripNearZero) {
  RandomPoses rnd(6);
  for (double angle : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15}) {
    for (int i = 0; i < 20; ++i) {
      SCOPED_TRACE(angle);
      const Eigen::Vector3d aa = rnd.unitAxis() * angle;
      const RigidPose pose = RigidPose::fromAxisAngle(aa, Eigen::Vector3d::Zero());
      expectRotation(pose.rotation, 1e-12);
      expectNear(pose.axisAngle(), aa, 1e-12);
    }
  }
}

TEST(RigidPose, AxisAngleRoundTripNearPi) {
  RandomPoses rnd(7);
  for (double delta : {1e-3, 1e-6, 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      SCOPED_TRACE(delta);
      const Eigen::Vector3d aa = rnd.unitAxis() * (kPi - delta);
      const RigidPose pose = RigidPose::fromAxisAngle(aa, Eigen::Vector3d::Zero());
      expectRotation(pose.rotation, 1e-12);
      const Eigen::Vector3d back = pose.axisAngle();
      expectNear(back, aa, 1e-9);
      EXPECT_LE(back.norm(), kPi + 1e-12);
    }
  }
}

TEST(RigidPose, AxisAngleAtExactlyPi) {
  // At π the axis sign is ambiguous: (π, n) and (π, −n) are the same rotation.
  RandomPoses rnd(8);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d axis = rnd.unitAxis();
    const RigidPose pose = RigidPose::fromAxisAngle(axis * kPi, Eigen::Vector3d::Zero());
    const Eigen::Vector3d back = pose.axisAngle();
    EXPECT_NEAR(back.norm(), kPi, 1e-9);
    EXPECT_NEAR(std::abs(back.normalized().dot(axis)), 1.0, 1e-9);
    expectNear(RigidPose::fromAxisAngle(back, Eigen::Vector3d::Zero()).rotation, pose.rotation,
               1e-9);
  }
}

TEST(RigidPose, AxisAngleOfARandomRotationMatrixRoundTrips) {
  RandomPoses rnd(9);
  for (int i = 0; i < 500; ++i) {
    const RigidPose pose = rnd.pose();
    const Eigen::Vector3d aa = pose.axisAngle();
    EXPECT_LE(aa.norm(), kPi + 1e-12);
    const RigidPose back = RigidPose::fromAxisAngle(aa, pose.translation);
    expectNear(back.rotation, pose.rotation, 1e-9);
  }
}

TEST(RigidPose, FromQuaternionNormalises) {
  // (w, x, y, z) = (2, 2, 0, 0): 90° about x, norm 2√2.
  const RigidPose pose =
      RigidPose::fromQuaternion(Eigen::Quaterniond(2, 2, 0, 0), Eigen::Vector3d(7, 8, 9));
  Eigen::Matrix3d expected;
  expected << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  expectNear(pose.rotation, expected, 1e-12);
  expectRotation(pose.rotation, 1e-12);
  EXPECT_EQ(pose.translation, Eigen::Vector3d(7, 8, 9));
}

TEST(RigidPose, FromQuaternionNormalisesRandomNonUnitQuaternions) {
  RandomPoses rnd(10);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond unit = rnd.unitQuaternion();
    const double scale = rnd.uniform(0.01, 100.0);
    const Eigen::Quaterniond scaled(unit.w() * scale, unit.x() * scale, unit.y() * scale,
                                    unit.z() * scale);
    const RigidPose pose = RigidPose::fromQuaternion(scaled, Eigen::Vector3d::Zero());
    expectRotation(pose.rotation, 1e-12);
    expectNear(pose.rotation, unit.toRotationMatrix(), 1e-12);
    // quaternion() gives back the same rotation (up to sign).
    const Eigen::Quaterniond q = pose.quaternion();
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(q.dot(unit)), 1.0, 1e-12);
  }
}

TEST(RigidPose, StaysOrthonormalAfterManyCompositions) {
  RandomPoses rnd(11);
  RigidPose acc;
  Eigen::Matrix3d reference = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 1000; ++i) {
    const RigidPose step = rnd.pose();
    acc = acc * step;
    reference = reference * step.rotation;
  }
  expectRotation(acc.rotation, 1e-9);
  expectNear(acc.rotation, reference, 1e-9);
}

TEST(RigidPose, RotationDistanceOfKnownRotations) {
  const Eigen::Vector3d t0 = Eigen::Vector3d::Zero();
  const RigidPose id = RigidPose::identity();
  const RigidPose z90 = RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, kPi / 2), t0);
  EXPECT_NEAR(hotrack::rotationDistance(id, z90), kPi / 2, 1e-12);
  EXPECT_NEAR(hotrack::rotationDistance(z90, id), kPi / 2, 1e-12);
  EXPECT_NEAR(hotrack::rotationDistance(id, id), 0.0, 1e-12);
  EXPECT_NEAR(hotrack::rotationDistance(z90, z90), 0.0, 1e-7);

  const RigidPose x180 = RigidPose::fromAxisAngle(Eigen::Vector3d(kPi, 0, 0), t0);
  EXPECT_NEAR(hotrack::rotationDistance(id, x180), kPi, 1e-7);

  const RigidPose y30 = RigidPose::fromAxisAngle(Eigen::Vector3d(0, kPi / 6, 0), t0);
  EXPECT_NEAR(hotrack::rotationDistance(id, y30), kPi / 6, 1e-12);
  // 90° about z and 30° about z: 60° apart.
  const RigidPose z30 = RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, kPi / 6), t0);
  EXPECT_NEAR(hotrack::rotationDistance(z30, z90), kPi / 3, 1e-12);
  // +90° and −90° about z: 180° apart.
  const RigidPose zm90 = RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, -kPi / 2), t0);
  EXPECT_NEAR(hotrack::rotationDistance(z90, zm90), kPi, 1e-7);
}

TEST(RigidPose, RotationDistanceIgnoresTranslation) {
  const RigidPose a =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(100, 0, 0));
  const RigidPose b =
      RigidPose::fromAxisAngle(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0, -50, 9));
  EXPECT_NEAR(hotrack::rotationDistance(a, b), 0.0, 1e-7);
}

TEST(RigidPose, RotationDistanceOfRandomRelativeRotations) {
  RandomPoses rnd(12);
  for (int i = 0; i < 200; ++i) {
    const RigidPose a = rnd.pose();
    const double angle = rnd.uniform(1e-3, kPi - 1e-3);
    const RigidPose delta =
        RigidPose::fromAxisAngle(rnd.unitAxis() * angle, Eigen::Vector3d::Zero());
    const RigidPose b = a * delta;
    const double d = hotrack::rotationDistance(a, b);
    EXPECT_NEAR(d, angle, 1e-9);
    EXPECT_NEAR(hotrack::rotationDistance(b, a), d, 1e-12);
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, kPi);
  }
}

}  // namespace
