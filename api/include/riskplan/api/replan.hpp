#pragma once
// Re-planning (issue 14 part 5): a new route from a state along the route being flown, for a
// ground station whose operator meets a changed situation (a new no-fly zone, other wind) part
// way through a flight. The re-plan starts at that state, goes to the mission's goal, and is
// compared with flying on along the old route (its remainder becomes a baseline).

#include <optional>
#include <string>

#include "riskplan/api/plan.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan::api {

/// Where a re-plan starts: `time_s` seconds into the mission trajectory named `trajectory` (the
/// route being flown, e.g. "planned" in the plan_mission.yaml that `plan --out` writes).
struct ReplanState {
  std::string trajectory;
  double time_s = 0.0;  ///< [s], in [0, the trajectory's duration)
};

/// The part of `trajectory` flown from `time_s` on: it starts at the state at that time (its
/// position, altitude and heading), the primitive under way shortened to what is left of it
/// and the later ones unchanged, so it ends where the trajectory ends. Throws InputError for a
/// time that is not finite or outside [0, duration) (naming both).
Trajectory remainder_after(const Trajectory& trajectory, double time_s);

/// The part of `trajectory` flown before `time_s`: the primitives up to the state at that time,
/// the one under way shortened to what has been flown of it (empty at time 0). Throws
/// InputError for a time that is not finite or outside [0, the trajectory's duration].
Trajectory flown_before(const Trajectory& trajectory, double time_s);

/// The budget a re-planned remainder must meet so that the whole flight meets `budget`, when
/// the part already flown carries `flown_fatalities_per_mission` (its exact risk by the plan's
/// evaluator): a per-mission budget less that risk (the flight's risk is the sum of its parts);
/// a per-flight-hour budget unchanged, a rate the remainder keeps on its own (the whole flight
/// then keeps it when the flown part did; `plan --from-state` reports the whole flight's rate).
/// Empty stays empty. Throws InputError naming both figures when the flown part alone reaches
/// the per-mission budget: no remainder can keep the flight within it.
std::optional<RiskBudget> remaining_budget(const std::optional<RiskBudget>& budget,
                                           double flown_fatalities_per_mission);

/// Where a re-plan starts: `from`, or, when less than the mission's planning.min_primitive_s is
/// left of the primitive under way, that primitive's end (or the end of the first later one
/// that leaves at least that much; the result is its own committed state). The planner flies no
/// primitive shorter
/// than that limit, so a remainder that began with the last 1.9 s of a primitive broke it: flying
/// on was refused and the coastal town's re-plan at 15 s found no route. The vehicle finishes the
/// primitive it flies. Throws InputError naming the mission for a trajectory it does not hold, a
/// time outside it, and a route that ends within min_primitive_s of the time (nothing to re-plan).
ReplanState committed_state(const Mission& mission, const ReplanState& from);

/// The mission re-posed at `from` (committed_state: it may start at the end of the primitive
/// under way): its planning start is the state of the trajectory at
/// from.time_s (position, altitude, heading), the goal and everything else unchanged, and the
/// remainder of that trajectory (remainder_after) is added first as trajectory
/// "<name> from <time> s", the time to 0.1 s (Mission::unused_trajectory_name: a mission
/// re-planned before may hold that name), so that `plan` compares the new route with flying on.
/// Its flown_before is the flight up to the state: the mission's own flown_before followed by
/// the trajectory's part before from.time_s (flown_before), so that a per-mission budget of a
/// chain of re-plans covers the whole flight. The altitude
/// layers are the ones the route was planned on (the mission's list; without one, the mission
/// start's altitude), plus the state's altitude when it lies between them (a refined route
/// climbs freely), since the lattice starts on a layer. Throws
/// InputError naming the trajectory when the mission has none of that name, for a time outside
/// it, when the mission has no goal, and for a mission with flown_before when the trajectory
/// does not start at the mission's start (it would not continue the flight).
Mission replan_mission(const Mission& mission, const ReplanState& from);

/// Plans from a state along the current route (committed_state): plan(replan_mission(mission,
/// from), request),
/// with the rest of the old route as the NLP's warm start (PlanRequest::warm_start, unless the
/// request sets one) and a per-mission risk budget (the request's or the mission's) reduced by
/// the exact risk of the flight up to the state (the re-posed mission's flown_before, by plan()),
/// so that the whole flight meets it: with a
/// solver, the answer is the better of the refined new lattice route and the refined old route
/// (with PlanRequest::repair_first: the refined old route alone when it beats the new lattice route
/// unrefined, which on the city crossing more than halves the time, tools/bench/replan_bench). The
/// mission may carry layers changed since the route was planned (a no-fly zone that appeared). The
/// lattice, its stencils and heuristic are built again for the new start (tools/bench/replan_bench
/// prints what that costs). Throws as replan_mission and plan.
PlanResult replan(const Mission& mission, const ReplanState& from, const PlanRequest& request = {});

}  // namespace riskplan::api
