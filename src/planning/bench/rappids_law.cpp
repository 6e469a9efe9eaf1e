#include "rappids_law.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace agri_fly::rappids_law {

namespace {

PinholeIntrinsics rappidsCamera(int w, int h, double f, double cx_rappids, double cy_rappids) {
  PinholeIntrinsics k;
  k.width_px = w;
  k.height_px = h;
  k.fx_px = k.fy_px = f;
  k.cx_px = cx_rappids - 0.5;  // its pixel i covers [i, i + 1): see the header
  k.cy_px = cy_rappids - 0.5;
  return k;
}

}  // namespace

PinholeIntrinsics coverageCamera() { return rappidsCamera(640, 480, 386.0, 320.0, 240.0); }
PinholeIntrinsics collisionCamera() { return rappidsCamera(160, 120, 386.643 / 4.0, 80.0, 60.0); }

std::vector<Bar> makeScene(Random& rng, const PinholeIntrinsics& k, std::vector<float>& depth, const SceneLaw& law) {
  const int w = k.width_px, h = k.height_px;
  depth.assign(static_cast<std::size_t>(w) * h, static_cast<float>(law.background_depth_m));
  std::vector<Bar> bars(law.bars);
  for (Bar& b : bars) {
    b.centre_u_px = rng.uniformInt(0, w - 1);
    b.centre_v_px = static_cast<int>(static_cast<float>(h) / static_cast<float>(w) * b.centre_u_px);
    const double z = rng.uniform(law.min_bar_depth_m, law.max_bar_depth_m);
    b.depth_m = std::floor(z / law.depth_step_m) * law.depth_step_m;
    b.thickness_px = k.fx_px * rng.uniform(law.min_bar_width_m, law.max_bar_width_m) / z;
    b.angle_deg = rng.uniform(0.0, 180.0);
    // The band: pixels whose centre lies within half the thickness of the long axis.
    const double a = b.angle_deg * M_PI / 180.0, nu = -std::sin(a), nv = std::cos(a), half = 0.5 * b.thickness_px;
    const float d = static_cast<float>(b.depth_m);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        if (std::abs(nu * (u - b.centre_u_px) + nv * (v - b.centre_v_px)) <= half)
          depth[static_cast<std::size_t>(v) * w + u] = d;
  }
  return bars;
}

PlannerStartState drawStart(Random& rng) {
  PlannerStartState s;
  const double vx = rng.uniform(-1.0, 1.0), vy = rng.uniform(-1.0, 1.0), vz = rng.uniform(0.0, 4.0);
  s.velocity_mps = Eigen::Vector3d(vx, vy, vz);
  s.acceleration_mps2 = Eigen::Vector3d(0.0, rng.uniform(-5.0, 5.0), 0.0);
  return s;
}

Candidate drawCandidate(Random& rng, const PinholeIntrinsics& k) {
  Candidate c;
  c.u_px = rng.uniform(-0.5, k.width_px - 0.5);
  c.v_px = rng.uniform(-0.5, k.height_px - 0.5);
  c.depth_m = rng.uniform(kMinEndDepthM, kMaxEndDepthM);
  c.duration_s = rng.uniform(kMinDurationS, kMaxDurationS);
  c.end_m = k.deproject(c.u_px, c.v_px, c.depth_m);
  return c;
}

double ExplorationCost::evaluate(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double T) const {
  return -(end.z() - start.z()) / T;
}

DepthPyramidPlannerParams plannerParams() {
  DepthPyramidPlannerParams p;
  p.vehicle_radius_m = kPlanningRadiusM;
  p.central_fraction = 1.0;
  p.adaptive_sampling = false;
  p.min_end_depth_m = kMinEndDepthM;
  p.max_end_depth_m = kMaxEndDepthM;
  p.min_duration_s = kMinDurationS;
  p.max_duration_s = kMaxDurationS;
  p.max_speed_per_axis_mps = 0.0;
  p.max_speed_mps = 0.0;
  p.goal_sample_fraction = 0.0;
  p.limits.min_thrust_mps2 = 0.0;
  p.limits.max_thrust_mps2 = 30.0;
  p.limits.max_body_rate_radps = 20.0;
  p.limits.min_section_s = 0.02;
  p.max_candidates = std::numeric_limits<int>::max();
  p.max_pyramids = 256;
  p.prune_by_cost = true;
  return p;
}

}  // namespace agri_fly::rappids_law
