#include "riskplan/optimizer/plan_pipeline.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "nlp_test_scene.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan_test/refinement_rounds.hpp"

namespace riskplan {
namespace {

PlanningProblem blob_problem() {
  PlanningProblem p;
  p.start =
      Pose{Vec3(test::BlobScene::kBlobNorth_m, 200.0, -test::BlobScene::kAltitude_m), kPi / 2};
  p.goal = test::BlobScene::goal();
  p.goal.position_tolerance_m = 40.0;  // one lattice step
  p.library.airspeeds_mps = {12.0, 18.0, 24.0};
  p.library.altitude_layers_m = {test::BlobScene::kAltitude_m};
  p.library.headings = 16;
  p.library.lattice_spacing_m = 40.0;  // two cells
  p.min_altitude_m = 60.0;
  p.max_altitude_m = 120.0;
  return p;
}

// The same status, start and route, bit for bit.
void expect_same_route(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.from_warm_start, b.from_warm_start);
  EXPECT_EQ(a.risk.fatalities_per_mission, b.risk.fatalities_per_mission);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k)
    EXPECT_EQ(a.trajectory.primitives()[k], b.trajectory.primitives()[k]) << k;
}

class PlanPipelineTest : public ::testing::Test {
 protected:
  test::BlobScene blob;
  DlaCorridorEvaluator dla;
  PlanPipeline pipeline{dla, blob.scene(), blob_problem()};
};

TEST_F(PlanPipelineTest, PlansAroundTheBlobAndTheRefinementNeverWorsensTheRoute) {
  PlanOptions o;
  o.lambda_per_s = 1e-9;
  const PlanResult lattice_only = pipeline.plan(o);
  ASSERT_EQ(lattice_only.status, PlanStatus::planned) << lattice_only.message;
  EXPECT_FALSE(lattice_only.refinement.has_value());
  EXPECT_TRUE(lattice_only.feasible);
  const double straight =
      dla.evaluate(test::BlobScene::straight(), blob.scene()).fatalities_per_mission;
  EXPECT_LT(lattice_only.risk.fatalities_per_mission, straight / 5.0);
  o.solver = "nlopt";
  o.nlp.max_iterations = 40;  // keeps the test short; the bound holds at any iteration count
  const PlanResult refined = pipeline.plan(o);
  ASSERT_EQ(refined.status, PlanStatus::planned);
  ASSERT_TRUE(refined.refinement.has_value());
  const RefinementResult& r = *refined.refinement;
  EXPECT_LE(r.final_objective, r.start_objective) << r.reason;
  // The start of the NLP is the lattice route, merged and with primitives shorter than
  // min_primitive_s blended into their neighbours: the same flight time (rounding only).
  EXPECT_NEAR(r.start_objective - r.start_fatalities_per_mission,
              1e-9 * lattice_only.trajectory.duration_s(), 1e-12 * r.start_objective);
  EXPECT_TRUE(refined.feasible);
  for (const State& s : refined.trajectory.sample_by_distance(2.0))
    ASSERT_FALSE(blob.layers().is_no_fly(s.position_ne()));
  const State end = refined.trajectory.end();
  EXPECT_LE((end.position_ne() - blob_problem().goal.position_ned_m.head<2>()).norm(), 40.0);
}

TEST_F(PlanPipelineTest, ParetoSweepTradesRiskForTimeMonotonically) {
  const std::vector<double> lambdas = {0.0, 1e-10, 1e-9, 3e-9, 1e-8, 1e-7, 1e-6};
  const auto points = pipeline.pareto(lambdas, PlanOptions{});
  ASSERT_EQ(points.size(), lambdas.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(points[i].status, PlanStatus::planned);
    if (i == 0)
      continue;
    // A* is optimal for each lambda, so time falls and risk rises weakly; the slack covers
    // the rounding of sums of edge costs (~1e-15 relative).
    EXPECT_LE(points[i].duration_s, points[i - 1].duration_s * (1 + 1e-12)) << i;
    EXPECT_GE(points[i].fatalities_per_mission, points[i - 1].fatalities_per_mission * (1 - 1e-12))
        << i;
  }
  EXPECT_LT(points.back().duration_s, points.front().duration_s);  // the sweep does trade
  EXPECT_GT(points.back().fatalities_per_mission, points.front().fatalities_per_mission);
}

