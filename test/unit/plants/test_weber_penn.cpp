// Weber-Penn generator against the paper's formulas: shape ratios, taper, branch and leaf counts,
// lengths, radii, down angles, rotation, splits, curvature, helix, attraction up, pruning, fruit.
// Most cases use a "straight" tree (no random curvature, no variation) so that every stem's offset on
// its parent can be read back from the part table and checked against the closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "agri_fly/plants/weber_penn.h"

namespace agri_fly {
namespace {

constexpr double kPi = 3.14159265358979323846;

WeberPennParams straightTree() {
  WeberPennParams p;
  p.species = "straight";
  p.shape = 4;  // tapered cylinder: 0.5 + 0.5 r
  p.base_size = 0.25;
  p.base_splits = 0;
  p.scale_m = 10.0;
  p.scale_v_m = 0.0;
  p.ratio = 0.02;
  p.ratio_power = 1.2;
  p.flare = 0.5;
  p.levels = 3;
  p.attraction_up = 0.0;
  p.level[0] = WeberPennLevelParams{};
  p.level[0].length = 1.0;
  p.level[0].curve_res = 4;
  p.level[1] = WeberPennLevelParams{};
  p.level[1].length = 0.4;
  p.level[1].curve_res = 5;
  p.level[1].down_angle_deg = 50.0;
  p.level[1].rotate_deg = 140.0;
  p.level[1].branches = 20.0;
  p.level[2] = WeberPennLevelParams{};
  p.level[2].length = 0.5;
  p.level[2].curve_res = 3;
  p.level[2].down_angle_deg = 40.0;
  p.level[2].rotate_deg = 90.0;
  p.level[2].branches = 8.0;
  p.level[3] = WeberPennLevelParams{};
  p.level[3].down_angle_deg = 30.0;
  p.level[3].rotate_deg = 77.0;
  p.leaves = 6.0;
  p.leaf_bend = 0.0;
  p.leaf_scale_m = 0.1;
  p.leaf_scale_x = 0.5;
  p.fruit.count = 0;
  return p;
}

PlantDetailParams lightDetail() {
  PlantDetailParams d;
  d.trunk_facets = 3;
  d.branch_facets = 3;
  d.fruit_subdivisions = 0;
  return d;
}

std::vector<const Part*> partsOf(const PlantGeometry& g, PartType type, int level = -1) {
  std::vector<const Part*> out;
  for (const Part& p : g.parts)
    if (p.type == type && (level < 0 || p.level == level)) out.push_back(&p);
  return out;
}

const Part& byId(const PlantGeometry& g, PartId id) { return g.parts.at(id - 1); }

Eigen::Vector3d axisOf(const Part& p) { return (p.orientation * Eigen::Vector3f::UnitZ()).cast<double>(); }

std::vector<const Capsule*> capsulesOf(const PlantGeometry& g, PartId id) {
  std::vector<const Capsule*> out;
  for (const Capsule& c : g.capsules)
    if (c.part_id == id) out.push_back(&c);
  return out;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::max(-1.0, std::min(1.0, a.normalized().dot(b.normalized())))) * 180.0 / kPi;
}

TEST(WeberPennFormulas, ShapeRatiosMatchThePaper) {
  WeberPennParams p;
  p.prune_width_peak = 0.3;
  p.prune_power_low = 0.5;
  p.prune_power_high = 2.0;
  const double r = 0.3;
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 0, r), 0.2 + 0.8 * r);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 1, r), 0.2 + 0.8 * std::sin(kPi * r));
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 2, r), 0.2 + 0.8 * std::sin(kPi * r / 2));
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 3, r), 1.0);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 4, r), 0.5 + 0.5 * r);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 5, r), r / 0.7);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 5, 0.85), 0.15 / 0.3);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 6, r), 1.0 - 0.8 * r);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 7, r), 0.5 + 0.5 * r / 0.7);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 7, 0.85), 0.5 + 0.5 * 0.15 / 0.3);
  // Envelope: 0 outside [0, 1], 1 at the peak and continuous there for any peak.
  EXPECT_EQ(weberPennShapeRatio(p, 8, -0.01), 0.0);
  EXPECT_EQ(weberPennShapeRatio(p, 8, 1.01), 0.0);
  EXPECT_NEAR(weberPennShapeRatio(p, 8, 0.7 - 1e-9), 1.0, 1e-6);
  EXPECT_NEAR(weberPennShapeRatio(p, 8, 0.7 + 1e-9), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 8, 0.35), std::pow(0.5, 2.0));
  EXPECT_DOUBLE_EQ(weberPennShapeRatio(p, 8, 0.85), std::pow(0.15 / 0.3, 0.5));
}

