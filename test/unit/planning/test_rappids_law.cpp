// RAPPIDS' benchmark laws as bench_planner --rappids restates them (src/planning/bench/rappids_law.h):
// the documented numbers (image size, f, bar count, widths and depths, background depth, start and
// candidate ranges) checked on draws, and the planner params that express the candidate law.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "rappids_law.h"

namespace agri_fly {
namespace {

using namespace rappids_law;

TEST(RappidsLaw, CamerasAreItsBenchmarkCameras) {
  const PinholeIntrinsics k = coverageCamera();
  EXPECT_EQ(k.width_px, 640);
  EXPECT_EQ(k.height_px, 480);
  EXPECT_DOUBLE_EQ(k.fx_px, 386.0);
  EXPECT_DOUBLE_EQ(k.fy_px, 386.0);
  // Its cx = 320, cy = 240 with pixel i covering [i, i + 1) is our 319.5, 239.5.
  EXPECT_DOUBLE_EQ(k.cx_px, 319.5);
  EXPECT_DOUBLE_EQ(k.cy_px, 239.5);
  EXPECT_EQ(k.validate(), "");
  const PinholeIntrinsics c = collisionCamera();
  EXPECT_EQ(c.width_px, 160);
  EXPECT_EQ(c.height_px, 120);
  EXPECT_DOUBLE_EQ(c.fx_px, 386.643 / 4.0);
  EXPECT_DOUBLE_EQ(c.cx_px, 79.5);
  EXPECT_DOUBLE_EQ(c.cy_px, 59.5);
}

TEST(RappidsLaw, SceneHasTwoBarsOfTheDocumentedSizeOnAValidFarBackground) {
  const PinholeIntrinsics k = coverageCamera();
  Random rng(7);
  std::vector<float> d;
  int min_u = k.width_px, max_u = -1, runs_checked = 0;
  for (int s = 0; s < 200; ++s) {
    const std::vector<Bar> bars = makeScene(rng, k, d);
    ASSERT_EQ(bars.size(), 2u);
    ASSERT_EQ(d.size(), static_cast<std::size_t>(640 * 480));
    std::set<float> painted;
    for (const Bar& b : bars) {
      EXPECT_GE(b.depth_m, 1.5 - 1e-3);
      EXPECT_LT(b.depth_m, 3.0);
      EXPECT_NEAR(b.depth_m * 1000.0, std::round(b.depth_m * 1000.0), 1e-6) << "millimetre image";
      // 0.2 m at a depth in [painted, painted + 1 mm): f 0.2 / z pixels thick.
      EXPECT_LE(b.thickness_px, 386.0 * 0.2 / b.depth_m + 1e-9);
      EXPECT_GT(b.thickness_px, 386.0 * 0.2 / (b.depth_m + 1e-3));
      EXPECT_EQ(b.centre_v_px, (b.centre_u_px * 3) / 4) << "centre on the image diagonal v = h / w u";
      EXPECT_GE(b.angle_deg, 0.0);
      EXPECT_LT(b.angle_deg, 180.0);
      painted.insert(static_cast<float>(b.depth_m));
      min_u = std::min(min_u, b.centre_u_px);
      max_u = std::max(max_u, b.centre_u_px);
    }
    int background = 0;
    for (float z : d) {
      if (z == 65.535f) ++background;
      else EXPECT_EQ(painted.count(z), 1u) << "a pixel is either background or a bar";
    }
    EXPECT_GT(background, 0);
    EXPECT_LT(background, 640 * 480);
    // The last bar is on top: along the image row through its centre its run is t / |sin(angle)|
    // pixels long (when the row crosses it steeply enough that the run stays in the image).
    const Bar& b = bars.back();
    const double sin_a = std::abs(std::sin(b.angle_deg * M_PI / 180.0));
    const float z = static_cast<float>(b.depth_m);
    const std::size_t row = static_cast<std::size_t>(b.centre_v_px) * 640;
    ASSERT_EQ(d[row + b.centre_u_px], z);
    const double run = b.thickness_px / std::max(sin_a, 1e-9);
    if (sin_a > 0.3 && b.centre_u_px - run > 0 && b.centre_u_px + run < 639 && bars[0].depth_m != b.depth_m) {
      int u0 = b.centre_u_px, u1 = b.centre_u_px;
      while (u0 > 0 && d[row + u0 - 1] == z) --u0;
      while (u1 < 639 && d[row + u1 + 1] == z) ++u1;
      EXPECT_NEAR(u1 - u0 + 1, run, 1.0 + 1e-9) << "angle " << b.angle_deg;
      ++runs_checked;
    }
  }
  EXPECT_LT(min_u, 20) << "bar centres span the image columns";
  EXPECT_GT(max_u, 619);
  EXPECT_GT(runs_checked, 50);
}

TEST(RappidsLaw, ScenesAreDeterministicForASeed) {
  const PinholeIntrinsics k = collisionCamera();
  std::vector<float> a, b, c;
  Random r1(3), r2(3), r3(4);
  makeScene(r1, k, a);
  makeScene(r2, k, b);
  makeScene(r3, k, c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(RappidsLaw, StartStateLaw) {
  Random rng(11);
  double lo_vz = 9, hi_vz = -9, lo_ay = 9, hi_ay = -9;
  for (int i = 0; i < 20000; ++i) {
    const PlannerStartState s = drawStart(rng);
    EXPECT_EQ(s.position_m, Eigen::Vector3d::Zero());
    EXPECT_LE(std::abs(s.velocity_mps.x()), 1.0);
    EXPECT_LE(std::abs(s.velocity_mps.y()), 1.0);
    EXPECT_EQ(s.acceleration_mps2.x(), 0.0);
    EXPECT_EQ(s.acceleration_mps2.z(), 0.0);
    lo_vz = std::min(lo_vz, s.velocity_mps.z());
    hi_vz = std::max(hi_vz, s.velocity_mps.z());
    lo_ay = std::min(lo_ay, s.acceleration_mps2.y());
    hi_ay = std::max(hi_ay, s.acceleration_mps2.y());
  }
  EXPECT_GE(lo_vz, 0.0);
  EXPECT_LT(lo_vz, 0.01);
  EXPECT_LE(hi_vz, 4.0);
  EXPECT_GT(hi_vz, 3.99);
  EXPECT_GE(lo_ay, -5.0);
  EXPECT_LT(lo_ay, -4.99);
  EXPECT_LE(hi_ay, 5.0);
  EXPECT_GT(hi_ay, 4.99);
}

// Over the whole image, not a central part; ends deproject back to their pixel and depth.
template <class Draw>
void expectWholeImage(const PinholeIntrinsics& k, int n, Draw draw) {
  double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9, mean_z = 0;
  for (int i = 0; i < n; ++i) {
    double z = 0, T = 0;
    const Eigen::Vector3d end = draw(&T);
    z = end.z();
    const Eigen::Vector2d px = k.project(end);
    EXPECT_GE(z, kMinEndDepthM);
    EXPECT_LT(z, kMaxEndDepthM);
    EXPECT_GE(T, kMinDurationS);
    EXPECT_LT(T, kMaxDurationS);
    EXPECT_GE(px.x(), -0.5 - 1e-9);
    EXPECT_LT(px.x(), k.width_px - 0.5 + 1e-9);
    EXPECT_GE(px.y(), -0.5 - 1e-9);
    EXPECT_LT(px.y(), k.height_px - 0.5 + 1e-9);
    lo_u = std::min(lo_u, px.x()), hi_u = std::max(hi_u, px.x());
    lo_v = std::min(lo_v, px.y()), hi_v = std::max(hi_v, px.y());
    mean_z += z / n;
  }
  EXPECT_LT(lo_u, -0.5 + 0.01 * k.width_px);
  EXPECT_GT(hi_u, k.width_px - 0.5 - 0.01 * k.width_px);
  EXPECT_LT(lo_v, -0.5 + 0.01 * k.height_px);
  EXPECT_GT(hi_v, k.height_px - 0.5 - 0.01 * k.height_px);
  EXPECT_NEAR(mean_z, 2.25, 0.03);
}

TEST(RappidsLaw, CandidatesAreDrawnOverTheWholeImageWithinTheDocumentedRanges) {
  const PinholeIntrinsics k = coverageCamera();
  Random rng(5);
  expectWholeImage(k, 20000, [&](double* T) {
    const Candidate c = drawCandidate(rng, k);
    EXPECT_NEAR((k.project(c.end_m) - Eigen::Vector2d(c.u_px, c.v_px)).norm(), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(c.end_m.z(), c.depth_m);
    *T = c.duration_s;
    return c.end_m;
  });
  Random a(9), b(9);
  EXPECT_EQ(drawCandidate(a, k).end_m, drawCandidate(b, k).end_m);
}

TEST(RappidsLaw, PlannerParamsDrawTheSameLaw) {
  DepthPyramidPlannerParams p = plannerParams();
  EXPECT_EQ(p.validate(), "");
  EXPECT_DOUBLE_EQ(p.vehicle_radius_m, 0.46);
  EXPECT_DOUBLE_EQ(p.limits.min_thrust_mps2, 0.0);
  const PinholeIntrinsics k = coverageCamera();
  p.max_candidates = 20000;
  p.recorded_candidates = 20000;
  DepthPyramidPlanner planner(p);
  Random rng(2);
  std::vector<float> d;
  makeScene(rng, k, d);
  const ExplorationCost cost;
  const PlanResult r = planner.plan(DepthImageView{d.data(), k.width_px, k.height_px, 0}, k, drawStart(rng),
                                    Eigen::Vector3d(0, kGravityMps2, 0), Eigen::Vector3d(0, 0, 100), 1, &cost);
  EXPECT_EQ(r.stats.candidates, 20000);
  EXPECT_EQ(r.stats.rejected_speed, 0) << "no speed bound";
  const std::vector<RecordedCandidate>& rec = planner.recordedCandidates();
  ASSERT_EQ(rec.size(), 20000u);
  std::size_t i = 0;
  expectWholeImage(k, 20000, [&](double* T) {
    *T = rec[i].duration_s;
    return rec[i++].end_m;
  });
}

TEST(RappidsLaw, ExplorationCostIsMinusDepthProgressPerSecond) {
  const ExplorationCost cost;
  EXPECT_DOUBLE_EQ(cost.evaluate(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3), 2.0), -1.5);
  EXPECT_DOUBLE_EQ(cost.evaluate(Eigen::Vector3d::Zero(), Eigen::Vector3d(-4, 9, 3), 2.0), -1.5);
  EXPECT_LT(cost.evaluate(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 3), 2.0),
            cost.evaluate(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 3), 2.5));
}

}  // namespace
}  // namespace agri_fly
