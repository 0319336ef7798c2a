#include "riskplan/optimizer/lattice_planner.hpp"

#include <algorithm>
#include <boost/graph/astar_search.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {

namespace detail {
// The search's access to LatticePlanner::expand.
class LatticeSearch {
 public:
  template <typename Skip, typename Emit>
  static void expand(const LatticePlanner& planner, const LatticeState& state, std::uint64_t id,
                     const Skip& skip, const Emit& emit) {
    planner.expand(state, id, skip, emit);
  }
};
}  // namespace detail

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Goal tests on lattice points allow for the rounding of positions computed from indices.
constexpr double kGoalSlack = 1e-9;

using Vertex = std::uint64_t;

struct Edge {
  Vertex source = 0;
  Vertex target = 0;
  std::size_t move = 0;
  double cost = 0.0;
  std::size_t vertex = 0;  // the target's vertex in the relaxation (point * headings + heading)
  bool operator==(const Edge&) const = default;
};

// The target of the edge last relaxed and its vertex in the relaxation: astar_search_no_init_tree
// asks for h(target) right after edge_relaxed, so the heuristic finds it here instead of
// dividing the state number.
struct LastRelaxed {
  Vertex vertex = std::numeric_limits<Vertex>::max();
  std::size_t relaxed = 0;
};

// A goal connector found for a lattice state (the edge into the virtual goal vertex).
struct GoalLink {
  std::vector<Primitive> primitives;
  double risk = 0.0;
};

// Edges from lattice states near the goal into one virtual goal vertex, when no lattice state
// lies within the goal tolerances (issue 11 part 8: any goal pose). Computed on first
// expansion and kept for the path's reconstruction.
struct GoalConnectors {
  bool enabled = false;
  Vertex goal_vertex = 0;
  const LatticeGoal* goal = nullptr;
  double radius_m = 0.0;
  std::map<Vertex, GoalLink> links;
};

// Search data of one state. A state never seen reads as {inf, not expanded}: what
// astar_search would have written into every vertex up front.
// The predecessor is not stored: the move that reached a state determines where it came from.
struct Node {
  double g = kInf;         // cost from the start
  std::uint16_t move = 0;  // the move of the best known edge into this state
  bool expanded = false;   // expanded at its current g (see Visitor)
};

// Nodes by state number, in pages of 1024 consecutive states allocated when one of them is
// first written: a lookup is two loads, without hashing or probing, and the states of one
// lattice point and of its east-west neighbours (consecutive numbers, see Lattice::id) share
// pages. Memory grows with the region the search touches, not with the lattice.
class NodeTable {
 public:
  explicit NodeTable(std::uint64_t vertex_count) : pages_((vertex_count >> kBits) + 1) {}
  const Node& find(Vertex k) const {
    const auto& page = pages_[k >> kBits];
    return page ? page[k & kMask] : kNever;
  }
  Node& at(Vertex k) {
    auto& page = pages_[k >> kBits];
    if (!page) {
      page = std::make_unique<Node[]>(std::size_t{1} << kBits);
      ++page_count_;
    }
    return page[k & kMask];
  }
  /// Bytes of the pages allocated.
  std::size_t bytes() const { return page_count_ * (sizeof(Node) << kBits); }

 private:
  static constexpr unsigned kBits = 10;
  static constexpr Vertex kMask = (Vertex{1} << kBits) - 1;
  static inline const Node kNever{};
  std::vector<std::unique_ptr<Node[]>> pages_;
  std::size_t page_count_ = 0;
};

// The implicit lattice graph: out_edges() generates a vertex's allowed edges into a buffer when
// asked. Boost's breadth_first_visit walks one vertex's out-edges completely before it asks for
// the next vertex's, so one buffer suffices. One graph per plan() call.
class SearchGraph {
 public:
  using vertex_descriptor = Vertex;
  using edge_descriptor = Edge;
  using directed_category = boost::directed_tag;
  using edge_parallel_category = boost::allow_parallel_edge_tag;
  using traversal_category = boost::incidence_graph_tag;
  using out_edge_iterator = std::vector<Edge>::const_iterator;
  using degree_size_type = std::size_t;
  static Vertex null_vertex() { return std::numeric_limits<Vertex>::max(); }

  SearchGraph(const LatticePlanner& planner, GoalConnectors& connectors, const NodeTable& table)
      : planner_(&planner),
        connectors_(&connectors),
        table_(&table),
        east_points_(static_cast<std::size_t>(planner.lattice().east_max() -
                                              planner.lattice().east_min() + 1)),
        headings_(planner.lattice().library().heading_count()) {}

  std::pair<out_edge_iterator, out_edge_iterator> out_edges(Vertex u) const {
    const Lattice& lat = planner_->lattice();
    buffer_.clear();
    if (u == skip_ || (connectors_->enabled && u == connectors_->goal_vertex)) {
      skip_ = null_vertex();
      return {buffer_.cbegin(), buffer_.cend()};
    }
    const LatticeState state = lat.state(u);
    // An expanded state is final: the heuristics are consistent (h(s) <= c(s, t) + h(t)), so
    // no later path reaches it cheaper, and its edge is not even costed.
    detail::LatticeSearch::expand(
        *planner_, state, u, [this](Vertex t) { return table_->find(t).expanded; },
        [&](std::size_t m, const LatticeState& ts, Vertex t, double, double cost) {
          buffer_.push_back({u, t, m, cost,
                             (static_cast<std::size_t>(ts.north - lat.north_min()) * east_points_ +
                              static_cast<std::size_t>(ts.east - lat.east_min())) *
                                     headings_ +
                                 ts.heading});
        });
    if (connectors_->enabled)
      add_goal_edge(u, state);
    generated_ += buffer_.size();
    return {buffer_.cbegin(), buffer_.cend()};
  }
  std::size_t generated() const { return generated_; }
  /// The next out_edges(u) call returns no edges (a stale queue entry, see Visitor).
  void skip(Vertex u) const { skip_ = u; }

