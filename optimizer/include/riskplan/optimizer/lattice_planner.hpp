#pragma once
// A* over the implicit lattice graph (Boost.Graph astar_search_no_init_tree, whose queue holds
// (f, state) pairs, with its distance map on pages of search nodes indexed by state number:
// states are generated when first reached, never listed up front; stale queue entries are
// skipped and expanded states are final, the heuristics being consistent).
//
// Edge cost = risk of the move (EdgeCostModel) [fatalities per mission] + lambda * flight time
// [s]; lambda = 0 gives the minimum-risk path. Heuristics (all admissible, so every one finds
// the same optimal cost; LatticePlannerOptions::heuristic):
//  - distance: h(s) = d(s) * (r_min + lambda / V_top), d(s) = horizontal distance from the
//    state's point to the goal point minus the position tolerance (>= 0), r_min =
//    EdgeCostModel::min_risk_per_m() (no move has less risk per metre of ground track), V_top =
//    the library's top ground speed (no move covers ground faster). Every path to the goal
//    region covers at least d(s) of ground, so h never overestimates.
//  - relaxed (default): the larger of the distance bound and the relaxed lattice's cost to go
//    (lattice_heuristic.hpp: a backward Dijkstra over (lattice point, heading) pairs with lower
//    bounds of the edge costs from the local density, around no-fly zones and obstacles),
//    computed once per plan().
//  - none: h = 0 (Dijkstra; for tests).
// Edges are costed from contiguous per-move offset tables (the cost model's linear_form and the
// constraints' floor; bounds checks only where a move's cells may leave the map), bit for bit as
// EdgeCostModel::risk and TrackConstraints::allowed; a model without a linear form through
// those calls.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/optimizer/edge_cost.hpp"
#include "riskplan/optimizer/lattice.hpp"
#include "riskplan/optimizer/lattice_heuristic.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {

namespace detail {
class LatticeSearch;  // the A* of lattice_planner.cpp
}

/// Where the search ends: within the position tolerance horizontally, the altitude tolerance
/// vertically and, if given, the heading tolerance of the goal pose.
struct LatticeGoal {
  Pose pose;
  double position_tolerance_m = 25.0;           ///< horizontal [m], >= 0
  double altitude_tolerance_m = 5.0;            ///< [m], >= 0
  std::optional<double> heading_tolerance_rad;  ///< absent: any heading; else in [0, pi]
  void validate() const;                        ///< Throws InputError naming the field.
};

/// Search settings.
struct LatticePlannerOptions {
  double lambda_per_s = 0.0;  ///< weight of flight time [fatalities per mission per s], >= 0
  /// Airspeed at the start [m/s] (the lattice airspeed nearest it is flown first); absent: the
  /// vehicle's cruise speed.
  std::optional<double> start_airspeed_mps;
  std::size_t max_expansions = 20'000'000;  ///< states expanded before giving up, >= 1
  /// The A* heuristic (see the file comment); relaxed falls back to distance for a cost model
  /// without a linear form or a lattice too large for its table (LatticePlan::heuristic says).
  LatticeHeuristicKind heuristic = LatticeHeuristicKind::relaxed;
  /// Weighted A*: f = g + weight * h, >= 1. Above 1 the plan may cost up to `weight` times the
  /// optimum (LatticePlan::suboptimality_bound) and is found with fewer expansions; 1 (the
  /// default) is optimal.
  double heuristic_weight = 1.0;
  /// Anytime weighted A* (for re-planning under an expansion budget; empty, the default: off):
  /// one search per weight, in order (each >= 1, decreasing), each pruned by the best plan so
  /// far, all within max_expansions together; plan() returns the best plan found and the
  /// smallest bound proven (LatticePlan::suboptimality_bound, LatticePlan::anytime).
  /// heuristic_weight is then unused. A last weight of 1 makes the final plan optimal when the
  /// budget allows it.
  std::vector<double> anytime_weights;
  /// Called every kCheckpointExpansions expansions of the search (empty: never). It may throw
  /// to stop planning (a ground station's or Python's cancel): the exception leaves plan() as
  /// it is, nothing is returned.
  std::function<void()> checkpoint;
  static constexpr std::size_t kCheckpointExpansions = 4096;
  void validate() const;  ///< Throws InputError naming the field.
};

enum class LatticeStatus {
  found,          ///< a path reaches the goal
  no_path,        ///< the goal region is unreachable (or max_expansions was hit; see message)
  start_blocked,  ///< the start is not a lattice state, or violates a hard constraint
  goal_blocked,   ///< every lattice state in the goal region violates a hard constraint
};

/// "found", "no_path", "start_blocked", "goal_blocked".
std::string_view to_string(LatticeStatus status);

/// One edge out of a state.
struct LatticeSuccessor {
  std::size_t move = 0;  ///< index into the library's moves
  LatticeState target;
  double risk_per_mission = 0.0;
  double cost = 0.0;            ///< risk + lambda * duration
  std::uint64_t target_id = 0;  ///< Lattice::id(target)
};

/// One search of an anytime plan (LatticePlannerOptions::anytime_weights).
struct AnytimeStep {
  double weight = 1.0;
  double cost = 0.0;  ///< of the plan it found (+infinity: none cheaper than the one before)
  std::size_t expanded = 0;
};

