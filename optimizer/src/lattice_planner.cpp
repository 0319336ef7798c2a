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

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {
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
  bool operator==(const Edge&) const = default;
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

  SearchGraph(const LatticePlanner& planner, GoalConnectors& connectors)
      : planner_(&planner), connectors_(&connectors) {}

  std::pair<out_edge_iterator, out_edge_iterator> out_edges(Vertex u) const {
    const Lattice& lat = planner_->lattice();
    buffer_.clear();
    if (connectors_->enabled && u == connectors_->goal_vertex)
      return {buffer_.cbegin(), buffer_.cend()};
    const LatticeState state = lat.state(u);
    planner_->successors(state, successors_);
    for (const LatticeSuccessor& s : successors_)
      buffer_.push_back({u, lat.id(s.target), s.move, s.cost});
    if (connectors_->enabled)
      add_goal_edge(u, state);
    generated_ += buffer_.size();
    return {buffer_.cbegin(), buffer_.cend()};
  }
  std::size_t generated() const { return generated_; }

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
  mutable std::vector<Edge> buffer_;
  mutable std::vector<LatticeSuccessor> successors_;
  mutable std::size_t generated_ = 0;
};

std::pair<SearchGraph::out_edge_iterator, SearchGraph::out_edge_iterator> out_edges(
    Vertex u, const SearchGraph& g) {
  return g.out_edges(u);
}
std::size_t out_degree(Vertex u, const SearchGraph& g) {
  auto [b, e] = g.out_edges(u);
  return static_cast<std::size_t>(e - b);
}
Vertex source(const Edge& e, const SearchGraph&) {
  return e.source;
}
Vertex target(const Edge& e, const SearchGraph&) {
  return e.target;
}

// Search data of one state. A state never seen reads as {inf, inf, white}: what astar_search
// would have written into every vertex up front.
// The predecessor is not stored: the move that reached a state determines where it came from.
struct Node {
  double g = kInf;          // cost from the start
  double f = kInf;          // g + h
  std::uint32_t index = 0;  // dense number in order of first sight (for the heap's index map)
  std::uint16_t move = 0;   // the move of the best known edge into this state
  std::uint8_t color = boost::white_color;
};

// Open-addressing hash map from vertex to Node (linear probing, power-of-two capacity, at most
// half full, key and node in one slot so that a lookup touches one cache line).
// std::unordered_map spent most of the search time in node allocation and pointer chasing.
class NodeTable {
 public:
  NodeTable() { rehash(1u << 16); }
  const Node* find(Vertex k) const {
    for (std::size_t i = slot(k);; i = (i + 1) & mask_) {
      if (slots_[i].key == k)
        return &slots_[i].node;
      if (slots_[i].key == kEmpty)
        return nullptr;
    }
  }
  Node& at(Vertex k) {
    for (std::size_t i = slot(k);; i = (i + 1) & mask_) {
      if (slots_[i].key == k)
        return slots_[i].node;
      if (slots_[i].key == kEmpty) {
        if (2 * (size_ + 1) > slots_.size()) {
          rehash(2 * slots_.size());
          return at(k);
        }
        slots_[i].key = k;
        slots_[i].node = Node{};
        slots_[i].node.index = static_cast<std::uint32_t>(size_++);
        return slots_[i].node;
      }
    }
  }
  std::size_t size() const { return size_; }

