#include "riskplan/api/replan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

// Marks the mission's no-fly cells within 100 m (north and east) of the route's point 60 s after
// `time_s`: a 200 m square ahead on the route. Returns the number of cells marked.
std::size_t mark_no_fly_square_ahead(Mission& m, const Trajectory& route, double time_s) {
  const Vec2 ahead = route.state_at(time_s + 60.0).position_ne();
  if (!m.layers.no_fly)
    m.layers.no_fly = Grid<double>(m.layers.geometry(), 0.0);
  Grid<double>& no_fly = *m.layers.no_fly;
  std::size_t marked = 0;
  for (std::size_t r = 0; r < no_fly.rows(); ++r) {
    for (std::size_t c = 0; c < no_fly.cols(); ++c) {
      const Vec2 centre = no_fly.geometry().cell_center({r, c});
      if (std::abs(centre.x() - ahead.x()) < 100.0 && std::abs(centre.y() - ahead.y()) < 100.0) {
        no_fly[{r, c}] = 1.0;
        ++marked;
      }
    }
  }
  return marked;
}

// A level straight, a turn and a climb: the remainder from inside the turn.
Trajectory three_primitives() {
  return Trajectory(Pose{Vec3(10.0, -20.0, -60.0), 0.3},
                    {Primitive{18.0, 0.0, 0.0, 10.0}, Primitive{18.0, 0.0, 0.15, 8.0},
                     Primitive{16.0, 1.0, 0.0, 6.0}});
}

TEST(RemainderAfter, StartsAtTheStateAtThatTimeAndEndsWhereTheRouteEnds) {
  const Trajectory t = three_primitives();
  const Trajectory rest = api::remainder_after(t, 13.0);
  const State at = t.state_at(13.0);
  EXPECT_EQ(rest.start().position_ned_m, at.position_ned_m);
  EXPECT_EQ(rest.start().heading_rad, at.heading_rad);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_DOUBLE_EQ(rest.primitives()[0].duration_s, 5.0);  // 8 s turn, 3 s flown
  EXPECT_NEAR(rest.duration_s(), t.duration_s() - 13.0, 1e-12);
  // The closed-form primitives flown from the intermediate state land on the same point; the
  // turn's arc is re-entered part way, so the end agrees to rounding of metre-scale sums.
  EXPECT_LT((rest.end().position_ned_m - t.end().position_ned_m).norm(), 1e-9);
  // At a primitive boundary the remainder starts with the next primitive, whole.
  EXPECT_EQ(api::remainder_after(t, 10.0).size(), 2u);
  EXPECT_DOUBLE_EQ(api::remainder_after(t, 10.0).primitives()[0].duration_s, 8.0);
}

TEST(RemainderAfter, RefusesATimeOutsideTheRoute) {
  const Trajectory t = three_primitives();
  for (double bad : {-1.0, 24.0, 30.0, std::nan("")})
    EXPECT_THROW(api::remainder_after(t, bad), InputError) << bad;
}

