#include "riskplan/api/plan.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan_test/refinement_rounds.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

TEST(ApiPlan, CoastalRouteReachesTheGoalAndCarriesItsExactRisk) {
  const Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  const PlanResult r = api::plan(m);
  ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
  const Vec3 end = r.trajectory.end().position_ned_m;
  EXPECT_LE((end.head<2>() - m.goal->pose.position_ned_m.head<2>()).norm(),
            m.goal->position_tolerance_m);
  // The reported risk is the DLA's of the route flown.
  const RiskResult again = api::evaluate(m, r.trajectory);
  EXPECT_EQ(r.risk.fatalities_per_mission, again.fatalities_per_mission);
  EXPECT_EQ(r.risk.primitives.size(), r.trajectory.size());
}

// The NLP keeps the track its field's footprint reach from the map border, a reach calibrated
// at the slowest airspeed (city centre, DLA: 45 m); the exact evaluator then holds every refined
// primitive to the lattice's off-map tolerance. Before, the refined city-centre route turned
// 54 m from the east border at 29 m/s, where 11.5% of a primitive's exposure fell off the map:
// risk the evaluator does not count.
TEST(ApiPlan, NoRefinedPrimitiveLosesMoreOfItsFootprintOffTheMapThanTheLatticeAllows) {
  const Mission m = api::load(source_dir() / "missions/examples/city_center.yaml");
  api::PlanRequest request;
  request.solver = "nlopt";
  request.nlp_iterations = 100;  // the CLI's default
  const PlanResult r = api::plan(m, request);
  ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
  ASSERT_TRUE(r.refinement && r.refinement->improved);
  ASSERT_EQ(r.risk.primitives.size(), r.trajectory.size());
  // 1e-12: rounding of the evaluator's 1 - inside / total where nothing is lost.
  for (const PrimitiveRisk& p : r.risk.primitives)
    EXPECT_LE(p.lost_mass, m.planning.max_lost_mass_fraction + 1e-12) << "primitive " << p.index;
}

// On the coastal town the rounds after the first gain under 2% (DLA: 0.3%, then 1%) or are
// rejected (risk map: three trust-region halvings of 84 iterations each, none accepted): the
// refinement stops after the second round.
TEST(ApiPlan, RefinementRoundsStopOnceOneGainsLittleOrIsRejectedAfterAnImprovement) {
  const Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  for (const char* method : {"dla", "map"}) {
    api::PlanRequest request;
    request.evaluation.method = method;
    request.solver = "nlopt";
    request.nlp_iterations = 100;  // the CLI's default, with which the rounds above were seen
    const PlanResult r = api::plan(m, request);
    ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
    ASSERT_TRUE(r.refinement.has_value());
    expect_rounds_follow_the_stopping_rules(*r.refinement, method);
    EXPECT_EQ(r.refinement->rounds, 2u) << method;
  }
}

// "Fastest route under the budget": on the coastal town (minimum-risk lattice route 1.02e-6
// per mission, refined 8.6e-7) no route planned with a weight of time that meets the budget is
// faster than the budget's route. Before the budget's NLP weighed time at three times the
// budget's worth of a second, the 9e-7 route took 37.08 s, slower than the 36.84 s route at
// lambda 5e-8 (risk 8.79e-7).
TEST(ApiPlan, NoWeightedRouteWithinTheBudgetIsFasterThanTheBudgetsRoute) {
  const Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  api::PlanRequest request;
  request.solver = "nlopt";
  request.nlp_iterations = 100;  // the CLI's default, with which the routes above were seen
  for (const double budget : {9.0e-7, 9.6e-7}) {
    api::PlanRequest within = request;
    within.budget = RiskBudget{budget, std::nullopt};
    const PlanResult fastest = api::plan(m, within);
    ASSERT_EQ(fastest.status, PlanStatus::planned) << budget << ": " << fastest.message;
    EXPECT_LE(fastest.risk.fatalities_per_mission, budget);
    std::size_t compared = 0;
    for (const double lambda : {1e-8, 3e-8, 5e-8, 1e-7}) {
      api::PlanRequest weighted = request;
      weighted.lambda_per_s = lambda;
      const PlanResult r = api::plan(m, weighted);
      if (r.status != PlanStatus::planned || r.risk.fatalities_per_mission > budget)
        continue;
      ++compared;
      EXPECT_LE(fastest.trajectory.duration_s(), r.trajectory.duration_s())
          << "budget " << budget << ", lambda " << lambda;
    }
    EXPECT_GE(compared, 2u) << budget;  // the comparison must have routes to compare with
  }
}