 private:
  void add_goal_edge(Vertex u, const LatticeState& state) const {
    const Lattice& lat = planner_->lattice();
    const PrimitiveLibrary& lib = lat.library();
    const LatticeGoal& goal = *connectors_->goal;
    const Vec2 target = goal.pose.position_ned_m.head<2>() - lat.position_ne(state);
    if (target.norm() > connectors_->radius_m)
      return;
    if (std::abs(lib.layer_altitude_m(state.layer) + goal.pose.position_ned_m.z()) >
        goal.altitude_tolerance_m + kGoalSlack)
      return;
    auto c = lib.goal_connector(state.heading, state.layer, state.speed, target,
                                goal.pose.heading_rad, goal.heading_tolerance_rad);
    if (!c)
      return;
    const Trajectory relative(
        Pose{Vec3(0.0, 0.0, -lib.layer_altitude_m(state.layer)), lib.heading_rad(state.heading)},
        c->primitives);
    if (planner_->constraints().path_blocked(state, relative))
      return;
    const auto risk = planner_->cost_model().path_risk(state, relative);
    if (!risk)
      return;
    const double cost = *risk + planner_->options().lambda_per_s * c->duration_s;
    connectors_->links[u] = GoalLink{std::move(c->primitives), *risk};
    buffer_.push_back({u, connectors_->goal_vertex, std::numeric_limits<std::size_t>::max(), cost});
  }

  const LatticePlanner* planner_;
  GoalConnectors* connectors_;
  const NodeTable* table_;
  std::size_t east_points_;
  std::size_t headings_;
  mutable std::vector<Edge> buffer_;
  mutable std::size_t generated_ = 0;
  mutable Vertex skip_ = null_vertex();
};

std::pair<SearchGraph::out_edge_iterator, SearchGraph::out_edge_iterator> out_edges(
    Vertex u, const SearchGraph& g) {
  return g.out_edges(u);
}
Vertex source(const Edge& e, const SearchGraph&) {
  return e.source;
}
Vertex target(const Edge& e, const SearchGraph&) {
  return e.target;
}

// The distance map of the search (g per state).
struct DistMap {
  using key_type = Vertex;
  using value_type = double;
  using reference = double;
  using category = boost::read_write_property_map_tag;
  NodeTable* table;
};
double get(const DistMap& m, Vertex k) {
  return m.table->find(k).g;
}
void put(const DistMap& m, Vertex k, double v) {
  m.table->at(k).g = v;
}

// The cost (f = g + h) map: astar_search_no_init_tree keeps f in its queue entries and reads the
// map only for the start.
struct StartCost {
  using key_type = Vertex;
  using value_type = double;
  using reference = double;
  using category = boost::read_write_property_map_tag;
  double start_f = 0.0;
};
double get(const StartCost& m, Vertex) {
  return m.start_f;
}
void put(const StartCost&, Vertex, double) {}

struct EdgeWeight {
  using key_type = Edge;
  using value_type = double;
  using reference = double;
  using category = boost::readable_property_map_tag;
};
double get(const EdgeWeight&, const Edge& e) {
  return e.cost;
}

// h(v) * weight: from the relaxed table per (lattice point, heading), the distance bound, or 0.
struct Heuristic : boost::astar_heuristic<SearchGraph, double> {
  const LatticePlanner* planner;
  const LatticeGoal* goal;
  const GoalConnectors* connectors;
  LatticeHeuristicKind kind = LatticeHeuristicKind::distance;
  const std::vector<double>* table = nullptr;  // relaxed: h per (point, heading)
  std::uint64_t per_point = 1;                 // states per lattice point (Lattice::id)
  std::uint64_t headings = 1;
  double weight = 1.0;
  const LastRelaxed* last = nullptr;
  double unweighted(Vertex v) const {
    if (connectors->enabled && v == connectors->goal_vertex)
      return 0.0;
    switch (kind) {
      case LatticeHeuristicKind::none:
        return 0.0;
      case LatticeHeuristicKind::relaxed:
        // State number = point * per_point + (...) * headings + heading (Lattice::id).
        return (*table)[v == last->vertex
                            ? last->relaxed
                            : static_cast<std::size_t>(v / per_point * headings + v % headings)];
      case LatticeHeuristicKind::distance:
        break;
    }
    return planner->distance_heuristic(planner->lattice().state(v), *goal);
  }
  double operator()(Vertex v) const { return weight * unweighted(v); }
};

struct FoundGoal {
  Vertex vertex;
};
struct LimitReached {};

// astar_search_no_init_tree queues a state again each time its g falls and never removes the
// older entries. A popped state that is already expanded is such an entry: the visitor tells
// the graph to give it no out-edges and does not count it. Expanded states are final (the graph
// does not even cost edges into them): the heuristics are consistent, so A* never finds a
// cheaper path to an expanded state, and weighted A* without re-expansions still costs at most
// weight times the optimum (Likhachev, Gordon and Thrun, ARA*, NIPS 2003).
struct Visitor : boost::default_astar_visitor {
  const LatticePlanner* planner;
  const LatticeGoal* goal;
  NodeTable* table;
  const SearchGraph* graph;
  std::size_t* expanded;
  std::size_t max_expansions;
  const GoalConnectors* connectors;
  Vertex* goal_source;
  LastRelaxed* last;
  const Heuristic* heuristic;
  const std::function<void()>* checkpoint = nullptr;
  double incumbent = kInf;  // anytime search: cost of the best plan so far

