// Weber-Penn stems: the recursion over levels, curvature, splits, clones and pruning.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "weber_penn_builder.h"

namespace agri_fly {
namespace weber_penn_detail {

void TreeBuilder::build() {
  scale_tree_ = p_.scale_m + tree_rng_.symmetric(p_.scale_v_m);
  base_len_ = p_.base_size * scale_tree_;
  stats_->tree_scale_m = scale_tree_;
  Frame trunk_frame;
  makeStem(0, trunk_frame, 0.0, nullptr, Random::deriveSeed(seed_, 2));
  makeFruit();
}

PartId TreeBuilder::addPart(PartType type, int level, PartId parent, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot,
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
double TreeBuilder::stemRadius(const Stem& st, double h) const {
  double r = weberPennTaperedRadius(st.radius_m, st.length_m, lp(st.level).taper, h);
  if (st.level == 0) {
    const double y = std::max(0.0, 1.0 - 8.0 * std::min(h / st.length_m, 1.0));
    r *= 1.0 + p_.flare * (std::pow(100.0, y) - 1.0) / 100.0;
  }
  return r;
}

bool TreeBuilder::insideEnvelope(const Eigen::Vector3d& q) const {
  const double r = std::hypot(q.x(), q.y()) / scale_tree_;
  const double ratio = (scale_tree_ - q.z()) / (scale_tree_ * (1.0 - p_.base_size));
  return r < p_.prune_width * shapeRatio(8, ratio);
}

// Length and radius of a stem that starts at `offset` on `parent` (before pruning).
void TreeBuilder::initialSize(int level, double offset, const Stem* parent, Random& rng, double* length, double* radius) const {
  if (level == 0) {
    *length = (p_.level[0].length + rng.symmetric(p_.level[0].length_v)) * scale_tree_;
    *radius = *length * p_.ratio * (p_.trunk_scale + rng.symmetric(p_.trunk_scale_v));
    return;
  }
  *length = sizeFor(level, offset, parent);
  *radius = radiusFor(*length, offset, parent);
}

double TreeBuilder::sizeFor(int level, double offset, const Stem* parent) const {
  if (level == 1) {
    const double denom = parent->length_m - base_len_;
    const double ratio = denom > 1e-9 ? (parent->length_m - offset) / denom : 0.0;
    return parent->length_m * parent->length_child_max * shapeRatio(p_.shape, ratio);
  }
  return parent->length_child_max * (parent->length_m - 0.6 * offset);
}

double TreeBuilder::radiusFor(double length, double offset, const Stem* parent) const {
  const double scaled = parent->radius_m * std::pow(length / parent->length_m, p_.ratio_power);
  return std::min(scaled, stemRadius(*parent, offset));  // never thicker than the parent where it grows
}

void TreeBuilder::makeStem(int level, const Frame& frame, double offset, const Stem* parent, std::uint64_t stem_seed) {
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
std::vector<Eigen::Vector3d> TreeBuilder::helixPoints(const Stem& st, const Frame& frame) const {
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
void TreeBuilder::newDirection(Stem& st, Frame& frame, int s) const {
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
void TreeBuilder::split(Stem& st, Frame& frame, double split_az_deg, int s, bool base_split, StemStream& rng) const {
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

int TreeBuilder::baseSplitSegment(const Stem& st) const {
  const int k = static_cast<int>(std::lround(p_.base_split_size * st.curve_res)) - 1;
  return std::max(0, std::min(st.curve_res - 2, k));
}

// How many clones at the end of segment s (updates the level's error accumulator `err`).
int TreeBuilder::cloneCount(const Stem& st, int s, double* err, bool* base_split) const {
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
double TreeBuilder::prune(const Stem& proto, const Frame& start, double length0) {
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

void TreeBuilder::addNode(Polyline& pl, const Stem& st, const Eigen::Vector3d& pos, double h) {
  pl.points_m.push_back(pos.cast<float>());
  pl.radii_m.push_back(static_cast<float>(stemRadius(st, h)));
}

// The paper's makeSegments for segments [s_from, s_to), starting at `frame`.
void TreeBuilder::makeSegments(Stem& st, Frame frame, int s_from, int s_to) {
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

// The paper's makeClones after segment s; the clones continue from segment s+1.
void TreeBuilder::makeClones(Stem& st, Frame& frame, int s) {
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

}  // namespace weber_penn_detail
}  // namespace agri_fly