// A budget no route meets reports the lowest exact risk among the routes the search refined:
// no higher than `plan`'s at lambda 0 (the minimum-risk refinement) or at the budget's worth of
// a second (the budget search's own second try). Before, the report came from the minimum-risk
// refinements only: on the city crossing at 2e-5 (40 iterations per round, to keep the test
// short) 3.19e-5 over 321 s, while `plan` at that weight found 3.10e-5 over 209 s.
TEST(ApiPlan, AnOverBudgetReportGivesTheLowestRiskTheSearchFound) {
  const Mission m = api::load(source_dir() / "missions/examples/city_crossing.yaml");
  api::PlanRequest request;
  request.solver = "nlopt";
  request.nlp_iterations = 40;
  const double budget = 2e-5;  // the refined routes of the crossing stay above 2.6e-5
  api::PlanRequest within = request;
  within.budget = RiskBudget{budget, std::nullopt};
  const PlanResult report = api::plan(m, within);
  ASSERT_EQ(report.status, PlanStatus::over_budget) << report.message;
  api::PlanRequest lattice_only = request;
  lattice_only.solver = "none";
  lattice_only.lambda_per_s = 0.0;
  const double slowest_s = api::plan(m, lattice_only).trajectory.duration_s();
  // nullopt: the mission's own weight of time, as `plan` without a budget.
  for (const std::optional<double> lambda :
       {std::optional<double>(0.0), std::optional<double>(budget / slowest_s),
        std::optional<double>()}) {
    api::PlanRequest weighted = request;
    weighted.lambda_per_s = lambda;
    const PlanResult r = api::plan(m, weighted);
    ASSERT_EQ(r.status, PlanStatus::planned) << lambda.value_or(-1.0);
    EXPECT_LE(report.risk.fatalities_per_mission, r.risk.fatalities_per_mission)
        << lambda.value_or(-1.0);
  }
}

// A budget that `plan`'s own route meets is met: the search must not report over budget where
// `plan` with the same options finds a route within it. Before it tried that route, the city
// crossing at 2.7e-5 (CLI defaults) reported over budget with 2.745e-5, while `plan` gave
// 2.693e-5; here a budget 0.1% above `plan`'s risk at 40 iterations per round.
TEST(ApiPlan, ABudgetThatPlansOwnRouteMeetsIsNeverReportedOverBudget) {
  const Mission m = api::load(source_dir() / "missions/examples/city_crossing.yaml");
  api::PlanRequest request;
  request.solver = "nlopt";
  request.nlp_iterations = 40;
  const PlanResult planned = api::plan(m, request);
  ASSERT_EQ(planned.status, PlanStatus::planned) << planned.message;
  const double budget = 1.001 * planned.risk.fatalities_per_mission;
  api::PlanRequest within = request;
  within.budget = RiskBudget{budget, std::nullopt};
  const PlanResult r = api::plan(m, within);
  ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
  EXPECT_LE(r.risk.fatalities_per_mission, budget);
}