TEST(WeberPennFormulas, TaperProfiles) {
  // 0: cylinder, 1: cone, 0.5: half-way.
  EXPECT_DOUBLE_EQ(weberPennTaperedRadius(0.2, 4.0, 0.0, 3.0), 0.2);
  EXPECT_DOUBLE_EQ(weberPennTaperedRadius(0.2, 4.0, 1.0, 3.0), 0.05);
  EXPECT_DOUBLE_EQ(weberPennTaperedRadius(0.2, 4.0, 1.0, 4.0), 0.0);
  EXPECT_DOUBLE_EQ(weberPennTaperedRadius(0.2, 4.0, 0.5, 2.0), 0.15);
  // 1-2: a rounded tip: within one radius of the tip the profile is a circle of that radius.
  const double t = 1.5, R = 0.2, L = 4.0;
  const double z = L - 0.05;                       // 5 cm below the tip
  const double linear = R * (1.0 - 0.5 * z / L);   // unit taper 2 - 1.5 = 0.5
  const double z2 = L - z;
  EXPECT_NEAR(weberPennTaperedRadius(R, L, t, z), std::sqrt(linear * linear - (z2 - linear) * (z2 - linear)), 1e-12);
  EXPECT_NEAR(weberPennTaperedRadius(R, L, t, 1.0), R * (1.0 - 0.5 * 0.25), 1e-12);  // far from the tip: linear
  // 2-3: periodic bulges: radius r at the nodes (Z3 = r), shrinking between them.
  const double bulge = weberPennTaperedRadius(0.1, 4.0, 2.5, 4.0 - 0.1 - 2 * 0.1 * 3);
  EXPECT_NEAR(bulge, 0.1, 1e-9);
  EXPECT_LT(weberPennTaperedRadius(0.1, 4.0, 2.5, 4.0 - 2 * 0.1 * 3), 0.1);
}

TEST(WeberPennFormulas, TrunkLengthAndRadius) {
  WeberPennParams p = straightTree();
  p.scale_v_m = 2.0;
  p.level[0].length = 0.9;
  p.trunk_scale = 1.5;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    WeberPennStats st;
    const PlantGeometry g = generateWeberPennTree(p, seed, lightDetail(), &st);
    ASSERT_GE(st.tree_scale_m, 8.0);
    ASSERT_LE(st.tree_scale_m, 12.0);
    EXPECT_NEAR(st.trunk_length_m, 0.9 * st.tree_scale_m, 1e-9);
    EXPECT_NEAR(st.trunk_radius_m, st.trunk_length_m * 0.02 * 1.5, 1e-9);
    const Part& trunk = g.parts.at(0);
    EXPECT_EQ(trunk.type, PartType::kTrunk);
    EXPECT_NEAR(trunk.size_m.z(), st.trunk_length_m, 1e-5);
    EXPECT_NEAR(trunk.size_m.x(), 2.0 * st.trunk_radius_m, 1e-5);
    // Flare: the ground capsule is 1 + flare*(100^1 - 1)/100 = 1.495 times the radius.
    const auto caps = capsulesOf(g, trunk.id);
    ASSERT_FALSE(caps.empty());
    EXPECT_NEAR(caps.front()->radius_m, st.trunk_radius_m * (1.0 + 0.5 * 0.99), 1e-5);
  }
}

