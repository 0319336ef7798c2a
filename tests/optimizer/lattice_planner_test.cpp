// Costs are compared to 1e-9 relative: A* and the reference Dijkstra add the same edge costs in
// possibly different orders (rounding ~1e-15 per addition over < 100 edges).
#include "riskplan/optimizer/lattice_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <unordered_map>

#include "lattice_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

namespace riskplan {
namespace {

// A square map of n x n cells of 10 m centred on the origin, lattice of 20 m from the point
// (-3, 7) (not on a cell line), layers at 40 and 60 m, the Talon (or another vehicle).
struct World {
  Vehicle vehicle;
  PrimitiveLibrary library;
  Layers layers;
  Lattice lattice;
  World(std::size_t n, Vehicle v = test::talon())
      : vehicle(std::move(v)),
        library(vehicle, test::small_library_options()),
        layers(test::flat_layers(n, n, 10.0, 1e-4, 5.0 * n, -5.0 * n)),
        lattice(library, layers.geometry(), Vec2(-3.0, 7.0)) {}
  Pose pose(int north, int east, unsigned heading = 4, unsigned layer = 0) const {
    return lattice.pose({north, east, heading, layer});
  }
};

LatticeGoal goal_at(const World& w, int north, int east, double tol_m = 15.0) {
  LatticeGoal g;
  g.pose = w.pose(north, east);
  g.position_tolerance_m = tol_m;
  g.altitude_tolerance_m = 25.0;  // either layer
  return g;
}

// Cost-to-go of every state by Dijkstra over the explicit reverse graph built from
// planner.successors() (every state of the lattice enumerated up front).
std::unordered_map<std::uint64_t, double> cost_to_go(const LatticePlanner& planner,
                                                     const LatticeGoal& goal) {
  const Lattice& lat = planner.lattice();
  std::unordered_map<std::uint64_t, std::vector<std::pair<std::uint64_t, double>>> reverse;
  std::unordered_map<std::uint64_t, double> dist;
  using Item = std::pair<double, std::uint64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (std::uint64_t id = 0; id < lat.state_count(); ++id) {
    const LatticeState s = lat.state(id);
    for (const auto& e : planner.successors(s))
      reverse[lat.id(e.target)].push_back({id, e.cost});
    if (planner.is_goal(s, goal)) {
      dist[id] = 0.0;
      open.push({0.0, id});
    }
  }
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist.at(u))
      continue;
    for (const auto& [v, c] : reverse[u]) {
      const auto it = dist.find(v);
      if (it == dist.end() || d + c < it->second) {
        dist[v] = d + c;
        open.push({d + c, v});
      }
    }
  }
  return dist;
}

// A lambda that makes one second of flight cost as much as a typical second of risk.
double balanced_lambda(const LatticePlanner& planner, const LatticeState& s) {
  double risk = 0.0, time = 0.0;
  for (const auto& e : planner.successors(s)) {
    risk += e.risk_per_mission;
    time += planner.lattice().library().moves()[e.move].duration_s;
  }
  return risk / time;
}

TEST(LatticePlanner, CostEqualsDijkstraAndTheHeuristicNeverOverestimates) {
  World w(30);
  test::randomise(w.layers, 0.001, 0.02, 5, 5.0);
  const DlaCorridorEvaluator dla;
  const RiskScene scene = test::lattice_scene(w.layers, w.vehicle);
  const StencilCostModel stencil(w.lattice, dla, scene);
  const MapCostModel map(w.lattice, w.layers.population_ppm2);
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticeGoal goal = goal_at(w, 4, 5);
  for (const EdgeCostModel* model :
       {static_cast<const EdgeCostModel*>(&stencil), static_cast<const EdgeCostModel*>(&map)}) {
    const double lambda0 = balanced_lambda(LatticePlanner(w.lattice, constraints, *model), {});
    for (double lambda : {0.0, lambda0}) {
      LatticePlannerOptions o;
      o.lambda_per_s = lambda;
      const LatticePlanner planner(w.lattice, constraints, *model, o);
      const auto truth = cost_to_go(planner, goal);
      const LatticePlan plan = planner.plan(w.pose(-4, -4), goal);
      ASSERT_EQ(plan.status, LatticeStatus::found) << plan.message;
      const double expected = truth.at(w.lattice.id({-4, -4, 4, 0}));
      EXPECT_NEAR(plan.cost, expected, 1e-9 * expected) << model->name() << " lambda " << lambda;
      EXPECT_NEAR(plan.risk_per_mission + lambda * plan.duration_s, plan.cost, 1e-9 * plan.cost);

      Rng rng(99);
      std::size_t informative = 0;
      for (int i = 0; i < 400; ++i) {
        const auto id = static_cast<std::uint64_t>(rng.uniform() * w.lattice.state_count());
        const auto it = truth.find(id);
        if (it == truth.end())
          continue;
        const double h = planner.heuristic(w.lattice.state(id), goal);
        EXPECT_LE(h, it->second * (1.0 + 1e-12)) << to_string(w.lattice.state(id));
        informative += h > 0.01 * it->second ? 1 : 0;
      }
      // The bound is loose at lambda = 0 (it uses the least dense cell, 1/40 of the densest),
      // but it must not be zero, or the check above proves nothing.
      EXPECT_GT(informative, 50u) << "heuristic is (nearly) zero: the test proves little";
    }
  }
}

