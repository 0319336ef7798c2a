#pragma once
// Lower bounds of the cost to go on a lattice (issue 14 part 3): the "relaxed lattice" heuristic
// of the lattice A*.
//
// The relaxation forgets altitude layer and airspeed: its vertices are the pairs (lattice
// point, heading), and it has an edge from (p, k) to (p + delta, k') for every move that flies
// from heading k by the displacement delta to heading k'. That edge stands for the moves
// M = M(k, delta, k') of every layer and airspeed flown from p, and costs no more than the
// cheapest of them:
//   LB(p, M) = s [ min_{m in M} R_m(p) + lambda min_{m in M} T_m ],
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
// table independent of lambda and loosens it little (over points alone, on the benchmark, 0.861
// of the optimum at the start against 0.866 with the joint minimum, which depends on lambda).
//
// (Hover turns join the headings of a point at cost 0.) Keeping the heading matters: a state
// heading away from the goal must turn, which a bound over points alone cannot see. On
// lattice_bench the bound at the start is 0.93 of the optimum (points alone: 0.86; the
// straight-line bound of issue 6: 0.34), and the A* expands 41 thousand states (points alone:
// 221 thousand; straight line: 1.49 million).
//
// A backward Dijkstra from the vertices where paths may end (the seeds, each with a lower bound
// of what is still to pay there) then gives, per vertex, the least relaxed cost to go. Every
// path of lattice moves maps onto a relaxed path of no greater cost, so the value never
// overestimates: A* with it finds the same optimum as with any other admissible heuristic, and
// expands fewer states where the straight-line bound ignores the density a route flies over
// and the no-fly zones it must go around.
//
// The lambda-independent part (groups, min R per point and group) is computed once per object;
// cost_to_go() runs the Dijkstra for one goal and lambda.

#include <cstddef>
#include <cstdint>
#include <optional>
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

/// A vertex of the relaxation (a lattice point and heading, LatticeHeuristic::vertex_index)
/// where a path may end, and a lower bound of the cost still to pay there (>= 0; 0 in the goal
/// region).
struct HeuristicSeed {
  std::size_t vertex = 0;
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

  /// Number of lattice points.
  std::size_t point_count() const { return point_count_; }
  /// Number of the relaxation's vertices: lattice points x headings.
  std::size_t vertex_count() const { return point_count_ * heading_count_; }
  /// Number of move groups (start heading, displacement, end heading): edges per point.
  std::size_t group_count() const { return groups_.size(); }
  /// (north - north_min) * (east points) + (east - east_min): the point of a lattice state.
  /// Throws InputError for a state outside the lattice.
  std::size_t point_index(const LatticeState& state) const;
  /// point_index(state) * headings + heading: the relaxation's vertex of a lattice state.
  std::size_t vertex_index(const LatticeState& state) const;
  /// The relaxation's edge from (point, start_heading) along the displacement (d_north, d_east)
  /// (lattice steps) to end_heading: LB of the file comment for `lambda_per_s` [fatalities per
  /// mission], or +infinity when the relaxation has no such edge (the target is off the lattice,
  /// or no move of the group is ever allowed there). Throws InputError for a point out of range
  /// or a (heading, displacement, heading) that no move has.
  double edge_bound(std::size_t point, unsigned start_heading, int d_north, int d_east,
                    unsigned end_heading, double lambda_per_s) const;
  /// The lower bound of the cost to go from every vertex (vertex_index) [fatalities per
  /// mission] for edges costing risk + lambda_per_s * duration: +infinity where no relaxed path
  /// reaches a seed. With `start`, the Dijkstra stops once it has settled every vertex up to
  /// settle_factor times the start's cost K: the vertices left get the cost D > settle_factor K
  /// at which it stopped (they all cost at least that; the bound stays consistent), which an A*
  /// from the start whose heuristic is within 1 / settle_factor of the optimum never needs
  /// more precisely. Throws InputError for a seed or start vertex out of range, a negative/NaN
  /// seed cost or lambda, or settle_factor < 1.
  std::vector<double> cost_to_go(const std::vector<HeuristicSeed>& seeds, double lambda_per_s,
                                 std::optional<std::size_t> start = std::nullopt,
                                 double settle_factor = 1.5) const;

 private:
  struct Group {
    unsigned start_heading = 0;
    unsigned end_heading = 0;
    int d_north = 0;
    int d_east = 0;
    std::vector<std::size_t> moves;
    std::ptrdiff_t point_offset = 0;  // point index of p + delta minus that of p
  };
  const Lattice* lattice_;
  const EdgeCostModel* cost_;
  std::size_t point_count_ = 0;
  std::size_t east_points_ = 0;
  unsigned heading_count_ = 1;
  std::vector<Group> groups_;             // by end heading
  std::vector<std::size_t> group_begin_;  // groups ending at heading k: [begin[k], begin[k+1])
  std::vector<unsigned char> hover_;      // [to * headings + from]: a hover turn joins them
  std::vector<double> min_duration_s_;    // per group
  double shrink_ = 1.0;                   // s of the file comment
  // min R of the edge of group g into point q (from q - delta_g), rounded down, at slot(q, g):
  // the edges into one vertex (q, k) are consecutive, and those of neighbouring points with the
  // same heading are near; +infinity when there is no such edge.
  std::vector<float> bound_in_;
  std::size_t slot(std::size_t q, std::size_t g) const {
    const std::size_t begin = group_begin_[groups_[g].end_heading];
    const std::size_t width = group_begin_[groups_[g].end_heading + 1] - begin;
    return begin * point_count_ + q * width + (g - begin);
  }
};

}  // namespace riskplan