TEST(WeberPennFormulas, FirstLevelCountsLengthsRadiiAndAngles) {
  const WeberPennParams p = straightTree();
  WeberPennStats st;
  const PlantGeometry g = generateWeberPennTree(p, 7, lightDetail(), &st);
  const double L = st.trunk_length_m, R = st.trunk_radius_m, base = 0.25 * 10.0;
  const auto level1 = partsOf(g, PartType::kBranch, 1);
  EXPECT_NEAR(static_cast<double>(level1.size()), 20.0, 1.0);  // error diffusion keeps the total
  double prev_azimuth = 0.0;
  for (std::size_t i = 0; i < level1.size(); ++i) {
    const Part& b = *level1[i];
    EXPECT_EQ(b.parent_id, 1u);
    const double off = b.position_m.z();
    EXPECT_GE(off, base - 1e-4);  // nothing below BaseSize
    EXPECT_LE(off, L);
    EXPECT_NEAR(std::hypot(b.position_m.x(), b.position_m.y()), 0.0, 1e-5);
    const double ratio = (L - off) / (L - base);
    const double length = L * 0.4 * (0.5 + 0.5 * ratio);  // shape 4
    EXPECT_NEAR(b.size_m.z(), length, 1e-4 * length);
    const double radius = std::min(R * std::pow(length / L, 1.2), R * (1.0 - off / L));
    EXPECT_NEAR(b.size_m.x(), 2.0 * radius, 1e-4 * radius + 1e-7);
    const Eigen::Vector3d axis = axisOf(b);
    EXPECT_NEAR(angleDeg(axis, Eigen::Vector3d::UnitZ()), 50.0, 1e-3);
    const double azimuth = std::atan2(axis.y(), axis.x()) * 180.0 / kPi;
    if (i > 0) {
      const double step = std::fmod(azimuth - prev_azimuth + 720.0, 360.0);
      EXPECT_NEAR(step, 140.0, 1e-3);  // phyllotaxis: nRotate between consecutive children
    }
    prev_azimuth = azimuth;
  }
  EXPECT_EQ(st.stems_per_level[1], static_cast<int>(level1.size()));
}

TEST(WeberPennFormulas, SecondLevelCountsLengthsAndRadii) {
  const WeberPennParams p = straightTree();
  WeberPennStats st;
  const PlantGeometry g = generateWeberPennTree(p, 11, lightDetail(), &st);
  const double L = st.trunk_length_m;
  double expected_total = 0.0;
  for (const Part* b : partsOf(g, PartType::kBranch, 1)) {
    const double l1 = b->size_m.z();
    const double count = std::floor(8.0 * (0.2 + 0.8 * (l1 / L) / 0.4));
    const double seg = l1 / 5.0;
    const double trunk_r = 0.5 * g.parts[0].size_m.x() * (1.0 - b->position_m.z() / L);
    expected_total += count * (1.0 - std::min(1.0, trunk_r / seg) / 5.0);  // none inside the trunk
  }
  const auto level2 = partsOf(g, PartType::kBranch, 2);
  EXPECT_NEAR(static_cast<double>(level2.size()), expected_total, 1.0);
  ASSERT_GT(level2.size(), 50u);
  for (const Part* c : level2) {
    const Part& parent = byId(g, c->parent_id);
    ASSERT_EQ(parent.level, 1);
    const double l1 = parent.size_m.z(), r1 = 0.5 * parent.size_m.x();
    const double off = (c->position_m - parent.position_m).norm();
    const double length = 0.5 * (l1 - 0.6 * off);
    EXPECT_NEAR(c->size_m.z(), length, 1e-4 * length + 1e-6);
    const double radius = std::min(r1 * std::pow(length / l1, 1.2), r1 * (1.0 - off / l1));
    EXPECT_NEAR(c->size_m.x(), 2.0 * radius, 1e-4 * radius + 1e-7);
    EXPECT_NEAR(angleDeg(axisOf(*c), axisOf(parent)), 40.0, 1e-2);
  }
}