struct BlobWorld : World {
  Vec2 centre{-3.0, 7.0};
  BlobWorld() : World(50) { test::add_blob(layers, centre, 80.0, 0.05); }
};

// The straight route from (0, -9) to (0, 9) heading east: 18 straight moves.
std::vector<std::size_t> straight_east(const World& w) {
  return std::vector<std::size_t>(18, w.library.moves_from(4, 0).front());
}

TEST(LatticePlanner, GoesAroundADenseBlobWithFiveTimesLessRisk) {
  const BlobWorld w;
  const DlaCorridorEvaluator dla;
  const RiskScene scene = test::lattice_scene(w.layers, w.vehicle);
  const StencilCostModel stencil(w.lattice, dla, scene);
  const Grid<double> risk_map = w.layers.population_ppm2;  // a stand-in risk map [per h]
  const MapCostModel map(w.lattice, risk_map);
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticeGoal goal = goal_at(w, 0, 9);
  const LatticeState start{0, -9, 4, 0};
  const Trajectory straight = w.lattice.trajectory(start, straight_east(w));

  const LatticePlan by_dla =
      LatticePlanner(w.lattice, constraints, stencil).plan(w.pose(0, -9), goal);
  ASSERT_EQ(by_dla.status, LatticeStatus::found) << by_dla.message;
  const double planned = dla.evaluate(by_dla.trajectory, scene).fatalities_per_mission;
  const double direct = dla.evaluate(straight, scene).fatalities_per_mission;
  EXPECT_NEAR(by_dla.risk_per_mission, planned, 1e-9 * planned);  // flat map: stencils exact
  EXPECT_LE(5.0 * planned, direct) << planned << " vs " << direct;

  const LatticePlan by_map = LatticePlanner(w.lattice, constraints, map).plan(w.pose(0, -9), goal);
  ASSERT_EQ(by_map.status, LatticeStatus::found) << by_map.message;
  double map_direct = 0.0;
  LatticeState s = start;
  for (std::size_t m : straight_east(w)) {
    map_direct += map.risk(s, m).value();
    s = w.lattice.apply(s, m);
  }
  EXPECT_LE(5.0 * by_map.risk_per_mission, map_direct);

  for (const LatticePlan* plan : {&by_dla, &by_map}) {
    double max_offset = 0.0;
    for (const Vec2& p : plan->trajectory.ground_track(1.0)) {
      EXPECT_GT((p - w.centre).norm(), 80.0) << "track enters the blob";
      max_offset = std::max(max_offset, std::abs(p.x() - w.centre.x()));
    }
    EXPECT_GT(max_offset, 80.0);
  }
}

