#pragma once
// Whether a mission trajectory's route is legal over the mission's map: no-fly zones, obstacles
// and terrain (with the planning clearance), the map border, the goal and the vehicle's limits.
// `mission-planner check` turns any violation into exit code 1, and `plan` marks baselines with
// them. A violation is a stretch of flight, not a sample: it is reported once, from where it
// starts (located to a microsecond) to where it ends.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/missions/mission.hpp"

namespace riskplan {

/// What a route violates.
enum class RouteViolationKind {
  no_fly,       ///< inside a no-fly cell (layers.no_fly == 1)
  obstacle,     ///< below obstacle top + clearance in a cell with an obstacle
  terrain,      ///< below terrain + clearance (heights: 1e-6 m of slack for rounding)
  off_map,      ///< outside the map's outer rectangle (unknown ground is not safe)
  goal,         ///< starts at the planning start but does not end at the goal
  feasibility,  ///< a primitive the vehicle cannot fly (primitives/feasibility.hpp)
};

/// "no_fly", "obstacle", "terrain", "off_map", "goal", "feasibility" (the JSON `kind`).
std::string_view to_string(RouteViolationKind kind);

/// One stretch of a route that breaks a rule.
struct RouteViolation {
  RouteViolationKind kind = RouteViolationKind::no_fly;
  std::size_t primitive_index = 0;  ///< primitive flown where the violation starts
  double time_s = 0.0;              ///< when it starts [s since the trajectory's start]
  double end_time_s = 0.0;          ///< when it ends [s]; == time_s for goal and feasibility
  double north_m = 0.0;             ///< where it starts, local frame [m]
  double east_m = 0.0;
  double altitude_m = 0.0;  ///< above the reference point [m]
  /// The zone: for no_fly/obstacle/terrain the cell "row R, col C" where it starts (the name
  /// of the vector feature there when the layer came from a file with a `name` attribute),
  /// "goal" for goal, "" for off_map and feasibility.
  std::string zone;
  std::string message;  ///< one line naming the trajectory, kind, zone, time and position
};

/// How to check a route.
struct RouteCheckOptions {
  /// Ground and vertical distance between samples [m]; 0: a quarter of a map cell. At most half
  /// a cell, so that no cell the route crosses along more than half a cell can be missed.
  double step_m = 0.0;
  /// Clearance required above terrain and obstacle tops [m], >= 0; absent: the mission's
  /// planning.terrain_clearance_m.
  std::optional<double> clearance_m;
  /// Check the goal for trajectories that start at the planning start (see
  /// starts_at_planning_start); reference routes from elsewhere are never goal-checked.
  bool check_goal = true;
  /// Report primitives the vehicle cannot fly.
  bool check_feasibility = true;

  /// Throws InputError naming the field for a negative or non-finite step or clearance, or a
  /// step above half of `cell_m`.
  void validate(double cell_m) const;
};

/// True when the trajectory starts at the mission's start: horizontally within the goal's
/// position tolerance and vertically within its altitude tolerance of it (the heading is not
/// compared). False for a mission without a goal, where there is nothing to fly to.
bool starts_at_planning_start(const Mission& mission, const Trajectory& trajectory);

/// True when `end` is within the goal's tolerances: horizontal distance <= position_tolerance_m,
/// |altitude difference| <= altitude_tolerance_m and, when the goal has a heading tolerance,
/// the heading difference within it. Each test has 1e-6 (m or rad) of slack, far above the
/// rounding of a closed-form end point and far below any tolerance a mission sets.
bool reaches_goal(const GoalSpec& goal, const State& end);

/// starts_at_planning_start && the end reaches the mission's goal.
bool flies_start_to_goal(const Mission& mission, const Trajectory& trajectory);

/// Every violation of `trajectory` over the mission's layers, ordered by start time (goal last).
/// The track is sampled every step_m of ground or vertical motion, plus every primitive's start
/// and end. Throws InputError for invalid options.
std::vector<RouteViolation> find_route_violations(const Mission& mission,
                                                  const NamedTrajectory& trajectory,
                                                  const RouteCheckOptions& options = {});

}  // namespace riskplan
