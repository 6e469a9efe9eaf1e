// The Weber-Penn tree generator: skeleton (stems, clones, leaves, fruit), part table, capsules and mesh.
//
// Randomness: every stem owns two streams derived from its own seed, one for its shape (curvature,
// splits) and one for what grows on it (children, leaves). So a stem's shape can be re-run exactly in
// the pruning test, and adding leaves or fruit does not move a single branch.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agri_fly/common/random.h"
#include "agri_fly/plants/mesh_builders.h"
#include "agri_fly/plants/weber_penn.h"

namespace agri_fly {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMinStemLength_m = 0.0005;   // the paper's cut-offs: shorter or thinner stems are dropped
constexpr double kMinStemRadius_m = 0.00005;
constexpr int kMaxStems = 200000;             // guards against parameter sets that explode combinatorially
constexpr int kMaxLeaves = 2000000;

Eigen::Matrix3d rotX(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rotZ(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// Declination of a direction from the vertical [rad].
double declination(const Eigen::Vector3d& z) { return std::acos(clamp(z.z(), -1.0, 1.0)); }

double wrapPi(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

// A cheap integer hash for colour variation: it must not consume random draws (that would make the
// skeleton depend on colours) and must be the same at every detail level.
std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

Rgb8 jitter(Rgb8 c, std::uint32_t key, double amount) {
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

  void build() {
    scale_tree_ = p_.scale_m + tree_rng_.symmetric(p_.scale_v_m);
    base_len_ = p_.base_size * scale_tree_;
    stats_->tree_scale_m = scale_tree_;
    Frame trunk_frame;
    makeStem(0, trunk_frame, 0.0, nullptr, Random::deriveSeed(seed_, 2));
    makeFruit();
  }

  void mesh(const PlantDetailParams& d) {
    TriangleMesh& m = out_->mesh;
    LeafStyle leaf_style;
    if (!d.leaf_single_quad) {
      leaf_style.segments_along = 4;
      leaf_style.segments_across = 2;
      leaf_style.outline = static_cast<LeafOutline>(p_.leaf_shape);
      leaf_style.fold_rad = 0.25f;
    }
    auto styleFor = [&](const Polyline& pl) {
      TubeStyle s;
      s.facets = pl.level == 0 ? d.trunk_facets : d.branch_facets;
      s.cap_end = true;
      if (pl.level == 0) {
        s.lobes = p_.lobes;
        s.lobe_depth = static_cast<float>(p_.lobe_depth);
      }
      return s;
    };
    std::size_t tris = 0, verts = 0;
    for (const Polyline& pl : polylines_) {
      if (pl.level > d.max_meshed_level || pl.points_m.size() < 2) continue;
      const TubeStyle s = styleFor(pl);
      tris += tubeTriangleCount(pl.points_m.size(), s, pl.radii_m.front() < 1e-6f, pl.radii_m.back() < 1e-6f);
      verts += pl.points_m.size() * static_cast<std::size_t>(s.facets) + s.facets + 2;
    }
    if (d.leaves) {
      tris += leaves_.size() * leafTriangleCount(leaf_style);
      verts += leaves_.size() * (leaf_style.segments_along > 0 ? 4 + 3 * leaf_style.segments_along : 4);
    }
    tris += fruit_.size() * icosphereTriangleCount(d.fruit_subdivisions);
    verts += fruit_.size() * icosphereTriangleCount(d.fruit_subdivisions) / 2 + 2 * fruit_.size();
    reserveMore(&m, verts, tris);

    for (const Polyline& pl : polylines_) {
      if (pl.level > d.max_meshed_level || pl.points_m.size() < 2) continue;
      appendTube(&m, pl.points_m, pl.radii_m, styleFor(pl), pl.part, jitter(p_.wood_color, pl.part, 0.08));
    }
    if (d.leaves) {
      for (const LeafRecord& l : leaves_) {
        LeafStyle s = leaf_style;
        s.droop_m = static_cast<float>(p_.leaf_droop) * l.length_m;
        appendLeaf(&m, l.pose, l.length_m, l.width_m, s, l.part, jitter(p_.leaf_color, l.part, 0.12));
      }
    }
    const float elong = static_cast<float>(p_.fruit.elongation);
    for (const Part& f : fruit_) {
      const float r = 0.5f * f.size_m.x();
      appendIcosphere(&m, f.position_m, f.orientation, Eigen::Vector3f(r, r, r * elong), d.fruit_subdivisions, f.id,
                      jitter(p_.fruit.color, f.id, 0.06));
    }
  }

 private:
  const WeberPennLevelParams& lp(int n) const { return p_.level[std::min(n, 3)]; }

  PartId addPart(PartType type, int level, PartId parent, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot,
                 const Eigen::Vector3f& size) {
    Part part;
    part.id = static_cast<PartId>(out_->parts.size() + 1);
    part.type = type;
    part.level = static_cast<std::uint8_t>(std::min(level, 255));
    part.parent_id = parent;
    part.position_m = pos.cast<float>();
    part.orientation = Eigen::Quaternionf(rot.cast<float>()).normalized();
    part.size_m = size;
    out_->parts.push_back(part);
    return part.id;
  }

  // The stem radius at distance h from its base, with the trunk's flare (the paper's radius(z)).
  double stemRadius(const Stem& st, double h) const {
    double r = weberPennTaperedRadius(st.radius_m, st.length_m, lp(st.level).taper, h);
    if (st.level == 0) {
      const double y = std::max(0.0, 1.0 - 8.0 * std::min(h / st.length_m, 1.0));
      r *= 1.0 + p_.flare * (std::pow(100.0, y) - 1.0) / 100.0;
    }
    return r;
  }

  double shapeRatio(int shape, double r) const { return weberPennShapeRatio(p_, shape, r); }

  bool insideEnvelope(const Eigen::Vector3d& q) const {
    const double r = std::hypot(q.x(), q.y()) / scale_tree_;
    const double ratio = (scale_tree_ - q.z()) / (scale_tree_ * (1.0 - p_.base_size));
    return r < p_.prune_width * shapeRatio(8, ratio);
  }

  // Length and radius of a stem that starts at `offset` on `parent` (before pruning).
  void initialSize(int level, double offset, const Stem* parent, Random& rng, double* length, double* radius) const {
    if (level == 0) {
      *length = (p_.level[0].length + rng.symmetric(p_.level[0].length_v)) * scale_tree_;
      *radius = *length * p_.ratio * (p_.trunk_scale + rng.symmetric(p_.trunk_scale_v));
      return;
    }
    *length = sizeFor(level, offset, parent);
    *radius = radiusFor(*length, offset, parent);
  }
  double sizeFor(int level, double offset, const Stem* parent) const {
    if (level == 1) {
      const double denom = parent->length_m - base_len_;
      const double ratio = denom > 1e-9 ? (parent->length_m - offset) / denom : 0.0;
      return parent->length_m * parent->length_child_max * shapeRatio(p_.shape, ratio);
    }
    return parent->length_child_max * (parent->length_m - 0.6 * offset);
  }
  double radiusFor(double length, double offset, const Stem* parent) const {
    const double scaled = parent->radius_m * std::pow(length / parent->length_m, p_.ratio_power);
    return std::min(scaled, stemRadius(*parent, offset));  // never thicker than the parent where it grows
  }

  void makeStem(int level, const Frame& frame, double offset, const Stem* parent, std::uint64_t stem_seed) {
    if (stem_count_ >= kMaxStems) return;
    Stem st;
    st.level = level;
    st.parent = parent;
    st.offset_m = offset;
    st.shape_rng = StemStream(Random::deriveSeed(stem_seed, 0));
    st.child_rng = StemStream(Random::deriveSeed(stem_seed, 1));
    st.curve_res = lp(level).curve_res;
    double length = 0.0, radius = 0.0;
    initialSize(level, offset, parent, tree_rng_, &length, &radius);
    if (level >= 1 && p_.prune_ratio > 0.0 && length > kMinStemLength_m) {
      const double pruned = prune(st, frame, length);
      if (pruned < length) {
        ++stats_->pruned_stems;
        length = pruned;
        radius = radiusFor(length, offset, parent);
      }
    }
    if (length < kMinStemLength_m || radius < kMinStemRadius_m) return;
    st.length_m = length;
    st.radius_m = radius;
    st.seg_len_m = length / st.curve_res;
    const WeberPennLevelParams& next = lp(level + 1);
    st.length_child_max = next.length + st.child_rng.symmetric(next.length_v);
    if (level == 0) {
      stats_->trunk_length_m = length;
      stats_->trunk_radius_m = radius;
    }

    // Children (or leaves) per full segment.
    if (level < p_.levels - 1) {
      double count = 0.0;
      if (level == 0) count = next.branches;
      else if (level == 1) count = std::floor(next.branches * (0.2 + 0.8 * (length / parent->length_m) / parent->length_child_max));
      else count = std::floor(next.branches * (1.0 - 0.5 * offset / parent->length_m));
      count = std::max(0.0, count);
      if (level == 0) {
        const double bearing = length - base_len_;
        st.children_per_seg = bearing > 1e-9 ? count * st.seg_len_m / bearing : 0.0;
      } else {
        st.children_per_seg = count / st.curve_res;
      }
    } else {
      const double ratio = parent ? offset / parent->length_m : 1.0;
      const double leaves = std::abs(p_.leaves) * shapeRatio(4, ratio) * p_.leaf_quality;
      if (p_.leaves > 0.0) {
        if (level == 0) {
          const double bearing = length - base_len_;
          st.children_per_seg = bearing > 1e-9 ? leaves * st.seg_len_m / bearing : 0.0;
        } else {
          st.children_per_seg = leaves / st.curve_res;
        }
      }
    }

    const WeberPennLevelParams& own = lp(level);
    st.helix = own.curve_v_deg < 0.0;
    if (st.helix) st.helix_points = helixPoints(st, frame);

    st.part = addPart(level == 0 ? PartType::kTrunk : PartType::kBranch, level,
                      parent ? parent->part : kNoPart, frame.origin, frame.rot,
                      Eigen::Vector3f(2.0f * static_cast<float>(radius), 2.0f * static_cast<float>(radius),
                                      static_cast<float>(length)));
    ++stem_count_;
    ++stats_->stems_per_level[std::min(level, 8)];
    makeSegments(st, frame, 0, st.curve_res);
  }

  // A helix of pitch angle |curve_v| that makes one turn over the stem and keeps its arc length L.
  std::vector<Eigen::Vector3d> helixPoints(const Stem& st, const Frame& frame) const {
    const double angle = std::min(89.0, std::abs(lp(st.level).curve_v_deg)) * kDegToRad;
    const double radius = st.length_m * std::sin(angle) / (2.0 * kPi);
    const double rise = st.length_m * std::cos(angle);
    std::vector<Eigen::Vector3d> pts;
    for (int s = 0; s <= st.curve_res; ++s) {
      const double u = static_cast<double>(s) / st.curve_res;
      const double phi = 2.0 * kPi * u;
      const Eigen::Vector3d local(radius * std::cos(phi) - radius, radius * std::sin(phi), rise * u);
      pts.push_back(frame.origin + frame.rot * local);
    }
    return pts;
  }

  // Turns the frame for segment s (the paper's newDirection); draws only from st.shape_rng.
  void newDirection(Stem& st, Frame& frame, int s) const {
    const WeberPennLevelParams& l = lp(st.level);
    double delta = 0.0;
    if (l.curve_back_deg == 0.0) delta = l.curve_deg / st.curve_res;
    else delta = s < (st.curve_res + 1) / 2 ? 2.0 * l.curve_deg / st.curve_res : 2.0 * l.curve_back_deg / st.curve_res;
    double angle = delta + st.split_corr_deg;
    if (l.curve_v_deg > 0.0) angle += st.shape_rng.symmetric(l.curve_v_deg) / st.curve_res;
    frame.rot = frame.rot * rotX(angle * kDegToRad);
    if (p_.attraction_up != 0.0 && st.level >= 2) {
      // Paper: up = AttractionUp * decl * cos(acos(y.Z)) / CurveRes about the stem's x axis; a rotation
      // by -up about x moves z toward +Z when y.Z > 0 (and away from it for negative AttractionUp).
      const double decl = declination(frame.rot.col(2));
      const double up = p_.attraction_up * decl * frame.rot.col(1).z() / st.curve_res;
      frame.rot = frame.rot * rotX(-up);
    }
  }

  // Deflects a stem at a split (the paper's split()): tilt about x, then (clones) turn about world Z.
  void split(Stem& st, Frame& frame, double split_az_deg, int s, bool base_split, StemStream& rng) const {
    const WeberPennLevelParams& l = lp(st.level);
    const double decl_deg = declination(frame.rot.col(2)) / kDegToRad;
    const double a = std::max(0.0, l.split_angle_deg + rng.symmetric(l.split_angle_v_deg) - decl_deg);
    frame.rot = frame.rot * rotX(a * kDegToRad);
    const int remaining = st.curve_res - s - 1;
    if (remaining > 0) st.split_corr_deg -= a / remaining;
    if (split_az_deg > 0.0) {
      double beta = 0.0;
      if (base_split) {
        beta = split_az_deg + rng.symmetric(l.split_angle_v_deg);
      } else {
        const double u = rng.uniform();
        const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
        beta = sign * (20.0 + 0.75 * (30.0 + std::abs(decl_deg - 90.0)) * u * u);
      }
      frame.rot = rotZ(beta * kDegToRad) * frame.rot;
    }
  }

  int baseSplitSegment(const Stem& st) const {
    const int k = static_cast<int>(std::lround(p_.base_split_size * st.curve_res)) - 1;
    return std::max(0, std::min(st.curve_res - 2, k));
  }

  // How many clones at the end of segment s (updates the level's error accumulator `err`).
  int cloneCount(const Stem& st, int s, double* err, bool* base_split) const {
    *base_split = false;
    if (st.helix) return 0;
    if (st.level == 0 && p_.base_splits > 0) {
      if (s == baseSplitSegment(st)) {
        *base_split = true;
        return p_.base_splits;
      }
      if (s < baseSplitSegment(st)) return 0;
    }
    const double want = lp(st.level).seg_splits;
    if (want <= 0.0) return 0;
    const int m = static_cast<int>(want + *err + 0.5);
    *err -= m - want;
    return std::max(0, m);
  }

  // Pruning (the paper's test-mode build): replays the stem's own shape stream for shorter and shorter
  // lengths until every segment end lies inside the envelope. Returns the pruned length.
  double prune(const Stem& proto, const Frame& start, double length0) {
    double fit = length0;
    for (int iter = 0; iter < 40 && fit > kMinStemLength_m; ++iter) {
      Stem st = proto;  // copies the shape stream: the real build draws the same numbers
      st.length_m = fit;
      st.seg_len_m = fit / st.curve_res;
      st.split_corr_deg = 0.0;
      double err = split_err_[std::min(st.level, p_.levels)];
      Frame frame = start;
      int outside = -1;
      const bool helix = lp(st.level).curve_v_deg < 0.0;
      std::vector<Eigen::Vector3d> hp;
      if (helix) {
        st.helix = true;
        hp = helixPoints(st, frame);
      }
      for (int s = 0; s < st.curve_res && outside < 0; ++s) {
        if (helix) {
          frame.origin = hp[s + 1];
        } else {
          if (s > 0) newDirection(st, frame, s);
          frame.origin += frame.rot.col(2) * st.seg_len_m;
        }
        if (!insideEnvelope(frame.origin)) {
          outside = s;
          break;
        }
        if (s < st.curve_res - 1) {
          bool base_split = false;
          const int m = cloneCount(st, s, &err, &base_split);
          if (m > 0) {
            for (int i = 1; i <= m; ++i) st.shape_rng.next();  // the clone seeds
            split(st, frame, 0.0, s, base_split, st.shape_rng);
          }
        }
      }
      if (outside < 0) break;
      const double inside_len = outside * st.seg_len_m;
      fit = std::min(std::max(inside_len, 0.5 * fit), fit - length0 / 15.0);
    }
    fit = std::max(0.0, fit);
    return length0 - (length0 - fit) * p_.prune_ratio;
  }

  void addNode(Polyline& pl, const Stem& st, const Eigen::Vector3d& pos, double h) {
    pl.points_m.push_back(pos.cast<float>());
    pl.radii_m.push_back(static_cast<float>(stemRadius(st, h)));
  }

  // The paper's makeSegments for segments [s_from, s_to), starting at `frame`.
  void makeSegments(Stem& st, Frame frame, int s_from, int s_to) {
    st.mesh_index = static_cast<int>(polylines_.size());
    polylines_.emplace_back();
    polylines_.back().part = st.part;
    polylines_.back().level = st.level;
    polylines_.back().points_m.reserve(s_to - s_from + 5);
    polylines_.back().radii_m.reserve(s_to - s_from + 5);
    const int mesh_index = st.mesh_index;
    addNode(polylines_[mesh_index], st, frame.origin, s_from * st.seg_len_m);
    const bool bears_leaves = st.level == p_.levels - 1;
    for (int s = s_from; s < s_to; ++s) {
      Eigen::Vector3d end;
      if (st.helix) {
        const Eigen::Vector3d dir = (st.helix_points[s + 1] - st.helix_points[s]).normalized();
        // Keep the frame orthonormal with z along the chord (x stays as close as possible to before).
        Eigen::Vector3d x = frame.rot.col(0) - frame.rot.col(0).dot(dir) * dir;
        if (x.squaredNorm() < 1e-12) x = dir.unitOrthogonal();
        x.normalize();
        frame.rot.col(0) = x;
        frame.rot.col(1) = dir.cross(x);
        frame.rot.col(2) = dir;
        frame.origin = st.helix_points[s];
        end = st.helix_points[s + 1];
      } else {
        if (s > 0) newDirection(st, frame, s);
        end = frame.origin + frame.rot.col(2) * st.seg_len_m;
      }
      const double seg_len = (end - frame.origin).norm();
      // Extra rings inside the trunk's flare (bottom eighth) so the swelling is visible and the
      // collision capsules there are not all as thick as the ground radius.
      if (st.level == 0) {
        for (double frac : {1.0 / 64.0, 1.0 / 32.0, 1.0 / 16.0, 1.0 / 8.0}) {
          const double h = frac * st.length_m;
          const double local = h - s * st.seg_len_m;
          if (local > 1e-6 && local < st.seg_len_m - 1e-6)
            addNode(polylines_[mesh_index], st, frame.origin + (end - frame.origin) * (local / st.seg_len_m), h);
        }
      }
      if (bears_leaves) spawnLeaves(st, frame, s, seg_len);
      else spawnChildren(st, frame, s, seg_len);
      frame.origin = end;
      addNode(polylines_[mesh_index], st, frame.origin, (s + 1) * st.seg_len_m);
      if (s < s_to - 1) makeClones(st, frame, s);
    }
    if (bears_leaves && p_.leaves < 0.0) spawnLeafFan(st, frame);
  }

  // Fraction of segment s that may carry children or leaves: none below the trunk's base_len, none
  // inside the parent's radius on a branch's first segment.
  double bearingFraction(const Stem& st, int s) const {
    if (st.level == 0) {
      const double seg_start = s * st.seg_len_m, seg_end = (s + 1) * st.seg_len_m;
      return clamp((seg_end - std::max(seg_start, base_len_)) / st.seg_len_m, 0.0, 1.0);
    }
    if (s == 0 && st.parent) {
      const double pr = stemRadius(*st.parent, st.offset_m);
      return clamp(1.0 - pr / st.seg_len_m, 0.0, 1.0);
    }
    return 1.0;
  }

  // Children (or leaves) on segment s: Floyd-Steinberg rounding of the per-segment rate per level.
  int placeCount(const Stem& st, int s, double* err, double* offs) const {
    const double fraction = bearingFraction(st, s);
    *offs = 1.0 - fraction;
    const double want = st.children_per_seg * fraction;
    const int k = std::max(0, static_cast<int>(want + *err + 0.5));
    *err -= k - want;
    return k;
  }

  // The child's azimuth about the stem [deg] (phyllotaxis or alternating) and its down angle [deg].
  void childAngles(Stem& st, const WeberPennLevelParams& next, double off, double* phi, double* theta) {
    if (next.rotate_deg >= 0.0) {
      st.rot_accum_deg = std::fmod(st.rot_accum_deg + next.rotate_deg + st.child_rng.symmetric(next.rotate_v_deg), 360.0);
      *phi = st.rot_accum_deg;
    } else {
      st.alt_sign = -st.alt_sign;
      *phi = st.alt_sign * (180.0 + next.rotate_deg + st.child_rng.symmetric(next.rotate_v_deg));
    }
    if (next.down_angle_v_deg >= 0.0) {
      *theta = next.down_angle_deg + st.child_rng.symmetric(next.down_angle_v_deg);
    } else {
      const double len = st.level == 0 ? st.length_m * (1.0 - p_.base_size) : st.length_m;
      const double ratio = len > 1e-9 ? (st.length_m - off) / len : 0.0;
      *theta = next.down_angle_deg + next.down_angle_v_deg * (1.0 - 2.0 * shapeRatio(0, ratio));
    }
  }

  void spawnChildren(Stem& st, const Frame& seg, int s, double seg_len) {
    double offs = 0.0;
    const int k = placeCount(st, s, &child_err_[st.level + 1], &offs);
    if (k <= 0) return;
    const WeberPennLevelParams& next = lp(st.level + 1);
    const double dist = (1.0 - offs) / k;
    for (int i = 0; i < k; ++i) {
      const double where = offs + dist / 2.0 + i * dist;
      const double off = (s + where) * st.seg_len_m;
      double phi = 0.0, theta = 0.0;
      childAngles(st, next, off, &phi, &theta);
      Frame child;
      child.rot = seg.rot * rotZ(phi * kDegToRad) * rotX(theta * kDegToRad);
      child.origin = seg.origin + seg.rot.col(2) * (where * seg_len);
      const std::uint64_t child_seed = st.child_rng.next();
      makeStem(st.level + 1, child, off, &st, child_seed);
    }
  }

  void addLeaf(const Stem& st, const Eigen::Matrix3d& child_rot, const Eigen::Vector3d& pos) {
    if (static_cast<int>(leaves_.size()) >= kMaxLeaves) return;
    // Leaf frame: width along the child's x, length along its z, normal x cross z.
    Eigen::Matrix3d r;
    r.col(0) = child_rot.col(0);
    r.col(1) = child_rot.col(2);
    r.col(2) = -child_rot.col(1);
    if (p_.leaf_bend > 0.0) {
      // LeafBend: turn the leaf's face outward (toward the azimuth of its position) ...
      Eigen::Vector3d n = r.col(2);
      if (std::hypot(pos.x(), pos.y()) > 1e-9 && std::hypot(n.x(), n.y()) > 1e-9) {
        const double turn = wrapPi(std::atan2(pos.y(), pos.x()) - std::atan2(n.y(), n.x()));
        r = rotZ(p_.leaf_bend * turn) * r;
      }
      // ... then tilt it toward the sky about the horizontal axis n x Z.
      n = r.col(2);
      const Eigen::Vector3d axis = n.cross(Eigen::Vector3d::UnitZ());
      if (axis.norm() > 1e-9) {
        const double tilt = p_.leaf_bend * std::atan2(std::hypot(n.x(), n.y()), n.z());
        r = Eigen::AngleAxisd(tilt, axis.normalized()).toRotationMatrix() * r;
      }
    }
    const double q = std::sqrt(p_.leaf_quality);
    const float length = static_cast<float>(p_.leaf_scale_m / q);
    const float width = static_cast<float>(p_.leaf_scale_m * p_.leaf_scale_x / q);
    const PartId id = addPart(PartType::kLeaf, 0, st.part, pos, r, Eigen::Vector3f(width, length, 0.0f));
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.linear() = r.cast<float>();
    pose.translation() = pos.cast<float>();
    leaves_.push_back(LeafRecord{id, pose, length, width});
    ++stats_->leaves;
  }

  void spawnLeaves(Stem& st, const Frame& seg, int s, double seg_len) {
    if (p_.leaves <= 0.0) return;
    double offs = 0.0;
    const int k = placeCount(st, s, &leaf_err_, &offs);
    if (k <= 0) return;
    const WeberPennLevelParams& leaf_level = lp(p_.levels);
    const double dist = (1.0 - offs) / k;
    for (int i = 0; i < k; ++i) {
      const double where = offs + dist / 2.0 + i * dist;
      const double off = (s + where) * st.seg_len_m;
      double phi = 0.0, theta = 0.0;
      childAngles(st, leaf_level, off, &phi, &theta);
      const Eigen::Matrix3d rot = seg.rot * rotZ(phi * kDegToRad) * rotX(theta * kDegToRad);
      addLeaf(st, rot, seg.origin + seg.rot.col(2) * (where * seg_len));
    }
  }

  // Negative Leaves: a fan of |Leaves| at the stem's tip, spread over nRotate about the stem axis.
  void spawnLeafFan(const Stem& st, const Frame& tip) {
    const int count = static_cast<int>(std::lround(std::abs(p_.leaves) * p_.leaf_quality));
    const WeberPennLevelParams& leaf_level = lp(p_.levels);
    for (int i = 0; i < count; ++i) {
      const double phi = count > 1 ? leaf_level.rotate_deg * (i / (count - 1.0) - 0.5) : 0.0;
      const Eigen::Matrix3d rot = tip.rot * rotZ(phi * kDegToRad) * rotX(leaf_level.down_angle_deg * kDegToRad);
      addLeaf(st, rot, tip.origin);
    }
  }

  // The paper's makeClones after segment s; the clones continue from segment s+1.
  void makeClones(Stem& st, Frame& frame, int s) {
    bool base_split = false;
    const int m = cloneCount(st, s, &split_err_[std::min(st.level, p_.levels)], &base_split);
    if (m < 1) return;
    std::vector<std::uint64_t> clone_seeds(m);
    for (int i = 0; i < m; ++i) clone_seeds[i] = st.shape_rng.next();
    st.children_per_seg /= (m + 1);  // the clones share the stem's branch (or leaf) density
    const double h = (s + 1) * st.seg_len_m;
    for (int i = 1; i <= m; ++i) {
      if (stem_count_ >= kMaxStems) break;
      Stem clone = st;
      clone.shape_rng = StemStream(Random::deriveSeed(clone_seeds[i - 1], 0));
      clone.child_rng = StemStream(Random::deriveSeed(clone_seeds[i - 1], 1));
      clone.rot_accum_deg = std::fmod(st.rot_accum_deg + 180.0, 360.0);
      Frame cf = frame;
      split(clone, cf, 360.0 * i / (m + 1), s, base_split, clone.shape_rng);
      const float r = static_cast<float>(stemRadius(st, h));
      clone.part = addPart(st.level == 0 ? PartType::kTrunk : PartType::kBranch, st.level, st.part, cf.origin, cf.rot,
                           Eigen::Vector3f(2.0f * r, 2.0f * r, static_cast<float>(st.length_m - h)));
      ++stem_count_;
      ++stats_->stems_per_level[std::min(st.level, 8)];
      ++stats_->clones_per_level[std::min(st.level, 8)];
      makeSegments(clone, cf, s + 1, st.curve_res);
    }
    split(st, frame, 0.0, s, base_split, st.shape_rng);
  }

  // Fruit hang below random points of the last-level stems, chosen by length; their own stream.
  // Clones count as stems of their own for per_stem.
  void makeFruit() {
    if ((p_.fruit.count <= 0 && p_.fruit.per_stem <= 0.0) || p_.fruit.type == "none") return;
    std::vector<const Polyline*> twigs;
    std::vector<double> cumulative;
    double total = 0.0;
    for (const Polyline& pl : polylines_) {
      if (pl.level != p_.levels - 1 || pl.points_m.size() < 2) continue;
      for (std::size_t i = 0; i + 1 < pl.points_m.size(); ++i) total += (pl.points_m[i + 1] - pl.points_m[i]).norm();
      twigs.push_back(&pl);
      cumulative.push_back(total);
    }
    if (twigs.empty() || total <= 0.0) return;
    const int count = p_.fruit.count > 0 ? p_.fruit.count
                                         : static_cast<int>(std::lround(p_.fruit.per_stem * twigs.size()));
    Random rng(Random::deriveSeed(seed_, 3));
    const double r = p_.fruit.radius_m;
    for (int n = 0; n < count; ++n) {
      const double pick = rng.uniform(0.0, total);
      const std::size_t k = std::min<std::size_t>(
          twigs.size() - 1, std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
      const Polyline& pl = *twigs[k];
      // Somewhere in the outer 80 % of the twig, where fruit set.
      const std::size_t nodes = pl.points_m.size();
      const double u = rng.uniform(0.2, 1.0) * (nodes - 1);
      const std::size_t i = std::min<std::size_t>(nodes - 2, static_cast<std::size_t>(u));
      const double t = u - i;
      const Eigen::Vector3d attach = (pl.points_m[i].cast<double>() * (1.0 - t) + pl.points_m[i + 1].cast<double>() * t);
      const Eigen::Vector3d center =
          attach - Eigen::Vector3d::UnitZ() * (p_.fruit.stalk_m + r * p_.fruit.elongation);
      const Eigen::Matrix3d rot = rotZ(rng.uniform(0.0, 2.0 * kPi));
      const float d = static_cast<float>(2.0 * r);
      addPart(PartType::kFruit, 0, pl.part, center, rot,
              Eigen::Vector3f(d, d, d * static_cast<float>(p_.fruit.elongation)));
      fruit_.push_back(out_->parts.back());
      ++stats_->fruit;
    }
  }

 public:
  void capsules() {
    std::size_t n = 0;
    for (const Polyline& pl : polylines_) n += pl.points_m.size() > 0 ? pl.points_m.size() - 1 : 0;
    out_->capsules.reserve(n);
    for (const Polyline& pl : polylines_) {
      for (std::size_t i = 0; i + 1 < pl.points_m.size(); ++i) {
        Capsule c;
        c.a_m = pl.points_m[i];
        c.b_m = pl.points_m[i + 1];
        c.radius_m = std::max(pl.radii_m[i], pl.radii_m[i + 1]);
        c.part_id = pl.part;
        out_->capsules.push_back(c);
      }
    }
  }

 private:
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

}  // namespace

double weberPennShapeRatio(const WeberPennParams& params, int shape, double r) {
  switch (shape) {
    case 0: return 0.2 + 0.8 * r;
    case 1: return 0.2 + 0.8 * std::sin(kPi * r);
    case 2: return 0.2 + 0.8 * std::sin(0.5 * kPi * r);
    case 3: return 1.0;
    case 4: return 0.5 + 0.5 * r;
    case 5: return r <= 0.7 ? r / 0.7 : (1.0 - r) / 0.3;
    case 6: return 1.0 - 0.8 * r;
    case 7: return r <= 0.7 ? 0.5 + 0.5 * r / 0.7 : 0.5 + 0.5 * (1.0 - r) / 0.3;
    case 8: {
      if (r < 0.0 || r > 1.0) return 0.0;
      const double peak = params.prune_width_peak;
      // Continuous at r = 1 - peak (the paper's second branch divides by 1 - peak, continuous only at .5).
      if (r < 1.0 - peak) return std::pow(r / (1.0 - peak), params.prune_power_high);
      return std::pow((1.0 - r) / peak, params.prune_power_low);
    }
    default: return 1.0;
  }
}

double weberPennTaperedRadius(double radius_m, double length_m, double taper, double z_m) {
  const double z = length_m > 0.0 ? std::min(std::max(z_m / length_m, 0.0), 1.0) : 1.0;
  const double unit_taper = taper <= 1.0 ? taper : taper <= 2.0 ? 2.0 - taper : 0.0;
  double r = radius_m * (1.0 - unit_taper * z);
  if (taper > 1.0 && r > 0.0) {
    const double z2 = (1.0 - z) * length_m;
    const double depth = (taper < 2.0 || z2 < r) ? 1.0 : taper - 2.0;
    const double z3 = taper < 2.0 ? z2 : std::abs(z2 - 2.0 * r * std::floor(z2 / (2.0 * r) + 0.5));
    if (taper > 2.0 || z3 < r) {
      const double under = std::max(0.0, r * r - (z3 - r) * (z3 - r));
      r = (1.0 - depth) * r + depth * std::sqrt(under);
    }
  }
  return std::max(0.0, r);
}

PlantGeometry generateWeberPennTree(const WeberPennParams& params, std::uint64_t seed,
                                    const PlantDetailParams& detail, WeberPennStats* stats) {
  const std::string reason = params.validate();
  if (!reason.empty()) throw std::invalid_argument("WeberPennParams: " + reason);
  const std::string detail_reason = detail.validate();
  if (!detail_reason.empty()) throw std::invalid_argument("PlantDetailParams: " + detail_reason);
  WeberPennStats local_stats;
  if (!stats) stats = &local_stats;
  *stats = WeberPennStats{};
  PlantGeometry out;
  out.species = params.species;
  TreeBuilder builder(params, seed, &out, stats);
  builder.build();
  builder.capsules();
  builder.mesh(detail);
  return out;
}

}  // namespace agri_fly
