// replan_bench: re-planning from the midpoint of the city crossing after a no-fly square appears
// on the route ahead (issue 14 part 5; goal under 0.5 s). Plans the route first (as `plan`, per
// solver), marks a 200 m no-fly square centred on the route 60 s past its midpoint, and times
// api::replan from the midpoint. Prints per solver: the first plan's wall time, the re-plan's wall
// time, its exact risk and duration, and the exact risk of flying on along the old route (which
// crosses the new square, so it is not legal), and which start the returned route came from:
// the NLP refines the new lattice route and the rest of the old route (the first plan's NLP
// solution) side by side and keeps the better; then with PlanRequest::repair_first, which keeps
// the refined old route without refining the lattice route when it beats that route unrefined.
//
// Usage: replan_bench [mission.yaml] (default missions/examples/city_crossing.yaml, run from the
// repository root)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "riskplan/api/api.hpp"
#include "riskplan/api/plan.hpp"
#include "riskplan/api/replan.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Marks every no-fly cell whose centre lies within 100 m (north and east) of `centre`.
void add_no_fly_square(Layers& layers, const Vec2& centre) {
  if (!layers.no_fly)
    layers.no_fly = Grid<double>(layers.geometry(), 0.0);
  Grid<double>& g = *layers.no_fly;
  for (std::size_t r = 0; r < g.rows(); ++r) {
    for (std::size_t c = 0; c < g.cols(); ++c) {
      const Vec2 p = g.geometry().cell_center({r, c});
      if (std::abs(p.x() - centre.x()) < 100.0 && std::abs(p.y() - centre.y()) < 100.0)
        g[{r, c}] = 1.0;
    }
  }
}

}  // namespace

static int run(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "missions/examples/city_crossing.yaml";
  for (const char* solver : {"none", "nlopt"}) {
    Mission m = api::load(file);
    api::PlanRequest request;
    request.solver = solver;
    request.nlp_iterations = 100;  // the CLI's default
    auto t0 = std::chrono::steady_clock::now();
    const PlanResult first = api::plan(m, request);
    const double first_s = seconds_since(t0);
    if (first.status != PlanStatus::planned) {
      std::printf("replan_bench: %s: the first plan failed: %s\n", solver, first.message.c_str());
      return 1;
    }
    const double half = 0.5 * first.trajectory.duration_s();
    add_no_fly_square(m.layers, first.trajectory.state_at(half + 60.0).position_ne());
    m.trajectories.insert(m.trajectories.begin(),
                          NamedTrajectory{"planned", first.trajectory, "primitives", {}, {}});
    const Mission posed = api::replan_mission(m, {"planned", half});
    // Where the re-plan starts: the midpoint, or the end of the primitive under way there when
    // less than min_primitive_s of it is left (api::committed_state).
    const double from_s = api::committed_state(m, {"planned", half}).time_s;
    const double flying_on =
        api::evaluate(posed, posed.trajectories.front().trajectory).fatalities_per_mission;
    // With a solver, the lattice route's and the old route's refinements are independent: once
    // on one thread, once side by side on two (the same route, checked).
    // Then with repair_first: the refined old route alone when it beats the new lattice route
    // unrefined (the same route as refining both when that route wins).
    std::optional<PlanResult> full;
    for (const bool repair_first : {false, true}) {
      if (repair_first && std::string(solver) == "none")
        break;
      request.repair_first = repair_first;
      std::optional<PlanResult> one_thread;
      for (const unsigned threads : {1u, 2u}) {
        if (threads > 1 && std::string(solver) == "none")
          break;
        request.threads = threads;
        t0 = std::chrono::steady_clock::now();
        const PlanResult again = api::replan(m, {"planned", half}, request);
        const double replan_s = seconds_since(t0);
        const bool same =
            !one_thread || (one_thread->trajectory.primitives() == again.trajectory.primitives());
        std::printf(
            "replan_bench: %s solver %-5s%s threads %u first plan %.3f s | re-plan from %.1f s "
            "(midpoint %.1f s) after a new no-fly square: %.3f s wall, status %s, exact risk %.4g "
            "over %.1f s "
            "(flying on through the square: %.4g), from the %s (%zu NLP iterations%s)%s%s | "
            "goal < 0.5 s\n",
            file.c_str(), solver, repair_first ? " repair-first" : "", threads, first_s, from_s,
            half, replan_s,
            (std::string(to_string(again.status)) +
             (again.message.empty() ? "" : " (" + again.message + ")"))
                .c_str(),
            again.risk.fatalities_per_mission, again.trajectory.duration_s(), flying_on,
            again.from_warm_start ? "old route" : "lattice route",
            again.refinement ? again.refinement->summary.iterations : std::size_t{0},
            again.lattice_route_refined || std::string(solver) == "none"
                ? ""
                : ", lattice route not refined",
            one_thread ? (same ? ", same route as 1 thread" : ", ROUTE DIFFERS FROM 1 THREAD") : "",
            repair_first && full ? (full->trajectory.primitives() == again.trajectory.primitives()
                                        ? ", same route as refining both"
                                        : ", not the route of refining both")
                                 : "");
        if (!one_thread)
          one_thread = again;
      }
      if (!repair_first)
        full = one_thread;
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("replan_bench", [&] { return run(argc, argv); });
}
