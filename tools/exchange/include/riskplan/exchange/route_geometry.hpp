#pragma once
// The exported route is the scored route: the waypoints a ground station flies, chosen so that
// the legs between them (geodesics on the WGS84 ellipsoid) stay within a cross-track tolerance
// of the scored trajectory, and the local check that a route keeps out of no-fly cells, below
// no obstacle and on the map.

#include <cstddef>
#include <string>
#include <vector>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan::exchange {

/// A waypoint of the exported route.
struct RoutePoint {
  GeoPoint position;          ///< WGS84 latitude, longitude and height above the ellipsoid
  double altitude_m = 0.0;    ///< height above the reference point, h = -z [m]
  double airspeed_mps = 0.0;  ///< airspeed of the primitive flown to this point (the first
                              ///< primitive's for the start) [m/s]
  std::size_t primitive = 0;  ///< that primitive's index
  double time_s = 0.0;        ///< time of arrival [s]
  bool primitive_end = true;  ///< false for points inside a primitive (added for a turn)
};

/// The waypoints of an export and how far their legs stray from the scored path.
struct ExportRoute {
  /// The start, points inside primitives where a turn (or a long leg) needs them, and the end of
  /// every primitive, in time order.
  std::vector<RoutePoint> points;
  /// Largest horizontal distance [m] from a leg's geodesic to the scored ground track of its
  /// piece (sampled along each leg, analytic distance to the line or arc it replaces).
  double max_deviation_m = 0.0;
  std::size_t max_deviation_primitive = 0;  ///< the primitive where it occurs
};

/// Splits every primitive into the fewest equal-time pieces whose legs stay within
/// `tolerance_m` of the scored ground track: a turn of radius R and heading change dchi starts
/// with ceil(|dchi| / (2 acos(1 - tol / R))) pieces (the chord's sagitta), a straight primitive
/// with one, and a piece count is doubled until the measured deviation is within the tolerance.
/// Heights change linearly in time along every primitive, as along a leg, so the vertical
/// deviation is zero. Throws InputError for an empty trajectory or a tolerance <= 0 or
/// non-finite, and when a primitive would need more than 100000 pieces.
ExportRoute export_route(const Trajectory& trajectory, const GeoFrame& frame, double tolerance_m);

/// Horizontal distance [m] from a local point (north, east) to the ground track that primitive
/// k flies between tau0_s and tau1_s after its start: a segment, an arc, or a point (hover).
/// Throws InputError for k out of range.
double distance_to_track_piece(const Trajectory& trajectory, std::size_t k, double tau0_s,
                               double tau1_s, const Vec2& point_ne);

/// What the route check found wrong at one place.
struct RouteViolation {
  std::string kind;                 ///< "no_fly", "obstacle" or "off_map"
  std::size_t primitive = 0;        ///< primitive being flown where it starts
  double time_s = 0.0;              ///< time it starts [s]
  GeoPoint position;                ///< where it starts (WGS84, height above the ellipsoid)
  Vec2 position_ne = Vec2::Zero();  ///< the same in the mission frame (north, east) [m]
  std::string zone;                 ///< the cell or border it concerns, for messages
  std::string describe() const;     ///< one line for messages
};

/// The local route check of `export`: samples the trajectory at a quarter of the map cell (and
/// at every primitive's start and end) and reports every stretch in a no-fly cell, below the top
/// of an obstacle (terrain + obstacle height above the reference, compared with the flight
/// altitude above the reference) or off the map, one violation per stretch and cell. Empty when
/// the route is clean. Kept in one function so a general route checker can replace it.
std::vector<RouteViolation> route_violations(const Trajectory& trajectory, const Layers& layers,
                                             const GeoFrame& frame);

}  // namespace riskplan::exchange
