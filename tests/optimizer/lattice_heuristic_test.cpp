// The relaxed lattice heuristic (issue 14 part 3) against the quantities it bounds: every
// allowed edge's cost, and the exact cost to go found by Dijkstra (the planner with heuristic
// none) from sampled states. Bounds are compared with a relative slack of 1e-12: the optimum
// and the bound sum the same kind of terms in different orders (~1e-15 relative per addition
// over < 100 edges); the bound itself is shrunk by ~1e-6 below its single-precision sums.
#include "riskplan/optimizer/lattice_heuristic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "lattice_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/optimizer/lattice_planner.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

namespace riskplan {
namespace {

constexpr double kSlack = 1e-12;

// n x n cells of 10 m centred on the origin, lattice of 20 m from (-3, 7) (not on a cell line),
// layers at 40 and 60 m, two airspeeds (speed changes are moves too), random density and
// sheltering, and (with_obstacles) a no-fly block and a 50 m tower that the low layer cannot
// pass. One airspeed: the cruise speed.
struct Scene {
  Vehicle vehicle = test::talon();
  PrimitiveLibrary library;
  Layers layers;
  Lattice lattice;
  explicit Scene(std::size_t n, bool with_obstacles = true, unsigned airspeeds = 2)
      : library(vehicle, options(airspeeds)),
        layers(test::flat_layers(n, n, 10.0, 1e-4, 5.0 * n, -5.0 * n)),
        lattice(library, layers.geometry(), Vec2(-3.0, 7.0)) {
    test::randomise(layers, 0.001, 0.02, 21, 6.0);
    if (!with_obstacles)
      return;
    test::add_no_fly_box(layers, 5.0, 35.0, -60.0, 40.0);
    test::add_tower(layers, Vec2(-80.0, 60.0), 20.0, 50.0);
  }
  static PrimitiveLibraryOptions options(unsigned airspeeds) {
    PrimitiveLibraryOptions o = test::small_library_options();
    if (airspeeds == 2)
      o.airspeeds_mps = {15.0, 20.0};  // the Talon's cruise speed is 18 m/s
    return o;
  }
  LatticeGoal goal(int north, int east) const {
    LatticeGoal g;
    g.pose = lattice.pose({north, east, 4, 0});
    g.position_tolerance_m = 15.0;
    g.altitude_tolerance_m = 25.0;  // either layer
    return g;
  }
};

// lambda such that time and risk weigh about the same over the scene's mean density.
double balanced_lambda(const Scene& s, const EdgeCostModel& model) {
  double risk = 0.0, time = 0.0;
  for (std::size_t m : s.library.moves_from(4, 0)) {
    risk += model.risk({0, 0, 4, 0, 0}, m).value_or(0.0);
    time += s.library.moves()[m].duration_s;
  }
  return risk / time;
}

// Seeded sample of states in the lattice.
std::vector<LatticeState> sample_states(const Lattice& lattice, std::size_t count,
                                        std::uint64_t seed) {
  Rng rng(seed);
  std::vector<LatticeState> out;
  for (std::size_t i = 0; i < count; ++i) {
    const auto id = static_cast<std::uint64_t>(rng.uniform() * lattice.state_count());
    out.push_back(lattice.state(std::min(id, lattice.state_count() - 1)));
  }
  return out;
}

// The cost of the cheapest path from `s` to the goal: the planner with heuristic none (Dijkstra),
// started at s's pose and airspeed; +infinity when there is none.
double exact_cost_to_go(const Scene& scene, const TrackConstraints& constraints,
                        const EdgeCostModel& model, double lambda, const LatticeState& s,
                        const LatticeGoal& goal) {
  LatticePlannerOptions o;
  o.lambda_per_s = lambda;
  o.heuristic = LatticeHeuristicKind::none;
  o.start_airspeed_mps = scene.library.airspeeds_mps()[s.speed];
  const LatticePlan plan =
      LatticePlanner(scene.lattice, constraints, model, o).plan(scene.lattice.pose(s), goal);
  return plan.status == LatticeStatus::found ? plan.cost : std::numeric_limits<double>::infinity();
}

TEST(LatticeHeuristic, EdgeBoundsNeverExceedTheCostOfAnAllowedEdge) {
  Scene scene(24);
  const GridGeometry& g = scene.layers.geometry();
  // A risk map with marked cells (001 eqs 12-13): edges touching them are forbidden.
  Grid<double> risk_map = scene.layers.population_ppm2;
  for (std::size_t r = 0; r < g.rows; r += 5)
    risk_map(r, (3 * r) % g.cols) = -1.0;
  const DlaCorridorEvaluator dla;
  const RiskScene rs = test::lattice_scene(scene.layers, scene.vehicle);
  const StencilCostModel stencil(scene.lattice, dla, rs);
  const MapCostModel map(scene.lattice, risk_map);
  const TrackConstraints constraints(scene.lattice, scene.layers);
  for (const EdgeCostModel* model :
       {static_cast<const EdgeCostModel*>(&stencil), static_cast<const EdgeCostModel*>(&map)}) {
    const LatticeHeuristic h(scene.lattice, constraints, *model);
    for (double lambda : {0.0, balanced_lambda(scene, *model)}) {
      LatticePlannerOptions o;
      o.lambda_per_s = lambda;
      const LatticePlanner planner(scene.lattice, constraints, *model, o);
      std::size_t edges = 0, tight = 0;
      for (std::uint64_t id = 0; id < scene.lattice.state_count(); ++id) {
        const LatticeState s = scene.lattice.state(id);
        for (const LatticeSuccessor& e : planner.successors(s)) {
          const int dn = e.target.north - s.north;
          const int de = e.target.east - s.east;
          if (dn == 0 && de == 0)
            continue;
          const double bound =
              h.edge_bound(h.point_index(s), s.heading, dn, de, e.target.heading, lambda);
          ASSERT_LE(bound, e.cost) << model->name() << " lambda " << lambda << " from "
                                   << to_string(s) << " move " << e.move;
          ++edges;
          tight += bound > 0.5 * e.cost ? 1 : 0;
        }
      }
      ASSERT_GT(edges, 10000u);
      // The bound is the cheapest move of the same headings and displacement (any layer and
      // airspeed): it must carry most of the cost, or the heuristic would be hardly better than
      // zero.
      EXPECT_GT(tight, edges / 2) << model->name() << " lambda " << lambda;
    }
  }
}

TEST(LatticeHeuristic, NeverOverestimatesTheCostToGoAndBeatsTheDistanceBound) {
  Scene scene(30);
  const DlaCorridorEvaluator dla;
  const RiskScene rs = test::lattice_scene(scene.layers, scene.vehicle);
  const StencilCostModel stencil(scene.lattice, dla, rs);
  const MapCostModel map(scene.lattice, scene.layers.population_ppm2);
  const TrackConstraints constraints(scene.lattice, scene.layers);
  const LatticeGoal goal = scene.goal(5, 5);
  for (const EdgeCostModel* model :
       {static_cast<const EdgeCostModel*>(&stencil), static_cast<const EdgeCostModel*>(&map)}) {
    for (double lambda : {0.0, balanced_lambda(scene, *model)}) {
      LatticePlannerOptions o;
      o.lambda_per_s = lambda;
      const LatticePlanner planner(scene.lattice, constraints, *model, o);
      ASSERT_EQ(planner.heuristic_kind(), LatticeHeuristicKind::relaxed);
      const std::vector<double> table = planner.heuristic_table(goal);
      const LatticeHeuristic index(scene.lattice, constraints, *model);
      std::size_t reachable = 0, better = 0;
      for (const LatticeState& s : sample_states(scene.lattice, 40, 7)) {
        const double truth = exact_cost_to_go(scene, constraints, *model, lambda, s, goal);
        const double h = table[index.vertex_index(s)];
        const double distance = planner.distance_heuristic(s, goal);
        EXPECT_DOUBLE_EQ(planner.heuristic(s, goal), h);
        EXPECT_GE(h, distance) << to_string(s);
        if (!std::isfinite(truth))
          continue;
        ++reachable;
        EXPECT_LE(h, truth * (1.0 + kSlack))
            << model->name() << " lambda " << lambda << " at " << to_string(s);
        better += h > 1.2 * distance ? 1 : 0;
      }
      EXPECT_GT(reachable, 25u);
      // Over random density the distance bound knows only the least dense cell.
      EXPECT_GT(better, reachable / 2) << model->name() << " lambda " << lambda;
    }
  }
}

TEST(LatticeHeuristic, GoesAroundANoFlyWall) {
  // A no-fly wall across the straight line from the start to the goal, open at its east end
  // (a 40 m gap before the map's edge):
  // the bound at the start rises by at least part of the detour and stays below the truth.
  Scene open(40, false, 1);
  Scene walled(40, false, 1);
  test::add_no_fly_box(walled.layers, -12.0, 12.0, -1e9, 160.0);
  const LatticeState start{-6, 0, 0, 0, 0};
  const LatticeGoal goal = open.goal(6, 0);
  double bound[2] = {0.0, 0.0};
  double truth[2] = {0.0, 0.0};
  int k = 0;
  for (const Scene* s : {&open, &walled}) {
    const MapCostModel map(s->lattice, s->layers.population_ppm2);
    const TrackConstraints constraints(s->lattice, s->layers);
    const LatticePlanner planner(s->lattice, constraints, map);
    bound[k] = planner.heuristic(start, goal);
    truth[k] = exact_cost_to_go(*s, constraints, map, 0.0, start, goal);
    EXPECT_LE(bound[k], truth[k] * (1.0 + kSlack));
    ++k;
  }
  // The detour east around the wall's end at 160 m is about 1.7 times the 240 m straight line.
  ASSERT_TRUE(std::isfinite(truth[1]));
  EXPECT_GT(truth[1], 1.5 * truth[0]);
  EXPECT_GT(bound[1], 1.5 * bound[0]) << bound[0] << " vs " << bound[1];
}

TEST(LatticeHeuristic, StoppingAfterTheStartCapsTheFarVerticesOnly) {
  const Scene scene(30);
  const MapCostModel map(scene.lattice, scene.layers.population_ppm2);
  const TrackConstraints constraints(scene.lattice, scene.layers);
  const LatticeHeuristic h(scene.lattice, constraints, map);
  std::vector<HeuristicSeed> seeds;
  for (unsigned k = 0; k < scene.library.heading_count(); ++k)
    seeds.push_back({h.vertex_index({4, 5, k, 0, 0}), 0.0});
  const std::size_t start = h.vertex_index({1, 2, 4, 0, 0});  // close to the goal
  const std::vector<double> full = h.cost_to_go(seeds, 0.0);
  const std::vector<double> part = h.cost_to_go(seeds, 0.0, start, 1.2);
  ASSERT_EQ(part[start], full[start]);
  ASSERT_GT(full[start], 0.0);
  std::size_t capped = 0;
  for (std::size_t v = 0; v < full.size(); ++v) {
    EXPECT_LE(part[v], full[v]) << v;
    if (full[v] <= 1.2 * full[start])
      EXPECT_EQ(part[v], full[v]) << v;
    else
      EXPECT_GT(part[v], 1.2 * full[start]) << v;
    capped += part[v] < full[v] ? 1 : 0;
  }
  EXPECT_GT(capped, full.size() / 2);  // most of the map lies farther than the start
  EXPECT_THROW(h.cost_to_go(seeds, 0.0, start, 0.5), InputError);
  EXPECT_THROW(h.cost_to_go(seeds, 0.0, h.vertex_count(), 1.5), InputError);
}

// A model that is not a stencil dot product.
class OpaqueModel final : public EdgeCostModel {
 public:
  explicit OpaqueModel(const EdgeCostModel& inner) : inner_(inner) {}
  std::string name() const override { return "opaque"; }
  std::optional<double> risk(const LatticeState& s, std::size_t m) const override {
    return inner_.risk(s, m);
  }
  std::optional<double> path_risk(const LatticeState& s, const Trajectory& t) const override {
    return inner_.path_risk(s, t);
  }
  double min_risk_per_m() const override { return inner_.min_risk_per_m(); }
  const std::vector<StencilCell>& stencil(std::size_t m) const override {
    return inner_.stencil(m);
  }

