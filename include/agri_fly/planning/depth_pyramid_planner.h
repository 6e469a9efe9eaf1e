#pragma once
// Collision-avoidance planning from one depth image (the RAPPIDS idea of Bucki, Lee & Mueller,
// RA-L 2020, written from the paper's description): sample end points in the image, keep
// dynamically feasible minimum-jerk primitives, prove them collision-free by fitting each
// depth-monotone section inside a rectangular pyramid of free space carved out of the depth image,
// and keep the cheapest one. Everything is in the camera optical frame of the depth frame
// (x right, y down, z forward), taken as inertial for the duration of the plan.
//
// Deterministic: every draw comes from a Random seeded by the caller, and the budget is counted in
// candidates. A caller-supplied stop callback can add a wall-clock cap (the core reads no clock).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "agri_fly/common/pinhole_intrinsics.h"
#include "agri_fly/planning/min_jerk_primitive.h"
#include "agri_fly/planning/near_field_tiles.h"

namespace agri_fly {

namespace detail {
/// Per-axis power-basis coefficients of a primitive [m, m/s, ...], fetched once per collision
/// check (the primitive's evaluators rebuild them on every call).
struct Quintics {
  double c[3][6];
  double duration;
};
/// The five planes of a pyramid with apex at the camera, as the hull test reads them: inward
/// normals of the left/right faces are (lr_x, 0, lr_z), of the top/bottom faces (0, tb_y, tb_z).
/// Inside: n . p >= offset [m] for the four faces and z <= base [m].
struct PyramidPlanes {
  double lr_x[2], lr_z[2];
  double tb_y[2], tb_z[2];
  double offset, base;
};
}  // namespace detail

namespace section_geometry {
struct SectionHull;  // Bernstein control points of a section (private to the planning library)
}  // namespace section_geometry

/// A non-owning view of a metric depth image: z-depth [m] per pixel, row-major; NaN, inf or <= 0
/// means no return. row_stride is in floats (0 = width).
struct DepthImageView {
  const float* data = nullptr;
  int width = 0, height = 0;
  int row_stride = 0;
};

/// Row v of `image` ([m], REP 117) with its stereo holes filled: each run of NaN pixels of at most
/// `max_run_px`, not at the row's ends and with a positive depth (measured or +inf) on both sides,
/// takes the nearest measured depth within `max_run_px` of it along the row (its bounds included).
/// A run with no measured depth that near (so between two no-return pixels), at most
/// `beyond_range_run_px` long and at least `max_run_px` from the left border (nearer, it may be
/// the unmatched band of something in range in a left-reference stereo pair) is the hole of
/// content beyond the range: it takes the nearest
/// measured depth within `beyond_range_run_px` of it in the rows within `beyond_range_run_px`
/// above and below (the dropped-out row of something in range), else +inf. Every other NaN stays
/// NaN. Returns the row itself when it holds no NaN, else `scratch` (`width` floats) holding the
/// filled row.
const float* fillStereoHoles(const DepthImageView& image, int v, float* scratch, int max_run_px,
                             int beyond_range_run_px = 0);
/// The same for a lone row of `width` pixels (no rows around it).
const float* fillStereoHoles(const float* row, float* scratch, int width, int max_run_px,
                             int beyond_range_run_px = 0);

/// The longest NaN run between two no-return pixels that content beyond a stereo camera's range
/// can leave along a row: ceil(fx_px baseline_m / range_m) + 2 [px] (8 for the D455 front camera:
/// fx 337 px, b 95 mm, 6 m); 0 when baseline_m is 0 (not stereo).
int stereoBeyondRangeRunPx(double fx_px, double baseline_m, double range_m);

/// A rectangular pyramid of free space: apex at the camera, lateral faces through the pixel edges
/// of [u_min, u_max] x [v_min, v_max], base at base_depth_m. Inward unit normals; a point p is
/// inside the inflated pyramid when normal . p >= vehicle radius for the four faces and
/// p.z <= base_depth_m (the base already has the radius subtracted).
struct DepthPyramid {
  int u_min = 0, u_max = 0, v_min = 0, v_max = 0;
  double base_depth_m = 0;
  Eigen::Vector3d normals[4];  ///< left, right, top, bottom
};

/// The state the plan starts from, in the camera frame of the depth frame.
struct PlannerStartState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
};

