// Planner benchmark: candidates evaluated within CPU-time budgets (the only place the planner is
// given a clock), pyramids per frame, collision-check cost, and motion-primitive throughput.
// Usage: bench_planner [scenes_per_case=100] [seed=1] [collision|profile]
//   collision: collision checks only (160x120); profile: time per pipeline stage, no budget.
//        bench_planner --rappids [scenes=500] [seed=1] [budget_ms|collision]
//   RAPPIDS' benchmark laws, counting, wall-clock budget and statistic (rappids_law.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "agri_fly/common/physical_constants.h"
#include "agri_fly/common/random.h"
#include "agri_fly/planning/depth_pyramid_planner.h"
#include "budget_poll.h"
#include "rappids_law.h"

using namespace agri_fly;

namespace {

using Clock = bench::ThreadCpuClock;
using BudgetPoll = bench::BudgetPoll<Clock>;

const float kNoReturn = std::numeric_limits<float>::infinity();  // REP 117: nothing within range

PinholeIntrinsics camera(int w, int h) {
  PinholeIntrinsics k;
  k.width_px = w;
  k.height_px = h;
  k.fx_px = k.fy_px = 0.5 * w / std::tan(0.5 * 87.0 * M_PI / 180.0);  // D455-like 87 deg horizontal FOV
  k.cx_px = 0.5 * w - 0.5;
  k.cy_px = 0.5 * h - 0.5;
  return k;
}

// RAPPIDS-like scene: two 0.2 m wide full-height obstacles at 1.5-3 m, nothing else (no return).
void syntheticScene(Random& rng, const PinholeIntrinsics& k, std::vector<float>& d) {
  d.assign(k.width_px * k.height_px, kNoReturn);
  for (int o = 0; o < 2; ++o) {
    const double z = rng.uniform(1.5, 3.0);
    const double half_view = z * (0.5 * k.width_px) / k.fx_px;
    const double x = rng.uniform(-0.6 * half_view, 0.6 * half_view);
    const int u0 = std::max(0, static_cast<int>(std::floor(k.fx_px * (x - 0.1) / z + k.cx_px)));
    const int u1 = std::min(k.width_px - 1, static_cast<int>(std::ceil(k.fx_px * (x + 0.1) / z + k.cx_px)));
    for (int v = 0; v < k.height_px; ++v)
      for (int u = u0; u <= u1; ++u) {
        float& p = d[v * k.width_px + u];
        if (!(p <= z)) p = static_cast<float>(z);
      }
  }
}

// Orchard-like scene: rows of trunks (r 0.08-0.15 m) 3 m apart, trees every 1.5 m, flat ground,
// camera 1.5 m up between two rows, looking along them with a random yaw of +-20 deg. Depth by
// analytic ray casting (stand-in until the renderer's orchard depth is wired into the benchmark).
void orchardScene(Random& rng, const PinholeIntrinsics& k, std::vector<float>& d) {
  struct Trunk {
    double x, y, r;
  };
  std::vector<Trunk> trunks;
  for (int row = -2; row <= 2; ++row)
    for (int i = 0; i < 12; ++i)
      trunks.push_back({1.0 + 1.5 * i + rng.symmetric(0.2), 3.0 * row + 1.5 + rng.symmetric(0.2), rng.uniform(0.08, 0.15)});
  const double yaw = rng.symmetric(20.0 * M_PI / 180.0), cz = 1.5;
  const double cy = rng.symmetric(0.5);
  d.assign(k.width_px * k.height_px, kNoReturn);
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) {
      // Optical (x right, y down, z forward) -> world (x forward, y left, z up), then yaw.
      const double ox = (u - k.cx_px) / k.fx_px, oy = (v - k.cy_px) / k.fy_px;
      const double fx = 1.0, fy = -ox, fz = -oy;
      const double dx = std::cos(yaw) * fx - std::sin(yaw) * fy, dy = std::sin(yaw) * fx + std::cos(yaw) * fy;
      double best = 10.0;
      if (fz < 0) best = std::min(best, -cz / fz);
      const double a = dx * dx + dy * dy;
      for (const Trunk& t : trunks) {
        const double px = -t.x, py = cy - t.y;
        const double b = px * dx + py * dy, c = px * px + py * py - t.r * t.r;
        const double disc = b * b - a * c;
        if (disc < 0) continue;
        const double s = (-b - std::sqrt(disc)) / a;
        if (s > 0 && s < best) best = s;
      }
      if (best < 10.0) d[v * k.width_px + u] = static_cast<float>(best);
    }
}

