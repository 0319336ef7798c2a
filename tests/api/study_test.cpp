#include "riskplan/api/study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "riskplan/api/api.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

Mission coastal() {
  return api::load(source_dir() / "missions/examples/coastal_town.yaml");
}

api::StudyRequest altitude_request() {
  api::StudyRequest r;
  r.axes = {api::parse_study_axis("altitude_m=30:90:30")};
  r.vehicles = {"Talon", "Disco"};
  r.methods = {"dla"};
  r.trajectories = {"A", "C"};
  return r;
}

TEST(ApiStudy, RowsAreTheEvaluationsOfTheVariedTrajectories) {
  const Mission m = coastal();
  const auto rows = api::study(m, altitude_request());
  // 2 vehicles x 3 altitudes x 2 trajectories, each a total and its one (ballistic) event row.
  ASSERT_EQ(rows.size(), 2u * 3u * 2u * 2u);
  const auto& first = rows.front();
  EXPECT_EQ(first.vehicle, "Talon");
  EXPECT_EQ(first.parameters, std::vector<double>{30.0});
  EXPECT_EQ(first.trajectory, "A");
  EXPECT_EQ(first.event, "total");
  Mission talon = m;
  NamedTrajectory& a = talon.trajectories[0];
  Pose start = a.trajectory.start();
  start.position_ned_m.z() = -30.0;
  a.trajectory = Trajectory(start, a.trajectory.primitives());
  EXPECT_EQ(first.fatalities_per_mission, api::evaluate(talon, "A").fatalities_per_mission);
  // The same route flown higher spreads its risk over a wider corridor of the same people:
  // different numbers for different altitudes (the axis does something).
  EXPECT_NE(rows[0].fatalities_per_mission, rows[4].fatalities_per_mission);
}

TEST(ApiStudy, RowsDoNotDependOnTheThreadCount) {
  const Mission m = coastal();
  api::StudyRequest one = altitude_request();
  api::StudyRequest two = one;
  two.threads = 2;
  const auto a = api::study(m, one), b = api::study(m, two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].vehicle, b[i].vehicle);
    EXPECT_EQ(a[i].fatalities_per_mission, b[i].fatalities_per_mission);
  }
}

// A study shared out over 3 ranks (of which one gets 2 of the 6 combinations, as every one
// here): the shares' rows, sorted stably by combination, are the whole study's bit for bit.
TEST(ApiStudy, SharesOfAStudySortedByCombinationAreTheWholeStudy) {
  const Mission m = coastal();
  const auto whole = api::study(m, altitude_request());
  std::vector<api::StudyRow> shared;
  for (std::size_t rank = 0; rank < 3; ++rank) {
    api::StudyRequest r = altitude_request();
    r.rank = rank;
    r.ranks = 3;
    const auto part = api::study(m, r);
    EXPECT_EQ(part.size(), whole.size() / 3) << rank;
    for (const api::StudyRow& row : part)
      EXPECT_EQ(row.combination % 3, rank);
    shared.insert(shared.end(), part.begin(), part.end());
  }
  std::stable_sort(shared.begin(), shared.end(),
                   [](const auto& a, const auto& b) { return a.combination < b.combination; });
  ASSERT_EQ(shared.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_EQ(shared[i].combination, whole[i].combination) << i;
    EXPECT_EQ(shared[i].vehicle, whole[i].vehicle) << i;
    EXPECT_EQ(shared[i].trajectory, whole[i].trajectory) << i;
    EXPECT_EQ(shared[i].event, whole[i].event) << i;
    EXPECT_EQ(shared[i].parameters, whole[i].parameters) << i;
    EXPECT_EQ(shared[i].fatalities_per_mission, whole[i].fatalities_per_mission) << i;
  }
  api::StudyRequest bad = altitude_request();
  bad.rank = 3;
  bad.ranks = 3;
  EXPECT_THROW(api::study(m, bad), InputError);
}

TEST(ApiStudy, ProgressCountsUpToTheTotalAndCancellationStopsEarly) {
  const Mission m = coastal();
  api::StudyRequest r = altitude_request();
  r.axes = {api::parse_study_axis("altitude_m=30:120:5")};  // 19 altitudes x 2 vehicles
  std::vector<std::size_t> seen;
  std::size_t total = 0;
  api::Progress p;
  p.report = [&](std::size_t done, std::size_t of) {
    seen.push_back(done);
    total = of;
  };
  api::study(m, r, api::default_evaluator_factory(), p);
  EXPECT_EQ(total, 38u);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 38u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));

  // Cancelled from the start: no combination is reported done.
  std::size_t reported = 0;
  api::Progress stop;
  stop.report = [&](std::size_t done, std::size_t) { reported = done; };
  stop.cancel_requested = [] { return true; };
  EXPECT_THROW(api::study(m, r, api::default_evaluator_factory(), stop), api::Cancelled);
  EXPECT_EQ(reported, 0u);
  // A hook that throws stops the study with its own exception.
  api::Progress failing;
  failing.report = [](std::size_t, std::size_t) { throw std::runtime_error("hook"); };
  EXPECT_THROW(api::study(m, r, api::default_evaluator_factory(), failing), std::runtime_error);
}

TEST(ApiStudy, BadRequestsAreRefusedNamingTheField) {
  const Mission m = coastal();
  EXPECT_THROW(api::parse_study_axis("height=1:2:1"), InputError);
  EXPECT_THROW(api::parse_study_axis("altitude_m=-5"), InputError);
  api::StudyRequest r = altitude_request();
  r.methods = {"dla", "dla"};
  EXPECT_THROW(api::study(m, r), InputError);
  r = altitude_request();
  r.vehicles = {"NoSuchPlane"};
  EXPECT_THROW(api::study(m, r), InputError);
  r = altitude_request();
  r.trajectories = {"Z"};
  EXPECT_THROW(api::study(m, r), InputError);
}

}  // namespace
}  // namespace riskplan::test
