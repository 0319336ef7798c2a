// plan(mission, ...): a minimum-risk route from the mission's start to its goal on the primitive
// lattice, refined by an NLP, as `mission-planner plan` computes it (same defaults).

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "riskplan/api/api.hpp"
#include "riskplan/api/plan.hpp"
#include "riskplan/api/replan.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/optimizer/plan_pipeline.hpp"

namespace riskplan::python {
namespace {

/// A planning answer with the mission's planned copy.
struct PlanAnswer {
  PlanResult result;
  std::string method;
  std::string solver;
  Mission planned_mission;  ///< the mission with the route inserted first as "planned"
};

/// The keyword arguments of plan() and replan() besides the evaluator's.
struct PlanKwargs {
  std::string method;
  std::string solver;
  std::optional<double> lambda_per_s;
  std::optional<double> budget_per_h;
  std::optional<double> budget_per_mission;
  std::size_t nlp_iterations = 100;
  std::optional<double> time_limit_s;
  std::optional<std::uint64_t> seed;
  unsigned threads = 0;
  bool repair_first = false;  // replan() only: PlanRequest::repair_first
};

// Plans `mission` as mission-planner plan does (with `warm_start` as PlanOptions::warm_start),
// on a worker thread so that Ctrl-C stops it: the planner calls the checkpoint every few thousand
// lattice expansions and before each NLP round. Must be called with the GIL held.
PlanAnswer run_plan(const Mission& given, const PlanKwargs& a, const py::kwargs& kwargs,
                    const std::optional<Trajectory>& warm_start) {
  EvaluatorSettings s;
  s.method = a.method;
  s.seed = a.seed;
  s.threads = a.threads;
  s.keep_cells = true;  // the lattice's stencils are the evaluator's cells
  read_evaluator_kwargs(kwargs, s);
  if (a.lambda_per_s && (a.budget_per_h || a.budget_per_mission))
    throw InputError("plan: lambda_per_s excludes risk_budget_per_h and risk_budget_per_mission");
  if (a.budget_per_h && a.budget_per_mission)
    throw InputError("plan: give risk_budget_per_h or risk_budget_per_mission, not both");
  // As the CLI: an earlier plan's "planned" route is renamed, so that the answer's mission
  // (with this route as "planned") saves to a file that loads again.
  std::optional<Mission> renamed;
  if (given.find_trajectory(api::kPlannedRouteName)) {
    renamed = given;
    api::rename_earlier_planned(*renamed);
  }
  const Mission& mission = renamed ? *renamed : given;
  return run_interruptible(
      [&](Tracker& tracker) {
        const RiskScene scene = scene_for(mission, s);
        const auto evaluator = make_evaluator(s, mission, scene);
        const PlanningProblem problem = api::planning_problem(mission);
        const PlanPipeline pipeline(*evaluator, scene, problem, api::planner_map(*evaluator));
        api::PlanRequest request;
        request.solver = a.solver;
        request.lambda_per_s = a.lambda_per_s;
        request.nlp_iterations = a.nlp_iterations;
        request.time_limit_s = a.time_limit_s;
        request.threads = a.threads;
        request.warm_start = warm_start;
        request.repair_first = a.repair_first;
        request.checkpoint = [&tracker] { tracker.check(); };
        if (a.budget_per_h || a.budget_per_mission)
          request.budget = RiskBudget{a.budget_per_mission, a.budget_per_h};
        PlanAnswer answer{api::plan(pipeline, mission, request), a.method, a.solver, mission};
        if (answer.result.status == PlanStatus::planned ||
            answer.result.status == PlanStatus::over_budget)
          answer.planned_mission.trajectories.insert(
              answer.planned_mission.trajectories.begin(),
              NamedTrajectory{"planned", answer.result.trajectory, "primitives", {}, {}});
        return answer;
      },
      py::none());
}

}  // namespace

void bind_plan(py::module_& m) {
  py::class_<PlanAnswer>(m, "PlanResult",
                         "A planned route (mission-planner plan --json's `planned`, `lattice` "
                         "and `nlp`). `status` is planned, start_blocked, goal_blocked, no_path "
                         "or over_budget; for over_budget the route is the lowest-risk one found.")
      .def_property_readonly(
          "status", [](const PlanAnswer& a) { return std::string(to_string(a.result.status)); })
      .def_property_readonly(
          "message", [](const PlanAnswer& a) { return a.result.message; },
          "what blocks, for anything but planned")
      .def_readonly("method", &PlanAnswer::method)
      .def_readonly("solver", &PlanAnswer::solver)
      .def_property_readonly(
          "lambda_per_s", [](const PlanAnswer& a) { return a.result.lambda_per_s; },
          "weight of flight time used [fatalities per second]")
      .def_property_readonly(
          "feasible", [](const PlanAnswer& a) { return a.result.feasible; },
          "every primitive can be flown")
      .def_property_readonly(
          "primitives", [](const PlanAnswer& a) { return primitives_array(a.result.trajectory); },
          "n x 4 array: airspeed_mps, climb_rate_mps, turn_rate_radps, duration_s")
      .def_property_readonly(
          "start", [](const PlanAnswer& a) { return pose_tuple(a.result.trajectory.start()); })
      .def_property_readonly("duration_s",
                             [](const PlanAnswer& a) { return a.result.trajectory.duration_s(); })
      .def_property_readonly("length_m",
                             [](const PlanAnswer& a) { return a.result.trajectory.length_m(); })
      .def_property_readonly(
          "fatalities_per_mission",
          [](const PlanAnswer& a) { return a.result.risk.fatalities_per_mission; },
          "the exact evaluator's risk of the route")
      .def_property_readonly(
          "fatalities_per_flight_hour",
          [](const PlanAnswer& a) { return a.result.risk.fatalities_per_flight_hour; })
      .def_property_readonly(
          "surrogate_fatalities_per_mission",
          [](const PlanAnswer& a) { return a.result.surrogate_fatalities_per_mission; },
          "what the optimiser minimised, at the route")
      .def_property_readonly(
          "risk",
          [](const PlanAnswer& a) {
            return api::TrajectoryRisk{"planned", a.result.risk, std::nullopt};
          },
          "the route's RiskResult (per primitive)")
      .def_property_readonly("lattice",
                             [](const PlanAnswer& a) {
                               py::dict d;
                               d["status"] = std::string(to_string(a.result.lattice.status));
                               d["expanded"] = a.result.lattice.expanded;
                               d["seconds"] = a.result.lattice.seconds;
                               d["risk_per_mission"] = a.result.lattice.risk_per_mission;
                               d["lower_bound"] = a.result.lattice.lower_bound;
                               return d;
                             })
      .def_property_readonly("nlp",
                             [](const PlanAnswer& a) {
                               py::dict d;
                               const auto& r = a.result.refinement;
                               d["status"] = r ? r->summary.status : std::string("not_run");
                               d["iterations"] = r ? r->summary.iterations : 0;
                               d["evaluations"] = r ? r->summary.evaluations : 0;
                               d["improved"] = r ? r->improved : false;
                               d["improvement"] = r ? r->improvement() : 0.0;
                               d["seconds"] = r ? r->summary.seconds : 0.0;
                               d["rounds"] = r ? r->rounds : 0;
                               d["started_from"] = std::string(started_from(a.result));
                               d["reference_route"] = a.result.reference_route;
                               d["lattice_route_refined"] = a.result.lattice_route_refined;
                               py::list log;
                               if (r) {
                                 for (const RefinementRound& round : r->round_log) {
                                   py::dict e;
                                   e["iterations"] = round.iterations;
                                   e["status"] = round.status;
                                   e["accepted"] = round.accepted;
                                   e["start_objective"] = round.start_objective;
                                   e["final_objective"] = round.final_objective;
                                   e["start_violations"] = round.start_violations;
                                   e["trust_fraction"] = round.trust_fraction;
                                   e["clearance_m"] = round.clearance_m;
                                   log.append(e);
                                 }
                               }
                               d["round_log"] = log;
                               return d;
                             })
      .def_readonly("mission", &PlanAnswer::planned_mission,
                    "the mission with the route inserted first as trajectory \"planned\" (what "
                    "plan --out writes to plan_mission.yaml); an earlier plan's \"planned\" is "
                    "renamed \"planned (earlier)\", so that it saves to a file that loads again")
      .def("__repr__", [](const PlanAnswer& a) {
        const PlanResult& r = a.result;
        return "<riskplan.PlanResult " + std::string(to_string(r.status)) + " (" + a.method +
               ", solver " + a.solver + "): " + std::to_string(r.trajectory.size()) +
               " primitives, " + short_number(r.trajectory.duration_s()) + " s, " +
               short_number(r.risk.fatalities_per_mission) + " fatalities per mission>";
      });

  const std::string doc =
      std::string(
          "plan(mission, method=\"dla\", solver=\"nlopt\", *, lambda_per_s=None, "
          "risk_budget_per_h=None, risk_budget_per_mission=None, nlp_iterations=100, "
          "time_limit_s=None, seed=None, threads=0, **options) -> PlanResult\n\n"
          "Plans a minimum-risk route from the start to the goal on the primitive lattice (A*) "
          "and refines it with the NLP (solver nlopt | nlopt-cobyla | ipopt | ipopt-exact | none), "
          "minimising "
          "risk + lambda_per_s x time [fatalities per second], or the fastest route under a "
          "risk budget [fatalities per flight hour or per mission]; without either, the "
          "mission's planning settings. The NLP stops on nlp_iterations per round, never on the "
          "clock unless time_limit_s [s] is given. Same route as mission-planner plan. Raises "
          "InputError for a mission without a goal or invalid options. Releases the GIL.\n\n") +
      kEvaluatorKwargsDoc;
  m.def(
      "plan",
      [](const Mission& mission, const std::string& method, const std::string& solver,
         std::optional<double> lambda_per_s, std::optional<double> budget_per_h,
         std::optional<double> budget_per_mission, std::size_t nlp_iterations,
         std::optional<double> time_limit_s, std::optional<std::uint64_t> seed, unsigned threads,
         const py::kwargs& kwargs) {
        return run_plan(mission,
                        {method, solver, lambda_per_s, budget_per_h, budget_per_mission,
                         nlp_iterations, time_limit_s, seed, threads},
                        kwargs, std::nullopt);
      },
      py::arg("mission"), py::arg("method") = "dla", py::arg("solver") = "nlopt", py::kw_only(),
      py::arg("lambda_per_s") = py::none(), py::arg("risk_budget_per_h") = py::none(),
      py::arg("risk_budget_per_mission") = py::none(), py::arg("nlp_iterations") = 100,
      py::arg("time_limit_s") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = 0,
      doc.c_str());

  m.def(
      "replan",
      [](const Mission& mission, const std::string& trajectory, double time_s,
         const std::string& method, const std::string& solver, std::optional<double> lambda_per_s,
         std::optional<double> budget_per_h, std::optional<double> budget_per_mission,
         std::size_t nlp_iterations, std::optional<double> time_limit_s,
         std::optional<std::uint64_t> seed, unsigned threads, bool repair_first,
         const py::kwargs& kwargs) {
        const Mission posed = api::replan_mission(mission, {trajectory, time_s});
        return run_plan(posed,
                        {method, solver, lambda_per_s, budget_per_h, budget_per_mission,
                         nlp_iterations, time_limit_s, seed, threads, repair_first},
                        kwargs, posed.trajectories.front().trajectory);
      },
      py::arg("mission"), py::arg("trajectory"), py::arg("time_s"), py::arg("method") = "dla",
      py::arg("solver") = "nlopt", py::kw_only(), py::arg("lambda_per_s") = py::none(),
      py::arg("risk_budget_per_h") = py::none(), py::arg("risk_budget_per_mission") = py::none(),
      py::arg("nlp_iterations") = 100, py::arg("time_limit_s") = py::none(),
      py::arg("seed") = py::none(), py::arg("threads") = 0, py::arg("repair_first") = false,
      "replan(mission, trajectory, time_s, method=\"dla\", solver=\"nlopt\", *, "
      "repair_first=False, **like plan) -> "
      "PlanResult\n\nRe-plans from the state time_s [s] along the mission's trajectory (e.g. "
      "\"planned\" of plan(...).mission), to the same goal, as mission-planner plan "
      "--from-state TRAJECTORY@SECONDS: the rest of that route warm-starts the NLP and is kept in "
      "the result's .mission as \"<name> from <t> s\", after the new \"planned\". Edit the "
      "mission first (a new no-fly zone, other wind). The NLP refines both the rest of the "
      "route and the new lattice route and keeps the better; repair_first=True (as --repair-first)"
      " keeps the refined rest alone when it beats the new lattice route unrefined, which is "
      "faster. Raises InputError for an unknown trajectory, a time outside it, and repair_first "
      "without a solver or with a risk budget. Releases the GIL; Ctrl-C stops it.");
}

}  // namespace riskplan::python