// Start state in the camera frame: lateral/vertical velocity U(-1,1) m/s, forward U(0,3) m/s,
// acceleration U(-2,2) m/s^2 per axis.
PlannerStartState randomStart(Random& rng) {
  PlannerStartState s;
  s.velocity_mps = Eigen::Vector3d(rng.symmetric(1.0), rng.symmetric(1.0), rng.uniform(0.0, 3.0));
  s.acceleration_mps2 = Eigen::Vector3d(rng.symmetric(2.0), rng.symmetric(2.0), rng.symmetric(2.0));
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct CaseResult {
  double trajectories, pyramids, fallbacks, generated, collision_checked;
};

// Depth frames rendered by the renderer (bench_render --dump-depth): see src/render/bench/bench_render.cpp.
struct RenderedFrames {
  PinholeIntrinsics camera;
  std::vector<std::vector<float>> frames;
};

bool loadRenderedFrames(const std::string& path, RenderedFrames* out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char magic[8];
  std::int32_t header[3];
  double k[4];
  bool ok = std::fread(magic, 1, 8, f) == 8 && std::memcmp(magic, "AFDEPTH1", 8) == 0 &&
            std::fread(header, sizeof(header), 1, f) == 1 && std::fread(k, sizeof(k), 1, f) == 1 && header[0] > 0 &&
            header[1] > 0 && header[2] > 0;
  if (ok) {
    out->camera = camera(header[0], header[1]);
    out->camera.fx_px = k[0];
    out->camera.fy_px = k[1];
    out->camera.cx_px = k[2];
    out->camera.cy_px = k[3];
    out->frames.assign(header[2], std::vector<float>(static_cast<std::size_t>(header[0]) * header[1]));
    for (auto& frame : out->frames) ok = ok && std::fread(frame.data(), sizeof(float), frame.size(), f) == frame.size();
  }
  std::fclose(f);
  return ok;
}

CaseResult runCase(const PinholeIntrinsics& k, double budget_ms, int scenes, std::uint64_t seed, bool orchard,
                   bool prune, const RenderedFrames* rendered = nullptr) {
  DepthPyramidPlannerParams params;
  params.max_candidates = std::numeric_limits<int>::max();
  params.stop_check_interval = 16;
  params.prune_by_cost = prune;
  DepthPyramidPlanner planner(params);
  Random rng(seed);
  std::vector<float> depth;
  std::vector<double> counts, pyramids, generated, checked;
  int fallbacks = 0;
  const Eigen::Vector3d gravity(0, kGravity, 0), goal(0, 0, 100);  // level camera, goal far ahead
  for (int s = 0; s < scenes; ++s) {
    if (rendered) depth = rendered->frames[s % rendered->frames.size()];
    else if (orchard) orchardScene(rng, k, depth);
    else syntheticScene(rng, k, depth);
    const PlannerStartState start = randomStart(rng);
    DepthImageView view{depth.data(), k.width_px, k.height_px, 0};
    BudgetPoll poll(budget_ms);
    const PlanResult r =
        planner.plan(view, k, start, gravity, goal, Random::deriveSeed(seed, s), nullptr, [&] { return poll(); });
    counts.push_back(poll.candidatesWithinBudget(params.stop_check_interval));
    pyramids.push_back(r.stats.pyramids);
    generated.push_back(r.stats.candidates - r.stats.rejected_cost);
    checked.push_back(r.stats.collision_checked);
    fallbacks += r.fallback;
  }
  return {median(counts), median(pyramids), 100.0 * fallbacks / scenes, median(generated), median(checked)};
}

// Collision checks on random input-feasible candidates, pyramids built on the fly as in planning.
double collisionCheckNs(const PinholeIntrinsics& k, int scenes, std::uint64_t seed, double* pyramids_per_frame) {
  DepthPyramidPlanner planner(DepthPyramidPlannerParams{});
  Random rng(seed);
  std::vector<float> depth;
  std::vector<MinJerkPrimitive> prims;
  double total_ns = 0, pyramids = 0;
  long checks = 0;
  const Eigen::Vector3d g(0, kGravity, 0);
  for (int s = 0; s < scenes; ++s) {
    syntheticScene(rng, k, depth);
    const PlannerStartState st = randomStart(rng);
    prims.clear();
    while (prims.size() < 1000) {
      const double z = rng.uniform(1.5, 3.0);
      const double u = rng.uniform(0.1, 0.9) * k.width_px, v = rng.uniform(0.1, 0.9) * k.height_px;
      MinJerkPrimitive p;
      p.reset(st.position_m, st.velocity_mps, st.acceleration_mps2, g);
      p.setGoalPosition(Eigen::Vector3d((u - k.cx_px) * z / k.fx_px, (v - k.cy_px) * z / k.fy_px, z));
      p.setGoalVelocity(Eigen::Vector3d::Zero());
      p.setGoalAcceleration(Eigen::Vector3d::Zero());
      p.generate(rng.uniform(2.0, 3.0));
      if (p.checkInputFeasibility(InputLimits{}) == InputFeasibility::Feasible) prims.push_back(p);
    }
    DepthImageView view{depth.data(), k.width_px, k.height_px, 0};
    int free = 0;
    const auto t0 = Clock::now();
    planner.prepareFrame(view, k);  // counted: RAPPIDS' figure includes its image preparation too
    for (const MinJerkPrimitive& p : prims) free += planner.checkCollision(p);
    total_ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    checks += prims.size();
    pyramids += planner.pyramids().size();
    if (getenv("BENCH_DEBUG")) {
      std::printf("scene %d: %d/%zu free, %zu pyramids\n", s, free, prims.size(), planner.pyramids().size());
      for (const DepthPyramid& p : planner.pyramids())
        std::printf("  [%d %d]x[%d %d] base %.2f\n", p.u_min, p.u_max, p.v_min, p.v_max, p.base_depth_m);
    }
  }
  if (pyramids_per_frame) *pyramids_per_frame = pyramids / scenes;
  return total_ns / checks;
}

// Per-stage cost of the full pipeline (`bench_planner N seed profile`): the planner's candidate
// distribution is drawn up front, then each stage runs on its own over the same candidates, so
// its time per candidate reads directly. The collision check runs twice: on the fresh frame
// (pyramids built on the way) and again with every pyramid already built.
void profileStages(const PinholeIntrinsics& k, const RenderedFrames* rendered, bool orchard, int scenes,
                   std::uint64_t seed, const char* name) {
  const int n = 15000;  // about what a 13.5 ms budget holds
  DepthPyramidPlannerParams params;
  DepthPyramidPlanner planner(params);
  params.prune_by_cost = false;
  params.max_candidates = n;
  DepthPyramidPlanner full(params);
  Random rng(seed);
  std::vector<float> depth;
  const Eigen::Vector3d gravity(0, kGravity, 0), goal(0, 0, 100), zero = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> ends(n);
  std::vector<double> durations(n);
  std::vector<MinJerkPrimitive> prims(n);
  enum { kSample, kCost, kGenerate, kFeasibility, kSpeed, kPrepare, kCollision, kCollisionAgain, kStages };
  double ns[kStages] = {};
  double pyramids = 0, free = 0, sink = 0, plan_ns = 0;
  for (int s = 0; s < scenes; ++s) {
    if (rendered) depth = rendered->frames[s % rendered->frames.size()];
    else if (orchard) orchardScene(rng, k, depth);
    else syntheticScene(rng, k, depth);
    const PlannerStartState start = randomStart(rng);
    Random draw(Random::deriveSeed(seed, s));
    const double f = params.central_fraction;
    const double u_lo = 0.5 * (1 - f) * k.width_px - 0.5, u_hi = 0.5 * (1 + f) * k.width_px - 0.5;
    const double v_lo = 0.5 * (1 - f) * k.height_px - 0.5, v_hi = 0.5 * (1 + f) * k.height_px - 0.5;
    std::mt19937_64& engine = draw.engine();  // drawn as DepthPyramidPlanner::plan draws them
    auto uniform = [&engine](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(engine() >> 11) * 0x1.0p-53); };
    const double inv_fx = 1.0 / k.fx_px, inv_fy = 1.0 / k.fy_px;
    Clock::time_point t[kStages + 1];
    t[kSample] = Clock::now();
    for (int i = 0; i < n; ++i) {
      const double u = uniform(u_lo, u_hi), v = uniform(v_lo, v_hi);
      const double d = uniform(params.min_end_depth_m, params.max_end_depth_m);
      ends[i] = Eigen::Vector3d((u - k.cx_px) * d * inv_fx, (v - k.cy_px) * d * inv_fy, d);
      durations[i] = uniform(params.min_duration_s, params.max_duration_s);
    }
    t[kCost] = Clock::now();
    const ProgressRateCost cost(goal);
    const CandidateCost& J = cost;
    for (int i = 0; i < n; ++i) sink += J.evaluate(start.position_m, ends[i], durations[i]);
    t[kGenerate] = Clock::now();
    for (int i = 0; i < n; ++i) {
      MinJerkPrimitive& p = prims[i];
      p.reset(start.position_m, start.velocity_mps, start.acceleration_mps2, gravity);
      p.setGoalPosition(ends[i]);
      p.setGoalVelocity(zero);
      p.setGoalAcceleration(zero);
      p.generate(durations[i]);
    }
    t[kFeasibility] = Clock::now();
    for (int i = 0; i < n; ++i) sink += prims[i].checkInputFeasibility(params.limits) == InputFeasibility::Feasible;
    t[kSpeed] = Clock::now();
    for (int i = 0; i < n; ++i) sink += prims[i].velocityWithin(params.max_speed_per_axis_mps);
    t[kPrepare] = Clock::now();
    planner.prepareFrame(DepthImageView{depth.data(), k.width_px, k.height_px, 0}, k);
    t[kCollision] = Clock::now();
    for (int i = 0; i < n; ++i) free += planner.checkCollision(prims[i]);
    t[kCollisionAgain] = Clock::now();
    for (int i = 0; i < n; ++i) sink += planner.checkCollision(prims[i]);
    t[kStages] = Clock::now();
    for (int i = 0; i < kStages; ++i) ns[i] += std::chrono::duration<double, std::nano>(t[i + 1] - t[i]).count();
    pyramids += planner.pyramids().size();
    // The whole pipeline as plan() runs it, for the same number of candidates and no clock.
    const auto p0 = Clock::now();
    const PlanResult r = full.plan(DepthImageView{depth.data(), k.width_px, k.height_px, 0}, k, start, gravity, goal,
                                   Random::deriveSeed(seed, s));
    plan_ns += std::chrono::duration<double, std::nano>(Clock::now() - p0).count();
    sink += r.stats.collision_free;
  }
  const double c = static_cast<double>(n) * scenes;
  std::printf("profile %s %dx%d (%d frames x %d candidates), ns per candidate: sample %.1f, cost %.1f, generate %.1f, "
              "feasibility %.1f, speed bound %.1f, collision %.1f (%.1f with every pyramid already built); "
              "frame preparation %.0f us; %.1f pyramids per frame; %.1f %% collision-free; plan() full pipeline "
              "%.1f ns per candidate (checksum %.6g)\n",
              name, k.width_px, k.height_px, scenes, n, ns[kSample] / c, ns[kCost] / c, ns[kGenerate] / c,
              ns[kFeasibility] / c, ns[kSpeed] / c, ns[kCollision] / c, ns[kCollisionAgain] / c,
              ns[kPrepare] / scenes / 1e3, pyramids / scenes, 100.0 * free / c, plan_ns / c, sink);
  std::fflush(stdout);
}

