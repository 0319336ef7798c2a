// lattice_bench: the lattice planner (issue 6) on 5 km x 5 km at 25 m cells, 16 headings, 3
// altitude layers, two airspeeds, DLA stencil costs, across a map with dense blobs between start
// and goal. Goal: planning under 2 s. Prints one summary line (medians of repeated runs): the
// library and stencil set-up times, planning time, states expanded and expanded per second.
//
// Usage: lattice_bench [repeats]   (default 5)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan/optimizer/edge_cost.hpp"
#include "riskplan/optimizer/lattice.hpp"
#include "riskplan/optimizer/lattice_planner.hpp"
#include "riskplan/optimizer/primitive_library.hpp"
#include "riskplan/risk/dla_corridor.hpp"

namespace {

using namespace riskplan;

// Processor time of this process [s]: on a shared machine the wall time also counts waiting.
double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double seconds(const std::function<void()>& run) {
  const auto t0 = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// 200 x 200 cells of 25 m, north edge 5000 m, west edge 0: a low background density with a
// seeded random texture and a dozen dense blobs (up to 0.01 people/m^2) around the diagonal.
Layers bench_layers() {
  GridGeometry g;
  g.north_m = 5000.0;
  g.west_m = 0.0;
  g.cell_m = 25.0;
  g.rows = 200;
  g.cols = 200;
  Layers layers;
  layers.population_ppm2 = Grid<double>(g, 0.0);
  Rng rng(2026);
  for (double& v : layers.population_ppm2.values())
    v = rng.uniform(1e-5, 2e-4);
  for (int b = 0; b < 12; ++b) {
    const Vec2 c(rng.uniform(1000.0, 4000.0), rng.uniform(1000.0, 4000.0));
    const double r = rng.uniform(150.0, 400.0);
    const double peak = rng.uniform(2e-3, 1e-2);
    for (std::size_t i = 0; i < g.rows; ++i) {
      for (std::size_t j = 0; j < g.cols; ++j) {
        const double d2 = (g.cell_center({i, j}) - c).squaredNorm();
        layers.population_ppm2(i, j) += peak * std::exp(-d2 / (2.0 * r * r));
      }
    }
  }
  return layers;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const Layers layers = bench_layers();
  const Vehicle vehicle = catalogue_vehicle("Talon");
  RiskScene scene{layers, vehicle, {}, {}, 0.0, 7};
  scene.failure_rates.ballistic_per_h = 0.01;

  PrimitiveLibraryOptions lo;
  lo.altitude_layers_m = {40.0, 70.0, 100.0};
  lo.headings = 16;
  lo.lattice_spacing_m = 25.0;
  std::optional<PrimitiveLibrary> library;
  const double library_s = seconds([&] { library.emplace(vehicle, lo); });
  const Vec2 start_ne(512.5, 512.5);  // a cell centre 500 m in from the south-west corner
  const Lattice lattice(*library, layers.geometry(), start_ne);
  const DlaCorridorEvaluator dla;
  std::optional<StencilCostModel> stencil;
  const double stencil_s = seconds([&] { stencil.emplace(lattice, dla, scene); });
  const TrackConstraints constraints(lattice, layers);

  const LatticeState start{0, 0, 2, 0};  // heading north-east in the low layer
  LatticeGoal goal;
  goal.pose = lattice.pose({160, 160, 2, 0});  // 4 km north and 4 km east
  goal.position_tolerance_m = 30.0;
  goal.altitude_tolerance_m = 100.0;

  // lambda: one second of flight weighs as much as the risk of a second over the background.
  double risk = 0.0, time = 0.0;
  for (std::size_t m : library->moves_from(start.heading, start.layer)) {
    risk += stencil->risk(start, m).value_or(0.0);
    time += library->moves()[m].duration_s;
  }
  LatticePlannerOptions po;
  po.lambda_per_s = risk / time;
  const LatticePlanner planner(lattice, constraints, *stencil, po);

  std::vector<double> plan_s, plan_cpu_s;
  LatticePlan plan;
  for (int i = 0; i < repeats; ++i) {
    const double c0 = cpu_seconds();
    plan_s.push_back(seconds([&] { plan = planner.plan(lattice.pose(start), goal); }));
    plan_cpu_s.push_back(cpu_seconds() - c0);
  }
  if (plan.status != LatticeStatus::found) {
    std::printf("lattice_bench: %s\n", plan.report.c_str());
    return 1;
  }
  const double t = median(plan_s);
  const double cpu = median(plan_cpu_s);
  std::printf(
      "lattice_bench 200x200 cells of 25 m, 16 headings, 3 layers, %zu moves, %llu states: "
      "library %.3f s, dla stencils %.3f s, plan median %.3f s wall %.3f s cpu (goal < 2 s), "
      "%zu expanded, %.0f expanded/s (cpu), %zu edges, path %zu moves %.0f m %.0f s, risk %.3g "
      "per mission\n",
      library->moves().size(), static_cast<unsigned long long>(lattice.state_count()), library_s,
      stencil_s, t, cpu, plan.expanded, static_cast<double>(plan.expanded) / cpu, plan.generated,
      plan.moves.size(), plan.length_m, plan.duration_s, plan.risk_per_mission);
  return 0;
}