TEST(LatticePlanner, PlansAreFeasibleReachTheGoalAndKeepOutOfNoFlyAndTerrain) {
  for (const Vehicle& v : {test::talon(), test::phantom()}) {
    World w(50, v);
    const GridGeometry& g = w.layers.geometry();
    w.layers.terrain_height_m = Grid<double>(g, 0.0);
    w.layers.obstacle_height_m = Grid<double>(g, 0.0);
    w.layers.no_fly = Grid<double>(g, 0.0);
    for (std::size_t r = 0; r < g.rows; ++r) {
      for (std::size_t c = 0; c < g.cols; ++c) {
        const Vec2 p = g.cell_center({r, c});
        // A hill of 30 m west of the goal, a no-fly strip across the middle, a 50 m tower.
        (*w.layers.terrain_height_m)(r, c) =
            30.0 * std::exp(-(p - Vec2(60.0, 60.0)).squaredNorm() / 5000.0);
        if (std::abs(p.y()) < 25.0 && p.x() > -120.0)
          (*w.layers.no_fly)(r, c) = 1.0;
        if ((p - Vec2(-100.0, 60.0)).norm() < 20.0)
          (*w.layers.obstacle_height_m)(r, c) = 50.0;
      }
    }
    const double clearance = 15.0;
    const DlaCorridorEvaluator dla;
    const StencilCostModel stencil(w.lattice, dla, test::lattice_scene(w.layers, w.vehicle));
    const TrackConstraints constraints(w.lattice, w.layers, clearance);
    LatticeGoal goal = goal_at(w, 4, 8, 10.0);
    goal.heading_tolerance_rad = 0.4;
    goal.altitude_tolerance_m = 1.0;  // the low layer
    LatticePlannerOptions o;
    o.lambda_per_s = 1e-9;
    const LatticePlan plan =
        LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(4, -8), goal);
    ASSERT_EQ(plan.status, LatticeStatus::found) << v.name << ": " << plan.message;

    for (const auto& f : check_feasibility(plan.trajectory, w.vehicle, 0.0))
      EXPECT_TRUE(f.feasible) << f.reason;
    const State end = plan.trajectory.end();
    EXPECT_LE((end.position_ne() - goal.pose.position_ned_m.head<2>()).norm(), 10.0 + 1e-9);
    EXPECT_LE(std::abs(end.altitude_m() - 40.0), 1.0);
    EXPECT_LE(std::abs(wrap_pi(end.heading_rad - goal.pose.heading_rad)), 0.4 + 1e-9);
    for (const State& s : plan.trajectory.sample_by_distance(1.0)) {
      const CellIndex c = g.cell_of(s.position_ne()).value();
      EXPECT_EQ((*w.layers.no_fly)[c], 0.0) << "no-fly at t = " << s.time_s;
      const double above =
          s.altitude_m() - (*w.layers.terrain_height_m)[c] - (*w.layers.obstacle_height_m)[c];
      EXPECT_GE(above, clearance - 1e-9) << "t = " << s.time_s;
    }
    EXPECT_EQ(plan.states.size(), plan.moves.size() + 1);
    EXPECT_GT(plan.expanded, 0u);
    EXPECT_NE(plan.report.find("found"), std::string::npos);
  }
}

TEST(LatticePlanner, FlightTimeFallsAndRiskRisesWithLambda) {
  const BlobWorld w;
  const DlaCorridorEvaluator dla;
  const StencilCostModel stencil(w.lattice, dla, test::lattice_scene(w.layers, w.vehicle));
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticeGoal goal = goal_at(w, 0, 9);
  const double base =
      balanced_lambda(LatticePlanner(w.lattice, constraints, stencil), {0, -9, 4, 0});
  std::vector<LatticePlan> plans;
  for (double f : {0.0, 0.01, 0.1, 1.0, 10.0, 100.0}) {
    LatticePlannerOptions o;
    o.lambda_per_s = f * base;
    plans.push_back(LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(0, -9), goal));
    ASSERT_EQ(plans.back().status, LatticeStatus::found);
  }
  for (std::size_t i = 1; i < plans.size(); ++i) {
    // Optimal plans at lambda_1 < lambda_2 satisfy T_2 <= T_1 and R_2 >= R_1 exactly; 1e-9
    // relative allows for the summation order.
    EXPECT_LE(plans[i].duration_s, plans[i - 1].duration_s * (1.0 + 1e-9)) << i;
    EXPECT_GE(plans[i].risk_per_mission, plans[i - 1].risk_per_mission * (1.0 - 1e-9)) << i;
  }
  EXPECT_LT(plans.back().duration_s, plans.front().duration_s);
  EXPECT_GT(plans.back().risk_per_mission, plans.front().risk_per_mission);
}