struct PrimitiveInput {
  Eigen::Vector3d v0, a0, pf;
  double T;
};

// Primitive throughput on fresh random cases (a 1 M-case table, larger than cache).
void primitiveThroughput(std::uint64_t seed, double& gen_cost_per_s, double& gen_feas_per_s) {
  Random rng(seed);
  std::vector<PrimitiveInput> in(1 << 20);
  for (PrimitiveInput& c : in) {
    c.v0 = Eigen::Vector3d(rng.symmetric(1), rng.symmetric(1), rng.uniform(0, 3));
    c.a0 = Eigen::Vector3d(rng.symmetric(2), rng.symmetric(2), rng.symmetric(2));
    const double z = rng.uniform(1.5, 3.0);
    c.pf = Eigen::Vector3d(rng.symmetric(0.8 * z), rng.symmetric(0.5 * z), z);
    c.T = rng.uniform(2.0, 3.0);
  }
  const Eigen::Vector3d g(0, kGravity, 0), zero = Eigen::Vector3d::Zero();
  const InputLimits lim;
  MinJerkPrimitive p;
  double sink = 0;
  auto t0 = Clock::now();
  for (int rep = 0; rep < 4; ++rep)
    for (const PrimitiveInput& c : in) {
      p.reset(zero, c.v0, c.a0, g);
      p.setGoalPosition(c.pf);
      p.setGoalVelocity(zero);
      p.setGoalAcceleration(zero);
      p.generate(c.T);
      sink += p.cost();
    }
  double s = std::chrono::duration<double>(Clock::now() - t0).count();
  gen_cost_per_s = 4.0 * in.size() / s;
  int feasible = 0;
  t0 = Clock::now();
  for (const PrimitiveInput& c : in) {
    p.reset(zero, c.v0, c.a0, g);
    p.setGoalPosition(c.pf);
    p.setGoalVelocity(zero);
    p.setGoalAcceleration(zero);
    p.generate(c.T);
    feasible += p.checkInputFeasibility(lim) == InputFeasibility::Feasible;
  }
  s = std::chrono::duration<double>(Clock::now() - t0).count();
  gen_feas_per_s = in.size() / s;
  std::printf("primitives: %.1f %% of the random cases feasible (checksum %.3g)\n", 100.0 * feasible / in.size(), sink);
}

