// Rotated planes pivoted at the source (see plane.hpp).
#include "autodrone/planner/plane.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace autodrone::planner {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMaxTiltDeg = 80.0;  // steeper planes are skipped: their cut grids and clearances grow without bound

}  // namespace

TiltedPlane::TiltedPlane(const Vec3& origin, const Vec2& gradient, double angle_deg)
    : origin_(origin), gradient_(gradient), angle_deg_(angle_deg) {
  // u: the plane's line over the world x axis; v: perpendicular to it in the plane.
  u_ = Vec3(1, 0, gradient.x()).normalized();
  const Vec3 n = Vec3(-gradient.x(), -gradient.y(), 1).normalized();
  v_ = n.cross(u_).normalized();
}

TiltedPlane TiltedPlane::through(const Vec3& s, const Vec3& d, double angle_deg) {
  const Vec3 line = d - s;
  const double across = line.head<2>().norm();
  if (!(across >= 1e-3)) throw std::invalid_argument("a plane through S and D needs them at least 1 mm apart horizontally");
  const Vec3 u = line.normalized();
  const Vec3 h = Vec3(-line.y(), line.x(), 0) / across;  // horizontal, to the left of S->D
  const double t = angle_deg * kDeg;
  const Vec3 v = std::cos(t) * h + std::sin(t) * u.cross(h);
  Vec3 n = u.cross(v);
  if (n.z() < 0) n = -n;
  if (!(n.z() > 1e-9)) throw std::invalid_argument("the plane through S and D at this angle is vertical");
  return TiltedPlane(s, Vec2(-n.x() / n.z(), -n.y() / n.z()), angle_deg);
}

TiltedPlane TiltedPlane::horizontal(const Vec2& pivot, double z) { return TiltedPlane(Vec3(pivot.x(), pivot.y(), z), Vec2(0, 0), 0); }

double TiltedPlane::tilt_rad() const { return std::atan(gradient_.norm()); }