 private:
  const EdgeCostModel& inner_;
};

TEST(LatticeHeuristic, RefusesWhatItCannotBoundAndThePlannerFallsBackToDistance) {
  Scene scene(20, false, 1);
  const MapCostModel map(scene.lattice, scene.layers.population_ppm2);
  const OpaqueModel opaque(map);
  const TrackConstraints constraints(scene.lattice, scene.layers);
  EXPECT_THROW(LatticeHeuristic(scene.lattice, constraints, opaque), InputError);
  EXPECT_THROW(LatticeHeuristic(scene.lattice, constraints, map, 10), InputError);
  EXPECT_GT(LatticeHeuristic::table_entries(scene.lattice), 10u);

  const LatticeHeuristic h(scene.lattice, constraints, map);
  EXPECT_THROW(h.cost_to_go({{h.vertex_count(), 0.0}}, 0.0), InputError);
  EXPECT_THROW(h.cost_to_go({{0, -1.0}}, 0.0), InputError);
  EXPECT_THROW(h.cost_to_go({{0, 0.0}}, -1.0), InputError);
  EXPECT_THROW(h.edge_bound(0, 0, 1000, 0, 0, 0.0), InputError);
  EXPECT_THROW(h.edge_bound(0, 0, 1, 0, 99, 0.0), InputError);
  EXPECT_THROW(h.point_index({1000, 0, 0, 0, 0}), InputError);
  // No seed: nothing is reachable.
  for (double v : h.cost_to_go({}, 0.0))
    EXPECT_EQ(v, std::numeric_limits<double>::infinity());

  const LatticePlanner planner(scene.lattice, constraints, opaque);
  EXPECT_EQ(planner.heuristic_kind(), LatticeHeuristicKind::distance);
  const LatticePlan plan = planner.plan(scene.lattice.pose({-3, -3, 4, 0}), scene.goal(3, 3));
  ASSERT_EQ(plan.status, LatticeStatus::found) << plan.message;
  EXPECT_EQ(plan.heuristic, LatticeHeuristicKind::distance);
  EXPECT_TRUE(planner.heuristic_table(scene.goal(3, 3)).empty());
  const LatticePlan relaxed = LatticePlanner(scene.lattice, constraints, map)
                                  .plan(scene.lattice.pose({-3, -3, 4, 0}), scene.goal(3, 3));
  EXPECT_EQ(relaxed.heuristic, LatticeHeuristicKind::relaxed);
  EXPECT_NEAR(relaxed.cost, plan.cost, 1e-9 * plan.cost);  // summation order only
}

}  // namespace
}  // namespace riskplan