// ---- bench_planner --rappids: RAPPIDS' Benchmarker laws (rappids_law.h), docs/planner.md ----

struct MeanMedian {
  double mean, median;
};

// The median as RAPPIDS takes it (element size / 2 after a partial sort) and the mean.
MeanMedian meanMedian(std::vector<double> v) {
  if (v.empty()) return {0, 0};
  double sum = 0;
  for (double x : v) sum += x;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return {sum / v.size(), v[v.size() / 2]};
}

using WallPoll = bench::BudgetPoll<std::chrono::steady_clock>;

// The candidate's primitive from the start state, coming to rest at its end point.
void restingPrimitive(const PlannerStartState& s, const Eigen::Vector3d& g, const rappids_law::Candidate& c,
                      MinJerkPrimitive& p) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  p.reset(s.position_m, s.velocity_mps, s.acceleration_mps2, g);
  p.setGoalPosition(c.end_m);
  p.setGoalVelocity(zero);
  p.setGoalAcceleration(zero);
  p.generate(c.duration_s);
}

// RAPPIDS' own loop with our parts: every candidate is drawn, its primitive generated and costed
// (counted), and only one that beats the best cost is feasibility- and collision-checked; the
// wall clock is read before each candidate, as RAPPIDS does. Returns the candidates started
// within the budget (RAPPIDS' count).
int rappidsLoop(DepthPyramidPlanner& planner, const DepthImageView& view, const PinholeIntrinsics& k,
                const PlannerStartState& start, double budget_ms, std::uint64_t seed, int* checked) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double, std::milli>(budget_ms));
  planner.prepareFrame(view, k);
  const rappids_law::ExplorationCost cost;
  const Eigen::Vector3d g(0, rappids_law::kGravityMps2, 0);
  const InputLimits limits = rappids_law::plannerParams().limits;
  Random rng(seed);
  MinJerkPrimitive p;
  double best = std::numeric_limits<double>::infinity();
  int n = 0;
  *checked = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const rappids_law::Candidate c = rappids_law::drawCandidate(rng, k);
    restingPrimitive(start, g, c, p);
    ++n;
    const double j = cost.evaluate(start.position_m, p.position(c.duration_s), c.duration_s);
    if (!(j < best) || p.checkInputFeasibility(limits) != InputFeasibility::Feasible) continue;
    ++*checked;
    if (planner.checkCollision(p)) best = j;
  }
  return n;
}

