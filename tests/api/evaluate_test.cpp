#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "riskplan/api/api.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

Mission coastal() {
  return api::load(source_dir() / "missions/examples/coastal_town.yaml");
}

void expect_equal_results(const RiskResult& a, const RiskResult& b) {
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.fatalities_per_mission, b.fatalities_per_mission);
  EXPECT_EQ(a.fatalities_per_flight_hour, b.fatalities_per_flight_hour);
  ASSERT_EQ(a.primitives.size(), b.primitives.size());
  for (std::size_t k = 0; k < a.primitives.size(); ++k)
    EXPECT_EQ(a.primitives[k].fatalities_per_mission, b.primitives[k].fatalities_per_mission);
}

TEST(ApiEvaluate, DlaIsTheCorridorEvaluatorOfTheMissionScene) {
  const Mission m = coastal();
  const auto all = api::evaluate_all(m);
  ASSERT_EQ(all.size(), m.trajectories.size());
  const DlaCorridorEvaluator direct;
  const RiskScene scene{m.layers, m.vehicle, m.wind, m.failure_rates, m.reference.alt_m, m.seed};
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].trajectory, m.trajectories[i].name);
    expect_equal_results(all[i].result, direct.evaluate(m.trajectories[i].trajectory, scene));
    double sum = 0.0;
    for (const PrimitiveRisk& p : all[i].result.primitives)
      sum += p.fatalities_per_mission;
    // The total is the sum over primitives (rounding of a few terms only).
    EXPECT_NEAR(sum, all[i].result.fatalities_per_mission, 1e-12 * sum);
  }
  expect_equal_results(api::evaluate(m, "C"), all[2].result);
}

TEST(ApiEvaluate, EveryMethodGivesOneRiskPerPrimitive) {
  const Mission m = coastal();
  for (const std::string& method : api::methods()) {
    api::EvaluationOptions o;
    o.method = method;
    o.sif.samples = 200;          // a small Monte Carlo keeps the test quick
    for (auto& e : o.pof.events)  // coarse kernels: the property checked needs no accuracy
      e.kernel_nodes = 2;
    const RiskResult r = api::evaluate(m, "C", o);
    EXPECT_EQ(r.method, method);
    EXPECT_EQ(r.primitives.size(), m.find_trajectory("C")->trajectory.size()) << method;
    EXPECT_GT(r.fatalities_per_flight_hour, 0.0) << method;  // C flies over the town centre
  }
}

TEST(ApiEvaluate, SeveralThreadsOnSeveralMissionsGiveTheSerialResults) {
  // Four missions that differ in their failure rates and seeds.
  std::vector<Mission> missions;
  for (int k = 0; k < 4; ++k) {
    Mission m = coastal();
    m.failure_rates.ballistic_per_h *= (k + 1);
    m.seed = 100 + static_cast<std::uint64_t>(k);
    missions.push_back(std::move(m));
  }
  for (const char* method : {"dla", "sif"}) {
    api::EvaluationOptions o;
    o.method = method;
    o.sif.samples = 200;
    std::vector<std::vector<api::TrajectoryRisk>> serial, parallel(missions.size());
    for (const Mission& m : missions)
      serial.push_back(api::evaluate_all(m, o));
    std::vector<std::thread> threads;
    for (std::size_t k = 0; k < missions.size(); ++k)
      threads.emplace_back([&, k] { parallel[k] = api::evaluate_all(missions[k], o); });
    for (std::thread& t : threads)
      t.join();
    for (std::size_t k = 0; k < missions.size(); ++k) {
      ASSERT_EQ(parallel[k].size(), serial[k].size());
      for (std::size_t i = 0; i < serial[k].size(); ++i)
        expect_equal_results(parallel[k][i].result, serial[k][i].result);
    }
    // The DLA scales linearly with the failure rate (rounding only).
    if (std::string(method) == "dla") {
      EXPECT_NEAR(serial[3][0].result.fatalities_per_mission,
                  4.0 * serial[0][0].result.fatalities_per_mission,
                  1e-12 * serial[3][0].result.fatalities_per_mission);
    }
  }
}