TEST(WeberPennFormulas, LeafCountAndSizeFollowLeavesAndQuality) {
  WeberPennParams p = straightTree();
  for (double quality : {1.0, 4.0}) {
    p.leaf_quality = quality;
    WeberPennStats st;
    const PlantGeometry g = generateWeberPennTree(p, 3, lightDetail(), &st);
    double expected = 0.0;
    for (const Part* b : partsOf(g, PartType::kBranch, 2)) {
      const Part& parent = byId(g, b->parent_id);
      const double off = (b->position_m - parent.position_m).norm();
      const double per_stem = 6.0 * (0.5 + 0.5 * off / parent.size_m.z()) * quality;  // ShapeRatio(4)
      const double seg = b->size_m.z() / 3.0;
      const double pr = 0.5 * parent.size_m.x() * (1.0 - off / parent.size_m.z());
      expected += per_stem * (1.0 - std::min(1.0, pr / seg) / 3.0);
    }
    const auto leaves = partsOf(g, PartType::kLeaf);
    EXPECT_EQ(static_cast<int>(leaves.size()), st.leaves);
    EXPECT_NEAR(static_cast<double>(leaves.size()), expected, 1.0);
    for (const Part* l : leaves) {
      EXPECT_EQ(byId(g, l->parent_id).level, 2);
      EXPECT_NEAR(l->size_m.y(), 0.1 / std::sqrt(quality), 1e-6);
      EXPECT_NEAR(l->size_m.x(), 0.05 / std::sqrt(quality), 1e-6);
      // Leaf length axis (local y) makes the leaf down angle with its twig (no bend).
      const Eigen::Vector3d along = (l->orientation * Eigen::Vector3f::UnitY()).cast<double>();
      EXPECT_NEAR(angleDeg(along, axisOf(byId(g, l->parent_id))), 30.0, 1e-2);
    }
  }
}

TEST(WeberPennFormulas, NegativeLeavesMakeAFanAtEachTip) {
  WeberPennParams p = straightTree();
  p.leaves = -5.0;
  const PlantGeometry g = generateWeberPennTree(p, 3, lightDetail());
  std::map<PartId, int> per_twig;
  for (const Part* l : partsOf(g, PartType::kLeaf)) ++per_twig[l->parent_id];
  const auto twigs = partsOf(g, PartType::kBranch, 2);
  ASSERT_EQ(per_twig.size(), twigs.size());
  for (const Part* t : twigs) {
    EXPECT_EQ(per_twig[t->id], 5);
    const Eigen::Vector3d tip = t->position_m.cast<double>() + axisOf(*t) * t->size_m.z();  // straight twig
    for (const Part* l : partsOf(g, PartType::kLeaf)) {
      if (l->parent_id == t->id) {
        EXPECT_NEAR((l->position_m.cast<double>() - tip).norm(), 0.0, 1e-4);
      }
    }
  }
}

TEST(WeberPennFormulas, NegativeDownAngleVIsAGradientAlongTheTrunk) {
  WeberPennParams p = straightTree();
  p.level[1].down_angle_deg = 60.0;
  p.level[1].down_angle_v_deg = -50.0;  // the aspen's 60/-50
  WeberPennStats st;
  const PlantGeometry g = generateWeberPennTree(p, 5, lightDetail(), &st);
  const double L = st.trunk_length_m;
  for (const Part* b : partsOf(g, PartType::kBranch, 1)) {
    const double off = b->position_m.z();
    const double ratio = (L - off) / (L * 0.75);
    const double expected = 60.0 - 50.0 * (1.0 - 2.0 * (0.2 + 0.8 * ratio));
    EXPECT_NEAR(angleDeg(axisOf(*b), Eigen::Vector3d::UnitZ()), expected, 1e-3);
  }
}

TEST(WeberPennFormulas, NegativeRotateAlternatesSides) {
  WeberPennParams p = straightTree();
  p.level[1].rotate_deg = -90.0;  // two-ranked: phi = +-(180 - 90)
  const PlantGeometry g = generateWeberPennTree(p, 5, lightDetail());
  const auto level1 = partsOf(g, PartType::kBranch, 1);
  ASSERT_GT(level1.size(), 4u);
  for (std::size_t i = 1; i < level1.size(); ++i) {
    const Eigen::Vector3d a = axisOf(*level1[i - 1]), b = axisOf(*level1[i]);
    const double az_a = std::atan2(a.y(), a.x()), az_b = std::atan2(b.y(), b.x());
    EXPECT_NEAR(std::abs(std::remainder(az_b - az_a, 2 * kPi)), kPi, 1e-4);
  }
}