// One budget on RAPPIDS' scenes and start states (the same for every case: one seed). Cases:
// "plan" = our plan() with params set to RAPPIDS' laws and cost pruning, wall clock;
// "loop" = RAPPIDS' loop with our primitives and collision check (rappidsLoop), wall clock;
// "default" = our default planner and our own count (full pipeline, thread CPU time).
void rappidsBudget(double budget_ms, int scenes, std::uint64_t seed) {
  const PinholeIntrinsics k = rappids_law::coverageCamera();
  const Eigen::Vector3d g(0, rappids_law::kGravityMps2, 0), goal(0, 0, 100);
  for (const char* mode : {"plan", "loop", "default"}) {
    const bool ours_default = std::string(mode) == "default";
    DepthPyramidPlannerParams params = ours_default ? DepthPyramidPlannerParams{} : rappids_law::plannerParams();
    params.max_candidates = std::numeric_limits<int>::max();
    params.stop_check_interval = 16;
    if (ours_default) params.prune_by_cost = false;
    DepthPyramidPlanner planner(params);
    const rappids_law::ExplorationCost exploration;
    Random rng(seed);
    std::vector<float> depth;
    std::vector<double> counts, pyramids, checked;
    int fallbacks = 0;
    for (int s = 0; s < scenes; ++s) {
      rappids_law::makeScene(rng, k, depth);
      const PlannerStartState start = rappids_law::drawStart(rng);
      const DepthImageView view{depth.data(), k.width_px, k.height_px, 0};
      const std::uint64_t plan_seed = Random::deriveSeed(seed, s);
      if (std::string(mode) == "loop") {
        int n_checked = 0;
        counts.push_back(rappidsLoop(planner, view, k, start, budget_ms, plan_seed, &n_checked));
        checked.push_back(n_checked);
        pyramids.push_back(planner.pyramids().size());
        continue;
      }
      PlanResult r;
      if (ours_default) {
        BudgetPoll poll(budget_ms);
        r = planner.plan(view, k, start, g, goal, plan_seed, nullptr, [&] { return poll(); });
        counts.push_back(poll.candidatesWithinBudget(params.stop_check_interval));
      } else {
        WallPoll poll(budget_ms);
        r = planner.plan(view, k, start, g, goal, plan_seed, &exploration, [&] { return poll(); });
        counts.push_back(poll.candidatesWithinBudget(params.stop_check_interval));
      }
      pyramids.push_back(r.stats.pyramids);
      checked.push_back(r.stats.collision_checked);
      fallbacks += r.fallback;
    }
    const MeanMedian c = meanMedian(counts), p = meanMedian(pyramids), ch = meanMedian(checked);
    std::printf("rappids-law %s %dx%d %.1f ms: mean %.0f, median %.0f trajectories (%d scenes); %.1f pyramids per "
                "frame (mean), %.0f collision-checked (mean)",
                mode, k.width_px, k.height_px, budget_ms, c.mean, c.median, scenes, p.mean, ch.mean);
    if (std::string(mode) != "loop") std::printf(", %.1f %% fallback", 100.0 * fallbacks / scenes);
    std::printf("\n");
    std::fflush(stdout);
  }
}