TEST(LatticePlanner, SaysWhichConstraintBlocksTheStartOrGoal) {
  World w(40);
  const GridGeometry& g = w.layers.geometry();
  w.layers.no_fly = Grid<double>(g, 0.0);
  const Vec2 goal_point = w.lattice.position_ne({5, 6, 0, 0});
  const Vec2 start_point = w.lattice.position_ne({-5, -6, 0, 0});
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const Vec2 p = g.cell_center({r, c});
      if ((p - goal_point).norm() < 30.0 || (p - start_point).norm() < 8.0)
        (*w.layers.no_fly)(r, c) = 1.0;
    }
  }
  const DlaCorridorEvaluator dla;
  const StencilCostModel stencil(w.lattice, dla, test::lattice_scene(w.layers, w.vehicle));
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticePlanner planner(w.lattice, constraints, stencil);

  const LatticePlan goal_blocked = planner.plan(w.pose(0, 0), goal_at(w, 5, 6, 10.0));
  EXPECT_EQ(goal_blocked.status, LatticeStatus::goal_blocked);
  EXPECT_NE(goal_blocked.message.find("no-fly zone"), std::string::npos) << goal_blocked.message;
  EXPECT_TRUE(goal_blocked.trajectory.empty());

  // A goal between the lattice points, with no lattice state within its tolerance, is reached
  // by a connector to the exact goal point: in the zone, that is goal_blocked too (it was
  // no_path after expanding every reachable state).
  LatticeGoal between = goal_at(w, 5, 6, 1.0);
  between.pose.position_ned_m.y() += 0.5 * w.lattice.library().spacing_m();
  const LatticePlan off_lattice = planner.plan(w.pose(0, 0), between);
  EXPECT_EQ(off_lattice.status, LatticeStatus::goal_blocked) << off_lattice.message;
  EXPECT_NE(off_lattice.message.find("no-fly zone"), std::string::npos) << off_lattice.message;

  const LatticePlan start_blocked = planner.plan(w.pose(-5, -6), goal_at(w, 0, 0));
  EXPECT_EQ(start_blocked.status, LatticeStatus::start_blocked);
  EXPECT_NE(start_blocked.message.find("start: no-fly zone"), std::string::npos)
      << start_blocked.message;

  // Any start heading is connected to the lattice (issue 11 part 8); a start off the lattice
  // points is not.
  Pose skew = w.pose(0, 0);
  skew.heading_rad += 0.1;
  const LatticePlan turned = planner.plan(skew, goal_at(w, 0, 8));
  ASSERT_EQ(turned.status, LatticeStatus::found) << turned.message;
  EXPECT_FALSE(turned.start_connector.empty());
  EXPECT_DOUBLE_EQ(turned.trajectory.start().heading_rad, skew.heading_rad);
  Pose shifted = w.pose(0, 0);
  shifted.position_ned_m.x() += 3.0;
  const LatticePlan off = planner.plan(shifted, goal_at(w, 2, 2));
  EXPECT_EQ(off.status, LatticeStatus::start_blocked);
  EXPECT_NE(off.message.find("is not on the lattice"), std::string::npos) << off.message;

  LatticePlannerOptions o;
  o.max_expansions = 5;
  const LatticePlan limited =
      LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(0, 0), goal_at(w, 0, 8));
  EXPECT_EQ(limited.status, LatticeStatus::no_path);
  EXPECT_NE(limited.message.find("max_expansions"), std::string::npos);

  LatticeGoal bad = goal_at(w, 0, 8);
  bad.position_tolerance_m = -1.0;
  EXPECT_THROW(planner.plan(w.pose(0, 0), bad), InputError);
  LatticePlannerOptions neg;
  neg.lambda_per_s = -1.0;
  EXPECT_THROW(LatticePlanner(w.lattice, constraints, stencil, neg), InputError);
}

// Marks no-fly every cell 40-60 m from the lattice point (north, east): a ring no move crosses.
void add_no_fly_ring_around(World& w, int north, int east) {
  const GridGeometry& g = w.layers.geometry();
  w.layers.no_fly = Grid<double>(g, 0.0);
  const Vec2 centre = w.lattice.position_ne({north, east, 0, 0});
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const double d = (g.cell_center({r, c}) - centre).norm();
      if (d > 40.0 && d < 60.0)
        (*w.layers.no_fly)(r, c) = 1.0;
    }
  }
}

TEST(LatticePlanner, UnreachableGoalInsideANoFlyRingIsNoPath) {
  World w(40);
  add_no_fly_ring_around(w, 5, 6);
  const MapCostModel map(w.lattice, w.layers.population_ppm2);
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticePlan plan =
      LatticePlanner(w.lattice, constraints, map).plan(w.pose(0, 0), goal_at(w, 5, 6));
  EXPECT_EQ(plan.status, LatticeStatus::no_path);
  EXPECT_NE(plan.message.find("cannot be reached"), std::string::npos) << plan.message;
  EXPECT_GT(plan.expanded, 100u);
}

