// Motion primitives against independent truths: the Hermite quintic from common/, numerical
// integration of the jerk, dense sampling of thrust and body rate, perturbation optimality.
#include <gtest/gtest.h>

#include <cmath>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/random.h"
#include "agri_fly/planning/min_jerk_primitive.h"

namespace agri_fly {
namespace {

const Eigen::Vector3d kGravityEnu(0, 0, -9.80665);

Eigen::Vector3d uniform3(Random& rng, double half) {
  return Eigen::Vector3d(rng.symmetric(half), rng.symmetric(half), rng.symmetric(half));
}

// Integral of |jerk|^2 by composite Simpson with 2000 intervals.
double numericJerkCost(const MinJerkPrimitive& p) {
  const int n = 2000;
  const double h = p.duration() / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += w * p.jerk(i * h).squaredNorm();
  }
  return sum * h / 3;
}

TEST(MinJerkPrimitive, FullyFixedMatchesHermiteQuintic) {
  Random rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p0 = uniform3(rng, 5), v0 = uniform3(rng, 3), a0 = uniform3(rng, 4);
    const Eigen::Vector3d pf = uniform3(rng, 5), vf = uniform3(rng, 3), af = uniform3(rng, 4);
    const double T = rng.uniform(0.3, 4.0);
    MinJerkPrimitive p;
    p.reset(p0, v0, a0, kGravityEnu);
    p.setGoalPosition(pf);
    p.setGoalVelocity(vf);
    p.setGoalAcceleration(af);
    p.generate(T);
    for (int axis = 0; axis < 3; ++axis) {
      const std::vector<double> ref = quinticCoefficients(p0[axis], v0[axis], a0[axis], pf[axis], vf[axis], af[axis], T);
      double c[6];
      p.positionCoefficients(axis, c);
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(c[k], ref[k], 1e-9 * (1 + std::abs(ref[k])));
    }
    EXPECT_NEAR((p.position(T) - pf).norm(), 0, 1e-9);
    EXPECT_NEAR((p.velocity(T) - vf).norm(), 0, 1e-9);
    EXPECT_NEAR((p.acceleration(T) - af).norm(), 0, 1e-9);
  }
}

// Every combination of fixed/free end values: start state exact, fixed values exact, free values
// satisfy the optimality (transversality) conditions, and perturbing a free value costs more.
TEST(MinJerkPrimitive, BoundaryConditionsAllCombinations) {
  Random rng(12);
  for (int mask = 0; mask < 8; ++mask) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d p0 = uniform3(rng, 5), v0 = uniform3(rng, 3), a0 = uniform3(rng, 4);
      const Eigen::Vector3d pf = uniform3(rng, 5), vf = uniform3(rng, 3), af = uniform3(rng, 4);
      const double T = rng.uniform(0.5, 3.0);
      const bool fp = mask & 4, fv = mask & 2, fa = mask & 1;
      MinJerkPrimitive p;
      p.reset(p0, v0, a0, kGravityEnu);
      if (fp) p.setGoalPosition(pf);
      if (fv) p.setGoalVelocity(vf);
      if (fa) p.setGoalAcceleration(af);
      p.generate(T);
      EXPECT_NEAR((p.position(0) - p0).norm(), 0, 1e-12);
      EXPECT_NEAR((p.velocity(0) - v0).norm(), 0, 1e-12);
      EXPECT_NEAR((p.acceleration(0) - a0).norm(), 0, 1e-12);
      if (fp) {
        EXPECT_NEAR((p.position(T) - pf).norm(), 0, 1e-9) << mask;
      }
      if (fv) {
        EXPECT_NEAR((p.velocity(T) - vf).norm(), 0, 1e-9) << mask;
      }
      if (fa) {
        EXPECT_NEAR((p.acceleration(T) - af).norm(), 0, 1e-9) << mask;
      }
      const double scale = 1 + p.jerk(0).norm();
      if (!fa) {
        EXPECT_NEAR(p.jerk(T).norm(), 0, 1e-9 * scale) << mask;
      }
      if (!fv) {
        EXPECT_NEAR(p.snap(T).norm(), 0, 1e-9 * scale) << mask;
      }
      if (!fp) {
        const Eigen::Vector3d crackle = p.snap(1.0) - p.snap(0.0);
        EXPECT_NEAR(crackle.norm(), 0, 1e-9 * scale) << mask;
      }
      // Optimality: pinning the free values at their optimum plus a perturbation costs more.
      const double best = p.cost();
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d delta = uniform3(rng, 0.5);
        MinJerkPrimitive q;
        q.reset(p0, v0, a0, kGravityEnu);
        q.setGoalPosition(fp ? pf : Eigen::Vector3d(p.position(T) + (k == 0 ? delta : Eigen::Vector3d::Zero())));
        q.setGoalVelocity(fv ? vf : Eigen::Vector3d(p.velocity(T) + (k == 1 ? delta : Eigen::Vector3d::Zero())));
        q.setGoalAcceleration(fa ? af : Eigen::Vector3d(p.acceleration(T) + (k == 2 ? delta : Eigen::Vector3d::Zero())));
        q.generate(T);
        EXPECT_GE(q.cost(), best - 1e-9 * (1 + best)) << "mask " << mask << " perturbed " << k;
      }
    }
  }
}

