#pragma once
// Lower bounds of the cost to go on a lattice (issue 14 part 3): the "relaxed lattice" heuristic
// of the lattice A*.
//
// The relaxation forgets heading, layer and airspeed: its vertices are the lattice points, and
// it has an edge from point p to p + delta for every displacement delta of some move. An edge
// (p, delta) stands for all the moves M(delta) with that displacement flown from any state at
// p, and costs no more than the cheapest of them:
//   LB(p, delta) = s [ min_{m in M(delta)} R_m(p) + lambda min_{m in M(delta)} T_m ],
// with T_m the move's duration and R_m(p) its risk from p: the sum of w_i grid(cell of p + d_i)
// over the stencil cells on the map plus the move's fixed risk (EdgeCostModel::linear_form),
// which is what the model charges whenever it allows the edge (a footprint partly off the map
// is charged its part on the map; a marked risk-map cell counts as +infinity). R_m(p) is
// +infinity where the move is never allowed: TrackConstraints forbids it (a track cell off the
// map or below the floor: no-fly zones, obstacles, terrain), or a stencil cell that alone holds
// more than the model's max_off_map_share of the weight lies off the map. So LB never exceeds
// an edge's cost. The dot products of every move at every point are computed at once as
// correlations in single precision; s = (1 - (cells + 2) 2^-22)(1 - 1e-9) absorbs their
// rounding (all terms are >= 0, so the relative error of a sum is at most its number of terms
// times 2^-24) and that of the double sums. Pricing time and risk by separate minima keeps the
// table independent of lambda and loosens it little: on the 5 km benchmark the bound at the
// start is 0.861 of the optimum, against 0.866 with the joint minimum.
//
// A backward Dijkstra from the points where paths may end (the seeds, each with a lower bound
// of what is still to pay there) then gives, per point, the least relaxed cost to go. Every
// path of lattice moves maps onto a relaxed path of no greater cost, so the value never
// overestimates: A* with it finds the same optimum as with any other admissible heuristic, and
// expands fewer states where the straight-line bound ignores the density a route flies over
// and the no-fly zones it must go around.
//
// The lambda-independent part (groups, min R per point and group) is computed once per object;
// cost_to_go() runs the Dijkstra for one goal and lambda.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "riskplan/optimizer/edge_cost.hpp"
#include "riskplan/optimizer/lattice.hpp"

namespace riskplan {

/// Which heuristic the lattice A* uses (all admissible: the same optimum, different effort).
enum class LatticeHeuristicKind {
  none,      ///< h = 0: Dijkstra
  distance,  ///< the straight-line bound of lattice_planner.hpp (issue 6)
  relaxed,   ///< the relaxed lattice of lattice_heuristic.hpp (issue 14), at least the distance
};

/// "none", "distance", "relaxed".
std::string_view to_string(LatticeHeuristicKind kind);

/// A lattice point where a path may end (LatticeHeuristic::point_index) and a lower bound of the
/// cost still to pay there (>= 0; 0 for a point in the goal region).
struct HeuristicSeed {
  std::size_t point = 0;
  double cost = 0.0;
};

/// The relaxed lattice of the file comment. Holds references to the lattice, constraints and
/// cost model, which must outlive it. Immutable; const methods are thread-safe.
class LatticeHeuristic {
 public:
  /// Default cap on table_entries(): 2^25 entries of 4 bytes (128 MiB).
  static constexpr std::size_t kDefaultMaxEntries = std::size_t{1} << 25;
  /// Groups the moves by displacement and computes min R for every point and group. Throws
  /// InputError when the cost model has no linear_form(), or when table_entries() exceeds
  /// `max_entries`.
  LatticeHeuristic(const Lattice& lattice, const TrackConstraints& constraints,
                   const EdgeCostModel& cost, std::size_t max_entries = kDefaultMaxEntries);
  /// Size of the table of a lattice: lattice points x distinct move displacements (4 bytes
  /// each).
  static std::size_t table_entries(const Lattice& lattice);

  /// Number of lattice points (the relaxation's vertices).
  std::size_t point_count() const { return point_count_; }
  /// Number of distinct move displacements (edges per point).
  std::size_t group_count() const { return groups_.size(); }
  /// (north - north_min) * (east points) + (east - east_min): the point of a lattice state. The
  /// state must be in the lattice.
  std::size_t point_index(const LatticeState& state) const;
  /// The relaxation's edge from point `point` along the displacement (d_north, d_east) (lattice
  /// steps): LB(p, delta) of the file comment for `lambda_per_s` [fatalities per mission], or
  /// +infinity when the relaxation has no such edge (the target is off the lattice, or a track
  /// cell every move shares is blocked). Throws InputError for a point out of range or a
  /// displacement no move has.
  double edge_bound(std::size_t point, int d_north, int d_east, double lambda_per_s) const;
  /// The lower bound of the cost to go from every point [fatalities per mission] for edges
  /// costing risk + lambda_per_s * duration: +infinity where no relaxed path reaches a seed.
  /// Throws InputError for a seed point out of range or a negative/NaN seed cost or lambda.
  std::vector<double> cost_to_go(const std::vector<HeuristicSeed>& seeds,
                                 double lambda_per_s) const;

 private:
  struct Group {
    int d_north = 0;
    int d_east = 0;
    std::vector<std::size_t> moves;
    std::ptrdiff_t point_offset = 0;  // point index of p + delta minus that of p
  };
  const Lattice* lattice_;
  const EdgeCostModel* cost_;
  std::size_t point_count_ = 0;
  std::size_t east_points_ = 0;
  std::vector<Group> groups_;
  std::vector<double> min_duration_s_;  // per group
  double shrink_ = 1.0;                 // s of the file comment
  // min R of the edge (q - delta_g) -> q at [q * groups + g], rounded down: +infinity when there
  // is no such edge.
  std::vector<float> bound_in_;
};

}  // namespace riskplan
