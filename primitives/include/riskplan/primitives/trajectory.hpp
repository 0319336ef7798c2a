#pragma once
// A trajectory: start position and heading plus a sequence of primitives (4M + 4 parameters,
// 000). States come from the closed-form integration of the heading chi(t) = chi0 + chidot t
// (DESIGN.md gives the corrected turn formulas; the printed eqs 3-4 are wrong for left turns).

#include <cstddef>
#include <vector>

#include "riskplan/core/types.hpp"
#include "riskplan/primitives/primitive.hpp"

namespace riskplan {

/// Vehicle state at an instant, in local NED.
struct State {
  double time_s = 0.0;  ///< time since the start of the trajectory [s]
  Vec3 position_ned_m = Vec3::Zero();
  double heading_rad = 0.0;              ///< chi, clockwise from north, wrapped to (-pi, pi]
  Vec3 velocity_ned_mps = Vec3::Zero();  ///< air-relative velocity (no wind) [m/s]
  double airspeed_mps = 0.0;
  double climb_rate_mps = 0.0;  ///< positive up
  double turn_rate_radps = 0.0;
  std::size_t primitive_index = 0;  ///< primitive being flown at this instant
  double distance_m = 0.0;          ///< ground-track distance flown since the start [m]

  double altitude_m() const { return -position_ned_m.z(); }  ///< h = -z [m]
  Vec2 position_ne() const { return position_ned_m.head<2>(); }
};

/// Start pose of a trajectory.
struct Pose {
  Vec3 position_ned_m = Vec3::Zero();
  double heading_rad = 0.0;  ///< clockwise from north
  bool operator==(const Pose&) const = default;
};

/// The displacement (north, east, down) [m] after flying `primitive` for `t_s` seconds from
/// heading chi0 (the heading change is chidot t). Exact closed form for straight, turning,
/// climbing and hover flight (corrected 000 eqs 1-4, see DESIGN.md), written as the chord
/// V cos(gamma) t sinc(chidot t / 2) along chi0 + chidot t / 2 so that tiny and zero turn rates
/// keep full precision. The primitive's duration is not used and t is not range-checked; throws
/// InputError when chi0 or t is not finite, V is not finite or |hdot| > V.
Vec3 primitive_displacement(const Primitive& primitive, double chi0_rad, double t_s);

/// A sequence of primitives from a start pose. Immutable after construction; const methods are
/// thread-safe. A default-constructed trajectory has no primitives and sits at the origin.
/// Times a caller passes may overshoot an end by up to 1e-9 s (sums of durations round): such a
/// time is taken as that end. Sample lists longer than 1e7 states are refused (InputError).
class Trajectory {
 public:
  Trajectory() = default;
  /// Throws InputError naming the primitive index for an invalid primitive, or for a
  /// non-finite start pose.
  Trajectory(const Pose& start, std::vector<Primitive> primitives);

  const Pose& start() const { return start_; }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  std::size_t size() const { return primitives_.size(); }
  bool empty() const { return primitives_.empty(); }
  /// True when the trajectory has primitives and starts at `pose`: positions within
  /// `tolerance` [m] and headings within `tolerance` [rad] (wrapped), by default 1e-6, to
  /// which a saved route's start reads back.
  bool starts_at(const Pose& pose, double tolerance = 1e-6) const;

  double duration_s() const;
  /// Length of the ground track [m].
  double length_m() const;
  /// Start time of primitive k [s]; k == size() gives the total duration. Throws InputError for
  /// k > size().
  double primitive_start_time_s(std::size_t k) const;

  /// State at the start of primitive k (k == size() gives the end state, whose rates and
  /// primitive_index are those of the last primitive). Throws InputError for k > size().
  State primitive_start(std::size_t k) const;
  /// State at time t [s]: binary search over the primitive start times, then the closed form.
  /// Throws InputError for NaN or t outside [0, duration] (beyond the 1e-9 s end slack). A time
  /// on a boundary between primitives belongs to the later one (the states agree there).
  State state_at(double t_s) const;
  /// State `tau_s` seconds into primitive k (0 <= tau <= dt_k). Throws InputError for k >= size()
  /// or tau outside that range (beyond the 1e-9 s end slack) or NaN.
  State state_in_primitive(std::size_t k, double tau_s) const;
  /// End state.
  State end() const { return primitive_start(primitives_.size()); }

  /// States at t = i * step_s from 0, always including the end; a sample within 1e-9 s of the
  /// end is replaced by the end. Throws InputError for step <= 0 or NaN.
  std::vector<State> sample_by_time(double step_s) const;
  /// States at ground-track distances j * step_m from the start, always including both ends (a
  /// sample within 1e-9 m of the end is replaced by the end); primitives with no ground motion
  /// (hover, vertical climb) contribute their start and end state. Throws InputError for
  /// step <= 0 or NaN.
  std::vector<State> sample_by_distance(double step_m) const;
  /// Ground-track polyline (north, east): the start, points at distances j * step_m and every end
  /// of a primitive that moves over the ground (no repeated points for hover). Throws InputError
  /// for step <= 0 or NaN.
  std::vector<Vec2> ground_track(double step_m) const;

 private:
  Pose start_;
  std::vector<Primitive> primitives_;
  // State at the start of each primitive, plus the end state; never empty.
  std::vector<State> starts_{State{}};
};

/// Options for turning a waypoint route into primitives.
struct WaypointOptions {
  double airspeed_mps = 20.0;    ///< airspeed along the route [m/s], > 0
  double turn_rate_radps = 0.2;  ///< turn rate of the fly-by arcs [rad/s], > 0
};

/// A fly-by route through waypoints (north, east, down) [m]: straight legs that carry the climb
/// or descent (hdot = V sin(atan(dh / L)) over the straight length L), joined by level arcs of
/// radius R = V / turn rate tangent to both legs (tangent distance R tan(|dchi| / 2) from the
/// waypoint). The route starts at the first waypoint heading at the second and ends exactly at
/// the last; interior waypoints are cut by the arcs (the arc midpoint passes R (1/cos(dchi/2) - 1)
/// from the waypoint, at its altitude). Throws InputError naming the (0-based) waypoint when fewer
/// than two are given, a coordinate is not finite, two coincide horizontally, the route reverses,
/// or a leg is too short for its arcs; also for invalid options.
Trajectory trajectory_from_waypoints(const std::vector<Vec3>& waypoints_ned_m,
                                     const WaypointOptions& options);

}  // namespace riskplan