TEST(ApiEvaluate, RefusalsNameTheMethodOrTrajectory) {
  const Mission m = coastal();
  api::EvaluationOptions o;
  o.method = "monte-carlo";
  try {
    api::evaluate(m, "C", o);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'monte-carlo'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dla, sif"), std::string::npos) << e.what();
  }
  try {
    api::evaluate(m, "Z");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("A, B, C"), std::string::npos) << e.what();
  }
}

// A trajectory from the start of a mission with flown_before (a saved re-plan) continues that
// flight: its whole flight is the flown part and it, by the same evaluator; others have none.
TEST(ApiEvaluate, ATrajectoryFromTheStartOfAReplannedMissionCarriesTheWholeFlight) {
  Mission m = coastal();
  for (const api::TrajectoryRisk& t : api::evaluate_all(m))
    EXPECT_FALSE(t.whole_flight.has_value()) << t.trajectory;
  ASSERT_EQ(m.start.heading_rad, 0.0);  // north: 60 m flown north end at the start
  m.flown_before = Trajectory(Pose{m.start.position_ned_m - Vec3(60.0, 0.0, 0.0), 0.0},
                              {Primitive{15.0, 0.0, 0.0, 4.0}});
  const double flown = api::evaluate(m, *m.flown_before).fatalities_per_mission;
  ASSERT_GT(flown, 0.0);
  std::size_t continuing = 0;
  for (const api::TrajectoryRisk& t : api::evaluate_all(m)) {
    const bool from_start = m.find_trajectory(t.trajectory)->trajectory.starts_at(m.start);
    ASSERT_EQ(t.whole_flight.has_value(), from_start) << t.trajectory;
    if (!from_start)
      continue;
    ++continuing;
    const api::WholeFlight& w = *t.whole_flight;
    EXPECT_EQ(w.flown_s, 4.0);
    EXPECT_EQ(w.flown_fatalities_per_mission, flown);
    EXPECT_EQ(w.fatalities_per_mission, flown + t.result.fatalities_per_mission);
    EXPECT_EQ(w.duration_s, 4.0 + t.result.duration_s);
    EXPECT_DOUBLE_EQ(w.fatalities_per_flight_hour(),
                     (flown + t.result.fatalities_per_mission) * 3600.0 / w.duration_s);
  }
  EXPECT_EQ(continuing, 1u);  // around_hospital, from the planning start
  const RiskResult any = api::evaluate(m, "A");
  EXPECT_THROW(api::whole_flight(m, m.trajectories[0].trajectory, any, -1.0), InputError);
  EXPECT_THROW(api::whole_flight(m, m.trajectories[0].trajectory, any, NAN), InputError);
}

// join_flights is the sum plan and evaluate report for a re-plan: the flown part then the route.
TEST(ApiEvaluate, JoinFlightsAddsTheFlownPartToTheRouteAndRefusesBadFlownFigures) {
  RiskResult route;
  route.duration_s = 90.0;
  route.fatalities_per_mission = 3e-6;
  const api::WholeFlight w = api::join_flights(30.0, 1e-6, route);
  EXPECT_EQ(w.flown_s, 30.0);
  EXPECT_EQ(w.flown_fatalities_per_mission, 1e-6);
  EXPECT_EQ(w.fatalities_per_mission, 1e-6 + 3e-6);
  EXPECT_EQ(w.duration_s, 120.0);
  EXPECT_DOUBLE_EQ(w.fatalities_per_flight_hour(), 4e-6 * 3600.0 / 120.0);
  EXPECT_EQ(api::join_flights(0.0, 0.0, route).fatalities_per_mission, 3e-6);  // time-0 re-plan
  for (const double bad_s : {-1.0, double(NAN), double(INFINITY)})
    EXPECT_THROW(api::join_flights(bad_s, 1e-6, route), InputError) << bad_s;
  for (const double bad_risk : {-1e-9, double(NAN), double(INFINITY)})
    EXPECT_THROW(api::join_flights(30.0, bad_risk, route), InputError) << bad_risk;
}

}  // namespace
}  // namespace riskplan::test