  void examine_vertex(Vertex u, const SearchGraph&) const {
    Node& n = table->at(u);
    if (n.expanded) {
      graph->skip(u);
      return;
    }
    // No path through u can beat the incumbent; a cheaper path to u queues it again.
    if (incumbent < kInf && n.g + heuristic->unweighted(u) >= incumbent) {
      graph->skip(u);
      return;
    }
    n.expanded = true;
    ++*expanded;
    if (*checkpoint && *expanded % LatticePlannerOptions::kCheckpointExpansions == 0)
      (*checkpoint)();
    if (connectors->enabled) {
      if (u == connectors->goal_vertex)
        throw FoundGoal{u};
    } else if (planner->is_goal(planner->lattice().state(u), *goal)) {
      throw FoundGoal{u};
    }
    if (*expanded >= max_expansions)
      throw LimitReached{};
  }
  void edge_relaxed(const Edge& e, const SearchGraph&) const {
    last->vertex = e.target;
    last->relaxed = e.vertex;
    Node& n = table->at(e.target);
    n.expanded = false;
    if (connectors->enabled && e.target == connectors->goal_vertex) {
      *goal_source = e.source;
      return;
    }
    n.move = static_cast<std::uint16_t>(e.move);
  }
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

std::string_view to_string(LatticeStatus status) {
  switch (status) {
    case LatticeStatus::found:
      return "found";
    case LatticeStatus::no_path:
      return "no_path";
    case LatticeStatus::start_blocked:
      return "start_blocked";
    case LatticeStatus::goal_blocked:
      return "goal_blocked";
  }
  return "unknown";
}

void LatticeGoal::validate() const {
  require_finite(pose.position_ned_m.x(), "goal north_m");
  require_finite(pose.position_ned_m.y(), "goal east_m");
  require_finite(pose.position_ned_m.z(), "goal down_m");
  require_finite(pose.heading_rad, "goal heading_rad");
  require_non_negative(position_tolerance_m, "goal position_tolerance_m");
  require_non_negative(altitude_tolerance_m, "goal altitude_tolerance_m");
  if (heading_tolerance_rad && !(*heading_tolerance_rad >= 0.0 && *heading_tolerance_rad <= kPi)) {
    throw InputError("goal heading_tolerance_rad must be in [0, pi], got " +
                     format_exact(*heading_tolerance_rad));
  }
}

void LatticePlannerOptions::validate() const {
  require_non_negative(lambda_per_s, "planner lambda_per_s");
  if (max_expansions < 1)
    throw InputError("planner max_expansions must be >= 1, got 0");
  if (!(heuristic_weight >= 1.0) || !std::isfinite(heuristic_weight)) {
    throw InputError("planner heuristic_weight must be a finite number >= 1, got " +
                     format_exact(heuristic_weight));
  }
  for (std::size_t i = 0; i < anytime_weights.size(); ++i) {
    const double w = anytime_weights[i];
    if (!(w >= 1.0) || !std::isfinite(w) || (i > 0 && w > anytime_weights[i - 1])) {
      throw InputError("planner anytime_weights must be finite, >= 1 and non-increasing; entry " +
                       std::to_string(i) + " is " + format_exact(w));
    }
  }
}

// Per move: where its track and stencil cells lie relative to its start cell, as offsets into
// the row-major map, in contiguous arrays (the stencil in the cost model's order, so that the
// dot product adds the same terms in the same order as EdgeCostModel::risk).
struct LatticePlanner::Kernel {
  struct Move {
    std::uint32_t track_begin = 0, track_end = 0;
    std::uint32_t stencil_begin = 0, stencil_end = 0;
    long row_lo = 0, row_hi = 0, col_lo = 0, col_hi = 0;  // box of all its cells
    std::int64_t id_delta = 0;                            // id(target) - id(start)
    double fixed_risk = 0.0;
    double total_weight = 0.0;   // sum of the stencil weights, in stencil order
    double max_off_share = 1.0;  // LinearStencilForm::max_off_map_share
  };
  std::vector<Move> moves;
  std::vector<std::ptrdiff_t> track_offset;
  std::vector<int> track_row, track_col;  // the same cells as (row, column) offsets
  std::vector<double> track_altitude_m;   // TrackCell::min_altitude_m
  std::vector<double> track_top_m;        // TrackCell::max_altitude_m
  std::vector<std::ptrdiff_t> stencil_offset;
  std::vector<int> stencil_row, stencil_col;
  std::vector<double> stencil_weight;
  const double* grid = nullptr;
  const double* floor = nullptr;
  const double* ceiling = nullptr;
  bool negative_forbids = false;
  long rows = 0;
  long cols = 0;
};

LatticePlanner::LatticePlanner(const Lattice& lattice, const TrackConstraints& constraints,
                               const EdgeCostModel& cost, const LatticePlannerOptions& options,
                               std::shared_ptr<const LatticeHeuristic> heuristic)
    : lattice_(&lattice),
      constraints_(&constraints),
      cost_(&cost),
      options_(options),
      relaxed_(std::move(heuristic)) {
  options_.validate();
  // The search stores move indices in 16 bits.
  const PrimitiveLibrary& lib = lattice.library();
  if (lib.moves().size() > std::numeric_limits<std::uint16_t>::max()) {
    throw InputError("lattice planner: the library has " + std::to_string(lib.moves().size()) +
                     " moves, more than the 65535 supported");
  }
  const auto form = cost.linear_form();
  if (form && form->grid != nullptr && form->grid->geometry().same_as(lattice.map()) &&
      constraints.floor_m().size() == lattice.map().size() &&
      constraints.ceiling_m().size() == lattice.map().size()) {
    auto k = std::make_shared<Kernel>();
    k->grid = form->grid->values().data();
    k->floor = constraints.floor_m().data();
    k->ceiling = constraints.ceiling_m().data();
    k->negative_forbids = form->negative_forbids;
    k->rows = static_cast<long>(lattice.map().rows);
    k->cols = static_cast<long>(lattice.map().cols);
    const std::uint64_t per_point =
        static_cast<std::uint64_t>(lib.heading_count()) * lib.layer_count() * lib.speed_count();
    const std::int64_t east_points = lattice.east_max() - lattice.east_min() + 1;
    for (std::size_t m = 0; m < lib.moves().size(); ++m) {
      const LatticeMove& mv = lib.moves()[m];
      Kernel::Move km;
      auto widen = [&](int r, int c) {
        km.row_lo = std::min<long>(km.row_lo, r);
        km.row_hi = std::max<long>(km.row_hi, r);
        km.col_lo = std::min<long>(km.col_lo, c);
        km.col_hi = std::max<long>(km.col_hi, c);
      };
      km.track_begin = static_cast<std::uint32_t>(k->track_offset.size());
      for (const TrackCell& c : constraints.track_cells(m)) {
        widen(c.d_row, c.d_col);
        k->track_offset.push_back(static_cast<std::ptrdiff_t>(c.d_row) * k->cols + c.d_col);
        k->track_row.push_back(c.d_row);
        k->track_col.push_back(c.d_col);
        k->track_altitude_m.push_back(c.min_altitude_m);
        k->track_top_m.push_back(c.max_altitude_m);
      }
      km.track_end = static_cast<std::uint32_t>(k->track_offset.size());
      km.stencil_begin = static_cast<std::uint32_t>(k->stencil_offset.size());
      for (const StencilCell& c : cost.stencil(m)) {
        widen(c.d_row, c.d_col);
        k->stencil_offset.push_back(static_cast<std::ptrdiff_t>(c.d_row) * k->cols + c.d_col);
        k->stencil_row.push_back(c.d_row);
        k->stencil_col.push_back(c.d_col);
        k->stencil_weight.push_back(c.weight);
        km.total_weight += c.weight;
      }
      km.max_off_share = form->max_off_map_share.at(m);
      km.stencil_end = static_cast<std::uint32_t>(k->stencil_offset.size());
      // id = point * per_point + ((speed * layers + layer) * headings + heading) (Lattice::id).
      auto hl = [&](unsigned speed, unsigned layer, unsigned heading) {
        return static_cast<std::int64_t>(
            (static_cast<std::uint64_t>(speed) * lib.layer_count() + layer) * lib.heading_count() +
            heading);
      };
      km.id_delta = (static_cast<std::int64_t>(mv.d_north) * east_points + mv.d_east) *
                        static_cast<std::int64_t>(per_point) +
                    hl(mv.end_speed, mv.end_layer, mv.end_heading) -
                    hl(mv.start_speed, mv.start_layer, mv.start_heading);
      km.fixed_risk = form->fixed_risk.at(m);
      k->moves.push_back(km);
    }
    kernel_ = std::move(k);
  }
  if (options_.heuristic == LatticeHeuristicKind::relaxed && !relaxed_ && form &&
      LatticeHeuristic::table_entries(lattice) <= LatticeHeuristic::kDefaultMaxEntries)
    relaxed_ = std::make_shared<const LatticeHeuristic>(lattice, constraints, cost);
}

std::vector<LatticeSuccessor> LatticePlanner::successors(const LatticeState& state) const {
  std::vector<LatticeSuccessor> out;
  successors(state, out);
  return out;
}

template <typename Skip, typename Emit>
void LatticePlanner::expand(const LatticeState& state, std::uint64_t id, const Skip& skip,
                            const Emit& emit) const {
  const PrimitiveLibrary& lib = lattice_->library();
  const auto& moves = lib.moves();
  const auto [r0, c0] = lattice_->cell_of(state);
  const Kernel* k = kernel_.get();
  for (std::size_t m : lib.moves_from(state.heading, state.layer, state.speed)) {
    const LatticeMove& mv = moves[m];
    const LatticeState t{state.north + mv.d_north, state.east + mv.d_east, mv.end_heading,
                         mv.end_layer, mv.end_speed};
    if (t.north < lattice_->north_min() || t.north > lattice_->north_max() ||
        t.east < lattice_->east_min() || t.east > lattice_->east_max())
      continue;
    const Kernel::Move* km = k != nullptr ? &k->moves[m] : nullptr;
    const std::uint64_t target_id =
        km != nullptr ? static_cast<std::uint64_t>(static_cast<std::int64_t>(id) + km->id_delta)
                      : lattice_->id(t);
    if (skip(target_id))
      continue;
    double risk = 0.0;
    if (km != nullptr && r0 + km->row_lo >= 0 && r0 + km->row_hi < k->rows &&
        c0 + km->col_lo >= 0 && c0 + km->col_hi < k->cols) {
      // Every cell of the move lies on the map: TrackConstraints::allowed and the model's dot
      // product without bounds checks.
      const double* floor = k->floor + (r0 * k->cols + c0);
      const double* ceiling = k->ceiling + (r0 * k->cols + c0);
      bool allowed = true;
      for (std::uint32_t i = km->track_begin; i < km->track_end; ++i) {
        if (k->track_altitude_m[i] < floor[k->track_offset[i]] ||
            k->track_top_m[i] > ceiling[k->track_offset[i]]) {
          allowed = false;
          break;
        }
      }
      if (!allowed)
        continue;
      const double* grid = k->grid + (r0 * k->cols + c0);
      double sum = 0.0;
      for (std::uint32_t i = km->stencil_begin; i < km->stencil_end; ++i) {
        const double v = grid[k->stencil_offset[i]];
        if (k->negative_forbids && v < 0.0) {
          allowed = false;
          break;
        }
        sum += k->stencil_weight[i] * v;
      }
      if (!allowed)
        continue;
      risk = sum + km->fixed_risk;
    } else if (km != nullptr) {
      // Cells may lie off the map: the same with bounds checks, as TrackConstraints::allowed
      // (the whole track on the map) and EdgeCostModel::risk (the stencil's part on the map,
      // and no more than max_off_map_share of its weight off it).
      bool allowed = true;
      for (std::uint32_t i = km->track_begin; i < km->track_end && allowed; ++i) {
        const long r = r0 + k->track_row[i];
        const long c = c0 + k->track_col[i];
        allowed = r >= 0 && r < k->rows && c >= 0 && c < k->cols &&
                  !(k->track_altitude_m[i] < k->floor[r * k->cols + c]) &&
                  !(k->track_top_m[i] > k->ceiling[r * k->cols + c]);
      }
      if (!allowed)
        continue;
      double sum = 0.0;
      double off = 0.0;
      for (std::uint32_t i = km->stencil_begin; i < km->stencil_end; ++i) {
        const long r = r0 + k->stencil_row[i];
        const long c = c0 + k->stencil_col[i];
        if (r < 0 || r >= k->rows || c < 0 || c >= k->cols) {
          off += k->stencil_weight[i];
          continue;
        }
        const double v = k->grid[r * k->cols + c];
        if (k->negative_forbids && v < 0.0) {
          allowed = false;
          break;
        }
        sum += k->stencil_weight[i] * v;
      }
      const double off_share = km->total_weight > 0.0 ? off / km->total_weight : 0.0;
      if (!allowed || off_share > km->max_off_share)
        continue;
      risk = sum + km->fixed_risk;
    } else {
      if (!constraints_->allowed(state, m))
        continue;
      const auto r = cost_->risk(state, m);
      if (!r)
        continue;
      risk = *r;
    }
    emit(m, t, target_id, risk, risk + options_.lambda_per_s * mv.duration_s);
  }
}

void LatticePlanner::successors(const LatticeState& state,
                                std::vector<LatticeSuccessor>& out) const {
  out.clear();
  expand(
      state, lattice_->id(state), [](std::uint64_t) { return false; },
      [&](std::size_t m, const LatticeState& t, std::uint64_t target_id, double risk, double cost) {
        out.push_back({m, t, risk, cost, target_id});
      });
}

double LatticePlanner::distance_heuristic(const LatticeState& state,
                                          const LatticeGoal& goal) const {
  const Vec2 d = lattice_->position_ne(state) - goal.pose.position_ned_m.head<2>();
  const double remaining = std::max(0.0, d.norm() - goal.position_tolerance_m);
  // A library of hover moves only covers no ground: then only the start point can be reached
  // and the time term is zero rather than lambda / 0.
  const double top = lattice_->library().top_ground_speed_mps();
  const double rate = cost_->min_risk_per_m() + (top > 0.0 ? options_.lambda_per_s / top : 0.0);
  return remaining * rate;
}

LatticeHeuristicKind LatticePlanner::heuristic_kind() const {
  if (options_.heuristic == LatticeHeuristicKind::relaxed && !relaxed_)
    return LatticeHeuristicKind::distance;
  return options_.heuristic;
}

std::vector<HeuristicSeed> LatticePlanner::seeds(const LatticeGoal& goal, bool connectors) const {
  // (Point, heading) pairs where a path may end, with a lower bound of what is left to pay
  // there: 0 in the goal region (headings within the goal's tolerance); with goal connectors
  // (no lattice state in the goal region), every heading at the points from which a connector
  // is tried, at lambda times the connector's least flight time (it covers at least the
  // straight distance, at most at the top speed); its risk is >= 0.
  std::vector<HeuristicSeed> out;
  const PrimitiveLibrary& lib = lattice_->library();
  const double radius = connectors ? goal_connect_radius_m() : goal.position_tolerance_m;
  double top = lib.top_ground_speed_mps();
  for (double v : lib.airspeeds_mps())
    top = std::max(top, v);
  const Vec2 g = goal.pose.position_ned_m.head<2>();
  const double s = lib.spacing_m();
  const Vec2 rel = g - lattice_->origin_ne();
  const double r = radius / s + 1.0;
  const int n0 = std::max(lattice_->north_min(), static_cast<int>(std::floor(rel.x() / s - r)));
  const int n1 = std::min(lattice_->north_max(), static_cast<int>(std::ceil(rel.x() / s + r)));
  const int e0 = std::max(lattice_->east_min(), static_cast<int>(std::floor(rel.y() / s - r)));
  const int e1 = std::min(lattice_->east_max(), static_cast<int>(std::ceil(rel.y() / s + r)));
  for (int n = n0; n <= n1; ++n) {
    for (int e = e0; e <= e1; ++e) {
      const LatticeState st{n, e, 0, 0, 0};
      const double d = (lattice_->position_ne(st) - g).norm();
      if (d > radius + kGoalSlack)
        continue;
      const double cost =
          connectors && top > 0.0 ? options_.lambda_per_s * std::max(0.0, d) / top : 0.0;
      for (unsigned k = 0; k < lib.heading_count(); ++k) {
        if (!connectors && goal.heading_tolerance_rad &&
            std::abs(wrap_pi(lib.heading_rad(k) - goal.pose.heading_rad)) >
                *goal.heading_tolerance_rad + kGoalSlack)
          continue;
        out.push_back({relaxed_->vertex_index({n, e, k, 0, 0}), cost});
      }
    }
  }
  return out;
}

std::vector<double> LatticePlanner::table_for(const LatticeGoal& goal, bool connectors,
                                              std::optional<LatticeState> start) const {
  // From a start, the Dijkstra settles the vertices up to 1.5 times the start's bound (an A*
  // whose bound at the start is within 2/3 of the optimum needs no more), the rest get that.
  std::optional<std::size_t> from;
  if (start)
    from = relaxed_->vertex_index(*start);
  std::vector<double> h =
      relaxed_->cost_to_go(seeds(goal, connectors), options_.lambda_per_s, from, 1.5);
  // The larger of two admissible bounds is admissible.
  for (int n = lattice_->north_min(); n <= lattice_->north_max(); ++n) {
    for (int e = lattice_->east_min(); e <= lattice_->east_max(); ++e) {
      const LatticeState st{n, e, 0, 0, 0};
      const double distance = distance_heuristic(st, goal);
      const std::size_t v0 = relaxed_->vertex_index(st);
      for (unsigned k = 0; k < lattice_->library().heading_count(); ++k)
        h[v0 + k] = std::max(h[v0 + k], distance);
    }
  }
  return h;
}

bool LatticePlanner::is_goal(const LatticeState& state, const LatticeGoal& goal) const {
  const PrimitiveLibrary& lib = lattice_->library();
  const Vec2 d = lattice_->position_ne(state) - goal.pose.position_ned_m.head<2>();
  if (d.norm() > goal.position_tolerance_m + kGoalSlack)
    return false;
  const double dh = lib.layer_altitude_m(state.layer) + goal.pose.position_ned_m.z();
  if (std::abs(dh) > goal.altitude_tolerance_m + kGoalSlack)
    return false;
  if (goal.heading_tolerance_rad) {
    const double dchi = wrap_pi(lib.heading_rad(state.heading) - goal.pose.heading_rad);
    if (std::abs(dchi) > *goal.heading_tolerance_rad + kGoalSlack)
      return false;
  }
  return true;
}

namespace {

// Whether the goal region holds an unblocked lattice state; the message when it does not.
std::optional<std::string> goal_region_blocked(const LatticePlanner& planner,
                                               const TrackConstraints& constraints,
                                               const LatticeGoal& goal, bool& any) {
  const Lattice& lat = planner.lattice();
  const double s = lat.library().spacing_m();
  const Vec2 g = goal.pose.position_ned_m.head<2>() - lat.origin_ne();
  const double r = goal.position_tolerance_m / s + 1.0;
  const int n0 = std::max(lat.north_min(), static_cast<int>(std::floor(g.x() / s - r)));
  const int n1 = std::min(lat.north_max(), static_cast<int>(std::ceil(g.x() / s + r)));
  const int e0 = std::max(lat.east_min(), static_cast<int>(std::floor(g.y() / s - r)));
  const int e1 = std::min(lat.east_max(), static_cast<int>(std::ceil(g.y() / s + r)));
  std::optional<std::string> first;
  any = false;
  for (int n = n0; n <= n1; ++n) {
    for (int e = e0; e <= e1; ++e) {
      for (unsigned l = 0; l < lat.library().layer_count(); ++l) {
        for (unsigned k = 0; k < lat.library().heading_count(); ++k) {
          const LatticeState st{n, e, k, l, 0};
          if (!planner.is_goal(st, goal))
            continue;
          any = true;
          const auto why = constraints.point_blocked(st);
          if (!why)
            return std::nullopt;
          if (!first)
            first = "goal " + to_string(st) + ": " + *why;
        }
      }
    }
  }
  if (!any) {
    return "no lattice state within the goal tolerances (position " +
           format_exact(goal.position_tolerance_m) + " m, altitude " +
           format_exact(goal.altitude_tolerance_m) + " m) on the map; widen them or move the goal";
  }
  return first;
}

// How far a move's risk footprint reaches from its own track [m]: the largest distance, over
// every move and every stencil cell of weight > 0, to the nearest cell the track crosses
// (Chebyshev, in whole cells of the stencil's grid); std::nullopt for a model without stencils
// on a grid (no linear form).
std::optional<double> footprint_reach_m(const PrimitiveLibrary& lib, const EdgeCostModel& cost,
                                        const TrackConstraints& constraints) {
  const std::optional<LinearStencilForm> form = cost.linear_form();
  if (!form || form->grid == nullptr)
    return std::nullopt;
  int reach_cells = 0;
  for (std::size_t m = 0; m < lib.moves().size(); ++m) {
    const std::vector<TrackCell>& track = constraints.track_cells(m);
    for (const StencilCell& c : cost.stencil(m)) {
      if (!(c.weight > 0.0))
        continue;
      int nearest = std::numeric_limits<int>::max();
      for (const TrackCell& t : track)
        nearest =
            std::min(nearest, std::max(std::abs(c.d_row - t.d_row), std::abs(c.d_col - t.d_col)));
      if (!track.empty())
        reach_cells = std::max(reach_cells, nearest);
    }
  }
  return reach_cells * form->grid->geometry().cell_m;
}

// When the goal point lies closer to the map's border than a footprint reaches: why a search
// that expanded every reachable state found no route into the goal region ("" otherwise).
std::string goal_near_border_hint(const Vec2& goal_ne, const GridGeometry& map,
                                  std::optional<double> reach_m) {
  if (!reach_m || !map.contains(goal_ne))
    return "";
  const std::pair<double, const char*> sides[] = {{map.north_m - goal_ne.x(), "north"},
                                                  {goal_ne.x() - map.south_m(), "south"},
                                                  {map.east_m() - goal_ne.y(), "east"},
                                                  {goal_ne.y() - map.west_m, "west"}};
  const auto nearest = *std::min_element(std::begin(sides), std::end(sides));
  if (!(nearest.first < *reach_m))
    return "";
  return "; the goal lies " + format_rounded(nearest.first, 1) + " m from the map's " +
         nearest.second + " border, closer than the " + format_rounded(*reach_m, 1) +
         " m a move's risk footprint reaches from its track (in whole cells), and a route keeps "
         "its footprint on the map (all but planning.max_lost_mass_fraction of its impact "
         "mass): a goal further inside the map, or a larger map, may be reachable";
}

}  // namespace

std::vector<double> LatticePlanner::heuristic_table(const LatticeGoal& goal) const {
  goal.validate();
  if (heuristic_kind() != LatticeHeuristicKind::relaxed)
    return {};
  bool any = false;
  (void)goal_region_blocked(*this, *constraints_, goal, any);
  return table_for(goal, !any);
}

double LatticePlanner::heuristic(const LatticeState& state, const LatticeGoal& goal) const {
  switch (heuristic_kind()) {
    case LatticeHeuristicKind::none:
      return 0.0;
    case LatticeHeuristicKind::distance:
      return distance_heuristic(state, goal);
    case LatticeHeuristicKind::relaxed:
      break;
  }
  return heuristic_table(goal)[relaxed_->vertex_index(state)];
}

double LatticePlanner::goal_connect_radius_m() const {
  // A turn of up to 180 degrees at the slowest turn, a straight before and after it, and two
  // lattice steps: beyond it a connector only repeats what lattice moves can fly.
  const PrimitiveLibrary& lib = lattice_->library();
  double r = 0.0;
  for (unsigned v = 0; v < lib.speed_count(); ++v) {
    const double speed = lib.airspeeds_mps()[v];
    const double w = lib.turn_rate_radps(v);
    const double radius = w > 0.0 ? speed / w : 0.0;
    r = std::max(r, 2.0 * radius + 2.0 * speed * lib.options().limits.min_primitive_s);
  }
  return r + 2.0 * lib.spacing_m();
}

namespace {

std::string pose_text(const Pose& p) {
  return "(north " + format_exact(p.position_ned_m.x()) + " m, east " +
         format_exact(p.position_ned_m.y()) + " m, altitude " +
         format_exact(-p.position_ned_m.z()) + " m, heading " + format_exact(p.heading_rad) +
         " rad)";
}

}  // namespace

LatticePlan LatticePlanner::plan(const Pose& start, const LatticeGoal& goal) const {
  const auto t0 = std::chrono::steady_clock::now();
  goal.validate();
  LatticePlan out;
  auto finish = [&](LatticeStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.report = "lattice A*: " + std::string(to_string(status)) +
                 (out.message.empty() ? "" : " (" + out.message + ")") + ", " +
                 std::to_string(out.expanded) + " states expanded in " + num(out.seconds) +
                 " s (heuristic " + std::string(to_string(out.heuristic)) +
                 (out.heuristic_weight > 1.0 ? " weighted " + num(out.heuristic_weight) : "") + ")";
    if (status == LatticeStatus::found) {
      out.report += "; " + std::to_string(out.moves.size()) + " moves, " +
                    std::to_string(out.trajectory.size()) + " primitives, risk " +
                    num(out.risk_per_mission) + " fatalities per mission, " + num(out.duration_s) +
                    " s, " + num(out.length_m) + " m, cost " + num(out.cost);
    }
    return out;
  };

  const PrimitiveLibrary& lib = lattice_->library();
  out.heuristic = heuristic_kind();
  out.heuristic_weight = options_.heuristic_weight;
  out.suboptimality_bound = options_.heuristic_weight;
  const unsigned speed =
      lib.nearest_speed(options_.start_airspeed_mps.value_or(lib.vehicle().cruise_speed_mps));
  // The start's point and layer must be on the lattice; its heading may be anything.
  const auto point = lattice_->state_at(start, 1e-6, kPi, speed);
  if (!point) {
    return finish(LatticeStatus::start_blocked,
                  "start " + pose_text(start) +
                      " is not on the lattice (a lattice point on the map at the height of one of "
                      "the altitude_layers_m)");
  }
  if (auto why = constraints_->point_blocked(*point))
    return finish(LatticeStatus::start_blocked, "start: " + *why);
  LatticeState first = *point;
  double start_cost = 0.0;
  if (!lattice_->state_at(start, 1e-6, 1e-6, speed)) {
    auto c = lib.start_connector(start.heading_rad, point->layer, speed);
    if (!c) {
      return finish(LatticeStatus::start_blocked,
                    "start " + pose_text(start) +
                        ": no flyable turn onto a lattice heading (min_primitive_s, max_bank_deg)");
    }
    const Trajectory relative(Pose{Vec3(0.0, 0.0, start.position_ned_m.z()), start.heading_rad},
                              c->primitives);
    if (auto why = constraints_->path_blocked(*point, relative))
      return finish(LatticeStatus::start_blocked, "start connector: " + *why);
    const auto risk = cost_->path_risk(*point, relative);
    if (!risk) {
      return finish(LatticeStatus::start_blocked,
                    "start connector: its footprint leaves the map beyond max_lost_mass_fraction");
    }
    first = {point->north + c->d_north, point->east + c->d_east, c->end_heading, point->layer,
             speed};
    if (!lattice_->contains(first))
      return finish(LatticeStatus::start_blocked, "start connector ends off the map");
    out.start_connector = c->primitives;
    out.risk_per_mission += *risk;
    out.duration_s += c->duration_s;
    out.length_m += c->length_m;
    start_cost = *risk + options_.lambda_per_s * c->duration_s;
  }

  GoalConnectors connectors;
  connectors.goal = &goal;
  bool any_goal_state = false;
  const auto goal_why = goal_region_blocked(*this, *constraints_, goal, any_goal_state);
  if (!any_goal_state) {
    connectors.enabled = true;
    connectors.goal_vertex = lattice_->state_count();
    connectors.radius_m = goal_connect_radius_m();
    if (!lattice_->map().contains(goal.pose.position_ned_m.head<2>())) {
      return finish(LatticeStatus::goal_blocked, "goal " + pose_text(goal.pose) +
                                                     " is outside the map (" +
                                                     lattice_->map().describe() + ")");
    }
    // A connector ends at the exact goal point: in a blocked cell none can (the search would
    // expand every reachable state and then report no_path, not the zone).
    if (const auto why = constraints_->point_blocked(goal.pose.position_ned_m.head<2>(),
                                                     -goal.pose.position_ned_m.z()))
      return finish(LatticeStatus::goal_blocked, "goal " + pose_text(goal.pose) + ": " + *why);
  } else if (goal_why) {
    return finish(LatticeStatus::goal_blocked, *goal_why);
  }
  if (!connectors.enabled && !is_goal(first, goal) && successors(first).empty()) {
    std::string why = "no move out of the start is allowed";
    const auto moves = lib.moves_from(first.heading, first.layer, first.speed);
    if (auto r = constraints_->blocked_reason(first, moves.front()))
      why += " (first move: " + *r + ")";
    return finish(LatticeStatus::start_blocked, why);
  }

  const Vertex v0 = lattice_->id(first);
  LastRelaxed last_relaxed;
  Heuristic h;
  h.last = &last_relaxed;
  h.planner = this;
  h.goal = &goal;
  h.connectors = &connectors;
  h.kind = out.heuristic;
  h.per_point =
      static_cast<std::uint64_t>(lib.heading_count()) * lib.layer_count() * lib.speed_count();
  h.headings = lib.heading_count();
  std::vector<double> relaxed_table;
  if (h.kind == LatticeHeuristicKind::relaxed) {
    const auto th = std::chrono::steady_clock::now();
    relaxed_table = table_for(goal, connectors.enabled, first);
    out.heuristic_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - th).count();
    h.table = &relaxed_table;
  }
  out.lower_bound = start_cost + h.unweighted(v0);