// A goal closer to the map's border than a move's risk footprint reaches cannot be entered with
// the footprint on the map: the no_path message says so (it named no cause), and only then.
TEST(LatticePlanner, AGoalTooCloseToTheBorderForTheFootprintIsNoPathNamingTheBorder) {
  World w(40);
  const DlaCorridorEvaluator dla;
  const StencilCostModel stencil(w.lattice, dla, test::lattice_scene(w.layers, w.vehicle));
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticePlanner planner(w.lattice, constraints, stencil);
  const LatticePlan edge = planner.plan(w.pose(0, 0), goal_at(w, w.lattice.north_max(), 0));
  ASSERT_EQ(edge.status, LatticeStatus::no_path) << edge.message;
  EXPECT_NE(edge.message.find("from the map's north border, closer than the"), std::string::npos)
      << edge.message;
  EXPECT_NE(edge.message.find("footprint"), std::string::npos) << edge.message;

  // Unreachable inside a no-fly ring in the middle of the map: no word of the border.
  add_no_fly_ring_around(w, 5, 6);
  const TrackConstraints ring(w.lattice, w.layers);
  const LatticePlan inside =
      LatticePlanner(w.lattice, ring, stencil).plan(w.pose(0, 0), goal_at(w, 5, 6));
  ASSERT_EQ(inside.status, LatticeStatus::no_path) << inside.message;
  EXPECT_EQ(inside.message.find("border"), std::string::npos) << inside.message;
}

TEST(LatticePlanner, SamePlanEveryRun) {
  const BlobWorld w;
  const MapCostModel map(w.lattice, w.layers.population_ppm2);
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticePlanner planner(w.lattice, constraints, map);
  const LatticePlan a = planner.plan(w.pose(0, -9), goal_at(w, 0, 9));
  const LatticePlan b = planner.plan(w.pose(0, -9), goal_at(w, 0, 9));
  EXPECT_EQ(a.moves, b.moves);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.expanded, b.expanded);
}

// A 40 x 40 world with random density and sheltering, a no-fly bar across the middle and a
// 50 m tower: the scene of the heuristic and edge-kernel tests below (issue 14 part 3).
struct ObstacleWorld : World {
  ObstacleWorld() : World(40) {
    test::randomise(layers, 0.001, 0.02, 31, 6.0);
    test::add_no_fly_box(layers, -15.0, 15.0, -120.0, 90.0);
    test::add_tower(layers, Vec2(80.0, -60.0), 20.0, 50.0);
  }
};

TEST(LatticePlanner, EveryHeuristicFindsTheSameOptimumAndTheRelaxedOneExpandsLeast) {
  const ObstacleWorld w;
  const DlaCorridorEvaluator dla;
  const RiskScene scene = test::lattice_scene(w.layers, w.vehicle);
  const StencilCostModel stencil(w.lattice, dla, scene);
  const MapCostModel map(w.lattice, w.layers.population_ppm2);
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticeGoal goal = goal_at(w, 7, 4);
  for (const EdgeCostModel* model :
       {static_cast<const EdgeCostModel*>(&stencil), static_cast<const EdgeCostModel*>(&map)}) {
    const double lambda0 =
        balanced_lambda(LatticePlanner(w.lattice, constraints, *model), {-7, -5, 4, 0});
    for (double lambda : {0.0, lambda0}) {
      std::vector<LatticePlan> plans;
      for (LatticeHeuristicKind kind : {LatticeHeuristicKind::none, LatticeHeuristicKind::distance,
                                        LatticeHeuristicKind::relaxed}) {
        LatticePlannerOptions o;
        o.lambda_per_s = lambda;
        o.heuristic = kind;
        plans.push_back(
            LatticePlanner(w.lattice, constraints, *model, o).plan(w.pose(-7, -5), goal));
        ASSERT_EQ(plans.back().status, LatticeStatus::found) << plans.back().message;
        EXPECT_EQ(plans.back().heuristic, kind);
        EXPECT_LE(plans.back().lower_bound, plans.back().cost * (1.0 + 1e-12));
      }
      const std::string what = model->name() + " lambda " + std::to_string(lambda);
      // Dijkstra (none) is the reference optimum; 1e-9 allows for the summation order.
      EXPECT_NEAR(plans[1].cost, plans[0].cost, 1e-9 * plans[0].cost) << what;
      EXPECT_NEAR(plans[2].cost, plans[0].cost, 1e-9 * plans[0].cost) << what;
      EXPECT_LT(plans[2].expanded, plans[1].expanded) << what;
      EXPECT_LT(plans[1].expanded, plans[0].expanded) << what;
      EXPECT_GT(plans[2].lower_bound, plans[1].lower_bound) << what;
    }
  }
}