// The sweep's points run in parallel (PlanOptions::threads), each into its own slot: any thread
// count gives the same points, bit for bit.
TEST_F(PlanPipelineTest, ParetoSweepIsTheSameForAnyThreadCount) {
  const std::vector<double> lambdas = {0.0, 1e-9, 1e-8, 1e-7, 1e-6};
  PlanOptions one;
  one.threads = 1;
  PlanOptions three = one;
  three.threads = 3;
  const auto a = pipeline.pareto(lambdas, one);
  const auto b = pipeline.pareto(lambdas, three);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].status, b[i].status) << i;
    EXPECT_EQ(a[i].lambda_per_s, b[i].lambda_per_s) << i;
    EXPECT_EQ(a[i].fatalities_per_mission, b[i].fatalities_per_mission) << i;
    EXPECT_EQ(a[i].exact_fatalities_per_mission, b[i].exact_fatalities_per_mission) << i;
    EXPECT_EQ(a[i].duration_s, b[i].duration_s) << i;
  }
}

// PlanOptions::checkpoint is called while planning and may stop it by throwing: the exception
// leaves plan() as it is; a checkpoint that does not throw leaves the route unchanged.
TEST_F(PlanPipelineTest, ACheckpointThatThrowsStopsPlanningAndOneThatDoesNotChangesNothing) {
  PlanOptions o;
  o.solver = "nlopt";
  o.nlp.max_iterations = 20;  // short; the checkpoint is called before each round
  const PlanResult plain = pipeline.plan(o);
  std::size_t calls = 0;
  o.checkpoint = [&calls] { ++calls; };
  const PlanResult watched = pipeline.plan(o);
  EXPECT_GT(calls, 0u);
  EXPECT_EQ(watched.risk.fatalities_per_mission, plain.risk.fatalities_per_mission);
  EXPECT_EQ(watched.trajectory.size(), plain.trajectory.size());
  o.checkpoint = [] { throw std::runtime_error("cancelled by the test"); };
  EXPECT_THROW((void)pipeline.plan(o), std::runtime_error);
  // The lattice search calls it too, every kCheckpointExpansions expansions.
  PlanOptions lattice_only;
  std::size_t lattice_calls = 0;
  lattice_only.checkpoint = [&lattice_calls] { ++lattice_calls; };
  const PlanResult r = pipeline.plan(lattice_only);
  EXPECT_EQ(lattice_calls, r.lattice.expanded / LatticePlannerOptions::kCheckpointExpansions);
}

TEST_F(PlanPipelineTest, ARiskBudgetIsMetAndATighterBudgetGivesASlowerRoute) {
  const auto ends = pipeline.pareto({0.0, 1e-6}, PlanOptions{});
  const double r0 = ends[0].fatalities_per_mission;
  const double r1 = ends[1].fatalities_per_mission;
  ASSERT_LT(r0, r1);
  RiskBudget loose;
  loose.per_mission = r0 + 0.6 * (r1 - r0);
  RiskBudget tight;
  tight.per_mission = r0 + 0.05 * (r1 - r0);
  const BudgetResult a = pipeline.plan_within_budget(loose, PlanOptions{});
  const BudgetResult b = pipeline.plan_within_budget(tight, PlanOptions{});
  for (const BudgetResult* r : {&a, &b}) {
    ASSERT_EQ(r->plan.status, PlanStatus::planned) << r->plan.message;
    EXPECT_GT(r->lattice_runs, 2u);
  }
  EXPECT_LE(a.plan.lattice.risk_per_mission, *loose.per_mission);
  EXPECT_LE(b.plan.lattice.risk_per_mission, *tight.per_mission);
  EXPECT_GT(b.plan.lattice.duration_s, a.plan.lattice.duration_s);
}