TEST(MinJerkPrimitive, CostEqualsIntegralOfSquaredJerk) {
  Random rng(13);
  for (int trial = 0; trial < 100; ++trial) {
    MinJerkPrimitive p;
    p.reset(uniform3(rng, 2), uniform3(rng, 3), uniform3(rng, 5), kGravityEnu);
    p.setGoalPosition(uniform3(rng, 4));
    if (trial % 2) p.setGoalVelocity(uniform3(rng, 2));
    if (trial % 3) p.setGoalAcceleration(uniform3(rng, 2));
    p.generate(rng.uniform(0.4, 3.0));
    const double numeric = numericJerkCost(p);
    EXPECT_NEAR(p.cost(), numeric, 1e-8 * (1 + numeric));
    EXPECT_NEAR(p.axisCost(0) + p.axisCost(1) + p.axisCost(2), p.cost(), 1e-12 * (1 + numeric));
  }
}

TEST(MinJerkPrimitive, RestToRestClosedForm) {
  // 1-D rest-to-rest over distance D in time T: cost 720 D^2 / T^5.
  MinJerkPrimitive p;
  p.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kGravityEnu);
  p.setGoalPosition(Eigen::Vector3d(2.0, 0, 0));
  p.setGoalVelocity(Eigen::Vector3d::Zero());
  p.setGoalAcceleration(Eigen::Vector3d::Zero());
  p.generate(2.0);
  EXPECT_NEAR(p.cost(), 720.0 * 4.0 / 32.0, 1e-9);
  EXPECT_NEAR(p.position(1.0).x(), 1.0, 1e-12);       // symmetric: half-way at half time
  EXPECT_NEAR(p.velocity(1.0).x(), 15.0 / 8.0, 1e-12);  // peak speed 1.875 D/T
}

// Dense sampling of the exact thrust and roll/pitch rate: Feasible must never coexist with a
// sampled violation; definite verdicts (ThrustHigh/Low, Rates) must be confirmed by the samples.
TEST(MinJerkPrimitive, FeasibilityIsConservative) {
  Random rng(14);
  InputLimits lim;  // 5..30 m/s^2, 20 rad/s, 20 ms
  int counts[5] = {0, 0, 0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    MinJerkPrimitive p;
    const double scale = rng.uniform(0.2, 3.0);
    p.reset(Eigen::Vector3d::Zero(), uniform3(rng, 3 * scale), uniform3(rng, 6 * scale), kGravityEnu);
    p.setGoalPosition(uniform3(rng, 4 * scale));
    p.setGoalVelocity(Eigen::Vector3d::Zero());
    p.setGoalAcceleration(Eigen::Vector3d::Zero());
    const double T = rng.uniform(0.3, 3.0);
    p.generate(T);
    const InputFeasibility verdict = p.checkInputFeasibility(lim);
    ++counts[static_cast<int>(verdict)];
    const int n = 1000;
    double fmin = 1e9, fmax = 0, wmax = 0;
    for (int i = 0; i <= n; ++i) {
      const double t = T * i / n;
      fmin = std::min(fmin, p.thrust(t));
      fmax = std::max(fmax, p.thrust(t));
      wmax = std::max(wmax, p.bodyRate(t));
    }
    if (verdict == InputFeasibility::Feasible) {
      EXPECT_GE(fmin, lim.min_thrust_mps2 - 1e-9) << trial;
      EXPECT_LE(fmax, lim.max_thrust_mps2 + 1e-9) << trial;
      EXPECT_LE(wmax, lim.max_body_rate_radps + 1e-9) << trial;
    } else if (verdict == InputFeasibility::ThrustHigh) {
      EXPECT_GT(fmax, lim.max_thrust_mps2 - 1e-3) << trial;
    } else if (verdict == InputFeasibility::ThrustLow) {
      EXPECT_LT(fmin, lim.min_thrust_mps2 + 1e-3) << trial;
    } else if (verdict == InputFeasibility::Rates) {
      EXPECT_GT(wmax, lim.max_body_rate_radps * 0.98) << trial;
    }
  }
  // The sample must exercise every verdict, or the test proves nothing.
  for (int k = 0; k < 5; ++k) EXPECT_GT(counts[k], 0) << toString(static_cast<InputFeasibility>(k));
  std::printf("feasibility verdicts: Feasible %d Indeterminable %d ThrustHigh %d ThrustLow %d Rates %d\n",
              counts[0], counts[1], counts[2], counts[3], counts[4]);
}

