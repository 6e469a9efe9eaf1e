// Weber-Penn organs on the stems: child stems, leaves and fruit.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "weber_penn_builder.h"

namespace agri_fly {
namespace weber_penn_detail {

// Fraction of segment s that may carry children or leaves: none below the trunk's base_len, none
// inside the parent's radius on a branch's first segment.
double TreeBuilder::bearingFraction(const Stem& st, int s) const {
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
int TreeBuilder::placeCount(const Stem& st, int s, double* err, double* offs) const {
  const double fraction = bearingFraction(st, s);
  *offs = 1.0 - fraction;
  const double want = st.children_per_seg * fraction;
  const int k = std::max(0, static_cast<int>(want + *err + 0.5));
  *err -= k - want;
  return k;
}

// The child's azimuth about the stem [deg] (phyllotaxis or alternating) and its down angle [deg].
void TreeBuilder::childAngles(Stem& st, const WeberPennLevelParams& next, double off, double* phi, double* theta) {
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

template <class Place>
void TreeBuilder::placeOnSegment(Stem& st, const Frame& seg, int s, double seg_len, double* err,
                                 const WeberPennLevelParams& level, Place place) {
  double offs = 0.0;
  const int k = placeCount(st, s, err, &offs);
  if (k <= 0) return;
  const double dist = (1.0 - offs) / k;
  for (int i = 0; i < k; ++i) {
    const double where = offs + dist / 2.0 + i * dist;
    const double off = (s + where) * st.seg_len_m;
    double phi = 0.0, theta = 0.0;
    childAngles(st, level, off, &phi, &theta);
    Frame at;
    at.rot = seg.rot * rotZ(phi * kDegToRad) * rotX(theta * kDegToRad);
    at.origin = seg.origin + seg.rot.col(2) * (where * seg_len);
    place(at, off);
  }
}

void TreeBuilder::spawnChildren(Stem& st, const Frame& seg, int s, double seg_len) {
  placeOnSegment(st, seg, s, seg_len, &child_err_[st.level + 1], lp(st.level + 1), [&](const Frame& child, double off) {
    const std::uint64_t child_seed = st.child_rng.next();
    makeStem(st.level + 1, child, off, &st, child_seed);
  });
}

void TreeBuilder::addLeaf(const Stem& st, const Eigen::Matrix3d& child_rot, const Eigen::Vector3d& pos) {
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

void TreeBuilder::spawnLeaves(Stem& st, const Frame& seg, int s, double seg_len) {
  if (p_.leaves <= 0.0) return;
  placeOnSegment(st, seg, s, seg_len, &leaf_err_, lp(p_.levels),
                 [&](const Frame& leaf, double) { addLeaf(st, leaf.rot, leaf.origin); });
}

// Negative Leaves: a fan of |Leaves| at the stem's tip, spread over nRotate about the stem axis.
void TreeBuilder::spawnLeafFan(const Stem& st, const Frame& tip) {
  const int count = static_cast<int>(std::lround(std::abs(p_.leaves) * p_.leaf_quality));
  const WeberPennLevelParams& leaf_level = lp(p_.levels);
  for (int i = 0; i < count; ++i) {
    const double phi = count > 1 ? leaf_level.rotate_deg * (i / (count - 1.0) - 0.5) : 0.0;
    const Eigen::Matrix3d rot = tip.rot * rotZ(phi * kDegToRad) * rotX(leaf_level.down_angle_deg * kDegToRad);
    addLeaf(st, rot, tip.origin);
  }
}

// Fruit hang below random points of the last-level stems, chosen by length; their own stream.
// Clones count as stems of their own for per_stem.
void TreeBuilder::makeFruit() {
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

}  // namespace weber_penn_detail
}  // namespace agri_fly