TEST(LatticePlanner, EdgeKernelCostsEveryEdgeExactlyAsTheModelAndConstraints) {
  // Every state, at the border too (where the kernel defers to the model): the successors are
  // the moves TrackConstraints allows and the model costs, with the model's risk to the bit.
  const ObstacleWorld w;
  const DlaCorridorEvaluator dla;
  const StencilCostModel stencil(w.lattice, dla, test::lattice_scene(w.layers, w.vehicle));
  Grid<double> marked = w.layers.population_ppm2;
  for (std::size_t r = 0; r < marked.rows(); r += 7)
    marked(r, (5 * r) % marked.cols()) = -1.0;
  const MapCostModel map(w.lattice, marked);
  const TrackConstraints constraints(w.lattice, w.layers);
  for (const EdgeCostModel* model :
       {static_cast<const EdgeCostModel*>(&stencil), static_cast<const EdgeCostModel*>(&map)}) {
    LatticePlannerOptions o;
    o.lambda_per_s = 1e-9;
    const LatticePlanner planner(w.lattice, constraints, *model, o);
    std::size_t edges = 0, refused = 0;
    for (std::uint64_t id = 0; id < w.lattice.state_count(); ++id) {
      const LatticeState s = w.lattice.state(id);
      const auto got = planner.successors(s);
      std::size_t k = 0;
      for (std::size_t m : w.library.moves_from(s.heading, s.layer, s.speed)) {
        const LatticeState t = w.lattice.apply(s, m);
        const auto risk = w.lattice.contains(t) && constraints.allowed(s, m)
                              ? model->risk(s, m)
                              : std::optional<double>();
        if (!risk) {
          ++refused;
          continue;
        }
        ASSERT_LT(k, got.size()) << to_string(s);
        EXPECT_EQ(got[k].move, m);
        EXPECT_EQ(got[k].target, t);
        EXPECT_EQ(got[k].target_id, w.lattice.id(t));
        EXPECT_EQ(got[k].risk_per_mission, *risk) << model->name() << " " << to_string(s);
        EXPECT_EQ(got[k].cost, *risk + 1e-9 * w.library.moves()[m].duration_s);
        ++k;
        ++edges;
      }
      EXPECT_EQ(k, got.size()) << to_string(s);
    }
    EXPECT_GT(edges, 10000u);
    EXPECT_GT(refused, 1000u);  // border, no-fly bar, tower, marked cells
  }
}

TEST(LatticePlanner, WeightedSearchStaysWithinItsBound) {
  const ObstacleWorld w;
  const DlaCorridorEvaluator dla;
  const StencilCostModel stencil(w.lattice, dla, test::lattice_scene(w.layers, w.vehicle));
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticeGoal goal = goal_at(w, 7, 4);
  const double lambda =
      balanced_lambda(LatticePlanner(w.lattice, constraints, stencil), {-7, -5, 4, 0});
  LatticePlannerOptions o;
  o.lambda_per_s = lambda;
  const LatticePlan optimal =
      LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(-7, -5), goal);
  ASSERT_EQ(optimal.status, LatticeStatus::found);
  EXPECT_EQ(optimal.suboptimality_bound, 1.0);
  for (double weight : {1.5, 3.0}) {
    o.heuristic_weight = weight;
    const LatticePlan p =
        LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(-7, -5), goal);
    ASSERT_EQ(p.status, LatticeStatus::found) << p.message;
    // The bound is the weight, or cost / lower_bound when that is smaller; it must hold.
    EXPECT_LE(p.suboptimality_bound, weight);
    EXPECT_GE(p.suboptimality_bound * optimal.cost, p.cost * (1.0 - 1e-9));
    EXPECT_GE(p.cost, optimal.cost * (1.0 - 1e-9));
    EXPECT_LE(p.cost, weight * optimal.cost);
    EXPECT_LE(p.expanded, optimal.expanded);
    EXPECT_NEAR(p.risk_per_mission + lambda * p.duration_s, p.cost, 1e-9 * p.cost);
  }
  o.heuristic_weight = 0.5;
  EXPECT_THROW(LatticePlanner(w.lattice, constraints, stencil, o), InputError);
}