TEST(MinJerkPrimitive, HoverIsFeasibleFreeFallIsNot) {
  InputLimits lim;
  MinJerkPrimitive hover;
  hover.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kGravityEnu);
  hover.setGoalPosition(Eigen::Vector3d::Zero());
  hover.setGoalVelocity(Eigen::Vector3d::Zero());
  hover.setGoalAcceleration(Eigen::Vector3d::Zero());
  hover.generate(1.0);
  EXPECT_EQ(hover.checkInputFeasibility(lim), InputFeasibility::Feasible);
  MinJerkPrimitive fall;
  fall.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kGravityEnu, kGravityEnu);
  fall.setGoalAcceleration(kGravityEnu);
  fall.generate(1.0);
  EXPECT_EQ(fall.checkInputFeasibility(lim), InputFeasibility::ThrustLow);
  MinJerkPrimitive hard;
  hard.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(40, 0, 0), kGravityEnu);
  hard.generate(1.0);
  EXPECT_EQ(hard.checkInputFeasibility(lim), InputFeasibility::ThrustHigh);
  InputLimits bad = lim;
  bad.max_thrust_mps2 = 1.0;
  EXPECT_NE(bad.validate(), "");
  EXPECT_EQ(lim.validate(), "");
}

TEST(MinJerkPrimitive, BernsteinMatchesPowerBasis) {
  Random rng(15);
  for (int trial = 0; trial < 100; ++trial) {
    double c[6];
    for (double& x : c) x = rng.symmetric(3);
    const double t1 = rng.uniform(-1, 1), t2 = t1 + rng.uniform(0.1, 2);
    double b[6];
    quinticToBernstein(c, t1, t2, b);
    const double binom[6] = {1, 5, 10, 10, 5, 1};
    for (int i = 0; i <= 10; ++i) {
      const double s = i / 10.0, t = t1 + s * (t2 - t1);
      double bern = 0, power = 0;
      for (int k = 0; k < 6; ++k) {
        bern += binom[k] * std::pow(s, k) * std::pow(1 - s, 5 - k) * b[k];
        power += c[k] * std::pow(t, k);
      }
      EXPECT_NEAR(bern, power, 1e-9 * (1 + std::abs(power)));
    }
  }
}

TEST(MinJerkPrimitive, HalfSpaceCheckIsConservative) {
  Random rng(16);
  int proven = 0, provable = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    MinJerkPrimitive p;
    p.reset(Eigen::Vector3d::Zero(), uniform3(rng, 2), uniform3(rng, 3), kGravityEnu);
    p.setGoalPosition(uniform3(rng, 3));
    p.generate(rng.uniform(0.5, 3));
    const Eigen::Vector3d normal = uniform3(rng, 1).normalized();
    const Eigen::Vector3d point = -normal * rng.uniform(-0.5, 3.0);
    const bool inside = p.inHalfSpace(point, normal);
    double lo = 1e9;
    for (int i = 0; i <= 2000; ++i) lo = std::min(lo, normal.dot(p.position(p.duration() * i / 2000) - point));
    if (inside) {
      EXPECT_GE(lo, -1e-12) << trial;
      ++proven;
    }
    if (lo > 1e-3) ++provable;
  }
  // Tightness: most trajectories with a clear margin are proven inside.
  EXPECT_GT(proven, 0.95 * provable);
  // Closed form: a straight rest-to-rest line along x from 0 to 1 never crosses x = 1.
  MinJerkPrimitive line;
  line.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kGravityEnu);
  line.setGoalPosition(Eigen::Vector3d(1, 0, 0));
  line.setGoalVelocity(Eigen::Vector3d::Zero());
  line.setGoalAcceleration(Eigen::Vector3d::Zero());
  line.generate(1.0);
  EXPECT_TRUE(line.inHalfSpace(Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d(-1, 0, 0)));
  EXPECT_FALSE(line.inHalfSpace(Eigen::Vector3d(0.99, 0, 0), Eigen::Vector3d(-1, 0, 0)));
  EXPECT_TRUE(line.inHalfSpace(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(-1, 0, 0), 0.0, 0.5));
  EXPECT_FALSE(line.inHalfSpace(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(-1, 0, 0), 0.0, 0.6));
}

TEST(MinJerkPrimitive, VelocityBoundIsConservative) {
  Random rng(17);
  int proven = 0, clear = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    MinJerkPrimitive p;
    p.reset(Eigen::Vector3d::Zero(), uniform3(rng, 4), uniform3(rng, 4), kGravityEnu);
    p.setGoalPosition(uniform3(rng, 6));
    p.setGoalVelocity(Eigen::Vector3d::Zero());
    p.setGoalAcceleration(Eigen::Vector3d::Zero());
    p.generate(rng.uniform(1.0, 3.0));
    double vmax = 0;
    for (int i = 0; i <= 2000; ++i) vmax = std::max(vmax, p.velocity(p.duration() * i / 2000).cwiseAbs().maxCoeff());
    const bool within = p.velocityWithin(5.0);
    if (within) {
      EXPECT_LE(vmax, 5.0 + 1e-9) << trial;
      ++proven;
    }
    if (vmax < 5.0 - 1e-3) ++clear;
  }
  EXPECT_GT(clear, 500);
  EXPECT_LT(clear, 4500);
  EXPECT_GT(proven, 0.95 * clear);
}

}  // namespace
}  // namespace agri_fly
