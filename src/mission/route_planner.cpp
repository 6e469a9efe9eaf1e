#include "agri_fly/mission/route_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "agri_fly/mission/mission_spec.h"
#include "agri_fly/scene/scene.h"

namespace agri_fly {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double distanceTo(const LayoutFootprint& f, const Eigen::Vector2d& p) {
  if (f.shape == LayoutFootprint::Shape::kDisk) return (p - f.center_m).norm() - f.radius_m;
  const Eigen::Vector2d d = (p - f.center_m).cwiseAbs() - f.half_size_m;
  const Eigen::Vector2d outside = d.cwiseMax(0.0);
  return outside.norm() + std::min(0.0, std::max(d.x(), d.y()));
}

bool meetsBand(const LayoutFootprint& f, double z_lo, double z_hi) { return f.z_max_m >= z_lo && f.z_min_m <= z_hi; }

std::string fmt(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(3);
  s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

// The clearance map of one leg: distance from each cell centre to the nearest footprint meeting
// the band, computed exactly within a window around each footprint (+inf beyond it).
struct ClearanceGrid {
  Eigen::Vector2d origin;  // centre of cell (0, 0)
  double cell = 0.2;
  int w = 0, h = 0;
  std::vector<double> c;

  int index(int i, int j) const { return j * w + i; }
  Eigen::Vector2d centre(int i, int j) const { return origin + cell * Eigen::Vector2d(i, j); }
  bool cellOf(const Eigen::Vector2d& p, int& i, int& j) const {
    i = static_cast<int>(std::lround((p.x() - origin.x()) / cell));
    j = static_cast<int>(std::lround((p.y() - origin.y()) / cell));
    return i >= 0 && j >= 0 && i < w && j < h;
  }
};

}  // namespace

std::string RoutePlannerParams::validate() const {
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(cell_m)) return "route_cell_m: must be finite and > 0";
  if (!positive(clearance_m)) return "route_clearance_m: must be finite and > 0";
  if (!positive(preferred_clearance_m)) return "route_preferred_clearance_m: must be finite and > 0";
  if (!(clearance_weight >= 0) || !std::isfinite(clearance_weight)) return "route_clearance_weight: must be finite and >= 0";
  if (!(band_margin_m >= 0) || !std::isfinite(band_margin_m)) return "route_band_margin_m: must be finite and >= 0";
  if (!positive(intermediate_acceptance_m)) return "route_acceptance_m: must be finite and > 0";
  return "";
}

std::vector<LayoutFootprint> sceneLayout(const Scene& scene, double clearance_m, const std::vector<Eigen::Vector3d>& inside) {
  // A grower's alley stays open: a canopy disk never reaches closer than a free band of 0.8 m
  // plus the clearance to the middle between two rows of its block.
  constexpr double kAlleyFreeBandM = 0.8;
  double cap = kInf;
  for (const PlantBlockParams& b : scene.params().blocks)
    if (b.rows > 1) cap = std::min(cap, 0.5 * (b.row_spacing_m - kAlleyFreeBandM) - clearance_m);
  cap = std::max(cap, 0.1);
  std::vector<LayoutFootprint> out;
  for (const PlacedPlant& p : scene.plants()) {
    LayoutFootprint f;
    f.center_m = p.pose.translation().head<2>();
    const Eigen::Vector3f size = p.world_bounds.sizes();
    f.radius_m = std::min(cap, 0.25 * (size.x() + size.y()));
    f.z_min_m = p.world_bounds.min().z();
    f.z_max_m = p.world_bounds.max().z();
    f.what = "plant " + std::to_string(p.plant_id) + " (" + p.species + ")";
    out.push_back(f);
  }
  for (const PlacedPlant& s : scene.fixtures()) {
    if (s.species == "ground" || s.world_bounds.isEmpty()) continue;
    const Eigen::AlignedBox3d box = s.world_bounds.cast<double>();
    // An enclosure (a greenhouse frame around the mission) is no footprint.
    const bool encloses = std::any_of(inside.begin(), inside.end(), [&](const Eigen::Vector3d& q) {
      return box.min().x() < q.x() && q.x() < box.max().x() && box.min().y() < q.y() && q.y() < box.max().y();
    });
    if (encloses) continue;
    LayoutFootprint f;
    f.shape = LayoutFootprint::Shape::kBox;
    f.center_m = box.center().head<2>();
    f.half_size_m = 0.5 * box.sizes().head<2>();
    f.z_min_m = box.min().z();
    f.z_max_m = box.max().z();
    f.what = s.species;
    out.push_back(f);
  }
  return out;
}