TEST_F(PlanPipelineTest, ABudgetBelowTheMinimumRiskIsReportedOverBudget) {
  const auto min_risk = pipeline.pareto({0.0}, PlanOptions{});
  RiskBudget budget;
  budget.per_mission = 0.5 * min_risk[0].fatalities_per_mission;
  const BudgetResult r = pipeline.plan_within_budget(budget, PlanOptions{});
  EXPECT_EQ(r.plan.status, PlanStatus::over_budget);
  EXPECT_NE(r.plan.message.find("exceeds the risk budget"), std::string::npos);
  EXPECT_EQ(r.lattice_runs, 1u);
  RiskBudget both;
  both.per_mission = 1e-6;
  both.per_h = 1e-6;
  EXPECT_THROW(pipeline.plan_within_budget(both, PlanOptions{}), InputError);
}

// The NLP solves that run side by side on threads (a warm start beside the lattice route, the
// unconstrained minimum-risk refinement beside the constrained one, the budget's second try beside
// its first, stopped once the first meets the budget) give the route of one thread.
TEST_F(PlanPipelineTest, SolvesSideBySideGiveTheRouteOfOneThread) {
  PlanOptions one;
  one.solver = "nlopt";
  one.nlp.max_iterations = 30;  // short: only the equality of the answers matters
  one.threads = 1;
  PlanOptions two = one;
  two.threads = 2;
  // A warm start: the lattice route of another time weight.
  PlanOptions fast;
  fast.lambda_per_s = 1e-6;
  one.warm_start = pipeline.plan(fast).trajectory;
  two.warm_start = one.warm_start;
  expect_same_route(pipeline.plan(one), pipeline.plan(two));
  one.warm_start.reset();
  two.warm_start.reset();
  // Over budget: both minimum-risk refinements run, and the lower is reported.
  const auto min_risk = pipeline.pareto({0.0}, PlanOptions{});
  RiskBudget budget;
  budget.per_mission = 1e-3 * min_risk[0].fatalities_per_mission;  // beyond any refinement
  const BudgetResult a = pipeline.plan_within_budget(budget, one);
  const BudgetResult b = pipeline.plan_within_budget(budget, two);
  EXPECT_EQ(a.plan.status, PlanStatus::over_budget);
  expect_same_route(a.plan, b.plan);
  // Below the lattice's minimum risk, within the first try's reach (measured: its route 2.57e-8
  // against the budget's 2.59e-8; with 2 threads the second try was stopped part way).
  budget.per_mission = 0.36 * min_risk[0].fatalities_per_mission;
  const BudgetResult c = pipeline.plan_within_budget(budget, one);
  const BudgetResult d = pipeline.plan_within_budget(budget, two);
  EXPECT_EQ(c.plan.status, PlanStatus::planned);
  EXPECT_LT(c.plan.risk.fatalities_per_mission, min_risk[0].fatalities_per_mission);
  expect_same_route(c.plan, d.plan);
}

// PlanOptions::repair_first: a warm start whose refinement beats the lattice route unrefined
// comes back without the lattice route refined, else the lattice route is refined too and the
// answer is that of refining both (PlanOptions::repair_first false); whenever refining both keeps
// the warm start, so does repair-first, with the same route. The same for 1 and 2 threads.
TEST_F(PlanPipelineTest, RepairFirstRefinesTheLatticeRouteOnlyWhenTheRepairLosesToIt) {
  PlanOptions both;
  both.solver = "nlopt";
  both.nlp.max_iterations = 30;  // short: the rule holds at any iteration count
  const double unrefined = pipeline.plan(PlanOptions{}).risk.fatalities_per_mission;  // lambda 0
  // Warm starts: the refined lattice route (its repair beats the lattice route, measured: 2.48e-8
  // against 7.18e-8 unrefined), and the straight line through the blob (1.44e-6; its repair
  // loses to the lattice route unrefined).
  const Trajectory refined = pipeline.plan(both).trajectory;
  for (const bool good : {true, false}) {
    both.warm_start = good ? refined : test::BlobScene::straight();
    const PlanResult b = pipeline.plan(both);
    PlanOptions repair = both;
    repair.repair_first = true;
    const PlanResult one = pipeline.plan(repair);
    repair.threads = 2;
    expect_same_route(one, pipeline.plan(repair));
    EXPECT_EQ(one.from_warm_start, good);
    EXPECT_EQ(one.lattice_route_refined, !good);
    EXPECT_TRUE(b.lattice_route_refined);
    if (one.from_warm_start) {
      EXPECT_LT(one.risk.fatalities_per_mission, unrefined);
      EXPECT_TRUE(one.feasible);
    }
    if (b.from_warm_start || one.lattice_route_refined)
      expect_same_route(one, b);
  }
}