// The flown part and the remainder split the route at the state: together they are the route.
TEST(FlownBefore, EndsAtTheStateWhereTheRemainderStarts) {
  const Trajectory t = three_primitives();
  const Trajectory flown = api::flown_before(t, 13.0);
  ASSERT_EQ(flown.size(), 2u);
  EXPECT_DOUBLE_EQ(flown.primitives()[1].duration_s, 3.0);  // 3 s of the 8 s turn
  EXPECT_DOUBLE_EQ(flown.duration_s(), 13.0);
  // Closed-form primitives from the same start: the end is the state to rounding.
  EXPECT_LT((flown.end().position_ned_m - t.state_at(13.0).position_ned_m).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(flown.duration_s() + api::remainder_after(t, 13.0).duration_s(), t.duration_s());
  EXPECT_TRUE(api::flown_before(t, 0.0).empty());
  EXPECT_EQ(api::flown_before(t, 10.0).size(), 1u);  // a boundary: the first primitive, whole
  EXPECT_EQ(api::flown_before(t, t.duration_s()).size(), 3u);
  for (double bad : {-1.0, 24.5, std::nan("")})
    EXPECT_THROW(api::flown_before(t, bad), InputError) << bad;
}

// A per-mission budget covers the whole flight, so the remainder gets what the flown part left;
// a per-hour budget is a rate and stays.
TEST(RemainingBudget, APerMissionBudgetLosesTheFlownRiskAndAPerHourOneStays) {
  const auto left = api::remaining_budget(RiskBudget{3e-5, std::nullopt}, 1e-5);
  ASSERT_TRUE(left && left->per_mission);
  EXPECT_DOUBLE_EQ(*left->per_mission, 2e-5);
  EXPECT_FALSE(left->per_h);
  const auto rate = api::remaining_budget(RiskBudget{std::nullopt, 6e-4}, 1e-5);
  ASSERT_TRUE(rate && rate->per_h);
  EXPECT_DOUBLE_EQ(*rate->per_h, 6e-4);
  EXPECT_FALSE(api::remaining_budget(std::nullopt, 1e-5).has_value());
  try {
    (void)api::remaining_budget(RiskBudget{3e-5, std::nullopt}, 3e-5);
    ADD_FAILURE() << "a budget the flown part has spent was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("already flown carries 3e-05"), std::string::npos) << m;
    EXPECT_NE(m.find("risk budget of 3e-05 per mission"), std::string::npos) << m;
  }
}

// The lattice starts on an altitude layer: a state between the mission's layers joins them.
TEST(ReplanMission, AddsTheStateAltitudeBetweenTheLayersAndStartsThere) {
  Mission m = api::load(source_dir() / "missions/examples/city_crossing.yaml");
  ASSERT_EQ(m.planning.altitude_layers_m, (std::vector<double>{50.0, 100.0}));
  const Trajectory level(Pose{Vec3(-800.0, -1850.0, -80.0), 1.0},
                         {Primitive{18.0, 0.0, 0.0, 30.0}});
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"flown", level, "primitives", {}, {}});
  const Mission posed = api::replan_mission(m, {"flown", 10.0});
  EXPECT_EQ(posed.planning.altitude_layers_m, (std::vector<double>{50.0, 80.0, 100.0}));
  EXPECT_EQ(posed.start.position_ned_m, level.state_at(10.0).position_ned_m);
  EXPECT_EQ(posed.trajectories.front().name, "flown from 10 s");
  EXPECT_EQ(posed.trajectories.size(), m.trajectories.size() + 1);
  // Re-planned again at the same time along the same route: the remainder's name is numbered.
  // (The posed mission's flight so far is dropped: "flown" does not continue it.)
  const auto without_flight = [](Mission mission) {
    mission.flown_before.reset();
    return mission;
  };
  EXPECT_EQ(api::replan_mission(without_flight(posed), {"flown", 10.0}).trajectories.front().name,
            "flown from 10 s (2)");
  // A state at a primitive's end lies at a sum of durations: the name reads to 0.1 s (it was
  // "planned from 61.801056564607656 s"), and one that rounds to a taken name is numbered.
  EXPECT_EQ(api::replan_mission(m, {"flown", 12.345678901234}).trajectories.front().name,
            "flown from 12.3 s");
  EXPECT_EQ(api::replan_mission(without_flight(api::replan_mission(m, {"flown", 12.31})),
                                {"flown", 12.29})
                .trajectories.front()
                .name,
            "flown from 12.3 s (2)");
}