PlaneCut cut_plane(const Grid& map, const TiltedPlane& plane, const PlaneCutDef& def) {
  if (!(def.cell_m > 0) || !std::isfinite(def.cell_m)) throw MapError("plane cut: cell size must be a positive number of metres");
  Vec2 lo = def.xy_min, hi = def.xy_max;
  if (!(hi.x() > lo.x() && hi.y() > lo.y())) { lo = {0, 0}; hi = {map.width_m(), map.height_m()}; }
  // The plane over the area, in plane coordinates: the box round its corners.
  Vec2 uv_lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), uv_hi = -uv_lo;
  for (const Vec2& c : {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}) {
    const Vec2 uv = plane.coords(Vec3(c.x(), c.y(), plane.z_at(c)));
    uv_lo = uv_lo.cwiseMin(uv);
    uv_hi = uv_hi.cwiseMax(uv);
  }
  const double p = def.cell_m;
  // Aligned so that a horizontal plane's cells are the map's cells.
  const Vec2 a = plane.origin().head<2>();
  PlaneCut out;
  out.plane = plane;
  out.uv_origin = Vec2(std::floor((uv_lo.x() + a.x()) / p + 1e-9) * p - a.x(), std::floor((uv_lo.y() + a.y()) / p + 1e-9) * p - a.y());
  const double w = std::ceil((uv_hi.x() - out.uv_origin.x()) / p - 1e-9), h = std::ceil((uv_hi.y() - out.uv_origin.y()) / p - 1e-9);
  if (!(w >= 1 && h >= 1) || w * h > static_cast<double>(1 << 26)) throw MapError("plane cut: the area gives an empty grid or one of more than 2^26 cells");
  out.grid = Grid(static_cast<int>(w), static_cast<int>(h), p);

  const double c = map.cell_size(), vc = def.vertical_clearance_m;
  auto first = [&](double m) { return static_cast<int>(std::floor(m / c + 1e-9)); };
  auto last = [&](double m) { return static_cast<int>(std::ceil(m / c - 1e-9)) - 1; };
  for (int j = 0; j < out.grid.height(); ++j) {
    for (int i = 0; i < out.grid.width(); ++i) {
      double zmin = std::numeric_limits<double>::infinity();
      Vec2 bmin = Vec2::Constant(std::numeric_limits<double>::infinity()), bmax = -bmin;
      for (int k = 0; k < 4; ++k) {
        const Vec3 q = out.to_world(Vec2((i + (k & 1)) * p, (j + (k >> 1)) * p));
        zmin = std::min(zmin, q.z());
        bmin = bmin.cwiseMin(q.head<2>());
        bmax = bmax.cwiseMax(q.head<2>());
      }
      // The airspace is a band, not an obstacle: a cell leaves it when its
      // centre does (a drone on the floor can plan from there on a tilted plane).
      const Vec3 centre = out.to_world(Vec2((i + 0.5) * p, (j + 0.5) * p));
      bool blocked = centre.z() < def.floor_m - 1e-9 || centre.z() > def.ceiling_m + 1e-9;
      for (const Vec3& e : def.band_exempt)
        if (blocked && (out.to_grid(centre) - out.to_grid(e)).norm() <= def.band_exempt_radius_m) blocked = false;
      if (!blocked && std::isfinite(def.disc_radius_m)) blocked = (centre.head<2>() - def.disc_centre).norm() > def.disc_radius_m;
      // The prisms under the cell's footprint: one whose top (plus the
      // clearance) the plane runs below anywhere there blocks it.
      for (int y = first(bmin.y()); !blocked && y <= last(bmax.y()); ++y)
        for (int x = first(bmin.x()); x <= last(bmax.x()); ++x)
          if (map.obstacle_height(x, y) > zmin - vc) { blocked = true; break; }
      if (blocked) out.grid.set(i, j, true);
    }
  }
  // The extra prisms: each over the cells its footprint's box can reach (found
  // through the plane's coordinates of its corners), so that many small ones
  // (drones along their legs) cost what they cover.
  for (const Prism& e : def.extra) {
    if (e.points.empty()) continue;
    Vec2 emin = e.points.front(), emax = e.points.front();
    for (const Vec2& pt : e.points) { emin = emin.cwiseMin(pt); emax = emax.cwiseMax(pt); }
    Vec2 gmin = Vec2::Constant(std::numeric_limits<double>::infinity()), gmax = -gmin;
    for (const Vec2& corner : {emin, Vec2(emax.x(), emin.y()), emax, Vec2(emin.x(), emax.y())}) {
      const Vec2 g = out.to_grid(Vec3(corner.x(), corner.y(), plane.z_at(corner)));
      gmin = gmin.cwiseMin(g);
      gmax = gmax.cwiseMax(g);
    }
    const int i0 = std::max(0, static_cast<int>(std::floor(gmin.x() / p)) - 1), i1 = std::min(out.grid.width() - 1, static_cast<int>(std::floor(gmax.x() / p)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::floor(gmin.y() / p)) - 1), j1 = std::min(out.grid.height() - 1, static_cast<int>(std::floor(gmax.y() / p)) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        if (out.grid.blocked(i, j)) continue;
        if (def.keep_free_radius_m > 0 && (Vec2((i + 0.5) * p, (j + 0.5) * p) - out.to_grid(def.keep_free_centre)).norm() < def.keep_free_radius_m) continue;
        double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
        Vec2 bmin = Vec2::Constant(std::numeric_limits<double>::infinity()), bmax = -bmin;
        for (int k = 0; k < 4; ++k) {
          const Vec3 q = out.to_world(Vec2((i + (k & 1)) * p, (j + (k >> 1)) * p));
          zmin = std::min(zmin, q.z());
          zmax = std::max(zmax, q.z());
          bmin = bmin.cwiseMin(q.head<2>());
          bmax = bmax.cwiseMax(q.head<2>());
        }
        // The plane over the cell meets the prism's span (grown by the clearance) over its footprint.
        const bool meets = zmin < e.top_m + vc && zmax > e.bottom_m - vc;
        if (meets && emin.x() < bmax.x() && bmin.x() < emax.x() && emin.y() < bmax.y() && bmin.y() < emax.y()) out.grid.set(i, j, true);
      }
  }
  return out;
}

