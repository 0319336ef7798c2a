// nlp_bench: NLP refinement (issue 6) of a 30-primitive path around a dense population blob on a
// 2 km x 2 km map of 20 m cells, DLA risk field, lambda = 3e-8 fatalities per second. Goal: under
// 5 s per backend. The vehicle is the catalogue's Talon. Prints one summary line per backend
// (median wall time of repeated solves, with the iterations, evaluations and exact risk of the
// last).
//
// Usage: nlp_bench [repeats]   (default 3)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "riskplan/core/layers.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan/optimizer/nlp_solver.hpp"
#include "riskplan/optimizer/risk_field.hpp"
#include "riskplan/optimizer/trajectory_problem.hpp"
#include "riskplan/risk/dla_corridor.hpp"

namespace {

using namespace riskplan;

Layers bench_layers() {
  GridGeometry g;
  g.cell_m = 20.0;
  g.rows = 100;
  g.cols = 100;
  Layers layers;
  layers.population_ppm2 = Grid<double>(g, 0.0);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const double d2 = (g.cell_center({r, c}) - Vec2(-1000.0, 1000.0)).squaredNorm();
      layers.population_ppm2(r, c) = 1e-5 + 3e-3 * std::exp(-0.5 * d2 / (250.0 * 250.0));
    }
  }
  return layers;
}

// A fly-by detour 250 m north of the blob, each of its 3 primitives cut into 10.
Trajectory bench_path() {
  WaypointOptions w;
  w.airspeed_mps = 18.0;
  w.turn_rate_radps = 0.15;
  const Trajectory t = trajectory_from_waypoints(
      {Vec3(-1000.0, 200.0, -100.0), Vec3(-750.0, 1000.0, -100.0), Vec3(-1000.0, 1800.0, -100.0)},
      w);
  std::vector<Primitive> out;
  for (const Primitive& p : t.primitives()) {
    for (int i = 0; i < 10; ++i)
      out.push_back(
          Primitive{p.airspeed_mps, p.climb_rate_mps, p.turn_rate_radps, p.duration_s / 10.0});
  }
  return Trajectory(t.start(), out);
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const Layers layers = bench_layers();
  const Vehicle vehicle = catalogue_vehicle("Talon");
  const RiskScene scene{layers, vehicle, Wind{}, FailureRates{1e-3, 0.0, 0.0, 0.0}, 0.0, 1};
  const DlaCorridorEvaluator dla;
  const RiskField field = RiskField::for_linear_evaluator(dla, scene, {100.0, 18.0});
  TrajectoryGoal goal;
  goal.position_ned_m = Vec3(-1000.0, 1800.0, -100.0);
  goal.position_tolerance_m = 20.0;
  TrajectoryProblemOptions o;
  o.lambda_per_s = 3e-8;
  o.min_altitude_m = 60.0;
  o.max_altitude_m = 120.0;
  const TrajectoryProblem problem(field, scene, bench_path(), goal, o);
  for (const char* name : {"nlopt", "ipopt"}) {
    const auto solver = make_nlp_solver(name);
    std::vector<double> seconds;
    RefinementResult last;
    for (int i = 0; i < repeats; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      last = refine_trajectory(problem, *solver, dla);
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
    std::printf(
        "nlp_bench %-12s primitives %zu variables %zu constraints %zu: median %.3f s (goal < 5 s), "
        "iterations %zu, evaluations %zu, status %s, risk %.4g -> %.4g per mission (%s)\n",
        solver->name().c_str(), problem.start().size(), problem.variable_count(),
        problem.constraint_count(), seconds[seconds.size() / 2], last.summary.iterations,
        last.summary.evaluations, last.summary.status.c_str(), last.start_fatalities_per_mission,
        last.final_fatalities_per_mission, last.improved ? "improved" : "start kept");
  }
  return 0;
}