// The re-posed mission holds the flight up to its state, through a chain of re-plans, so that a
// per-mission budget covers the whole flight.
TEST(ReplanMission, HoldsTheFlightUpToTheStateAsFlownBefore) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  ASSERT_FALSE(m.flown_before.has_value());
  const Trajectory level(m.start, {Primitive{18.0, 0.0, 0.0, 30.0}});
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"flown", level, "primitives", {}, {}});
  const Mission posed = api::replan_mission(m, {"flown", 10.0});
  ASSERT_TRUE(posed.flown_before.has_value());
  EXPECT_DOUBLE_EQ(posed.flown_before->duration_s(), 10.0);
  EXPECT_EQ(posed.flown_before->start(), m.start);
  // 1e-9 m: closed-form primitives from the same start, rounding of 180 m sums.
  EXPECT_LT((posed.flown_before->end().position_ned_m - posed.start.position_ned_m).norm(), 1e-9);
  // Re-planned again 5 s along the rest: the flight so far is 15 s from the first start.
  const Mission again = api::replan_mission(posed, {"flown from 10 s", 5.0});
  ASSERT_TRUE(again.flown_before.has_value());
  EXPECT_DOUBLE_EQ(again.flown_before->duration_s(), 15.0);
  EXPECT_EQ(again.flown_before->start(), m.start);
  EXPECT_LT((again.flown_before->end().position_ned_m - again.start.position_ned_m).norm(), 1e-9);
  // At the start of the rest nothing more is flown.
  EXPECT_DOUBLE_EQ(api::replan_mission(posed, {"flown from 10 s", 0.0}).flown_before->duration_s(),
                   10.0);
  // The whole old route starts where the flight began, not at the posed start: re-planning
  // along it cannot continue the flight flown so far.
  try {
    (void)api::replan_mission(posed, {"flown", 20.0});
    ADD_FAILURE() << "a route that does not continue the flight was re-planned along";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not start at the mission's start"),
              std::string::npos)
        << e.what();
  }
}

// Without a list of layers the route was planned on the start's altitude: that layer stays
// (the NLP's field is calibrated on the lowest layer), and the state's altitude joins it.
TEST(ReplanMission, KeepsTheStartAltitudeLayerOfAMissionWithoutLayers) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  ASSERT_TRUE(m.planning.altitude_layers_m.empty());
  const double start_altitude = -m.start.position_ned_m.z();
  const Trajectory climb(m.start, {Primitive{18.0, 1.0, 0.0, 30.0}});
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"flown", climb, "primitives", {}, {}});
  const Mission posed = api::replan_mission(m, {"flown", 10.0});
  EXPECT_EQ(posed.planning.altitude_layers_m,
            (std::vector<double>{start_altitude, start_altitude + 10.0}));
  // At the start's altitude the layer is not doubled.
  const Trajectory level(m.start, {Primitive{18.0, 0.0, 0.0, 30.0}});
  m.trajectories.front().trajectory = level;
  EXPECT_EQ(api::replan_mission(m, {"flown", 10.0}).planning.altitude_layers_m,
            (std::vector<double>{start_altitude}));
}