// When the lattice finds no route (here its expansion limit; in a re-plan, a new no-fly zone
// that closes its way) a warm start whose refinement passes the exact checks is the route, in
// both warm-start modes and for 1 and 2 threads; without a warm start the status stays no_path.
TEST_F(PlanPipelineTest, ALegalRepairIsTheRouteWhenTheLatticeFindsNone) {
  PlanOptions o;
  o.solver = "nlopt";
  o.nlp.max_iterations = 30;  // short: only which route is returned matters
  const Trajectory refined = pipeline.plan(o).trajectory;
  o.max_expansions = 1;
  EXPECT_EQ(pipeline.plan(o).status, PlanStatus::no_path);
  o.warm_start = refined;
  for (const bool repair_first : {false, true}) {
    o.repair_first = repair_first;
    o.threads = 1;
    const PlanResult r = pipeline.plan(o);
    ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
    EXPECT_TRUE(r.from_warm_start);
    EXPECT_FALSE(r.lattice_route_refined);
    EXPECT_EQ(r.lattice.status, LatticeStatus::no_path);
    EXPECT_TRUE(r.feasible);
    for (const State& s : r.trajectory.sample_by_distance(2.0))
      ASSERT_FALSE(blob.layers().is_no_fly(s.position_ne()));
    o.threads = 2;
    expect_same_route(r, pipeline.plan(o));
  }
  // A warm start that the NLP cannot make legal leaves the lattice's answer.
  o.warm_start = Trajectory(refined.start(), {Primitive{18.0, 0.0, 0.0, 5.0}});
  EXPECT_EQ(pipeline.plan(o).status, PlanStatus::no_path);
}

// A reference route that passes the exact checks and beats the planner's own route is the
// answer: as it is without a solver, refined (and no worse) with one. One that stops short of
// the goal is never the answer, though it carries less risk than the lattice route.
TEST_F(PlanPipelineTest, ALegalReferenceRouteThatBeatsThePlannedRouteIsTheAnswer) {
  PlanOptions o;
  o.solver = "nlopt";
  o.nlp.max_iterations = 30;  // short: only which route is returned matters
  const PlanResult refined = pipeline.plan(o);
  PlanOptions lattice_only;
  const PlanResult own = pipeline.plan(lattice_only);
  ASSERT_EQ(own.status, PlanStatus::planned) << own.message;
  ASSERT_LT(refined.risk.fatalities_per_mission, own.risk.fatalities_per_mission);
  std::vector<Primitive> cut = refined.trajectory.primitives();
  cut.pop_back();
  const Trajectory short_of_goal(refined.trajectory.start(), cut);
  ASSERT_GT(
      (short_of_goal.end().position_ne() - blob_problem().goal.position_ned_m.head<2>()).norm(),
      blob_problem().goal.position_tolerance_m);
  ASSERT_LT(dla.evaluate(short_of_goal, blob.scene()).fatalities_per_mission,
            own.risk.fatalities_per_mission);
  lattice_only.reference_routes = {{"short of the goal", short_of_goal},
                                   {"refined", refined.trajectory}};
  const PlanResult r = pipeline.plan(lattice_only);
  EXPECT_EQ(r.reference_route, "refined");
  EXPECT_EQ(started_from(r), "reference_route");
  EXPECT_EQ(r.risk.fatalities_per_mission, refined.risk.fatalities_per_mission);
  EXPECT_EQ(r.lattice.status, LatticeStatus::found);
  EXPECT_FALSE(r.refinement.has_value());
  // Without the legal one the planner's own route stands.
  lattice_only.reference_routes.pop_back();
  EXPECT_TRUE(pipeline.plan(lattice_only).reference_route.empty());
  // With a solver the winning reference route is refined from: no worse than it.
  o.reference_routes = {{"refined", refined.trajectory}};
  o.nlp.max_iterations = 10;  // the reference (30 iterations) beats the route refined in 10
  const PlanResult again = pipeline.plan(o);
  ASSERT_EQ(again.status, PlanStatus::planned);
  EXPECT_EQ(again.reference_route, "refined");
  ASSERT_TRUE(again.refinement.has_value());
  EXPECT_LE(again.risk.fatalities_per_mission, refined.risk.fatalities_per_mission);
  EXPECT_TRUE(again.feasible);
  for (const State& s : again.trajectory.sample_by_distance(2.0))
    ASSERT_FALSE(blob.layers().is_no_fly(s.position_ne()));
}

