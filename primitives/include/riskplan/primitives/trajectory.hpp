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
  double time_s = 0.0;            ///< time since the start of the trajectory [s]
  Vec3 position_ned_m = Vec3::Zero();
  double heading_rad = 0.0;       ///< chi, clockwise from north, wrapped to (-pi, pi]
  Vec3 velocity_ned_mps = Vec3::Zero();  ///< air-relative velocity (no wind) [m/s]
  double airspeed_mps = 0.0;
  double climb_rate_mps = 0.0;    ///< positive up
  double turn_rate_radps = 0.0;
  std::size_t primitive_index = 0;  ///< primitive being flown at this instant
  double distance_m = 0.0;        ///< ground-track distance flown since the start [m]

  double altitude_m() const { return -position_ned_m.z(); }  ///< h = -z [m]
  Vec2 position_ne() const { return position_ned_m.head<2>(); }
};

/// Start pose of a trajectory.
struct Pose {
  Vec3 position_ned_m = Vec3::Zero();
  double heading_rad = 0.0;  ///< clockwise from north
  bool operator==(const Pose&) const = default;
};

/// The displacement (north, east, down) [m] and heading change after flying `primitive` for
/// `t_s` seconds from heading chi0. Exact closed form for straight, turning, climbing and hover.
Vec3 primitive_displacement(const Primitive& primitive, double chi0_rad, double t_s);

/// A sequence of primitives from a start pose. Immutable after construction; const methods are
/// thread-safe.
class Trajectory {
 public:
  Trajectory() = default;
  /// Throws InputError naming the primitive index for an invalid primitive.
  Trajectory(const Pose& start, std::vector<Primitive> primitives);

  const Pose& start() const { return start_; }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  std::size_t size() const { return primitives_.size(); }
  bool empty() const { return primitives_.empty(); }

  double duration_s() const;
  /// Length of the ground track [m].
  double length_m() const;
  /// Start time of primitive k [s]; k == size() gives the total duration.
  double primitive_start_time_s(std::size_t k) const;

  /// State at the start of primitive k (k == size() gives the end state).
  State primitive_start(std::size_t k) const;
  /// State at time t [s], clamped to neither end: throws InputError for t outside
  /// [0, duration] or NaN.
  State state_at(double t_s) const;
  /// State `tau_s` seconds into primitive k (0 <= tau <= dt_k).
  State state_in_primitive(std::size_t k, double tau_s) const;
  /// End state.
  State end() const { return primitive_start(primitives_.size()); }

  /// States every `step_s` seconds from 0, always including the end. Throws for step <= 0.
  std::vector<State> sample_by_time(double step_s) const;
  /// States every `step_m` metres of ground track, always including both ends; hover primitives
  /// (no ground motion) contribute their start and end. Throws for step <= 0.
  std::vector<State> sample_by_distance(double step_m) const;
  /// Ground-track polyline (north, east) sampled every `step_m` metres plus every primitive end.
  std::vector<Vec2> ground_track(double step_m) const;

 private:
  Pose start_;
  std::vector<Primitive> primitives_;
  std::vector<State> starts_;  // state at the start of each primitive, plus the end state
};

/// Options for turning a waypoint route into primitives.
struct WaypointOptions {
  double airspeed_mps = 20.0;     ///< airspeed along the route [m/s], > 0
  double turn_rate_radps = 0.2;   ///< turn rate of the fly-by arcs [rad/s], > 0
};

/// A fly-by route through waypoints (north, east, down) [m]: straight legs that carry the climb
/// or descent, joined by level arcs tangent to both legs. The start heading points at the second
/// waypoint. Throws InputError naming the waypoint when fewer than two are given, two coincide,
/// or a leg is too short for its arcs.
Trajectory trajectory_from_waypoints(const std::vector<Vec3>& waypoints_ned_m,
                                     const WaypointOptions& options);

}  // namespace riskplan
