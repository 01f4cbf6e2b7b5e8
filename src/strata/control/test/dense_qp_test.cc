#include "strata/control/dense_qp.h"

#include <gtest/gtest.h>

#include "strata/core/rng.h"

namespace strata {
namespace {

TEST(DenseQp, SolvesASmallQpExactly) {
  // min (x0 − 1)² + (x1 − 2)²  s.t.  x0 + x1 ≤ 1  →  x = (0, 1)
  DenseQp qp(2, 4);
  qp.G = 2.0 * Eigen::Matrix2d::Identity();
  qp.a = Eigen::Vector2d(-2.0, -4.0);
  qp.normals.col(0) = Eigen::Vector2d(-1.0, -1.0);
  qp.b[0] = -1.0;
  qp.num_constraints = 1;
  ASSERT_EQ(qp.solve(), DenseQp::Status::kOptimal);
  EXPECT_NEAR(qp.x()[0], 0.0, 1e-12);
  EXPECT_NEAR(qp.x()[1], 1.0, 1e-12);
  EXPECT_NEAR(qp.multiplier(0), 2.0, 1e-12);
}

// Random QPs: the answer satisfies the KKT conditions.
TEST(DenseQp, RandomQpsSatisfyKkt) {
  Rng rng(7);
  const int n = 8, m = 20;
  DenseQp qp(n, m);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a(i, j) = rng.normal();
    }
    qp.G = a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i) qp.a[i] = 3.0 * rng.normal();
    for (int c = 0; c < m; ++c) {
      for (int i = 0; i < n; ++i) qp.normals(i, c) = rng.normal();
      qp.b[c] = -rng.uniform(0.0, 1.0);  // x = 0 is feasible
    }
    qp.num_constraints = m;
    ASSERT_EQ(qp.solve(), DenseQp::Status::kOptimal);
    const Eigen::VectorXd& x = qp.x();
    Eigen::VectorXd stat = qp.G * x + qp.a;
    for (int c = 0; c < m; ++c) {
      const double s = qp.normals.col(c).dot(x) - qp.b[c];
      EXPECT_GE(s, -1e-9);
      EXPECT_GE(qp.multiplier(c), -1e-12);
      EXPECT_NEAR(qp.multiplier(c) * s, 0.0, 1e-8);
      stat -= qp.multiplier(c) * qp.normals.col(c);
    }
    EXPECT_LT(stat.norm(), 1e-8);
  }
}

TEST(DenseQp, ContradictoryConstraintIsSkipped) {
  DenseQp qp(1, 2);
  qp.G(0, 0) = 1.0;
  qp.a[0] = 0.0;
  qp.normals(0, 0) = 1.0;  // x ≥ 1
  qp.b[0] = 1.0;
  qp.normals(0, 1) = -1.0;  // x ≤ −1
  qp.b[1] = 1.0;
  qp.num_constraints = 2;
  EXPECT_EQ(qp.solve(), DenseQp::Status::kPartial);
  EXPECT_EQ(qp.num_skipped(), 1);
}

}  // namespace
}  // namespace strata
