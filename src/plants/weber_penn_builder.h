#pragma once
// Private to the Weber-Penn generator (weber_penn*.cpp): the builder that grows a tree the way the
// paper's recursion does (stems, splits and clones in weber_penn_stems.cpp; children, leaves and
// fruit in weber_penn_organs.cpp) and turns it into capsules and a mesh (weber_penn_mesh.cpp).
//
// Randomness: every stem owns two streams derived from its own seed, one for its shape (curvature,
// splits) and one for what grows on it (children, leaves). So a stem's shape can be re-run exactly in
// the pruning test, and adding leaves or fruit does not move a single branch.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/plants/weber_penn.h"

namespace agri_fly {
namespace weber_penn_detail {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMinStemLength_m = 0.0005;   // the paper's cut-offs: shorter or thinner stems are dropped
constexpr double kMinStemRadius_m = 0.00005;
constexpr int kMaxStems = 200000;             // guards against parameter sets that explode combinatorially
constexpr int kMaxLeaves = 2000000;

inline Eigen::Matrix3d rotX(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
inline Eigen::Matrix3d rotZ(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

inline double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// Declination of a direction from the vertical [rad].
inline double declination(const Eigen::Vector3d& z) { return std::acos(clamp(z.z(), -1.0, 1.0)); }

inline double wrapPi(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

// A cheap integer hash for colour variation: it must not consume random draws (that would make the
// skeleton depend on colours) and must be the same at every detail level.
inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

inline Rgb8 jitter(Rgb8 c, std::uint32_t key, double amount) {
  const double f = 1.0 + amount * ((hash32(key) & 0xffff) / 32767.5 - 1.0);
  auto ch = [f](std::uint8_t v) { return static_cast<std::uint8_t>(clamp(std::lround(v * f), 0, 255)); };
  return Rgb8{ch(c.r), ch(c.g), ch(c.b)};
}

// A stem's own random stream: splitmix64 over a counter (Random::deriveSeed), seeded from the tree seed.
// A full Random (mt19937_64: 2.5 KB of state, 312-word seeding) per stem cost more than the stem itself.
class StemStream {
 public:
  explicit StemStream(std::uint64_t seed = 0) : seed_(seed) {}
  std::uint64_t next() { return Random::deriveSeed(seed_, counter_++); }
  /// Uniform in [lo, hi).
  double uniform(double lo = 0.0, double hi = 1.0) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
  }
  /// Weber-Penn's var(x): uniform in [-x, x]; no draw for x = 0 (as Random::symmetric).
  double symmetric(double half_range) { return half_range == 0.0 ? 0.0 : uniform(-half_range, half_range); }

 private:
  std::uint64_t seed_;
  std::uint64_t counter_ = 0;
};

struct Frame {
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();  // columns: x (curve axis), y, z (growth direction)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

// One stem (or clone) as the paper's recursion carries it.
struct Stem {
  int level = 0;
  double length_m = 0.0;       // L
  double radius_m = 0.0;       // R (base radius, before flare)
  double length_child_max = 0; // Lcmax, for the children's lengths
  double offset_m = 0.0;       // where it sits on its parent
  double seg_len_m = 0.0;
  int curve_res = 1;
  double children_per_seg = 0.0;  // children (or leaves, on the last level) per full segment
  double split_corr_deg = 0.0;    // per-segment correction that curves a split stem back
  double rot_accum_deg = 0.0;
  double alt_sign = 1.0;
  bool helix = false;
  std::vector<Eigen::Vector3d> helix_points;  // axis points (curve_res + 1) of a helical stem
  const Stem* parent = nullptr;
  PartId part = kNoPart;
  int mesh_index = -1;          // index into the builder's polylines
  StemStream shape_rng;
  StemStream child_rng;
};

struct Polyline {
  PartId part = kNoPart;
  int level = 0;
  std::vector<Eigen::Vector3f> points_m;
  std::vector<float> radii_m;
};

struct LeafRecord {
  PartId part;
  Eigen::Isometry3f pose;
  float length_m, width_m;
};

class TreeBuilder {
 public:
  TreeBuilder(const WeberPennParams& p, std::uint64_t seed, PlantGeometry* out, WeberPennStats* stats)
      : p_(p), seed_(seed), out_(out), stats_(stats), tree_rng_(Random::deriveSeed(seed, 1)) {
    child_err_.assign(p.levels + 1, 0.0);
    split_err_.assign(p.levels + 1, 0.0);
  }

  void build();
  void mesh(const PlantDetailParams& d);
  void capsules();

 private:
  const WeberPennLevelParams& lp(int n) const { return p_.level[std::min(n, 3)]; }
  PartId addPart(PartType type, int level, PartId parent, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot,
                 const Eigen::Vector3f& size);
  // The stem radius at distance h from its base, with the trunk's flare (the paper's radius(z)).
  double stemRadius(const Stem& st, double h) const;
  double shapeRatio(int shape, double r) const { return weberPennShapeRatio(p_, shape, r); }
  bool insideEnvelope(const Eigen::Vector3d& q) const;
  // Length and radius of a stem that starts at `offset` on `parent` (before pruning).
  void initialSize(int level, double offset, const Stem* parent, Random& rng, double* length, double* radius) const;
  double sizeFor(int level, double offset, const Stem* parent) const;
  double radiusFor(double length, double offset, const Stem* parent) const;
  void makeStem(int level, const Frame& frame, double offset, const Stem* parent, std::uint64_t stem_seed);
  // A helix of pitch angle |curve_v| that makes one turn over the stem and keeps its arc length L.
  std::vector<Eigen::Vector3d> helixPoints(const Stem& st, const Frame& frame) const;
  // Turns the frame for segment s (the paper's newDirection); draws only from st.shape_rng.
  void newDirection(Stem& st, Frame& frame, int s) const;
  // Deflects a stem at a split (the paper's split()): tilt about x, then (clones) turn about world Z.
  void split(Stem& st, Frame& frame, double split_az_deg, int s, bool base_split, StemStream& rng) const;
  int baseSplitSegment(const Stem& st) const;
  // How many clones at the end of segment s (updates the level's error accumulator `err`).
  int cloneCount(const Stem& st, int s, double* err, bool* base_split) const;
  // Pruning (the paper's test-mode build): replays the stem's own shape stream for shorter and shorter
  // lengths until every segment end lies inside the envelope. Returns the pruned length.
  double prune(const Stem& proto, const Frame& start, double length0);
  void addNode(Polyline& pl, const Stem& st, const Eigen::Vector3d& pos, double h);
  // The paper's makeSegments for segments [s_from, s_to), starting at `frame`.
  void makeSegments(Stem& st, Frame frame, int s_from, int s_to);
  // Fraction of segment s that may carry children or leaves: none below the trunk's base_len, none
  // inside the parent's radius on a branch's first segment.
  double bearingFraction(const Stem& st, int s) const;
  // Children (or leaves) on segment s: Floyd-Steinberg rounding of the per-segment rate per level.
  int placeCount(const Stem& st, int s, double* err, double* offs) const;
  // The child's azimuth about the stem [deg] (phyllotaxis or alternating) and its down angle [deg].
  void childAngles(Stem& st, const WeberPennLevelParams& next, double off, double* phi, double* theta);
  // Children or leaves on segment s of `seg_len` [m] (placeCount's many, at `level`'s angles):
  // place(frame, offset along the stem [m]) for each, base to tip.
  template <class Place>
  void placeOnSegment(Stem& st, const Frame& seg, int s, double seg_len, double* err, const WeberPennLevelParams& level,
                      Place place);
  void spawnChildren(Stem& st, const Frame& seg, int s, double seg_len);
  void addLeaf(const Stem& st, const Eigen::Matrix3d& child_rot, const Eigen::Vector3d& pos);
  void spawnLeaves(Stem& st, const Frame& seg, int s, double seg_len);
  // Negative Leaves: a fan of |Leaves| at the stem's tip, spread over nRotate about the stem axis.
  void spawnLeafFan(const Stem& st, const Frame& tip);
  // The paper's makeClones after segment s; the clones continue from segment s+1.
  void makeClones(Stem& st, Frame& frame, int s);
  // Fruit hang below random points of the last-level stems, chosen by length; their own stream.
  // Clones count as stems of their own for per_stem.
  void makeFruit();

  const WeberPennParams& p_;
  std::uint64_t seed_;
  PlantGeometry* out_;
  WeberPennStats* stats_;
  Random tree_rng_;
  double scale_tree_ = 0.0;
  double base_len_ = 0.0;
  int stem_count_ = 0;
  std::vector<double> child_err_, split_err_;
  double leaf_err_ = 0.0;
  std::vector<Polyline> polylines_;
  std::vector<LeafRecord> leaves_;
  std::vector<Part> fruit_;
};

}  // namespace weber_penn_detail
}  // namespace agri_fly