TEST(WeberPennFormulas, BaseSplitsMakeEvenlySpreadScaffoldsThatCurveBack) {
  WeberPennParams p = straightTree();
  p.base_splits = 3;
  p.level[0].split_angle_deg = 40.0;
  p.level[0].curve_res = 6;
  WeberPennStats st;
  const PlantGeometry g = generateWeberPennTree(p, 2, lightDetail(), &st);
  const auto trunks = partsOf(g, PartType::kTrunk);
  ASSERT_EQ(trunks.size(), 4u);
  EXPECT_EQ(st.clones_per_level[0], 3);
  const double seg = st.trunk_length_m / 6.0;
  std::vector<double> azimuths;
  for (std::size_t i = 1; i < trunks.size(); ++i) {
    EXPECT_EQ(trunks[i]->parent_id, trunks[0]->id);
    EXPECT_NEAR(trunks[i]->position_m.z(), seg, 1e-4);  // split after segment 0
    const Eigen::Vector3d axis = axisOf(*trunks[i]);
    EXPECT_NEAR(angleDeg(axis, Eigen::Vector3d::UnitZ()), 40.0, 1e-3);
    azimuths.push_back(std::atan2(axis.y(), axis.x()));
  }
  // The original stem tilts toward its own -y (azimuth -90 deg); clones at +90, +180, +270 from it.
  for (std::size_t i = 0; i < azimuths.size(); ++i)
    EXPECT_NEAR(std::remainder(azimuths[i] - (-kPi / 2 + (i + 1) * kPi / 2), 2 * kPi), 0.0, 1e-4);
  // splitCorr: every scaffold's last segment is vertical again.
  for (const Part* t : trunks) {
    const auto caps = capsulesOf(g, t->id);
    ASSERT_FALSE(caps.empty());
    const Eigen::Vector3d last = (caps.back()->b_m - caps.back()->a_m).cast<double>();
    EXPECT_NEAR(angleDeg(last, Eigen::Vector3d::UnitZ()), 0.0, 1e-2);
  }
  // The clones share the branch density: the level-1 total stays about nBranches.
  EXPECT_NEAR(static_cast<double>(partsOf(g, PartType::kBranch, 1).size()), 20.0, 2.0);
}

TEST(WeberPennFormulas, SegmentSplitsDoublePerSegment) {
  WeberPennParams p = straightTree();
  p.levels = 2;
  p.level[0].seg_splits = 1.0;
  p.level[0].split_angle_deg = 20.0;
  p.level[0].curve_res = 4;
  WeberPennStats st;
  generateWeberPennTree(p, 4, lightDetail(), &st);
  EXPECT_EQ(st.clones_per_level[0], 7);  // 2^(CurveRes-1) - 1: every stem splits after segments 0..2
  p.level[0].seg_splits = 0.5;
  generateWeberPennTree(p, 4, lightDetail(), &st);
  EXPECT_GT(st.clones_per_level[0], 0);
  EXPECT_LT(st.clones_per_level[0], 7);
}