  // One weighted A* (f = g + weight h) below `incumbent`, at most `budget` expansions, into
  // `into` (which holds the start connector): found, stopped on the budget, or exhausted.
  enum class Outcome { found, limit, exhausted };
  auto search = [&](double weight, std::size_t budget, double incumbent,
                    LatticePlan& into) -> Outcome {
    NodeTable table(lattice_->state_count() + 1);
    SearchGraph graph(*this, connectors, table);
    Heuristic hw = h;
    hw.weight = weight;
    last_relaxed = LastRelaxed{};
    table.at(v0).g = start_cost;
    Vertex goal_source = v0;
    Visitor vis;
    vis.planner = this;
    vis.goal = &goal;
    vis.table = &table;
    vis.graph = &graph;
    vis.expanded = &into.expanded;
    vis.max_expansions = budget;
    vis.connectors = &connectors;
    vis.goal_source = &goal_source;
    vis.last = &last_relaxed;
    vis.heuristic = &h;
    vis.checkpoint = &options_.checkpoint;
    vis.incumbent = incumbent;
    std::optional<Vertex> reached;
    try {
      boost::astar_search_no_init_tree(graph, v0, hw, vis, boost::dummy_property_map(),
                                       StartCost{start_cost + hw(v0)}, DistMap{&table},
                                       EdgeWeight{}, std::less<double>(),
                                       boost::closed_plus<double>(kInf), kInf, 0.0);
    } catch (const FoundGoal& f) {
      reached = f.vertex;
    } catch (const LimitReached&) {
      into.generated += graph.generated();
      return Outcome::limit;
    }
    into.generated += graph.generated();
    if (!reached)
      return Outcome::exhausted;
    into.cost = table.find(*reached).g;
    Vertex last = *reached;
    if (connectors.enabled) {
      last = goal_source;
      const GoalLink& link = connectors.links.at(last);
      into.goal_connector = link.primitives;
      into.risk_per_mission += link.risk;
      for (const Primitive& p : link.primitives) {
        into.duration_s += p.duration_s;
        into.length_m += p.ground_length_m();
      }
    }
    for (Vertex v = last; v != v0;) {
      const LatticeMove& m = lib.moves()[table.find(v).move];
      into.moves.push_back(table.find(v).move);
      const LatticeState s = lattice_->state(v);
      v = lattice_->id(
          {s.north - m.d_north, s.east - m.d_east, m.start_heading, m.start_layer, m.start_speed});
    }
    std::reverse(into.moves.begin(), into.moves.end());
    into.states.push_back(first);
    for (std::size_t m : into.moves) {
      const LatticeState& s = into.states.back();
      into.risk_per_mission += cost_->risk(s, m).value();
      into.duration_s += lib.moves()[m].duration_s;
      into.length_m += lib.moves()[m].ground_length_m;
      into.states.push_back(lattice_->apply(s, m));
    }
    std::vector<Primitive> prims = into.start_connector;
    lattice_->append_primitives(first, into.moves, prims);
    prims.insert(prims.end(), into.goal_connector.begin(), into.goal_connector.end());
    into.trajectory = Trajectory(Pose{lattice_->pose(*point).position_ned_m, start.heading_rad},
                                 std::move(prims));
    return Outcome::found;
  };