/// Pluggable cost of a candidate; lower is better. It sees only the end points and duration so
/// it can reject a candidate before its primitive is even generated.
class CandidateCost {
 public:
  virtual ~CandidateCost() = default;
  /// start/end [m] in the camera frame, duration [s].
  virtual double evaluate(const Eigen::Vector3d& start_m, const Eigen::Vector3d& end_m, double duration_s) const = 0;
};

/// Progress rate toward a goal: -(|start - goal| - |end - goal|) / duration [m/s, negated].
class ProgressRateCost : public CandidateCost {
 public:
  explicit ProgressRateCost(const Eigen::Vector3d& goal_m) : goal_(goal_m) {}
  double evaluate(const Eigen::Vector3d& start_m, const Eigen::Vector3d& end_m, double duration_s) const override;

 private:
  Eigen::Vector3d goal_;
};

struct DepthPyramidPlannerParams {
  InputLimits limits;                  ///< thrust 5..30 m/s^2, body rate 20 rad/s, 20 ms sections
  double vehicle_radius_m = 0.174;     ///< planning radius (physical 0.116 m plus margin) [m]
  double max_speed_per_axis_mps = 5.0;  ///< |v| bound per camera-frame axis; 0 = no bound [m/s]
  /// Bound on the speed |v| along the whole candidate; 0 = none [m/s]. A start faster than the
  /// bound (a gust) raises it to the start speed for that plan, so braking plans stay feasible.
  double max_speed_mps = 0.0;
  /// true: end points are drawn for the state the plan starts in. The distance to the end is a
  /// fraction [min_speed_fraction, max_speed_fraction] of speed_reference x duration (speed
  /// reference: max_speed_mps, else max_speed_per_axis_mps), at least min_end_range_m, and no
  /// deeper than the free depth the image shows at that pixel. false: the RAPPIDS law, end depth
  /// uniform in [min_end_depth_m, max_end_depth_m].
  bool adaptive_sampling = false;
  /// A rest-ended quintic over d in T peaks at 1.875 d / T; from a start at speed v it keeps v
  /// at d = 0.6 v T. 0.1-0.7 spans creeping, accelerating from rest and cruising at the bound.
  double min_speed_fraction = 0.1;
  double max_speed_fraction = 0.7;
  double min_end_range_m = 0.3;        ///< shortest sampled distance to the end point [m]
  double min_end_depth_m = 1.5;        ///< sampled end point depth range [m]
  double max_end_depth_m = 3.0;
  double min_duration_s = 2.0;         ///< sampled duration range [s]
  double max_duration_s = 3.0;
  double central_fraction = 0.8;       ///< end pixels are drawn in this central part of the image (0, 1]
  int max_candidates = 20000;          ///< budget per plan [candidates]
  int max_pyramids = 64;               ///< pyramids per frame [count]
  /// Depth pixels follow REP 117: +inf = no return within the sensor's range (free up to here;
  /// keep it at most the sensor's range: 6 m for the D455 preset) [m]; NaN, -inf (nearer than the sensor's minimum) and
  /// <= 0 are unknown and count as an obstacle at depth unknown_depth_radii x vehicle_radius_m on
  /// their ray unless unknown_depth_is_free.
  double no_return_depth_m = 10.0;
  /// Depth of the obstacle an unknown pixel may hide, in vehicle radii (> 1): nearer, the space
  /// round the vehicle is assumed free (the vehicle is in it). At 1 no section could leave the
  /// start sphere past a hole; 2 leaves one radius to move in [radii].
  double unknown_depth_radii = 2.0;
  /// true: unknown pixels count as no return (free up to no_return_depth_m), for sources that
  /// encode "nothing in range" as NaN or 0. Not conservative: what they hide may be near.
  bool unknown_depth_is_free = false;
  /// Stereo holes: a run of NaN pixels along an image row of at most this many pixels, with a
  /// positive depth on both sides (measured or +inf), takes the nearest measured depth within this
  /// many pixels of it (fillStereoHoles), as a RealSense
  /// hole-filling filter in its "nearest from around" mode would. A stereo camera writes NaN where
  /// matching failed: the occlusion shadow left of every nearer object (up to f b / z_min px wide:
  /// 62 px for the D455 front camera at its 0.52 m Min-Z) and random holes on depth edges; what such
  /// a run hides is either of the surfaces that bound it or lies behind the object that casts the
  /// shadow (a far twig in a branch's shadow against open sky is NaN between two no-return pixels),
  /// so the nearest measured depth around it is the conservative guess. Runs next to -inf / <= 0,
  /// or with no measured depth within the limit, stay unknown. A run from the
  /// image's left or right border (stereo's band without a match, left of a left-reference pair's
  /// image: f b / z wide) narrows the field of view instead: the widest such run over all rows, up
  /// to this limit and rounded up to whole grid cells, is treated as outside the image (its pixels
  /// stay unknown in the grid, but no longer bound the near field).
  /// 0 = off (every NaN unknown); ground-truth depth has no NaN, so it is unaffected [px].
  int stereo_hole_fill_max_px = 64;
  /// Baseline of the stereo pair the depth comes from; 0 = not stereo [m]. A NaN run between two
  /// no-return pixels with no measured depth within stereo_hole_fill_max_px, and at most
  /// ceil(fx b / no_return_depth_m) + 2 px long (8 px for the D455 front camera), is the hole of
  /// content beyond the range and counts as no return: an occlusion shadow is as wide as the
  /// disparity step of its occluder, under fx b / z_max when the occluder is beyond range too (an
  /// occluder in range would be measured beside its shadow), and an edge dropout adds a pixel on
  /// either side. What it leaves out: an occluder in range that drops out entirely in that row
  /// (every pixel of it a hole) while its shadow is shorter than the limit; its other rows in the
  /// same grid cell still bound the cell (docs/planner.md).
  double stereo_baseline_m = 0.0;
  int fov_margin_px = 0;               ///< pyramids stay this many pixels inside the image border
  /// Pyramids are grown on a grid of stride x stride pixel cells holding each block's nearest
  /// depth (conservative), which makes building them ~stride^2 cheaper. 0 = auto: width / 160.
  int pyramid_grid_stride_px = 0;
  double near_field_margin_m = 0.3;    ///< near the camera, how far outside the field of view a section may go [m]
  /// The near field (where a section may leave the field of view by near_field_margin_m: space
  /// the vehicle has just flown through) ends at this depth at the latest [m]. Deeper, every
  /// section must be inside an inflated pyramid.
  double near_field_max_depth_m = 2.0;
  /// true: when the near field bounded by the nearest pixel of the whole image is too shallow, a
  /// section up to near_field_max_depth_m is also proven free by its distance to every image tile
  /// (16 x 12) of observed points (depth, range and angular bounds), so one near branch in a
  /// corner does not stop the planner.
  bool local_near_field = true;
  /// true: in the near field, beyond the start region (depth vehicle_radius_m / sin(half the
  /// narrower field-of-view angle) + near_field_margin_m, where no sphere fits in the view), the
  /// whole sphere must stay inside the field of view, as in the pyramids, and not only its centre
  /// inside the view widened by near_field_margin_m: nothing unseen beside or below the camera
  /// is taken for free there.
  bool near_field_sphere_in_fov = false;
  double min_valid_pixel_fraction = 0.0;  ///< below this fraction of valid pixels: fallback [0, 1]
  double goal_reach_distance_m = 1.5;  ///< goal nearer than this (or within the end depth range): sample at it [m]
  double goal_sample_fraction = 0.25;  ///< fraction of candidates drawn near a reachable goal [0, 1]
  double goal_sample_stddev_m = 0.05;  ///< spread of those end points around the goal [m]
  double brake_deceleration_mps2 = 4.0;  ///< sets the fallback's duration from the speed [m/s^2]
  double min_brake_duration_s = 0.5;     ///< shortest fallback [s]
  int stop_check_interval = 8;         ///< call the stop callback every this many candidates
  int recorded_candidates = 0;         ///< keep this many sampled candidates for visualisation
  /// true: a candidate that cannot beat the best cost is dropped before its primitive is even
  /// generated (fast). false: every candidate runs the whole pipeline (generation, feasibility,
  /// collision) and the cost only picks among the collision-free ones (for benchmarking like RAPPIDS).
  bool prune_by_cost = true;
  /// "" when usable, else the reason (names the field).
  std::string validate() const;
};