PlanesResult plan_on_planes(const Grid& map, const PlanesQuery& q, PlannerDef def) {
  PlanesResult best;
  if (!((q.to - q.from).head<2>().norm() >= 1e-3)) {
    best.status = Status::invalid_endpoint;
    best.reason = "S and D are less than 1 mm apart horizontally: no plane holds them but a vertical one";
    return best;
  }
  if (!(q.step_deg > 0) || !(q.max_angle_deg >= 0)) throw MapError("planes: step_deg must be > 0 and max_angle_deg >= 0");
  std::vector<double> angles{0};
  for (double a = q.step_deg; a <= q.max_angle_deg + 1e-9; a += q.step_deg) {
    angles.push_back(a);
    angles.push_back(-a);
  }
  const double line_slope_deg = std::atan2(std::abs(q.to.z() - q.from.z()), (q.to - q.from).head<2>().norm()) / kDeg;
  int no_path = 0, too_steep = 0, refused = 0;
  std::string first_reason;
  best.length = std::numeric_limits<double>::infinity();
  for (double angle : angles) {
    // The plane's tilt: cos t = cos(angle) cos(slope of S-D).
    if (std::cos(angle * kDeg) * std::cos(line_slope_deg * kDeg) < std::cos(kMaxTiltDeg * kDeg)) continue;
    const TiltedPlane plane = TiltedPlane::through(q.from, q.to, angle);
    PlannerDef pd = def;
    pd.clearance_m = q.clearance_m / std::cos(plane.tilt_rad());
    PlaneCutDef cd = q.cut;
    cd.band_exempt = {q.from, q.to};
    cd.band_exempt_radius_m = pd.clearance_m + 2 * cd.cell_m * std::sqrt(2.0);
    const PlaneCut cut = cut_plane(map, plane, cd);
    Planner pl(cut.grid, pd);
    ++best.planes;
    Vec2 from = cut.to_grid(q.from), to = cut.to_grid(q.to);
    PlanResult r = pl.plan(from, to);
    for (int fix = 0; fix < 2 && r.status == Status::invalid_endpoint; ++fix) {
      const bool start = r.bad_endpoint == Endpoint::start;
      if (!(start ? q.nudge_start : q.nudge_destination)) break;
      const std::optional<Vec2> c = free_centre_near(pl, start ? from : to);
      if (!c) break;
      (start ? from : to) = *c;
      r = pl.plan(from, to);
    }
    if (r.status == Status::out_of_memory) {
      // A plane left unsearched could hold the shortest path: no answer.
      PlanesResult oom;
      oom.status = Status::out_of_memory;
      oom.reason = "plane " + std::to_string(best.planes) + " (" + std::to_string(angle) + " deg): " + r.reason;
      oom.planes = best.planes;
      return oom;
    }
    if (r.found() && from != cut.to_grid(q.from)) r.waypoints.insert(r.waypoints.begin(), cut.to_grid(q.from));
    if (!r.found()) {
      (r.status == Status::invalid_endpoint ? refused : no_path) += 1;
      if (first_reason.empty()) first_reason = r.reason;
      continue;
    }
    std::vector<Vec3> path;
    path.reserve(r.waypoints.size());
    for (const Vec2& g : r.waypoints) path.push_back(cut.to_world(g));
    // The endpoints are S and D themselves, not their round trip through the plane's frame.
    path.front() = q.from;
    if (to == cut.to_grid(q.to)) path.back() = q.to;
    bool ok = true;
    double length = 0;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const Vec3 step = path[k + 1] - path[k];
      const double across = step.head<2>().norm(), rise = step.z();
      if ((rise > 0 && rise > q.max_climb_slope * across + 1e-9) || (rise < 0 && -rise > q.max_descent_slope * across + 1e-9)) ok = false;
      length += step.norm();
    }
    if (!ok) { ++too_steep; continue; }
    ++best.feasible;
    if (length < best.length - 1e-9) {
      best.length = length;
      best.angle_deg = angle;
      best.waypoints = std::move(path);
      best.status = Status::found;
    }
  }
  if (best.found()) return best;
  best.length = 0;
  best.status = refused == best.planes && best.planes > 0 ? Status::invalid_endpoint : Status::unreachable;
  best.reason = "no plane holds a feasible path: " + std::to_string(best.planes) + " planes, " + std::to_string(no_path) + " without a path, " +
                std::to_string(too_steep) + " too steep, " + std::to_string(refused) + " refusing an endpoint" +
                (first_reason.empty() ? std::string() : " (" + first_reason + ")");
  return best;
}

}  // namespace autodrone::planner
