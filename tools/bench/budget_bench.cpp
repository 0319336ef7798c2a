// budget_bench: `mission-planner plan <mission> --method dla --risk-budget-per-mission B` (and
// `--risk-budget B` per flight hour) as the CLI runs it: PlanPipeline::plan_within_budget with the
// NLP (SLSQP, 100 iterations per round, the CLI's defaults), one line per budget with the wall
// time, status, the exact risk and duration of the route, and the lattice searches made. Goal
// (issue 14): a budget run under 5 s on the 2-core machine. The route's duration shows whether
// the budget's slack went on speed ("fastest route under this risk").
//
// Usage: budget_bench [--threads N] [--per-mission B]... [--per-h B]... [mission.yaml]
//   (default missions/examples/city_crossing.yaml from the repository root; budgets 5e-5, 3e-5,
//   2.8e-5 and 2e-5 per mission, which the city crossing's minimum-risk lattice route (3.6e-5
//   over 373 s) meets, breaks, breaks further and cannot reach (its refined minimum 2.7e-5);
//   threads 0: one per core, as the CLI)

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "riskplan/api/api.hpp"
#include "riskplan/api/plan.hpp"
#include "riskplan/optimizer/plan_pipeline.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

struct Case {
  RiskBudget budget;
  std::string label;
};

Case case_of(const char* flag, const char* value) {
  const double b = std::atof(value);
  Case c;
  if (std::strcmp(flag, "--per-h") == 0) {
    c.budget.per_h = b;
    c.label = std::string(value) + " per flight hour";
  } else {
    c.budget.per_mission = b;
    c.label = std::string(value) + " per mission";
  }
  return c;
}

}  // namespace

static int run(int argc, char** argv) {
  std::string file = "missions/examples/city_crossing.yaml";
  std::vector<Case> cases;
  unsigned threads = 0;
  for (int i = 1; i < argc; ++i) {
    if ((std::strcmp(argv[i], "--per-mission") == 0 || std::strcmp(argv[i], "--per-h") == 0) &&
        i + 1 < argc) {
      cases.push_back(case_of(argv[i], argv[i + 1]));
      ++i;
    } else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = static_cast<unsigned>(std::atoi(argv[++i]));
    } else {
      file = argv[i];
    }
  }
  if (cases.empty()) {
    for (const char* b : {"5e-5", "3e-5", "2.8e-5", "2e-5"})
      cases.push_back(case_of("--per-mission", b));
  }
  const Mission mission = api::load(file);
  const auto evaluator = api::make_evaluator(mission, api::EvaluationOptions{});
  const RiskScene scene = api::scene_of(mission);
  const PlanPipeline pipeline(*evaluator, scene, api::planning_problem(mission),
                              api::planner_map(*evaluator));
  PlanOptions options;
  options.solver = "nlopt";
  options.nlp.max_iterations = 100;  // the CLI's --nlp-iterations default
  options.threads = threads;
  options.lambda_per_s = mission.planning.lambda_per_s;  // as the CLI: `plan`'s weight of time
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const BudgetResult r = pipeline.plan_within_budget(c.budget, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "budget_bench %s dla nlopt threads %u budget %s: %.2f s wall (goal < 5 s), status %s, "
        "exact risk %.5g per mission (%.5g per flight hour) over %.1f s, lattice runs %zu\n",
        file.c_str(), threads, c.label.c_str(), seconds,
        std::string(to_string(r.plan.status)).c_str(), r.plan.risk.fatalities_per_mission,
        r.plan.risk.fatalities_per_flight_hour, r.plan.trajectory.duration_s(), r.lattice_runs);
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("budget_bench", [&] { return run(argc, argv); });
}