/// Candidates at each stage of one plan.
struct PlanStatistics {
  int candidates = 0;           ///< sampled
  int rejected_cost = 0;        ///< could not beat the best cost so far
  int rejected_input = 0;       ///< not proven input-feasible (thrust, body rates)
  int rejected_speed = 0;       ///< over the speed bound (max_speed_mps or max_speed_per_axis_mps)
  int collision_checked = 0;    ///< reached the collision check
  int rejected_collision = 0;   ///< not proven collision-free
  int collision_free = 0;       ///< proven collision-free
  int improved = 0;             ///< became the new best
  int pyramids = 0;             ///< pyramids built this frame
  int valid_pixels = 0;
};

/// One sampled candidate kept for visualisation.
struct RecordedCandidate {
  Eigen::Vector3d end_m;
  double duration_s;
  int stage;  ///< 0 cost, 1 input, 2 collision, 3 collision-free
};

struct PlanResult {
  MinJerkPrimitive trajectory;  ///< camera frame, starts at the start state at t = 0
  bool fallback = true;         ///< true: nothing collision-free; trajectory brakes to rest
  std::string fallback_reason;  ///< why (empty on success)
  double cost = 0;
  PlanStatistics stats;
};

class DepthPyramidPlanner {
 public:
  /// Throws std::invalid_argument if params.validate() fails.
  explicit DepthPyramidPlanner(const DepthPyramidPlannerParams& params);