TEST(WeberPennFormulas, CurveCurveBackAndHelix) {
  WeberPennParams p = straightTree();
  p.levels = 2;
  p.level[1].curve_res = 6;
  p.level[1].curve_deg = -60.0;
  PlantGeometry g = generateWeberPennTree(p, 1, lightDetail());
  for (const Part* b : partsOf(g, PartType::kBranch, 1)) {
    const auto caps = capsulesOf(g, b->id);
    ASSERT_EQ(caps.size(), 6u);
    const Eigen::Vector3d first = (caps.front()->b_m - caps.front()->a_m).cast<double>();
    const Eigen::Vector3d last = (caps.back()->b_m - caps.back()->a_m).cast<double>();
    EXPECT_NEAR(angleDeg(first, last), 60.0 * 5.0 / 6.0, 1e-2);  // segment 0 keeps the start direction
    EXPECT_LT(angleDeg(last, Eigen::Vector3d::UnitZ()), angleDeg(first, Eigen::Vector3d::UnitZ()));  // curls up
  }
  p.level[1].curve_back_deg = 60.0;  // S-curve: s = 1, 2 bend by 2C/R each, s = 3..5 by 2CB/R
  g = generateWeberPennTree(p, 1, lightDetail());
  for (const Part* b : partsOf(g, PartType::kBranch, 1)) {
    const auto caps = capsulesOf(g, b->id);
    const Eigen::Vector3d first = (caps.front()->b_m - caps.front()->a_m).cast<double>();
    const Eigen::Vector3d mid = (caps[2]->b_m - caps[2]->a_m).cast<double>();
    const Eigen::Vector3d last = (caps.back()->b_m - caps.back()->a_m).cast<double>();
    EXPECT_NEAR(angleDeg(first, mid), 2 * 2 * 60.0 / 6.0, 1e-2);
    EXPECT_NEAR(angleDeg(first, last), std::abs(4 * -60.0 + 6 * 60.0) / 6.0, 1e-2);
  }
  p.level[1].curve_back_deg = 0.0;
  p.level[1].curve_v_deg = -30.0;  // helix of 30 deg
  p.level[1].curve_res = 12;
  g = generateWeberPennTree(p, 1, lightDetail());
  for (const Part* b : partsOf(g, PartType::kBranch, 1)) {
    const auto caps = capsulesOf(g, b->id);
    ASSERT_EQ(caps.size(), 12u);
    const double L = b->size_m.z();
    const double helix_r = L * std::sin(30.0 * kPi / 180.0) / (2 * kPi);
    // Axis of the helix: through base - helix_r * x, along the stem's z.
    const Eigen::Vector3d x = (b->orientation * Eigen::Vector3f::UnitX()).cast<double>();
    const Eigen::Vector3d z = axisOf(*b);
    const Eigen::Vector3d center = b->position_m.cast<double>() - helix_r * x;
    for (const Capsule* c : caps) {
      const Eigen::Vector3d q = c->b_m.cast<double>() - center;
      EXPECT_NEAR((q - q.dot(z) * z).norm(), helix_r, 1e-4);
    }
    const Eigen::Vector3d end = caps.back()->b_m.cast<double>() - b->position_m.cast<double>();
    EXPECT_NEAR(end.dot(z), L * std::cos(30.0 * kPi / 180.0), 1e-4);  // one turn: back on the axis line
  }
}

TEST(WeberPennFormulas, AttractionUpRaisesTwigs) {
  WeberPennParams p = straightTree();
  p.level[2].curve_res = 5;
  auto meanTipUp = [&](double attraction) {
    p.attraction_up = attraction;
    const PlantGeometry g = generateWeberPennTree(p, 9, lightDetail());
    double sum = 0.0;
    int n = 0;
    for (const Part* b : partsOf(g, PartType::kBranch, 2)) {
      const auto caps = capsulesOf(g, b->id);
      sum += (caps.back()->b_m - caps.back()->a_m).normalized().z();
      ++n;
    }
    return sum / n;
  };
  const double none = meanTipUp(0.0), up = meanTipUp(2.0), down = meanTipUp(-2.0);
  EXPECT_GT(up, none + 0.05);
  EXPECT_LT(down, none - 0.05);
}

TEST(WeberPennFormulas, PruningKeepsBranchesInsideTheEnvelope) {
  WeberPennParams p = straightTree();
  p.levels = 2;
  p.shape = 8;
  p.level[1].length = 1.0;  // far too long: pruning must cut them
  p.prune_ratio = 1.0;
  p.prune_width = 0.3;
  p.prune_width_peak = 0.5;
  WeberPennStats st;
  const PlantGeometry g = generateWeberPennTree(p, 3, lightDetail(), &st);
  EXPECT_GT(st.pruned_stems, 0);
  const double scale = st.tree_scale_m;
  for (const Capsule& c : g.capsules) {
    if (byId(g, c.part_id).type != PartType::kBranch) continue;
    const Eigen::Vector3f q = c.b_m;
    const double ratio = (scale - q.z()) / (scale * (1.0 - p.base_size));
    EXPECT_LE(std::hypot(q.x(), q.y()) / scale, p.prune_width * weberPennShapeRatio(p, 8, ratio) + 1e-6);
  }
  // Half pruning: lengths between unpruned and fully pruned.
  WeberPennParams half = p;
  half.prune_ratio = 0.5;
  WeberPennParams none = p;
  none.prune_ratio = 0.0;
  auto total = [](const PlantGeometry& t) {
    double s = 0.0;
    for (const Part& q : t.parts)
      if (q.type == PartType::kBranch) s += q.size_m.z();
    return s;
  };
  const double full_len = total(g), half_len = total(generateWeberPennTree(half, 3, lightDetail()));
  const double none_len = total(generateWeberPennTree(none, 3, lightDetail()));
  EXPECT_LT(full_len, half_len);
  EXPECT_LT(half_len, none_len);
}