// The planner flies no primitive shorter than planning.min_primitive_s (2 s): a state with less
// than that left of its primitive re-plans from the primitive's end, where flying on is legal.
TEST(CommittedState, MovesAStateWithLessThanTheShortestPrimitiveLeftToThatPrimitivesEnd) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  ASSERT_DOUBLE_EQ(m.planning.min_primitive_s, 2.0);
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"flown", three_primitives(), "primitives", {}, {}});
  EXPECT_DOUBLE_EQ(api::committed_state(m, {"flown", 7.0}).time_s, 7.0);   // 3 s left
  EXPECT_DOUBLE_EQ(api::committed_state(m, {"flown", 8.0}).time_s, 8.0);   // 2 s left
  EXPECT_DOUBLE_EQ(api::committed_state(m, {"flown", 8.5}).time_s, 10.0);  // 1.5 s left
  EXPECT_DOUBLE_EQ(api::committed_state(m, {"flown", 17.9}).time_s, 18.0);
  EXPECT_EQ(api::committed_state(m, {"flown", 8.5}).trajectory, "flown");
  EXPECT_EQ(api::replan_mission(m, {"flown", 8.5}).trajectories.front().name, "flown from 10 s");
  EXPECT_EQ(api::replan_mission(m, {"flown", 8.5}).start.position_ned_m,
            three_primitives().state_at(10.0).position_ned_m);
  // Past several short primitives in a row, and the state it gives is its own.
  const Trajectory shorts(Pose{Vec3(10.0, -20.0, -60.0), 0.3},
                          {Primitive{18.0, 0.0, 0.0, 10.0}, Primitive{18.0, 0.0, 0.15, 1.0},
                           Primitive{18.0, 0.0, -0.15, 1.5}, Primitive{18.0, 0.0, 0.0, 6.0}});
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"shorts", shorts, "primitives", {}, {}});
  EXPECT_DOUBLE_EQ(api::committed_state(m, {"shorts", 9.0}).time_s, 12.5);
  EXPECT_DOUBLE_EQ(api::committed_state(m, {"shorts", 12.5}).time_s, 12.5);
  // The last primitive's last 2 s leave nothing to re-plan.
  EXPECT_THROW(api::committed_state(m, {"flown", 22.5}), InputError);
  EXPECT_THROW(api::committed_state(m, {"no such route", 1.0}), InputError);
  EXPECT_THROW(api::committed_state(m, {"flown", 24.0}), InputError);
  // At its very end the route has nothing left; that is not a time outside it.
  const double end = m.find_trajectory("flown")->trajectory.duration_s();
  try {
    (void)api::committed_state(m, {"flown", end});
    ADD_FAILURE() << "a re-plan at the route's end was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing left to re-plan"), std::string::npos) << e.what();
  }
}

// Re-plan from the midpoint of the planned city crossing after a no-fly square appears on the
// route ahead: the new route starts at the state along the old one, never enters the new
// square, and the old route's remainder (which crosses it) is the mission's first trajectory.
TEST(ApiReplan, AvoidsANoFlySquareThatAppearsAheadOnTheRoute) {
  Mission m = api::load(source_dir() / "missions/examples/city_crossing.yaml");
  api::PlanRequest request;  // lattice only: the test checks the re-plan, not the NLP
  const PlanResult first = api::plan(m, request);
  ASSERT_EQ(first.status, PlanStatus::planned) << first.message;
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"planned", first.trajectory, "primitives", {}, {}});
  const double half = 0.5 * first.trajectory.duration_s();
  ASSERT_GT(mark_no_fly_square_ahead(m, first.trajectory, half), 300u);  // 20 x 20 cells of 10 m
  const PlanResult again = api::replan(m, {"planned", half}, request);
  ASSERT_EQ(again.status, PlanStatus::planned) << again.message;
  // The state along the old route where the re-plan starts (the end of the primitive under way
  // when less than min_primitive_s of it is left at `half`).
  const State from = first.trajectory.state_at(api::committed_state(m, {"planned", half}).time_s);
  EXPECT_EQ(again.trajectory.start().position_ned_m, from.position_ned_m);
  EXPECT_EQ(again.trajectory.start().heading_rad, from.heading_rad);
  for (const State& s : again.trajectory.sample_by_distance(2.0))
    ASSERT_FALSE(m.layers.is_no_fly(s.position_ne())) << "t = " << s.time_s;
  const Mission posed = api::replan_mission(m, {"planned", half});
  ASSERT_FALSE(posed.trajectories.empty());
  bool old_route_enters = false;
  for (const State& s : posed.trajectories.front().trajectory.sample_by_distance(2.0))
    old_route_enters = old_route_enters || m.layers.is_no_fly(s.position_ne());
  EXPECT_TRUE(old_route_enters);
  EXPECT_NE(posed.trajectories.front().name.find("planned from "), std::string::npos);
  EXPECT_THROW(api::replan_mission(m, {"no such route", 1.0}), InputError);
}