  /// Plans once. gravity_mps2 and goal_m are in the camera frame; seed fixes every random draw.
  /// cost == nullptr uses ProgressRateCost(goal_m). stop (optional) is polled every
  /// stop_check_interval candidates and ends the search early when it returns true. Never throws
  /// on bad input: it returns the braking fallback with the reason.
  PlanResult plan(const DepthImageView& depth, const PinholeIntrinsics& intrinsics, const PlannerStartState& start,
                  const Eigen::Vector3d& gravity_mps2, const Eigen::Vector3d& goal_m, std::uint64_t seed,
                  const CandidateCost* cost = nullptr, const std::function<bool()>& stop = {});

  /// Loads a depth frame for checkCollision() (plan() calls it). Returns "" or why it is unusable.
  std::string prepareFrame(const DepthImageView& depth, const PinholeIntrinsics& intrinsics);
  /// True when the primitive is proven collision-free against the prepared frame (conservative).
  bool checkCollision(const MinJerkPrimitive& trajectory);

  /// The braking trajectory to rest used as fallback (camera frame).
  MinJerkPrimitive brakingTrajectory(const PlannerStartState& start, const Eigen::Vector3d& gravity_mps2) const;

  const std::vector<DepthPyramid>& pyramids() const { return pyramids_; }
  const std::vector<RecordedCandidate>& recordedCandidates() const { return recorded_; }
  const DepthPyramidPlannerParams& params() const { return params_; }
  /// Changes the speed bound per camera-frame axis (e.g. the mission's speed for the current
  /// waypoint) [m/s]; 0 = none. Throws std::invalid_argument for a negative or non-finite value.
  void setMaxSpeedPerAxis(double max_speed_mps);
  /// Changes the bound on the speed |v| (max_speed_mps) [m/s]; 0 = none. Throws
  /// std::invalid_argument for a negative or non-finite value.
  void setMaxSpeed(double max_speed_mps);