/// The planner's answer.
struct LatticePlan {
  LatticeStatus status = LatticeStatus::no_path;
  std::string message;    ///< for anything but found: what blocks (constraint, cell, position)
  Trajectory trajectory;  ///< the path's primitives from the start pose (empty if none)
  /// Primitives from an off-lattice start heading to the first lattice state (empty when the
  /// start is a lattice pose); they begin `trajectory`.
  std::vector<Primitive> start_connector;
  /// Primitives from the last lattice state to the exact goal pose when no lattice state lies
  /// within the goal tolerances (empty otherwise); they end `trajectory`.
  std::vector<Primitive> goal_connector;
  std::vector<std::size_t> moves;    ///< the moves flown, in order
  std::vector<LatticeState> states;  ///< first lattice state, then the state after each move
  double cost = 0.0;                 ///< sum of edge costs
  double risk_per_mission = 0.0;     ///< sum of the edges' risks [fatalities per mission]
  double duration_s = 0.0;
  double length_m = 0.0;      ///< ground track [m]
  std::size_t expanded = 0;   ///< states taken off the open list
  std::size_t generated = 0;  ///< edges costed
  /// The heuristic the search used (the relaxed one falls back to distance, see options).
  LatticeHeuristicKind heuristic = LatticeHeuristicKind::distance;
  double heuristic_weight = 1.0;  ///< the options' weight
  /// cost <= suboptimality_bound * (optimal cost): the smaller of the heuristic weight (of the
  /// last anytime search that finished) and cost / lower_bound; 1 for an optimal search.
  double suboptimality_bound = 1.0;
  std::vector<AnytimeStep> anytime;  ///< the anytime searches made (empty when off)
  /// The (unweighted) heuristic at the first lattice state plus the start connector's cost: a
  /// lower bound of the optimal cost (0 when the search did not start).
  double lower_bound = 0.0;
  double heuristic_seconds = 0.0;  ///< wall time of the heuristic's table (in seconds)
  double seconds = 0.0;            ///< wall time of plan()
  std::string report;              ///< one human line
};

/// A* planner. Holds references to the lattice, constraints and cost model, which must outlive
/// it. Immutable; plan() is const and thread-safe (all search state is local).
class LatticePlanner {
 public:
  /// Throws InputError for invalid options. The constraints and cost model must be built on
  /// the same lattice. For the relaxed heuristic, `heuristic` may pass the relaxed lattice of
  /// the same lattice, constraints and cost model (shared by planners that differ only in their
  /// options); without it the planner builds one.
  LatticePlanner(const Lattice& lattice, const TrackConstraints& constraints,
                 const EdgeCostModel& cost, const LatticePlannerOptions& options = {},
                 std::shared_ptr<const LatticeHeuristic> heuristic = nullptr);

  /// Plans from `start` (its position within 1e-6 m of a lattice point and 1e-6 m of a layer,
  /// otherwise start_blocked saying so; any heading: an off-lattice heading is connected to the
  /// lattice by PrimitiveLibrary::start_connector) to the goal region. When no lattice state lies
  /// within the goal's tolerances, the lattice states near the goal are connected to its exact
  /// pose by PrimitiveLibrary::goal_connector. Throws InputError for an invalid goal. Never
  /// throws for a blocked or unreachable goal: the status and message say why.
  LatticePlan plan(const Pose& start, const LatticeGoal& goal) const;

  /// The allowed edges out of a state, with their costs (what A* expands; exposed for tests).
  std::vector<LatticeSuccessor> successors(const LatticeState& state) const;
  /// The same into `out` (cleared first), reusing its storage.
  void successors(const LatticeState& state, std::vector<LatticeSuccessor>& out) const;
  /// The heuristic h(s) of options().heuristic (unweighted). For the relaxed one this builds
  /// its table for the goal (a Dijkstra over the lattice points); for many states use
  /// heuristic_table().
  double heuristic(const LatticeState& state, const LatticeGoal& goal) const;
  /// h of the relaxed heuristic per (point, heading) (LatticeHeuristic::vertex_index), already the
  /// larger of it and the distance bound; empty when the planner uses another heuristic.
  std::vector<double> heuristic_table(const LatticeGoal& goal) const;
  /// The distance bound of the file comment.
  double distance_heuristic(const LatticeState& state, const LatticeGoal& goal) const;
  /// The heuristic the planner uses (relaxed falls back to distance, see the options).
  LatticeHeuristicKind heuristic_kind() const;
  /// True when the state lies in the goal region.
  bool is_goal(const LatticeState& state, const LatticeGoal& goal) const;

  const Lattice& lattice() const { return *lattice_; }
  const LatticePlannerOptions& options() const { return options_; }
  const TrackConstraints& constraints() const { return *constraints_; }
  const EdgeCostModel& cost_model() const { return *cost_; }
  /// Distance from the goal within which lattice states try a goal connector [m].
  double goal_connect_radius_m() const;

 private:
  friend class detail::LatticeSearch;
  struct Kernel;  // per-move offset tables of the edge fast path (lattice_planner.cpp)
  // The allowed edges out of `state` (number `id`) whose target `skip(target id)` does not
  // exclude, as emit(move, target state, target id, risk, cost) (lattice_planner.cpp).
  template <typename Skip, typename Emit>
  void expand(const LatticeState& state, std::uint64_t id, const Skip& skip,
              const Emit& emit) const;
  std::vector<HeuristicSeed> seeds(const LatticeGoal& goal, bool connectors) const;
  std::vector<double> table_for(const LatticeGoal& goal, bool connectors,
                                std::optional<LatticeState> start = std::nullopt) const;
  const Lattice* lattice_;
  const TrackConstraints* constraints_;
  const EdgeCostModel* cost_;
  LatticePlannerOptions options_;
  std::shared_ptr<const LatticeHeuristic> relaxed_;
  std::shared_ptr<const Kernel> kernel_;
};

}  // namespace riskplan