// With a solver, api::replan also refines the rest of the old route (the NLP's last solution)
// and keeps the better answer: on the city crossing it is never worse, by the exact risk +
// lambda T, than the new lattice route refined alone, and it starts at the state along the route.
// (30 NLP iterations per round keep the test short; the comparison holds at any count.)
TEST(ApiReplan, WithASolverIsNoWorseThanTheNewLatticeRouteRefinedAlone) {
  Mission m = api::load(source_dir() / "missions/examples/city_crossing.yaml");
  api::PlanRequest request;
  request.solver = "nlopt";
  request.nlp_iterations = 30;
  const PlanResult first = api::plan(m, request);
  ASSERT_EQ(first.status, PlanStatus::planned) << first.message;
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"planned", first.trajectory, "primitives", {}, {}});
  const api::ReplanState from{"planned", 0.5 * first.trajectory.duration_s()};
  const PlanResult again = api::replan(m, from, request);
  const PlanResult alone = api::plan(api::replan_mission(m, from), request);
  ASSERT_EQ(again.status, PlanStatus::planned) << again.message;
  ASSERT_EQ(alone.status, PlanStatus::planned) << alone.message;
  EXPECT_FALSE(alone.from_warm_start);
  const double lambda = m.planning.lambda_per_s;
  EXPECT_LE(again.risk.fatalities_per_mission + lambda * again.trajectory.duration_s(),
            alone.risk.fatalities_per_mission + lambda * alone.trajectory.duration_s());
  EXPECT_EQ(again.trajectory.start().position_ned_m,
            first.trajectory.state_at(from.time_s).position_ned_m);
}

// PlanRequest::repair_first after a no-fly square appears ahead (replan_bench's case): the
// refined rest of the old route goes around the square and beats the new lattice route
// unrefined, so it comes back without that route refined; refining both is never worse. (At 30
// iterations per round, as here, refining both keeps the refined lattice route; at the CLI's
// 100, replan_bench, it keeps the old route too and the two answers are the same.)
TEST(ApiReplan, RepairFirstKeepsTheRepairedOldRouteAroundANewNoFlySquare) {
  Mission m = api::load(source_dir() / "missions/examples/city_crossing.yaml");
  api::PlanRequest request;
  request.solver = "nlopt";
  request.nlp_iterations = 30;  // keeps the test short
  const PlanResult first = api::plan(m, request);
  ASSERT_EQ(first.status, PlanStatus::planned) << first.message;
  m.trajectories.insert(m.trajectories.begin(),
                        NamedTrajectory{"planned", first.trajectory, "primitives", {}, {}});
  const api::ReplanState from{"planned", 0.5 * first.trajectory.duration_s()};
  ASSERT_GT(mark_no_fly_square_ahead(m, first.trajectory, from.time_s), 300u);
  const PlanResult both = api::replan(m, from, request);
  request.repair_first = true;
  const PlanResult repaired = api::replan(m, from, request);
  const PlanResult lattice = api::plan(api::replan_mission(m, from));  // no solver
  ASSERT_EQ(repaired.status, PlanStatus::planned) << repaired.message;
  ASSERT_EQ(both.status, PlanStatus::planned) << both.message;
  EXPECT_TRUE(repaired.from_warm_start);
  EXPECT_FALSE(repaired.lattice_route_refined);
  EXPECT_TRUE(both.lattice_route_refined);
  EXPECT_TRUE(repaired.feasible);
  for (const State& s : repaired.trajectory.sample_by_distance(2.0))
    ASSERT_FALSE(m.layers.is_no_fly(s.position_ne())) << "t = " << s.time_s;
  const double lambda = m.planning.lambda_per_s;
  const auto objective = [&](const PlanResult& r) {
    return r.risk.fatalities_per_mission + lambda * r.trajectory.duration_s();
  };
  EXPECT_LT(objective(repaired), objective(lattice));
  EXPECT_LE(objective(both), objective(repaired));
}

}  // namespace
}  // namespace riskplan::test