 private:
  bool sectionFree(const detail::Quintics& trajectory, double t1, double t2);
  /// Why a section was not proven free.
  enum class SectionVerdict { kFree, kNearFieldBlocked, kNotInPyramids };
  /// The section with its part shallower than `near_depth_m` in the near field (local: proven by
  /// the tile distance bounds) and the rest in an inflated pyramid; `may_build`: a new pyramid may
  /// be grown for it.
  SectionVerdict sectionFreeWithNearField(const detail::Quintics& trajectory, double t1, double t2, double near_depth_m,
                                          bool local, bool may_build);
  /// Index of the first pyramid whose pixel rectangle covers the cell of the camera-frame point
  /// [m] and whose inflated planes `holds` accepts (the last hit first), or -1.
  template <class Holds>
  int firstCoveringPyramid(double x_m, double y_m, double z_m, Holds holds) const;
  /// True when the camera-frame point [m] is inside one of the inflated pyramids.
  bool pointInPyramids(double x, double y, double z) const;
  /// near_field_sphere_in_fov: the near-field part [ta, tb] (hull h) of a section is in view:
  /// in the start region inside the view widened by the margin, beyond it inside sphere_planes.
  bool nearFieldInView(const detail::Quintics& trajectory, const section_geometry::SectionHull& h, double ta,
                       double tb, const detail::PyramidPlanes& sphere_planes) const;
  /// False when the end point (camera frame [m]) of a primitive can be in no free section: an
  /// O(1)-ish test before the sections are walked.
  bool endPointProvable(double x_m, double y_m, double z_m) const;
  /// The pyramid part of a section (already split off the near field).
  bool sectionInPyramids(const detail::Quintics& trajectory, double t1, double t2, bool may_build);
  /// Grid cell of the pixel a camera-frame point [m] projects into; false outside the image.
  bool cellOf(double x, double y, double z, int& cu, int& cv) const;
  bool buildPyramid(const Eigen::Vector3d& seed_point_m, DepthPyramid& out) const;

  DepthPyramidPlannerParams params_;
  PinholeIntrinsics intrinsics_;
  std::vector<float> depth_;  ///< grid of block minima; no return = no_return_depth_m, unknown = its obstacle depth
  std::vector<float> row_;    ///< one cleaned image row (scratch of prepareFrame)
  std::vector<float> hole_row_;  ///< one image row with its stereo holes filled (scratch of prepareFrame)
  int crop_left_cells_ = 0, crop_right_cells_ = 0;  ///< grid columns of a stereo border band (outside the view)
  int stride_ = 1, grid_w_ = 0, grid_h_ = 0;
  std::vector<int> cell_of_u_, cell_of_v_;  ///< pixel column / row -> grid cell (no division in the hot path)
  double min_depth_m_ = 0;    ///< over the whole image
  double near_field_depth_m_ = 0;  ///< sections below this depth are free of every observed point
  Eigen::Vector3d fov_normals_[4];
  detail::PyramidPlanes fov_planes_{};  ///< the near field: FOV widened by the margin, base at its depth
  detail::PyramidPlanes local_fov_planes_{};  ///< the same, base at near_field_max_depth_m (local near field)
  // near_field_sphere_in_fov:
  double start_region_depth_m_ = 0;               ///< shallower, a section may leave the view by the margin [m]
  detail::PyramidPlanes start_planes_{};          ///< FOV widened by the margin, base at start_region_depth_m_
  detail::PyramidPlanes sphere_fov_planes_{};     ///< FOV narrowed by the radius, base at the global near field's depth
  detail::PyramidPlanes sphere_fov_local_planes_{};  ///< the same, base at near_field_max_depth_m
  int valid_pixels_ = 0;
  NearFieldTiles near_tiles_;  ///< the local near field: observed points by image tile
  std::vector<DepthPyramid> pyramids_;
  std::vector<detail::PyramidPlanes> planes_;  ///< pyramids_ inflated by the radius, same order
  int last_hit_ = 0;  ///< index of the pyramid that held the last section (tried first)
  /// Bit i of column_mask_[c * mask_words_ + i / 64] (row_mask_[r * ...]): pyramid i's pixel
  /// rectangle spans grid column c (row r). Both set: the cell is inside the rectangle.
  int mask_words_ = 1;
  std::vector<std::uint64_t> column_mask_, row_mask_;
  std::vector<RecordedCandidate> recorded_;
};

}  // namespace agri_fly

namespace agri_fly {

struct PolynomialSegment;

/// The primitive as one PolynomialSegment in another frame: p_out(t) = rotation * p(t) + translation
/// (rotation/translation map camera coordinates into world coordinates) [m].
PolynomialSegment transformedSegment(const MinJerkPrimitive& primitive, const Eigen::Matrix3d& rotation,
                                     const Eigen::Vector3d& translation_m);

}  // namespace agri_fly
