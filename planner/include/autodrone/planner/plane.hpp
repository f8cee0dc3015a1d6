#pragma once
// The paper's second 3D method (section 3.3): "multiple discretely rotated 2D
// planes (at small angles) pivoted at the source. The drone can then run the
// proposed path-planning technique on each plane and choose the plane which
// gives the least distance."
//
// Every plane holds S and D. The flattest one holds the horizontal direction
// across S->D (when S and D are at one altitude it is that altitude's layer);
// the others are it rotated about the line S-D by small angles both ways. Each
// plane is cut through the obstacle prisms (a map cell of height h is the prism
// from the ground to h) into a 2D grid at precision p in the plane's own
// coordinates, the 2D planner runs on it, and the shortest path in 3D wins.
//
// Plane coordinates (u, v) are isometric (a metre in them is a metre in 3D).
// Their axes are chosen to project onto the world's x and y as closely as an
// isometry allows: u runs along the plane's line over the world x axis, v is
// perpendicular to it in the plane. A horizontal plane's grid is therefore the
// map's own grid, cell for cell.

#include "autodrone/planner/grid.hpp"
#include "autodrone/planner/planner.hpp"

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace autodrone::planner {

/// A point in metres in the world frame, z up from the ground.
using Vec3 = Eigen::Vector3d;

/// A non-vertical plane in the world, with isometric coordinates (u, v) whose
/// origin is the pivot (the source S).
class TiltedPlane {
 public:
  /// The plane through s and d, rotated by angle_deg about the line s-d from
  /// the flattest plane through them (positive: the side to the left of s->d,
  /// seen from above, goes up). Requires s and d at least 1 mm apart
  /// horizontally and |angle_deg| < 90 minus the line's own slope (else the
  /// plane would be vertical); throws std::invalid_argument otherwise.
  static TiltedPlane through(const Vec3& s, const Vec3& d, double angle_deg);
  /// The horizontal plane at altitude z metres, pivoted at (pivot, z).
  static TiltedPlane horizontal(const Vec2& pivot, double z);

  /// The world point at plane coordinates uv (metres).
  Vec3 at(const Vec2& uv) const { return origin_ + uv.x() * u_ + uv.y() * v_; }
  /// Plane coordinates of the world point p projected onto the plane (metres).
  Vec2 coords(const Vec3& p) const { return {(p - origin_).dot(u_), (p - origin_).dot(v_)}; }
  /// Altitude of the plane over the world point (x, y), metres.
  double z_at(const Vec2& xy) const { return origin_.z() + gradient_.dot(xy - origin_.head<2>()); }
  /// dz/dx and dz/dy of the plane.
  const Vec2& gradient() const { return gradient_; }
  /// Angle between the plane and the horizontal, radians in [0, pi/2).
  double tilt_rad() const;
  /// The rotation about S-D it was made with, degrees (0 for horizontal()).
  double angle_deg() const { return angle_deg_; }
  const Vec3& origin() const { return origin_; }

 private:
  TiltedPlane(const Vec3& origin, const Vec2& gradient, double angle_deg);
  Vec3 origin_;
  Vec2 gradient_;
  Vec3 u_, v_;
  double angle_deg_ = 0;
};

/// An obstacle that is not on the map: a footprint from bottom_m up to top_m,
/// such as a moving obstacle where it will be (from the ground) or another
/// drone (round its altitude). The cut blocks its bounding box (conservative;
/// movers are boxes).
struct Prism {
  std::vector<Vec2> points;  ///< footprint, metres (at least one point)
  double top_m = 1e9;        ///< metres
  double bottom_m = 0;       ///< metres
};

/// How a plane is cut into a grid.
struct PlaneCutDef {
  double cell_m = 1.0;                 ///< precision p of the plane's grid, metres (> 0)
  double floor_m = 0.0;                ///< lowest altitude allowed, metres
  double ceiling_m = 120.0;            ///< highest altitude allowed, metres
  double vertical_clearance_m = 0.0;   ///< kept above an obstacle's top, metres (>= 0)
  Vec2 xy_min{0, 0}, xy_max{0, 0};     ///< the world area cut (metres); empty: the whole map
  /// Cells whose centre lies farther than this from disc_centre (horizontally)
  /// are unknown and so blocked; infinity: no limit (the drone's window).
  double disc_radius_m = std::numeric_limits<double>::infinity();
  Vec2 disc_centre{0, 0};
  std::vector<Prism> extra;            ///< obstacles beside the map's (movers)
  /// Points (world) round which the airspace test is waived within
  /// band_exempt_radius_m (plane metres): a drone at the floor or the ceiling
  /// must be able to leave it, and to come to it. Obstacles still block there.
  std::vector<Vec3> band_exempt;
  double band_exempt_radius_m = 0;
  /// The extra prisms never block a cell whose centre lies within this many
  /// plane metres of keep_free_centre (the drone itself must be able to start,
  /// as perception keeps its own surroundings open; 0: no such disc).
  Vec3 keep_free_centre{0, 0, 0};
  double keep_free_radius_m = 0;
};

/// A plane cut into a grid: cell (i, j) covers plane coordinates
/// uv_origin + p * [i, i + 1] x [j, j + 1].
struct PlaneCut {
  TiltedPlane plane = TiltedPlane::horizontal({0, 0}, 0);
  Vec2 uv_origin{0, 0};
  Grid grid;
  /// Grid metres of a world point (projected onto the plane).
  Vec2 to_grid(const Vec3& p) const { return plane.coords(p) - uv_origin; }
  /// World point of grid metres g.
  Vec3 to_world(const Vec2& g) const { return plane.at(g + uv_origin); }
};

/// Cuts `plane` through the obstacle prisms of `map` (each blocked cell of
/// height h is the prism from 0 to h; outside the map is blocked) and `def.extra`.
/// A cell of the plane's grid is blocked when the plane anywhere over it runs
/// below an obstacle's top plus the vertical clearance (tested over the
/// bounding box of the cell's footprint, so conservatively), or when its
/// centre lies outside [floor, ceiling] (the airspace is a band, not an
/// obstacle: a drone at the floor may start on a tilted plane) or outside
/// the disc. The grid
/// covers the plane over def's area. Throws MapError for a cell size that is
/// not positive, an empty area, or one of more than 2^26 cells.
PlaneCut cut_plane(const Grid& map, const TiltedPlane& plane, const PlaneCutDef& def);

/// A path flown on one plane.
struct PlanesQuery {
  Vec3 from{0, 0, 0}, to{0, 0, 0};     ///< S and D, metres
  double max_angle_deg = 30;           ///< planes rotated up to this both ways (0..80)
  double step_deg = 5;                 ///< between planes (> 0)
  PlaneCutDef cut;                     ///< how each plane is cut
  double clearance_m = 0;              ///< kept horizontally from obstacles, metres
  double max_climb_slope = std::numeric_limits<double>::infinity();    ///< dz / horizontal distance allowed rising (>= 0)
  double max_descent_slope = std::numeric_limits<double>::infinity();  ///< the same falling
  /// An endpoint a plane's whole-cell inflation refuses moves to the free cell
  /// centre next to it (free_centre_near): S stays the path's first point, a
  /// moved D is its last (for a stop, not for a destination that must be met).
  bool nudge_start = false, nudge_destination = false;
};

/// The best plane's path.
struct PlanesResult {
  Status status = Status::unreachable;
  std::string reason;                  ///< why, for anything but found
  double length = 0;                   ///< 3D length of the path, metres
  double angle_deg = 0;                ///< rotation of the plane it lies on
  std::vector<Vec3> waypoints;         ///< S, the deflection points, D (metres)
  int planes = 0;                      ///< planes cut and planned on
  int feasible = 0;                    ///< of them, with a path within the slope limits
  bool found() const { return status == Status::found; }
};

/// Plans from `q.from` to `q.to` on each rotated plane (the flattest, then
/// +-step, +-2 step, ... up to max_angle; angles that would make the plane
/// steeper than 80 degrees are skipped) and returns the shortest feasible
/// path in 3D. A path is feasible when none of its legs rises or falls more
/// steeply than the slopes allowed. On a plane tilted by t the horizontal
/// clearance is planned as clearance / cos t in plane metres, which keeps it
/// in the world. The airspace test is waived round S and D (by the clearance
/// and two cells): an endpoint may lie at the floor or the ceiling. S and D
/// closer than 1 mm horizontally give invalid_endpoint. A plane's query that
/// runs out of memory gives out_of_memory, the planes after it untried (one
/// unsearched could hold the shortest path); cutting a plane or building its
/// planner throws std::bad_alloc as any build does.
PlanesResult plan_on_planes(const Grid& map, const PlanesQuery& q, PlannerDef def = {});

}  // namespace autodrone::planner
