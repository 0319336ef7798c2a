// lattice_bench: the lattice planner (issues 6, 14) on 5 km x 5 km at 25 m cells, 16 headings,
// 3 altitude layers, three airspeeds, DLA stencil costs, across a map with dense blobs between
// start and goal. Goal (issue 14): planning under 0.5 s. In one run, so that the ratios do not
// depend on the machine's load, it plans with the straight-line heuristic of issue 6
// ("distance"), the relaxed-lattice heuristic of issue 14 ("relaxed", the default) and the
// relaxed one weighted by 1.5 (weighted A*, off by default), and prints per run (medians of
// repeated plans): the planner's set-up (the relaxed heuristic's lambda-independent table),
// the plan time (wall and processor; it includes the heuristic's per-goal table), states
// expanded, expanded per second, edges costed, the heuristic at the start over the optimum,
// and the path; then the ratios of relaxed to distance.
//
// Usage: lattice_bench [repeats] [distance|relaxed]   (default 5 repeats, every heuristic)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan/optimizer/edge_cost.hpp"
#include "riskplan/optimizer/lattice.hpp"
#include "riskplan/optimizer/lattice_planner.hpp"
#include "riskplan/optimizer/primitive_library.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

#include "bench_main.hpp"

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

static int run(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  // "relaxed" or "distance" plans with that heuristic only (for profilers); default: both.
  const std::string only = argc > 2 ? argv[2] : "";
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

  // One planner per heuristic, the old (distance) and the new (relaxed) in the same run.
  struct Run {
    LatticeHeuristicKind kind;
    double weight;
    std::vector<double> wall_s, cpu_s, heuristic_s;
    LatticePlan plan;
    double setup_s = 0.0;
    double setup_cpu_s = 0.0;
  };
  std::vector<Run> runs;
  if (only != "relaxed")
    runs.push_back({LatticeHeuristicKind::distance, 1.0, {}, {}, {}, {}, 0.0, 0.0});
  if (only != "distance")
    runs.push_back({LatticeHeuristicKind::relaxed, 1.0, {}, {}, {}, {}, 0.0, 0.0});
  if (only.empty())
    runs.push_back({LatticeHeuristicKind::relaxed, 1.5, {}, {}, {}, {}, 0.0, 0.0});
  std::vector<std::optional<LatticePlanner>> planners(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    LatticePlannerOptions o = po;
    o.heuristic = runs[k].kind;
    o.heuristic_weight = runs[k].weight;
    const double c0 = cpu_seconds();
    runs[k].setup_s = seconds([&] { planners[k].emplace(lattice, constraints, *stencil, o); });
    runs[k].setup_cpu_s = cpu_seconds() - c0;
  }
  for (int i = 0; i < repeats; ++i) {
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const double c0 = cpu_seconds();
      runs[k].wall_s.push_back(
          seconds([&] { runs[k].plan = planners[k]->plan(lattice.pose(start), goal); }));
      runs[k].cpu_s.push_back(cpu_seconds() - c0);
      runs[k].heuristic_s.push_back(runs[k].plan.heuristic_seconds);
    }
  }
  for (const Run& r : runs) {
    if (r.plan.status != LatticeStatus::found) {
      std::printf("lattice_bench: %s\n", r.plan.report.c_str());
      return 1;
    }
  }
  std::printf(
      "lattice_bench 200x200 cells of 25 m, 16 headings, 3 layers, %u airspeeds, %zu moves, "
      "%llu states: library %.3f s, dla stencils %.3f s\n",
      library->speed_count(), library->moves().size(),
      static_cast<unsigned long long>(lattice.state_count()), library_s, stencil_s);
  for (const Run& r : runs) {
    const double cpu = median(r.cpu_s);
    const std::string name =
        std::string(to_string(r.kind)) + (r.weight > 1.0 ? " x" + std::to_string(r.weight) : "");
    std::printf(
        "  %-17s: set-up %.3f s (%.3f s cpu), plan %.3f s wall %.3f s cpu (goal < 0.5 s; heuristic "
        "table %.3f s), %zu expanded, %.0f expanded/s, %zu edges, h(start)/cost %.3f, cost %.6g "
        "(bound x%.3f), path %zu moves %.0f m %.0f s, risk %.4g per mission\n",
        name.substr(0, name.find_last_not_of('0') + 1).c_str(), r.setup_s, r.setup_cpu_s,
        median(r.wall_s), cpu, median(r.heuristic_s), r.plan.expanded,
        static_cast<double>(r.plan.expanded) / cpu, r.plan.generated,
        r.plan.lower_bound / r.plan.cost, r.plan.cost, r.plan.suboptimality_bound,
        r.plan.moves.size(), r.plan.length_m, r.plan.duration_s, r.plan.risk_per_mission);
  }
  if (runs.size() < 2)
    return 0;
  const Run& old_run = runs[0];
  const Run& new_run = runs[1];
  std::printf(
      "  relaxed vs distance: expanded x%.4f, edges x%.4f, plan cpu x%.3f, plan wall x%.3f; same "
      "cost %s (relative difference %.2g), same moves %s\n",
      static_cast<double>(new_run.plan.expanded) / static_cast<double>(old_run.plan.expanded),
      static_cast<double>(new_run.plan.generated) / static_cast<double>(old_run.plan.generated),
      median(new_run.cpu_s) / median(old_run.cpu_s),
      median(new_run.wall_s) / median(old_run.wall_s),
      new_run.plan.cost == old_run.plan.cost ? "yes" : "no",
      std::abs(new_run.plan.cost - old_run.plan.cost) / old_run.plan.cost,
      new_run.plan.moves == old_run.plan.moves ? "yes" : "no");
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("lattice_bench", [&] { return run(argc, argv); });
}