TEST(LatticePlanner, AnytimeSearchImprovesWithinItsBudgetAndEndsOptimal) {
  const ObstacleWorld w;
  const DlaCorridorEvaluator dla;
  const StencilCostModel stencil(w.lattice, dla, test::lattice_scene(w.layers, w.vehicle));
  const TrackConstraints constraints(w.lattice, w.layers);
  const LatticeGoal goal = goal_at(w, 7, 4);
  LatticePlannerOptions o;
  o.lambda_per_s = balanced_lambda(LatticePlanner(w.lattice, constraints, stencil), {-7, -5, 4, 0});
  o.heuristic = LatticeHeuristicKind::distance;  // loose enough for the weights to matter
  const LatticePlan optimal =
      LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(-7, -5), goal);
  ASSERT_EQ(optimal.status, LatticeStatus::found);

  o.anytime_weights = {4.0, 2.0, 1.0};
  const LatticePlan full =
      LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(-7, -5), goal);
  ASSERT_EQ(full.status, LatticeStatus::found) << full.message;
  ASSERT_EQ(full.anytime.size(), 3u);
  EXPECT_NEAR(full.cost, optimal.cost, 1e-9 * optimal.cost);
  EXPECT_EQ(full.suboptimality_bound, 1.0);
  std::size_t total = 0;
  double previous = std::numeric_limits<double>::infinity();
  for (const AnytimeStep& step : full.anytime) {
    total += step.expanded;
    // Each search is pruned by the best plan so far: it finds a cheaper one or none (+inf).
    if (std::isfinite(step.cost)) {
      EXPECT_LT(step.cost, previous);
      previous = step.cost;
    }
  }
  EXPECT_EQ(full.expanded, total);
  EXPECT_NEAR(full.risk_per_mission + o.lambda_per_s * full.duration_s, full.cost,
              1e-9 * full.cost);

  // A budget that ends during the second search: the first plan, within its weight.
  o.max_expansions = full.anytime[0].expanded + 1;
  const LatticePlan cut =
      LatticePlanner(w.lattice, constraints, stencil, o).plan(w.pose(-7, -5), goal);
  ASSERT_EQ(cut.status, LatticeStatus::found) << cut.message;
  EXPECT_EQ(cut.anytime.size(), 1u);
  EXPECT_EQ(cut.cost, full.anytime[0].cost);
  EXPECT_LE(cut.suboptimality_bound, 4.0);
  EXPECT_GE(cut.suboptimality_bound * optimal.cost, cut.cost * (1.0 - 1e-9));
  EXPECT_LE(cut.expanded, o.max_expansions);

  o.anytime_weights = {1.5, 2.0};
  EXPECT_THROW(LatticePlanner(w.lattice, constraints, stencil, o), InputError);
}

TEST(LatticePlanner, AnOffLatticeGoalCostsTheSameWithEveryHeuristic) {
  // No lattice state within the goal's tolerances: goal connectors end the route, and the
  // relaxed heuristic is seeded around the goal instead of in its region.
  const ObstacleWorld w;
  const MapCostModel map(w.lattice, w.layers.population_ppm2);
  const TrackConstraints constraints(w.lattice, w.layers);
  LatticeGoal goal;
  goal.pose = Pose{Vec3(148.0, 95.0, -40.0), 1.0};
  goal.position_tolerance_m = 2.0;
  goal.altitude_tolerance_m = 2.0;
  goal.heading_tolerance_rad = 0.2;
  std::vector<LatticePlan> plans;
  for (LatticeHeuristicKind kind : {LatticeHeuristicKind::none, LatticeHeuristicKind::relaxed}) {
    LatticePlannerOptions o;
    o.heuristic = kind;
    plans.push_back(LatticePlanner(w.lattice, constraints, map, o).plan(w.pose(-7, -5), goal));
    ASSERT_EQ(plans.back().status, LatticeStatus::found) << plans.back().message;
    ASSERT_FALSE(plans.back().goal_connector.empty());
  }
  EXPECT_NEAR(plans[1].cost, plans[0].cost, 1e-9 * plans[0].cost);
  EXPECT_LT(plans[1].expanded, plans[0].expanded);
}

}  // namespace
}  // namespace riskplan
