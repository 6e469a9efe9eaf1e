#include <gtest/gtest.h>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/random.h"

using namespace agri_fly;

TEST(Polynomial, DerivativesMatchClosedForm) {
  // p(t) = 1 + 2t + 3t^2 + 4t^3
  const std::vector<double> c{1, 2, 3, 4};
  const double t = 0.7;
  EXPECT_DOUBLE_EQ(evaluatePolynomial(c, t, 0), 1 + 2 * t + 3 * t * t + 4 * t * t * t);
  EXPECT_DOUBLE_EQ(evaluatePolynomial(c, t, 1), 2 + 6 * t + 12 * t * t);
  EXPECT_DOUBLE_EQ(evaluatePolynomial(c, t, 2), 6 + 24 * t);
  EXPECT_DOUBLE_EQ(evaluatePolynomial(c, t, 3), 24);
  EXPECT_DOUBLE_EQ(evaluatePolynomial(c, t, 4), 0);
}

TEST(Polynomial, QuinticMeetsBoundaryConditions) {
  Random rng(42);
  for (int trial = 0; trial < 100; ++trial) {
    const double p0 = rng.uniform(-5, 5), v0 = rng.uniform(-3, 3), a0 = rng.uniform(-9, 9);
    const double p1 = rng.uniform(-5, 5), v1 = rng.uniform(-3, 3), a1 = rng.uniform(-9, 9);
    const double T = rng.uniform(0.2, 4.0);
    const auto c = quinticCoefficients(p0, v0, a0, p1, v1, a1, T);
    EXPECT_NEAR(evaluatePolynomial(c, 0, 0), p0, 1e-12);
    EXPECT_NEAR(evaluatePolynomial(c, 0, 1), v0, 1e-12);
    EXPECT_NEAR(evaluatePolynomial(c, 0, 2), a0, 1e-12);
    EXPECT_NEAR(evaluatePolynomial(c, T, 0), p1, 1e-9);
    EXPECT_NEAR(evaluatePolynomial(c, T, 1), v1, 1e-9);
    EXPECT_NEAR(evaluatePolynomial(c, T, 2), a1, 1e-9);
  }
}

TEST(PolynomialTrajectory, EvaluatesAcrossSegmentsAndHoldsAtEnds) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 2, 3), c(-1, 0, 2);
  PolynomialTrajectory traj(10.0, {PolynomialTrajectory::quinticRestToRest(a, b, 0, 1, 2.0),
                                   PolynomialTrajectory::quinticRestToRest(b, c, 1, 0.5, 1.0)});
  EXPECT_EQ(traj.validate(), "");
  EXPECT_DOUBLE_EQ(traj.duration(), 3.0);
  EXPECT_TRUE(traj.evaluate(5.0).position_m.isApprox(a));
  EXPECT_NEAR((traj.evaluate(12.0).position_m - b).norm(), 0, 1e-12);
  EXPECT_NEAR(traj.evaluate(12.0).yaw_rad, 1.0, 1e-12);
  EXPECT_NEAR((traj.evaluate(13.0).position_m - c).norm(), 0, 1e-12);
  const auto after = traj.evaluate(20.0);
  EXPECT_NEAR((after.position_m - c).norm(), 0, 1e-12);
  EXPECT_EQ(after.velocity_mps.norm(), 0.0);
  EXPECT_NEAR(after.yaw_rad, 0.5, 1e-12);
  // Midpoint of a symmetric rest-to-rest quintic is the geometric midpoint, at peak speed 15/8 * d/T.
  const auto mid = traj.evaluate(11.0);
  EXPECT_NEAR((mid.position_m - 0.5 * (a + b)).norm(), 0, 1e-12);
  EXPECT_NEAR(mid.velocity_mps.norm(), 15.0 / 8.0 * (b - a).norm() / 2.0, 1e-12);
}

TEST(PolynomialTrajectory, ValidateNamesTheProblem) {
  EXPECT_EQ(PolynomialTrajectory().validate(), "trajectory has no segments");
  auto s = PolynomialTrajectory::quinticRestToRest({0, 0, 0}, {1, 0, 0}, 0, 0, 1.0);
  auto gap = PolynomialTrajectory::quinticRestToRest({2, 0, 0}, {3, 0, 0}, 0, 0, 1.0);
  EXPECT_EQ(PolynomialTrajectory(0, {s, gap}).validate(), "segment 1: does not start where the previous segment ends");
  s.duration_s = -1;
  EXPECT_EQ(PolynomialTrajectory(0, {s}).validate(), "segment 0: duration must be positive and finite");
}
