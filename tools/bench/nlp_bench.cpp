// nlp_bench: NLP refinement (issue 6) of a 30-primitive path around a dense population blob on a
// 2 km x 2 km map of 20 m cells, DLA risk field, lambda = 3e-8 fatalities per second. Goal: under
// 5 s per backend. The vehicle is the catalogue's Talon. Prints one summary line per backend and
// form (median wall time of repeated solves, with the iterations, evaluations and exact risk of
// the last): before issue 14 (central-difference derivatives, one clearance row per track
// sample, Ipopt on the dense single-shooting form) and after it (exact derivatives, a smooth
// minimum per primitive, Ipopt on the sparse multiple-shooting form), on the same problem and run;
// and "banded", SLSQP on the form PlanPipeline gives it (one row per two-sided limit).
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
#include "riskplan/risk/evaluators/dla_corridor.hpp"

#include "bench_main.hpp"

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

static int run(int argc, char** argv) {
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
  TrajectoryProblemOptions per_sample = o;
  per_sample.smooth_min_clearance = false;
  TrajectoryProblemOptions banded = o;
  banded.one_row_per_band = true;  // as PlanPipeline poses it for SLSQP
  const TrajectoryProblem after(field, scene, bench_path(), goal, o);
  const TrajectoryProblem after_banded(field, scene, bench_path(), goal, banded);
  const TrajectoryProblem before(field, scene, bench_path(), goal, per_sample);
  struct Run {
    const char* form;
    const char* solver;
    NlpDerivatives derivatives;
    const TrajectoryProblem* problem;
  };
  const Run runs[] = {
      {"before", "nlopt", NlpDerivatives::central_differences, &before},
      {"after", "nlopt", NlpDerivatives::exact, &after},
      {"banded", "nlopt", NlpDerivatives::exact, &after_banded},
      {"before", "ipopt-dense", NlpDerivatives::central_differences, &before},
      {"after", "ipopt", NlpDerivatives::exact, &after},
  };
  for (const Run& run : runs) {
    const auto solver = make_nlp_solver(run.solver);
    NlpOptions options;
    options.derivatives = run.derivatives;
    std::vector<double> seconds;
    RefinementResult last;
    for (int i = 0; i < repeats; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      last = refine_trajectory(*run.problem, *solver, dla, options);
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
    std::printf(
        "nlp_bench %-6s %-12s %-19s primitives %zu variables %zu constraints %zu: median %.3f s "
        "(goal < 5 s), iterations %zu, evaluations %zu, status %s, risk %.4g -> %.4g per mission "
        "(%s)\n",
        run.form, solver->name().c_str(),
        run.derivatives == NlpDerivatives::exact ? "exact" : "central-differences",
        run.problem->start().size(), last.summary.variables, last.summary.constraints,
        seconds[seconds.size() / 2], last.summary.iterations, last.summary.evaluations,
        last.summary.status.c_str(), last.start_fatalities_per_mission,
        last.final_fatalities_per_mission, last.improved ? "improved" : "start kept");
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("nlp_bench", [&] { return run(argc, argv); });
}