TEST(WeberPennFormulas, FruitHangOnTheLastLevel) {
  WeberPennParams p = straightTree();
  p.fruit.type = "test";
  p.fruit.count = 50;
  p.fruit.radius_m = 0.02;
  p.fruit.elongation = 1.5;
  p.fruit.stalk_m = 0.01;
  WeberPennStats st;
  const PlantGeometry g = generateWeberPennTree(p, 3, lightDetail(), &st);
  const auto fruit = partsOf(g, PartType::kFruit);
  ASSERT_EQ(fruit.size(), 50u);
  EXPECT_EQ(st.fruit, 50);
  for (const Part* f : fruit) {
    EXPECT_EQ(byId(g, f->parent_id).level, 2);
    EXPECT_NEAR(f->size_m.x(), 0.04f, 1e-6f);
    EXPECT_NEAR(f->size_m.z(), 0.06f, 1e-6f);
    // The fruit's top hangs stalk_m below a point of its twig's axis.
    double best = 1e9;
    for (const Capsule* c : capsulesOf(g, f->parent_id)) {
      const Eigen::Vector3d top = f->position_m.cast<double>() + Eigen::Vector3d(0, 0, 0.01 + 0.03);
      const Eigen::Vector3d a = c->a_m.cast<double>(), b = c->b_m.cast<double>();
      const double t = std::max(0.0, std::min(1.0, (top - a).dot(b - a) / (b - a).squaredNorm()));
      best = std::min(best, (a + t * (b - a) - top).norm());
    }
    EXPECT_LT(best, 1e-4);
  }
  // Fruit draw from their own stream: the skeleton and leaves do not move.
  WeberPennParams no_fruit = p;
  no_fruit.fruit.count = 0;
  const PlantGeometry h = generateWeberPennTree(no_fruit, 3, lightDetail());
  ASSERT_EQ(h.parts.size() + 50, g.parts.size());
  for (std::size_t i = 0; i < h.parts.size(); ++i) EXPECT_EQ(h.parts[i].position_m, g.parts[i].position_m);
  // Per-stem density instead of a count: round(per_stem x last-level stems).
  WeberPennParams dense = no_fruit;
  dense.fruit.per_stem = 0.75;
  const PlantGeometry k = generateWeberPennTree(dense, 3, lightDetail());
  const double twigs = static_cast<double>(partsOf(k, PartType::kBranch, 2).size());
  EXPECT_EQ(partsOf(k, PartType::kFruit).size(), static_cast<std::size_t>(std::lround(0.75 * twigs)));
}

TEST(WeberPennFormulas, InvalidParamsAreRejected) {
  WeberPennParams p = straightTree();
  EXPECT_EQ(p.validate(), "");
  p.shape = 9;
  EXPECT_NE(p.validate().find("shape"), std::string::npos);
  EXPECT_THROW(generateWeberPennTree(p, 1, lightDetail()), std::invalid_argument);
  p = straightTree();
  p.level[2].curve_res = 0;
  EXPECT_NE(p.validate().find("level[2].curve_res"), std::string::npos);
  p = straightTree();
  p.ratio = std::nan("");
  EXPECT_NE(p.validate().find("ratio"), std::string::npos);
  p = straightTree();
  p.scale_v_m = 20.0;
  EXPECT_NE(p.validate().find("scale_v_m"), std::string::npos);
  PlantDetailParams d = lightDetail();
  d.branch_facets = 2;
  EXPECT_THROW(generateWeberPennTree(straightTree(), 1, d), std::invalid_argument);
}

}  // namespace
}  // namespace agri_fly