  // Built only when the search exhausts (the footprint's reach scans every move's stencil).
  const auto unreachable = [&] {
    return std::string(
               "the goal region cannot be reached from the start on the lattice within the "
               "hard constraints (every reachable state was expanded)") +
           (connectors.enabled
                ? "; no lattice state lies within the goal tolerances, and no flyable "
                  "connector to the exact goal pose was found"
                : "") +
           goal_near_border_hint(goal.pose.position_ned_m.head<2>(), lattice_->map(),
                                 footprint_reach_m(lib, *cost_, *constraints_));
  };
  const std::string stopped =
      "search stopped after max_expansions = " + std::to_string(options_.max_expansions) +
      " states without reaching the goal";
  if (options_.anytime_weights.empty()) {
    const Outcome o = search(options_.heuristic_weight, options_.max_expansions, kInf, out);
    if (o == Outcome::limit)
      return finish(LatticeStatus::no_path, stopped);
    if (o == Outcome::exhausted)
      return finish(LatticeStatus::no_path, unreachable());
    // cost <= weight * optimum, and optimum >= lower_bound.
    if (out.lower_bound > 0.0)
      out.suboptimality_bound = std::min(out.suboptimality_bound, out.cost / out.lower_bound);
    return finish(LatticeStatus::found, "");
  }

