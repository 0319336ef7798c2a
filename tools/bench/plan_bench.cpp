// plan_bench: `mission-planner plan <mission> --method dla` as the CLI runs it (lattice, then the
// NLP refinement with the CLI's 100 iterations per round), once per NLP backend and derivative
// mode, so that the figures before and after issue 14 part 1 come from the same run: central
// differences (the derivatives before it, NlpDerivatives::central_differences) against the exact
// derivatives. Prints one line per run: wall time of the whole plan and of the NLP, NLP rounds,
// iterations and evaluations of (f, g), the problem's size, its status, and the exact risk of the
// returned route (the evaluator's, as `plan` reports it); and the process CPU time of the plan
// and of the NLP (the plan's less a lattice-only plan's, run first), which a machine shared with
// other work inflates less than the wall time. Goal (issue 14): under 2 s for the
// city crossing with both backends, Ipopt within 2x of NLopt, the exact risk no worse than with
// central differences.
//
// Usage: plan_bench [--exact-only] [--before-ipopt] [--solver nlopt|ipopt] [--nlp-iterations N]
//                   [mission.yaml ...]
//   (default missions/examples/city_crossing.yaml and missions/examples/coastal_town.yaml, run
//   from the repository root, both solvers, 100 iterations per round as the CLI; --exact-only
//   skips the central-difference runs; Ipopt's before form runs only with --before-ipopt: on
//   the city crossing it did not finish in 31 CPU minutes)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "riskplan/api/api.hpp"
#include "riskplan/api/plan.hpp"
#include "riskplan/optimizer/plan_pipeline.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

const char* mode_name(NlpDerivatives d) {
  return d == NlpDerivatives::exact ? "after (exact)" : "before (central-diff)";
}

}  // namespace

static int run(int argc, char** argv) {
  bool exact_only = false;
  bool before_ipopt = false;
  std::vector<std::string> files;
  std::vector<std::string> solvers = {"nlopt", "ipopt"};
  std::size_t iterations = 100;  // the CLI's --nlp-iterations default
  double tolerance = NlpOptions{}.relative_tolerance;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--exact-only") == 0) {
      exact_only = true;
    } else if (std::strcmp(argv[i], "--before-ipopt") == 0) {
      before_ipopt = true;
    } else if (std::strcmp(argv[i], "--solver") == 0 && i + 1 < argc) {
      solvers = {argv[++i]};
    } else if (std::strcmp(argv[i], "--nlp-tolerance") == 0 && i + 1 < argc) {
      tolerance = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--nlp-iterations") == 0 && i + 1 < argc) {
      iterations = static_cast<std::size_t>(std::max(1, std::atoi(argv[++i])));
    } else {
      files.emplace_back(argv[i]);
    }
  }
  if (files.empty())
    files = {"missions/examples/city_crossing.yaml", "missions/examples/coastal_town.yaml"};
  std::vector<NlpDerivatives> modes = {NlpDerivatives::exact};
  if (!exact_only)
    modes.insert(modes.begin(), NlpDerivatives::central_differences);
  for (const std::string& file : files) {
    const Mission mission = api::load(file);
    const auto evaluator = api::make_evaluator(mission, api::EvaluationOptions{});
    const RiskScene scene = api::scene_of(mission);
    const PlanPipeline pipeline(*evaluator, scene, api::planning_problem(mission),
                                api::planner_map(*evaluator));
    PlanOptions lattice_only;
    lattice_only.lambda_per_s = mission.planning.lambda_per_s;
    const std::clock_t c0 = std::clock();
    const auto l0 = std::chrono::steady_clock::now();
    const PlanResult lattice = pipeline.plan(lattice_only);
    const double lattice_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("plan_bench %s dla lattice only: plan %.2f s, cpu %.2f s, exact risk %.6g\n",
                file.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - l0).count(),
                lattice_cpu, lattice.risk.fatalities_per_mission);
    for (const std::string& solver : solvers) {
      for (NlpDerivatives mode : modes) {
        if (solver == "ipopt" && mode != NlpDerivatives::exact && !before_ipopt)
          continue;
        PlanOptions options;
        options.solver = solver;
        options.lambda_per_s = mission.planning.lambda_per_s;
        options.nlp.max_iterations = iterations;
        options.nlp.relative_tolerance = tolerance;
        options.nlp.derivatives = mode;
        options.smooth_min_clearance = mode == NlpDerivatives::exact;
        const std::clock_t cpu0 = std::clock();
        const auto t0 = std::chrono::steady_clock::now();
        const PlanResult r = pipeline.plan(options);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
        const NlpSummary& s = r.refinement ? r.refinement->summary : NlpSummary{};
        std::printf(
            "plan_bench %s dla %-6s %-21s: plan %.2f s (goal < 2 s), nlp %.2f s, cpu plan %.2f s "
            "nlp %.2f s, rounds %zu, "
            "iterations %zu, evaluations %zu, variables %zu, constraints %zu, status %s, exact "
            "risk %.6g per mission (lattice %.6g)%s\n",
            file.c_str(), solver.c_str(), mode_name(mode), seconds, s.seconds, cpu,
            cpu - lattice_cpu, r.refinement ? r.refinement->rounds : 0, s.iterations, s.evaluations,
            s.variables, s.constraints, s.status.c_str(), r.risk.fatalities_per_mission,
            r.lattice.risk_per_mission,
            r.refinement && r.refinement->improved ? "" : " (NLP result not kept)");
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("plan_bench", [&] { return run(argc, argv); });
}