// The collision check timed RAPPIDS' way: its 160x120 scenes, 10,000 unfiltered candidates of
// its law a frame (no feasibility filter), the frame preparation and the pyramid building left
// out (the second pass over the same candidates, every pyramid already built). The first pass,
// with the building, is printed too, and its true collision-free fraction (RAPPIDS' Benchmarker
// reports 1 whenever any candidate is free).
void rappidsCollision(int scenes, std::uint64_t seed) {
  const PinholeIntrinsics k = rappids_law::collisionCamera();
  DepthPyramidPlanner planner(rappids_law::plannerParams());
  Random rng(seed);
  std::vector<float> depth;
  std::vector<MinJerkPrimitive> prims(10000);
  std::vector<double> first_ns, again_ns, pyramids, free_fraction;
  int scenes_with_free = 0;  // RAPPIDS' Benchmarker's "percent collision-free" is the mean of this
  const Eigen::Vector3d g(0, rappids_law::kGravityMps2, 0);
  for (int s = 0; s < scenes; ++s) {
    rappids_law::makeScene(rng, k, depth);
    const PlannerStartState st = rappids_law::drawStart(rng);
    for (MinJerkPrimitive& p : prims) {
      restingPrimitive(st, g, rappids_law::drawCandidate(rng, k), p);
    }
    planner.prepareFrame(DepthImageView{depth.data(), k.width_px, k.height_px, 0}, k);
    int free = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const MinJerkPrimitive& p : prims) free += planner.checkCollision(p);
    const auto t1 = std::chrono::steady_clock::now();
    int sink = 0;  // the second pass may prove more (pyramids built after a candidate's first check)
    for (const MinJerkPrimitive& p : prims) sink += planner.checkCollision(p);
    const auto t2 = std::chrono::steady_clock::now();
    if (sink < free) std::printf("rappids-law collision: scene %d: the second pass proves fewer\n", s);
    first_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / prims.size());
    again_ns.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / prims.size());
    pyramids.push_back(planner.pyramids().size());
    free_fraction.push_back(100.0 * free / prims.size());
    scenes_with_free += free > 0;
  }
  const MeanMedian a = meanMedian(again_ns), f = meanMedian(first_ns), p = meanMedian(pyramids),
                   c = meanMedian(free_fraction);
  std::printf("rappids-law collision %dx%d: mean %.0f, median %.0f ns per trajectory without pyramid building "
              "(mean %.0f, median %.0f with it); %.1f pyramids per frame (mean), %.1f %% collision-free (mean, "
              "%d scenes x %zu candidates; %.1f %% of the scenes have one)\n",
              k.width_px, k.height_px, a.mean, a.median, f.mean, f.median, p.mean, c.mean, scenes, prims.size(),
              100.0 * scenes_with_free / scenes);
  std::fflush(stdout);
}

