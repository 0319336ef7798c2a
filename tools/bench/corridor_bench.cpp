// corridor_bench: the DLA and SIF corridor evaluators (issue 4) on a 50-primitive trajectory
// with turns over a 1000 x 1000 grid of 10 m cells. Goals: DLA under 5 ms, SIF under 20 ms once
// its table is built. Prints one line per measurement (median of repeated runs).
//
// Usage: corridor_bench [repeats]   (default 30)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"
#include "riskplan/risk/evaluators/sif_table.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

double median_ms(int repeats, const std::function<void()>& run) {
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

Layers bench_layers() {
  GridGeometry g;
  g.north_m = 0.0;
  g.west_m = 0.0;
  g.cell_m = 10.0;
  g.rows = 1000;
  g.cols = 1000;
  Layers layers;
  layers.population_ppm2 = Grid<double>(g, 0.0);
  Rng rng(2024);
  for (double& v : layers.population_ppm2.values())
    v = rng.uniform(0.0, 4e-3);
  return layers;
}

// 50 primitives: 10 s legs and 8 s turns alternating right and left, at 20 m/s and 50 m,
// heading north-east from the south-west corner (about 9 km of track). With `climbs`, every
// other leg and turn climbs or descends at 1.5 m/s, so the DLA and SIF change along them and
// those primitives are cut into 5 m pieces.
Trajectory bench_trajectory(bool climbs) {
  std::vector<Primitive> p;
  for (int i = 0; i < 50; ++i) {
    const double hdot = climbs && (i / 2) % 2 == 1 ? ((i / 4) % 2 == 0 ? 1.5 : -1.5) : 0.0;
    if (i % 2 == 0)
      p.push_back({20.0, hdot, 0.0, 10.0});
    else
      p.push_back({20.0, hdot, (i % 4 == 1 ? 0.12 : -0.12), 8.0});
  }
  return Trajectory({Vec3(-9500.0, 500.0, -50.0), 0.25 * kPi}, p);
}

Vehicle bench_vehicle() {
  Vehicle v;
  v.name = "bench wing";
  v.type = VehicleType::fixed_wing;
  v.mass_kg = 3.75;
  v.max_power_w = 300.0;
  v.cruise_speed_mps = 20.0;
  v.fixed_wing = {0.43, 1.718, 0.035, 0.0618, 1.2, 3.0};
  v.descent.frontal_area_m2 = 0.1;
  v.descent.ballistic_drag_coef = Distribution::normal(0.9, 0.2);
  return v;
}

void report(const char* what, double ms, std::size_t primitives, const char* goal) {
  std::printf(
      "corridor_bench %-34s 50 primitives, 1000x1000 cells of 10 m: median %8.3f ms "
      "(%7.1f us per primitive)%s\n",
      what, ms, 1000.0 * ms / static_cast<double>(primitives), goal);
}

}  // namespace

static int run(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
  const Layers layers = bench_layers();
  const Vehicle vehicle = bench_vehicle();
  RiskScene scene{layers, vehicle, {}, {}, 0.0, 7};
  scene.failure_rates.ballistic_per_h = 0.01;
  const Trajectory trajectory = bench_trajectory(false);
  const Trajectory climbing = bench_trajectory(true);
  const std::size_t n = trajectory.size();

  const DlaCorridorEvaluator dla;
  double sink = 0.0;
  const double dla_ms =
      median_ms(repeats, [&] { sink += dla.evaluate(trajectory, scene).fatalities_per_mission; });
  report("dla (cells kept)", dla_ms, n, "  goal < 5 ms");

  CorridorOptions bare;
  bare.keep_cells = false;
  const DlaCorridorEvaluator dla_bare(bare);
  const double dla_bare_ms = median_ms(
      repeats, [&] { sink += dla_bare.evaluate(trajectory, scene).fatalities_per_mission; });
  report("dla (totals only)", dla_bare_ms, n, "");

  CorridorOptions drag;
  drag.fall_model = FallModel::ballistic;
  const DlaCorridorEvaluator dla_drag(drag);
  dla_drag.evaluate(trajectory, scene);  // builds the shared ballistic table once
  const double dla_drag_ms = median_ms(
      repeats, [&] { sink += dla_drag.evaluate(trajectory, scene).fatalities_per_mission; });
  report("dla (drag fall)", dla_drag_ms, n, "");
  const double dla_climb_ms =
      median_ms(repeats, [&] { sink += dla.evaluate(climbing, scene).fatalities_per_mission; });
  report("dla (with climbs, 5 m pieces)", dla_climb_ms, n, "");

  const SifOptions sif_options;
  const auto t0 = std::chrono::steady_clock::now();
  const auto table =
      std::make_shared<const SifTable>(SifTable::build(sif_table_spec(sif_options, scene)));
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("corridor_bench %-34s %zu nodes x %zu draws: %.2f s (once; cached by the CLI)\n",
              "sif table build", table->node_count(), sif_options.samples, build_s);
  const SifCorridorEvaluator sif(sif_options, table);
  const double sif_ms =
      median_ms(repeats, [&] { sink += sif.evaluate(trajectory, scene).fatalities_per_mission; });
  report("sif (table cached)", sif_ms, n, "  goal < 20 ms");
  const double sif_climb_ms =
      median_ms(repeats, [&] { sink += sif.evaluate(climbing, scene).fatalities_per_mission; });
  report("sif (table, with climbs)", sif_climb_ms, n, "");

  const SifCorridorEvaluator sif_fresh(sif_options);
  const double fresh_ms = median_ms(std::max(1, repeats / 5), [&] {
    sink += sif_fresh.evaluate(trajectory, scene).fatalities_per_mission;
  });
  report("sif (fresh Monte Carlo)", fresh_ms, n, "");
  const double fresh_climb_ms = median_ms(std::max(1, repeats / 10), [&] {
    sink += sif_fresh.evaluate(climbing, scene).fatalities_per_mission;
  });
  report("sif (fresh Monte Carlo, with climbs)", fresh_climb_ms, n, "");
  std::printf("corridor_bench totals: DLA %.6g, SIF %.6g fatalities per mission (checksum %.3g)\n",
              dla.evaluate(trajectory, scene).fatalities_per_mission,
              sif.evaluate(trajectory, scene).fatalities_per_mission, sink);
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("corridor_bench", [&] { return run(argc, argv); });
}