RoutePlanner::RoutePlanner(std::vector<LayoutFootprint> layout, const RoutePlannerParams& params)
    : layout_(std::move(layout)), params_(params) {
  const std::string why = params.validate();
  if (!why.empty()) throw std::invalid_argument("RoutePlannerParams: " + why);
}

double RoutePlanner::clearance(const Eigen::Vector2d& p, double z) const {
  double best = kInf;
  for (const LayoutFootprint& f : layout_)
    if (meetsBand(f, z - params_.band_margin_m, z + params_.band_margin_m)) best = std::min(best, distanceTo(f, p));
  return best;
}

std::optional<std::vector<Eigen::Vector3d>> RoutePlanner::route(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                                std::string* why) const {
  const double z_lo = std::min(a.z(), b.z()) - params_.band_margin_m, z_hi = std::max(a.z(), b.z()) + params_.band_margin_m;
  std::vector<const LayoutFootprint*> relevant;
  for (const LayoutFootprint& f : layout_)
    if (meetsBand(f, z_lo, z_hi)) relevant.push_back(&f);
  auto clear2d = [&](const Eigen::Vector2d& p) {
    double best = kInf;
    for (const LayoutFootprint* f : relevant) best = std::min(best, distanceTo(*f, p));
    return best;
  };
  // The line keeps the clearance (or loses none it had at its ends): nothing to insert.
  auto lineClear = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    const double len = (q - p).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * params_.cell_m))));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d x = p + (q - p) * (static_cast<double>(k) / n);
      const double c = clear2d(x);
      const double allowed = std::min({params_.clearance_m, clear2d(p) + (x - p).norm(), clear2d(q) + (x - q).norm()});
      if (c < allowed - 1e-9) return false;
    }
    return true;
  };
  const Eigen::Vector2d a2 = a.head<2>(), b2 = b.head<2>();
  if (lineClear(a2, b2)) return std::vector<Eigen::Vector3d>{};

  // The grid: both ends and every relevant footprint, with room to go round.
  Eigen::AlignedBox2d box(a2);
  box.extend(b2);
  for (const LayoutFootprint* f : relevant) {
    const Eigen::Vector2d half = f->shape == LayoutFootprint::Shape::kDisk ? Eigen::Vector2d::Constant(f->radius_m) : f->half_size_m;
    box.extend(f->center_m - half);
    box.extend(f->center_m + half);
  }
  const double pad = 2.0 * params_.clearance_m + params_.preferred_clearance_m + 1.0;
  ClearanceGrid g;
  g.cell = params_.cell_m;
  g.origin = box.min() - Eigen::Vector2d::Constant(pad);
  const Eigen::Vector2d extent = box.sizes() + Eigen::Vector2d::Constant(2 * pad);
  g.w = static_cast<int>(std::ceil(extent.x() / g.cell)) + 1;
  g.h = static_cast<int>(std::ceil(extent.y() / g.cell)) + 1;
  if (static_cast<double>(g.w) * g.h > 4e6) {
    if (why) *why = "the scene is too large to route on a " + std::to_string(g.cell) + " m grid";
    return std::nullopt;
  }
  g.c.assign(static_cast<std::size_t>(g.w) * g.h, kInf);
  const double reach = params_.preferred_clearance_m + g.cell;
  for (const LayoutFootprint* f : relevant) {
    const Eigen::Vector2d half = f->shape == LayoutFootprint::Shape::kDisk ? Eigen::Vector2d::Constant(f->radius_m) : f->half_size_m;
    int i0, j0, i1, j1;
    g.cellOf(f->center_m - half - Eigen::Vector2d::Constant(reach), i0, j0);
    g.cellOf(f->center_m + half + Eigen::Vector2d::Constant(reach), i1, j1);
    for (int j = std::max(0, j0); j <= std::min(g.h - 1, j1); ++j)
      for (int i = std::max(0, i0); i <= std::min(g.w - 1, i1); ++i) {
        double& c = g.c[g.index(i, j)];
        c = std::min(c, distanceTo(*f, g.centre(i, j)));
      }
  }
  int si, sj, gi, gj;
  g.cellOf(a2, si, sj);
  g.cellOf(b2, gi, gj);
  // An end inside a footprint leaves through the nearest way out: cells it may cross are those
  // no nearer to a footprint than the end itself.
  const double start_c = std::min(params_.clearance_m, g.c[g.index(si, sj)]);
  const double goal_c = std::min(params_.clearance_m, g.c[g.index(gi, gj)]);
  auto passable = [&](int i, int j) {
    const double c = g.c[g.index(i, j)];
    if (c >= params_.clearance_m) return true;
    const Eigen::Vector2d x = g.centre(i, j);
    const double near = params_.clearance_m + g.cell;
    const bool leaving_start = c >= start_c - 1e-9 && (x - a2).norm() < near;
    const bool reaching_goal = c >= goal_c - 1e-9 && (x - b2).norm() < near;
    return leaving_start || reaching_goal;
  };
  // A* over 8 neighbours; a step costs more where the clearance is below the preferred.
  std::vector<double> cost(g.c.size(), kInf);
  std::vector<int> parent(g.c.size(), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int start = g.index(si, sj), goal = g.index(gi, gj);
  std::vector<char> closed(g.c.size(), 0);
  cost[start] = 0;
  open.push({(g.centre(si, sj) - b2).norm(), start});
  const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const int cur = open.top().second;
    open.pop();
    if (cur == goal) break;
    if (closed[cur]) continue;  // an older, costlier entry
    closed[cur] = 1;
    const int ci = cur % g.w, cj = cur / g.w;
    const double here = cost[cur];
    for (int k = 0; k < 8; ++k) {
      const int ni = ci + di[k], nj = cj + dj[k];
      if (ni < 0 || nj < 0 || ni >= g.w || nj >= g.h || !passable(ni, nj)) continue;
      const int n = g.index(ni, nj);
      const double missing = std::max(0.0, params_.preferred_clearance_m - g.c[n]) / params_.preferred_clearance_m;
      const double step = g.cell * (k < 4 ? 1.0 : M_SQRT2) * (1.0 + params_.clearance_weight * missing);
      if (here + step < cost[n]) {
        cost[n] = here + step;
        parent[n] = cur;
        open.push({cost[n] + (g.centre(ni, nj) - b2).norm(), n});
      }
    }
  }
  if (!std::isfinite(cost[goal])) {
    if (why) {
      std::ostringstream s;
      s << "no route from " << fmt(a) << " to " << fmt(b) << " keeps " << params_.clearance_m
        << " m from the rows and structures (an alley narrower than the vehicle plus margin, or walled in)";
      *why = s.str();
    }
    return std::nullopt;
  }
  std::vector<Eigen::Vector2d> path;
  for (int cur = goal; cur != -1; cur = parent[cur]) path.push_back(g.centre(cur % g.w, cur / g.w));
  std::reverse(path.begin(), path.end());
  path.front() = a2;
  path.back() = b2;
  // The fewest straight pieces that keep the clearance: from each corner, the farthest path point
  // in a clear line.
  std::vector<Eigen::Vector2d> corners{a2};
  std::size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    std::size_t next = anchor + 1;
    for (std::size_t j = path.size() - 1; j > anchor + 1; --j)
      if (lineClear(path[anchor], path[j])) {
        next = j;
        break;
      }
    corners.push_back(path[next]);
    anchor = next;
  }
  // Heights along the way: straight from a's to b's by distance flown.
  double total = 0;
  for (std::size_t i = 1; i < corners.size(); ++i) total += (corners[i] - corners[i - 1]).norm();
  std::vector<Eigen::Vector3d> out;
  double along = 0;
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    along += (corners[i] - corners[i - 1]).norm();
    const double s = total > 0 ? along / total : 0.0;
    out.emplace_back(corners[i].x(), corners[i].y(), a.z() + s * (b.z() - a.z()));
  }
  return out;
}

MissionRoute RoutePlanner::routeMission(const MissionSpec& mission, const Eigen::Vector3d& start_m) const {
  MissionRoute r;
  Eigen::Vector3d from = start_m;
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i) {
    const Eigen::Vector3d& to = mission.waypoints[i].position_m;
    std::string why;
    const auto leg = route(from, to, &why);
    if (!leg) {
      r.problem = "waypoints[" + std::to_string(i) + "]: " + why;
      r.legs.clear();
      return r;
    }
    r.legs.push_back(*leg);
    from = to;
  }
  return r;
}

}  // namespace agri_fly