// bench_planner --rappids [scenes=500] [seed=1] [budget_ms|collision]
int rappidsMain(int argc, char** argv) {
  const int scenes = argc > 2 ? std::max(1, std::atoi(argv[2])) : 500;
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  const std::string what = argc > 4 ? argv[4] : "";
  if (what == "collision" || what.empty()) rappidsCollision(scenes, seed);
  if (what == "collision") return 0;
  const double one = what.empty() ? 0 : std::atof(what.c_str());
  if (!what.empty() && !(one > 0)) {
    std::fprintf(stderr, "bench_planner --rappids: budget_ms: must be > 0 or \"collision\" (got %s)\n", what.c_str());
    return 2;
  }
  if (one > 0) rappidsBudget(one, scenes, seed);
  else
    for (const double b : {1.9, 5.1, 13.5, 36.0}) rappidsBudget(b, scenes, seed);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--rappids") return rappidsMain(argc, argv);
  const int scenes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 100;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  if (argc > 3 && std::string(argv[3]) == "profile") {  // profiling aid: time per stage
    const int frames = std::max(1, scenes / 5);
    profileStages(camera(640, 480), nullptr, false, frames, seed, "synthetic");
    profileStages(camera(160, 120), nullptr, false, frames, seed, "synthetic");
    profileStages(camera(640, 480), nullptr, true, frames, seed, "orchard");
    RenderedFrames rendered;
    const char* path = std::getenv("BENCH_PLANNER_DEPTH_FRAMES");
    if (path && loadRenderedFrames(path, &rendered))
      profileStages(rendered.camera, &rendered, false, frames, seed, "rendered-almond_orchard");
    return 0;
  }
  if (argc > 3 && std::string(argv[3]) == "collision") {  // profiling aid: collision checks only
    std::printf("collision check 160x120: %.0f ns\n", collisionCheckNs(camera(160, 120), scenes, seed, nullptr));
    return 0;
  }
  const double budgets[] = {1.9, 5.1, 13.5, 36.0};
  double headline = 0;
  // "full": every candidate is generated, feasibility-tested and collision-checked (comparable
  // to RAPPIDS' count); "pruned": the planner's default, where candidates that cannot beat the
  // best cost are dropped before generation.
  for (const bool prune : {false, true}) {
    for (const bool orchard : {false, true}) {
      for (const auto& res : {std::pair<int, int>{640, 480}, std::pair<int, int>{160, 120}}) {
        const PinholeIntrinsics k = camera(res.first, res.second);
        for (double b : budgets) {
          const CaseResult r = runCase(k, b, scenes, seed, orchard, prune);
          std::printf("%s %s %dx%d %.1f ms: %.0f trajectories, %.0f pyramids per frame (median of %d scenes; "
                      "%.0f generated+feasibility-tested, %.0f collision-checked, %.0f %% fallback)\n",
                      prune ? "pruned" : "full", orchard ? "orchard" : "synthetic", res.first, res.second, b,
                      r.trajectories, r.pyramids, scenes, r.generated, r.collision_checked, r.fallbacks);
          std::fflush(stdout);
          if (!prune && !orchard && res.first == 640 && b == 13.5) headline = r.trajectories / 13.5e-3;
        }
      }
    }
  }
  // Rendered orchard depth (scripts/bench_planner renders it with bench_render when it can).
  RenderedFrames rendered;
  const char* rendered_path = std::getenv("BENCH_PLANNER_DEPTH_FRAMES");
  if (rendered_path && loadRenderedFrames(rendered_path, &rendered)) {
    for (const bool prune : {false, true})
      for (double b : budgets) {
        const CaseResult r = runCase(rendered.camera, b, scenes, seed, false, prune, &rendered);
        std::printf("%s rendered-almond_orchard %dx%d %.1f ms: %.0f trajectories, %.0f pyramids per frame (median of %d "
                    "frames; %.0f generated+feasibility-tested, %.0f collision-checked, %.0f %% fallback)\n",
                    prune ? "pruned" : "full", rendered.camera.width_px, rendered.camera.height_px, b, r.trajectories,
                    r.pyramids, scenes, r.generated, r.collision_checked, r.fallbacks);
        std::fflush(stdout);
      }
  } else if (rendered_path) {
    std::printf("rendered orchard depth: cannot read %s (skipped)\n", rendered_path);
  }
  for (const auto& res : {std::pair<int, int>{160, 120}, std::pair<int, int>{640, 480}}) {
    double pyr = 0;
    const double ns = collisionCheckNs(camera(res.first, res.second), std::max(1, scenes / 5), seed, &pyr);
    std::printf("collision check %dx%d: %.0f ns per trajectory, %.1f pyramids per 1000 checks (incl. image preparation)\n",
                res.first, res.second, ns, pyr);
  }
  double gc, gf;
  primitiveThroughput(seed, gc, gf);
  std::printf("primitives: generate + cost %.1f M/s, generate + input feasibility %.2f M/s\n", gc / 1e6, gf / 1e6);
  std::printf("bench_planner: %.0f trajectories/s (full pipeline, 640x480, 13.5 ms budget)\n", headline);
  return 0;
}