// A mission saved by a re-plan holds the flight before its start (flown_before): a per-mission
// budget is the whole flight's, so the route gets what that part left, and a budget it has spent
// is refused. Lattice routes only (solver none), to keep the test short.
TEST(ApiPlan, APerMissionBudgetCoversTheFlightFlownBefore) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  ASSERT_EQ(m.start.heading_rad, 0.0);  // north: 60 m flown north end at the start
  m.flown_before = Trajectory(Pose{m.start.position_ned_m - Vec3(60.0, 0.0, 0.0), 0.0},
                              {Primitive{15.0, 0.0, 0.0, 4.0}});
  const double flown = api::evaluate(m, *m.flown_before).fatalities_per_mission;
  ASSERT_GT(flown, 0.0);
  api::PlanRequest request;
  request.solver = "none";
  request.budget = RiskBudget{flown + 1.2e-6, std::nullopt};  // the minimum-risk route: 1.02e-6
  const PlanResult r = api::plan(m, request);
  ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
  EXPECT_LE(r.risk.fatalities_per_mission, 1.2e-6 * (1.0 + 1e-12));  // 1e-12: the subtraction
  request.budget = RiskBudget{0.5 * flown, std::nullopt};
  try {
    (void)api::plan(m, request);
    ADD_FAILURE() << "a budget the flown part has spent was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("already flown"), std::string::npos) << e.what();
  }
  // Without the flown part the same budget is searched (and reported over budget).
  m.flown_before.reset();
  EXPECT_EQ(api::plan(m, request).status, PlanStatus::over_budget);
}

// A caller that scored the flown part already (plan --from-state does, for whole_flight) passes
// its risk, and plan() uses that figure instead of scoring the flight again: the same route
// when it is the evaluator's figure, a refusal when it claims the budget spent. A figure that
// is not a risk is refused.
TEST(ApiPlan, AGivenFlownRiskStandsForScoringTheFlightFlownBefore) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  m.flown_before = Trajectory(Pose{m.start.position_ned_m - Vec3(60.0, 0.0, 0.0), 0.0},
                              {Primitive{15.0, 0.0, 0.0, 4.0}});
  const double flown = api::evaluate(m, *m.flown_before).fatalities_per_mission;
  api::PlanRequest request;
  request.solver = "none";
  request.budget = RiskBudget{flown + 1.2e-6, std::nullopt};
  const PlanResult scored = api::plan(m, request);
  request.flown_fatalities_per_mission = flown;
  const PlanResult given = api::plan(m, request);
  ASSERT_EQ(given.status, PlanStatus::planned) << given.message;
  EXPECT_EQ(given.trajectory.primitives(), scored.trajectory.primitives());
  EXPECT_EQ(given.risk.fatalities_per_mission, scored.risk.fatalities_per_mission);
  request.flown_fatalities_per_mission = 2.0 * (flown + 1.2e-6);  // more than the budget
  EXPECT_THROW((void)api::plan(m, request), InputError);
  for (const double bad : {-1e-9, std::nan("")}) {
    request.flown_fatalities_per_mission = bad;
    EXPECT_THROW((void)api::plan(m, request), InputError) << bad;
  }
}

TEST(ApiPlan, MissionWithoutAGoalIsRefused) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  m.goal.reset();
  EXPECT_THROW(api::planning_problem(m), InputError);
}

// A mission saved by a plan holds "planned"; before the new route takes the name, the earlier
// one becomes "planned (earlier)", then "planned (earlier) (2)" along a chain of plans.
TEST(ApiPlan, AnEarlierPlannedRouteIsRenamedToTheFirstFreeEarlierName) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  const Mission unchanged = m;
  api::rename_earlier_planned(m);
  ASSERT_EQ(m.trajectories.size(), unchanged.trajectories.size());
  for (std::size_t i = 0; i < m.trajectories.size(); ++i)
    EXPECT_EQ(m.trajectories[i].name, unchanged.trajectories[i].name);
  NamedTrajectory planned = m.trajectories[0];
  planned.name = api::kPlannedRouteName;
  m.trajectories.insert(m.trajectories.begin(), planned);
  api::rename_earlier_planned(m);
  EXPECT_EQ(m.trajectories[0].name, "planned (earlier)");
  m.trajectories.insert(m.trajectories.begin(), planned);
  api::rename_earlier_planned(m);
  EXPECT_EQ(m.trajectories[0].name, "planned (earlier) (2)");
  EXPECT_EQ(m.trajectories[1].name, "planned (earlier)");
  EXPECT_EQ(m.find_trajectory(api::kPlannedRouteName), nullptr);
}

}  // namespace
}  // namespace riskplan::test
