#include "constraint/algebra/dual_quaternion.h"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "constraint/algebra/nearest_rotation.h"

namespace constraint {
namespace {

Eigen::Matrix4d RandomTransform(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q.toRotationMatrix();
  m.topRightCorner<3, 1>() << 3 * u(rng), 3 * u(rng), 3 * u(rng);
  return m;
}

TEST(DualQuaternionTest, RoundTripThroughMatrices) {
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Matrix4d m = RandomTransform(rng);
    EXPECT_LT((TransformFromDualQuaternion(DualQuaternionFromTransform(m)) - m).cwiseAbs().maxCoeff(),
              1e-13);
  }
}

TEST(DualQuaternionTest, ProductComposesLikeMatrices) {
  std::mt19937 rng(2);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Matrix4d a = RandomTransform(rng), b = RandomTransform(rng);
    const DualQuaternion<double> g = DualQuaternionFromTransform(a) * DualQuaternionFromTransform(b);
    EXPECT_LT((TransformFromDualQuaternion(g) - a * b).cwiseAbs().maxCoeff(), 1e-12);
    // g g* is real (the Study condition, Eq. 2.7).
    const DualQuaternion<double> n = g * g.Conjugate();
    for (int c = 1; c < 8; ++c) EXPECT_NEAR(n.component(c), 0.0, 1e-12) << c;
  }
}

TEST(DualQuaternionTest, NearestRotationRepairsRoundedMatrices) {
  Eigen::Matrix4d t;  // the 6R target of thesis Table 4.4, printed with 4 digits
  t << -0.7601, -0.6416, 0.1022, -1.1401, 0.1333, 0, 0.991, 0, -0.6359, 0.7669, 0.0855, 0, 0, 0,
      0, 1;
  double change = 0;
  const Eigen::Matrix4d r = NearestRigidTransform(t, &change);
  const Eigen::Matrix3d rot = r.topLeftCorner<3, 3>();
  EXPECT_LT((rot * rot.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 4e-15);
  EXPECT_NEAR(rot.determinant(), 1.0, 4e-15);
  EXPECT_GT(change, 1e-6);
  EXPECT_LT(change, 1e-3);
}

}  // namespace
}  // namespace constraint