  // Anytime: weighted searches with the weights in order, each pruned by the best plan so far,
  // within max_expansions in all; the best plan, its bound the smallest proven.
  const LatticePlan base = out;
  std::optional<LatticePlan> best;
  double bound = kInf;
  std::size_t used = 0;
  std::size_t generated = 0;
  bool limited = false;
  for (double weight : options_.anytime_weights) {
    if (used >= options_.max_expansions) {
      limited = true;
      break;
    }
    LatticePlan attempt = base;
    attempt.expanded = 0;
    attempt.generated = 0;
    const Outcome o =
        search(weight, options_.max_expansions - used, best ? best->cost : kInf, attempt);
    used += attempt.expanded;
    generated += attempt.generated;
    if (o == Outcome::limit) {
      limited = true;
      break;
    }
    // Found: cost <= weight * optimum. Exhausted below the incumbent: the optimum is at least
    // incumbent / weight (a weighted search misses nothing cheaper than that).
    bound = std::min(bound, weight);
    out.anytime.push_back({weight, o == Outcome::found ? attempt.cost : kInf, attempt.expanded});
    if (o == Outcome::found) {
      attempt.heuristic_weight = weight;
      best = std::move(attempt);
    }
    if (weight <= 1.0)
      break;  // optimal
  }
  if (!best) {
    out.expanded = used;
    out.generated = generated;
    return finish(LatticeStatus::no_path, limited ? stopped : unreachable());
  }
  std::vector<AnytimeStep> steps = std::move(out.anytime);
  out = std::move(*best);
  out.anytime = std::move(steps);
  out.expanded = used;
  out.generated = generated;
  out.suboptimality_bound = bound;
  if (out.lower_bound > 0.0)
    out.suboptimality_bound = std::min(out.suboptimality_bound, out.cost / out.lower_bound);
  return finish(LatticeStatus::found, "");
}

}  // namespace riskplan