// The planner's rules, as messages: none for a route it returned; the goal miss for one that
// stops short; the blocked cell for a detour through the no-fly box (550 m north of the blob).
TEST_F(PlanPipelineTest, ExactCheckFailuresNameTheRulesARouteBreaks) {
  const PlanOptions o;
  const PlanResult own = pipeline.plan(o);
  ASSERT_EQ(own.status, PlanStatus::planned) << own.message;
  EXPECT_TRUE(pipeline.exact_check_failures(own.trajectory, o).empty());
  std::vector<Primitive> cut = own.trajectory.primitives();
  cut.pop_back();
  const auto short_of_goal =
      pipeline.exact_check_failures(Trajectory(own.trajectory.start(), cut), o);
  ASSERT_EQ(short_of_goal.size(), 1u);
  EXPECT_NE(short_of_goal.front().find("from the goal (tolerance"), std::string::npos)
      << short_of_goal.front();
  const auto through = pipeline.exact_check_failures(test::BlobScene::detour(550.0), o);
  ASSERT_FALSE(through.empty());
  bool no_fly = false;
  for (const std::string& m : through)
    no_fly = no_fly || m.find("is in a no-fly cell") != std::string::npos;
  EXPECT_TRUE(no_fly) << through.front();
  EXPECT_EQ(pipeline.exact_check_failures(Trajectory(own.trajectory.start(), {}), o),
            std::vector<std::string>{"the route has no primitive"});
}

// The stopping rules of the sequential correction on the blob scene's refinements: minimum risk,
// with a time weight, under a budget, and from a warm start that crosses the blob. (These stop on
// their own before the rules bite; tests/api/plan_test.cpp has routes where they do.)
TEST_F(PlanPipelineTest, RefinementRoundsFollowTheStoppingRules) {
  PlanOptions o;
  o.solver = "nlopt";
  o.nlp.max_iterations = 30;  // keeps the test short; the rules hold at any iteration count
  std::size_t checked = 0;
  for (double lambda : {0.0, 1e-9}) {
    o.lambda_per_s = lambda;
    const PlanResult p = pipeline.plan(o);
    ASSERT_TRUE(p.refinement.has_value());
    test::expect_rounds_follow_the_stopping_rules(*p.refinement,
                                                  lambda == 0.0 ? "min risk" : "1e-9");
    ++checked;
    // Re-planned with the straight line through the blob as the warm start.
    PlanOptions warm = o;
    warm.warm_start = test::BlobScene::straight();
    const PlanResult w = pipeline.plan(warm);
    ASSERT_TRUE(w.refinement.has_value());
    test::expect_rounds_follow_the_stopping_rules(*w.refinement, "warm start");
    ++checked;
  }
  const PlanResult lattice = pipeline.plan(PlanOptions{});
  RiskBudget budget;
  budget.per_mission = 0.8 * lattice.risk.fatalities_per_mission;
  const BudgetResult b = pipeline.plan_within_budget(budget, o);
  ASSERT_TRUE(b.plan.refinement.has_value());
  test::expect_rounds_follow_the_stopping_rules(*b.plan.refinement, "budget");
  EXPECT_EQ(checked, 4u);
}

TEST(PlanPipeline, AGoalInsideANoFlyZoneIsGoalBlocked) {
  test::BlobScene blob;
  const DlaCorridorEvaluator dla;
  PlanningProblem p = blob_problem();
  p.goal.position_ned_m = Vec3(test::BlobScene::kBlobNorth_m + 550.0, 1000.0, -100.0);
  p.goal.position_tolerance_m = 20.0;
  const PlanPipeline pipeline(dla, blob.scene(), p);
  const PlanResult r = pipeline.plan(PlanOptions{});
  EXPECT_EQ(r.status, PlanStatus::goal_blocked);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace riskplan