 private:
  static constexpr Vertex kEmpty = std::numeric_limits<Vertex>::max();
  struct Slot {
    Vertex key = kEmpty;
    Node node;
  };
  // Blocks of 32 consecutive vertices (the states of one lattice point, see Lattice::id) land
  // in 32 consecutive slots; the blocks themselves are scattered by Fibonacci hashing.
  std::size_t slot(Vertex k) const {
    const std::uint64_t block = ((k >> 5) * 0x9E3779B97F4A7C15ull) >> shift_;
    return static_cast<std::size_t>(((block << 5) | (k & 31u)) & mask_);
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    shift_ = 64 + 5;  // 64 - log2(capacity / 32)
    for (std::size_t c = capacity; c > 1; c >>= 1)
      --shift_;
    for (const Slot& s : old) {
      if (s.key == kEmpty)
        continue;
      std::size_t j = slot(s.key);
      while (slots_[j].key != kEmpty)
        j = (j + 1) & mask_;
      slots_[j] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  unsigned shift_ = 64;
  std::size_t size_ = 0;
};

// Property maps onto one field of the node table.
template <typename V, V Node::*Field>
struct NodeField {
  using key_type = Vertex;
  using value_type = V;
  using reference = V;
  using category = boost::read_write_property_map_tag;
  NodeTable* table;
};
template <typename V, V Node::*Field>
V get(const NodeField<V, Field>& m, Vertex k) {
  const Node* n = m.table->find(k);
  return n == nullptr ? Node{}.*Field : n->*Field;
}
template <typename V, V Node::*Field>
void put(const NodeField<V, Field>& m, Vertex k, const V& v) {
  m.table->at(k).*Field = v;
}
using DistMap = NodeField<double, &Node::g>;
using CostMap = NodeField<double, &Node::f>;

struct ColorMap {
  using key_type = Vertex;
  using value_type = boost::default_color_type;
  using reference = boost::default_color_type;
  using category = boost::read_write_property_map_tag;
  NodeTable* table;
};
boost::default_color_type get(const ColorMap& m, Vertex k) {
  const Node* n = m.table->find(k);
  return static_cast<boost::default_color_type>(n == nullptr ? Node{}.color : n->color);
}
void put(const ColorMap& m, Vertex k, boost::default_color_type c) {
  m.table->at(k).color = static_cast<std::uint8_t>(c);
}

// Dense indices for the heap's index-in-heap map, handed out in order of first sight.
struct LazyIndex {
  using key_type = Vertex;
  using value_type = std::size_t;
  using reference = std::size_t;
  using category = boost::readable_property_map_tag;
  NodeTable* table;
};
std::size_t get(const LazyIndex& m, Vertex k) {
  return m.table->at(k).index;
}

struct EdgeWeight {
  using key_type = Edge;
  using value_type = double;
  using reference = double;
  using category = boost::readable_property_map_tag;
};
double get(const EdgeWeight&, const Edge& e) {
  return e.cost;
}

struct Heuristic : boost::astar_heuristic<SearchGraph, double> {
  const LatticePlanner* planner;
  const LatticeGoal* goal;
  const GoalConnectors* connectors;
  double operator()(Vertex v) const {
    if (connectors->enabled && v == connectors->goal_vertex)
      return 0.0;
    return planner->heuristic(planner->lattice().state(v), *goal);
  }
};

struct FoundGoal {
  Vertex vertex;
};
struct LimitReached {};

struct Visitor : boost::default_astar_visitor {
  const LatticePlanner* planner;
  const LatticeGoal* goal;
  NodeTable* table;
  std::size_t* expanded;
  std::size_t max_expansions;
  const GoalConnectors* connectors;
  Vertex* goal_source;

  void examine_vertex(Vertex u, const SearchGraph&) const {
    ++*expanded;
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
    if (connectors->enabled && e.target == connectors->goal_vertex) {
      *goal_source = e.source;
      return;
    }
    table->at(e.target).move = static_cast<std::uint16_t>(e.move);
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
}

LatticePlanner::LatticePlanner(const Lattice& lattice, const TrackConstraints& constraints,
                               const EdgeCostModel& cost, const LatticePlannerOptions& options)
    : lattice_(&lattice), constraints_(&constraints), cost_(&cost), options_(options) {
  options_.validate();
  // The search stores move indices in 16 bits.
  if (lattice.library().moves().size() > std::numeric_limits<std::uint16_t>::max()) {
    throw InputError("lattice planner: the library has " +
                     std::to_string(lattice.library().moves().size()) +
                     " moves, more than the 65535 supported");
  }
}

std::vector<LatticeSuccessor> LatticePlanner::successors(const LatticeState& state) const {
  std::vector<LatticeSuccessor> out;
  successors(state, out);
  return out;
}

void LatticePlanner::successors(const LatticeState& state,
                                std::vector<LatticeSuccessor>& out) const {
  out.clear();
  const PrimitiveLibrary& lib = lattice_->library();
  for (std::size_t m : lib.moves_from(state.heading, state.layer, state.speed)) {
    const LatticeState t = lattice_->apply(state, m);
    if (!lattice_->contains(t) || !constraints_->allowed(state, m))
      continue;
    const auto risk = cost_->risk(state, m);
    if (!risk)
      continue;
    out.push_back({m, t, *risk, *risk + options_.lambda_per_s * lib.moves()[m].duration_s});
  }
}

double LatticePlanner::heuristic(const LatticeState& state, const LatticeGoal& goal) const {
  const Vec2 d = lattice_->position_ne(state) - goal.pose.position_ned_m.head<2>();
  const double remaining = std::max(0.0, d.norm() - goal.position_tolerance_m);
  // A library of hover moves only covers no ground: then only the start point can be reached
  // and the time term is zero rather than lambda / 0.
  const double top = lattice_->library().top_ground_speed_mps();
  const double rate = cost_->min_risk_per_m() + (top > 0.0 ? options_.lambda_per_s / top : 0.0);
  return remaining * rate;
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

}  // namespace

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
                 std::to_string(out.expanded) + " states expanded in " + num(out.seconds) + " s";
    if (status == LatticeStatus::found) {
      out.report += "; " + std::to_string(out.moves.size()) + " moves, " +
                    std::to_string(out.trajectory.size()) + " primitives, risk " +
                    num(out.risk_per_mission) + " fatalities per mission, " + num(out.duration_s) +
                    " s, " + num(out.length_m) + " m, cost " + num(out.cost);
    }
    return out;
  };

  const PrimitiveLibrary& lib = lattice_->library();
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

  SearchGraph graph(*this, connectors);
  NodeTable table;
  const Vertex v0 = lattice_->id(first);
  Heuristic h;
  h.planner = this;
  h.goal = &goal;
  h.connectors = &connectors;
  table.at(v0).g = start_cost;
  table.at(v0).f = start_cost + h(v0);
  Vertex goal_source = v0;
  Visitor vis;
  vis.planner = this;
  vis.goal = &goal;
  vis.table = &table;
  vis.expanded = &out.expanded;
  vis.max_expansions = options_.max_expansions;
  vis.connectors = &connectors;
  vis.goal_source = &goal_source;

  std::optional<Vertex> reached;
  try {
    boost::astar_search_no_init(graph, v0, h, vis, boost::dummy_property_map(), CostMap{&table},
                                DistMap{&table}, EdgeWeight{}, ColorMap{&table}, LazyIndex{&table},
                                std::less<double>(), boost::closed_plus<double>(kInf), kInf, 0.0);
  } catch (const FoundGoal& f) {
    reached = f.vertex;
  } catch (const LimitReached&) {
    out.generated = graph.generated();
    return finish(LatticeStatus::no_path, "search stopped after max_expansions = " +
                                              std::to_string(options_.max_expansions) +
                                              " states without reaching the goal");
  }
  out.generated = graph.generated();
  if (!reached) {
    return finish(LatticeStatus::no_path,
                  std::string("the goal region cannot be reached from the start on the lattice "
                              "within the hard constraints (every reachable state was expanded)") +
                      (connectors.enabled ? "; no lattice state lies within the goal tolerances, "
                                            "and no flyable connector to the exact goal pose was "
                                            "found"
                                          : ""));
  }

  out.cost = table.find(*reached)->g;
  Vertex last = *reached;
  if (connectors.enabled) {
    last = goal_source;
    const GoalLink& link = connectors.links.at(last);
    out.goal_connector = link.primitives;
    out.risk_per_mission += link.risk;
    for (const Primitive& p : link.primitives) {
      out.duration_s += p.duration_s;
      out.length_m += p.ground_length_m();
    }
  }
  for (Vertex v = last; v != v0;) {
    const LatticeMove& m = lib.moves()[table.find(v)->move];
    out.moves.push_back(table.find(v)->move);
    const LatticeState s = lattice_->state(v);
    v = lattice_->id(
        {s.north - m.d_north, s.east - m.d_east, m.start_heading, m.start_layer, m.start_speed});
  }
  std::reverse(out.moves.begin(), out.moves.end());
  out.states.push_back(first);
  for (std::size_t m : out.moves) {
    const LatticeState& s = out.states.back();
    out.risk_per_mission += cost_->risk(s, m).value();
    out.duration_s += lib.moves()[m].duration_s;
    out.length_m += lib.moves()[m].ground_length_m;
    out.states.push_back(lattice_->apply(s, m));
  }
  std::vector<Primitive> prims = out.start_connector;
  lattice_->append_primitives(first, out.moves, prims);
  prims.insert(prims.end(), out.goal_connector.begin(), out.goal_connector.end());
  out.trajectory =
      Trajectory(Pose{lattice_->pose(*point).position_ned_m, start.heading_rad}, std::move(prims));
  return finish(LatticeStatus::found, "");
}

}  // namespace riskplan
