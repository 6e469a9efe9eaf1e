#pragma once
// The laws of RAPPIDS' public benchmark program (Bucki, Lee & Mueller, "Rectangular Pyramid
// Partitioning using Integrated Depth Sensors", RA-L 2020; its Benchmarker test), restated from
// its documented options and defaults so that bench_planner --rappids runs our planner on the same
// scenes, start states, candidates and vehicle (docs/planner.md, "Like for like with RAPPIDS").
// Pixel convention: RAPPIDS projects u = f x / z + cx and takes pixel floor(u), so its pixel i
// covers [i, i + 1); ours (PinholeIntrinsics) has pixel centres at integers, so its cx = 320 is
// our 319.5, and its end pixels U(0, w) are our U(-0.5, w - 0.5) = central_fraction 1.
#include <vector>

#include "agri_fly/common/pinhole_intrinsics.h"
#include "agri_fly/common/random.h"
#include "agri_fly/planning/depth_pyramid_planner.h"

namespace agri_fly::rappids_law {

/// Its trajectory-coverage run (README: --w 640 --h 480 --f 386 --cx 320 --cy 240).
PinholeIntrinsics coverageCamera();
/// Its collision-checking-time run (defaults: 160x120, f = 386.643 / 4, cx 80, cy 60).
PinholeIntrinsics collisionCamera();

/// Scene law: `bars` bars of width U(min, max) at depth U(min, max), each an infinitely long band
/// through the pixel (c, h / w c), c uniform over the columns, at an angle U(0, 180) deg, painted
/// in order (a later bar overwrites an earlier one, nearer or not) over a valid background.
struct SceneLaw {
  int bars = 2;
  double min_bar_width_m = 0.2, max_bar_width_m = 0.2;
  double min_bar_depth_m = 1.5, max_bar_depth_m = 3.0;
  double depth_step_m = 0.001;         ///< 16-bit image in millimetres: depths truncate to this [m]
  double background_depth_m = 65.535;  ///< 0xFFFF mm, a valid return (not "no return") [m]
};

/// One painted bar (pixel coordinates with pixel centres at integers, as painted).
struct Bar {
  int centre_u_px = 0, centre_v_px = 0;
  double angle_deg = 0;      ///< of the band's long axis, from the image u axis toward v
  double depth_m = 0;        ///< as painted (truncated to depth_step_m)
  double thickness_px = 0;   ///< f width / depth (from the untruncated depth)
};

/// Fills `depth_m` (row-major, k.width_px x k.height_px) with one scene; returns its bars.
std::vector<Bar> makeScene(Random& rng, const PinholeIntrinsics& k, std::vector<float>& depth_m,
                           const SceneLaw& law = SceneLaw{});

/// Start-state law (camera frame, position 0): velocity x, y U(-1, 1), z U(0, 4) m/s;
/// acceleration (0, U(-5, 5), 0) m/s^2. Gravity is (0, 9.81, 0) m/s^2 (camera y down).
PlannerStartState drawStart(Random& rng);
constexpr double kGravityMps2 = 9.81;

/// One candidate of its random candidate law: end pixel over the whole image, end depth and
/// duration uniform, coming to rest.
struct Candidate {
  double u_px, v_px;  ///< our pixel convention, in [-0.5, w - 0.5) x [-0.5, h - 0.5)
  double depth_m;     ///< [1.5, 3)
  double duration_s;  ///< [2, 3)
  Eigen::Vector3d end_m;  ///< (u, v, depth) deprojected [m]
};
constexpr double kMinEndDepthM = 1.5, kMaxEndDepthM = 3.0;
constexpr double kMinDurationS = 2.0, kMaxDurationS = 3.0;
Candidate drawCandidate(Random& rng, const PinholeIntrinsics& k);

/// Vehicle: planning radius 0.46 m (physical 0.26 m; RAPPIDS also skips sections shallower than
/// 1 m, which our planner does not do).
constexpr double kPlanningRadiusM = 0.46;

/// Its cost: minus the end point's progress along the exploration direction (0, 0, 1) per
/// second, -z_end / T [m/s].
class ExplorationCost : public CandidateCost {
 public:
  double evaluate(const Eigen::Vector3d& start_m, const Eigen::Vector3d& end_m, double duration_s) const override;
};

/// Our planner's params set to those laws: radius, whole-image end pixels, end depth and duration
/// ranges, no adaptive sampling, no goal samples, no speed bound, thrust 0-30 m/s^2 and 20 rad/s in
/// 20 ms sections, no candidate cap; cost pruning as RAPPIDS does (only candidates that beat the
/// best cost go on). max_pyramids 256 stands in for its unlimited count.
DepthPyramidPlannerParams plannerParams();

}  // namespace agri_fly::rappids_law
