// End-to-end tests of `mission-planner evaluate` (DLA and SIF corridors of 000).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

TEST(EvaluateCommand, JsonHasTheIssueKeysAndRanksCAboveBAboveA) {
  TempDir cache;
  for (const char* method : {"dla", "sif"}) {
    const auto r =
        run_planner(std::string("evaluate missions/examples/coastal_town.yaml --json ") +
                    "--method " + method + " --cache-dir " + shell_quote(cache.path().string()));
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    const auto json = nlohmann::json::parse(r.stdout_text);  // stdout holds only the JSON
    EXPECT_EQ(json.at("method"), method);
    const auto& t = json.at("trajectories");
    ASSERT_EQ(t.size(), 3u);
    for (const auto& traj : t) {
      for (const char* key :
           {"name", "fatalities_per_mission", "fatalities_per_flight_hour", "duration_s"})
        EXPECT_TRUE(traj.contains(key)) << key;
      double sum = 0.0;
      for (const auto& p : traj.at("primitives")) {
        EXPECT_TRUE(p.contains("index"));
        sum += p.at("fatalities_per_mission").get<double>();
      }
      // The total is the sum of the primitives (rounding only).
      EXPECT_NEAR(sum, traj.at("fatalities_per_mission").get<double>(), 1e-12 * sum);
    }
    auto per_hour = [&](int i) { return t[i].at("fatalities_per_flight_hour").get<double>(); };
    EXPECT_GT(per_hour(2), per_hour(1)) << method;  // C > B
    EXPECT_GT(per_hour(1), per_hour(0)) << method;  // B > A
    // The three routes last about as long (40 s), so they rank the same per mission (000 Fig. 17).
    auto per_mission = [&](int i) { return t[i].at("fatalities_per_mission").get<double>(); };
    EXPECT_GT(per_mission(2), per_mission(1)) << method;
    EXPECT_GT(per_mission(1), per_mission(0)) << method;
  }
}

TEST(EvaluateCommand, SifTableIsCachedByItsKey) {
  TempDir cache;
  const std::string args =
      "evaluate missions/examples/coastal_town.yaml --method sif "
      "--trajectory C --quiet --cache-dir " +
      shell_quote(cache.path().string());
  ASSERT_EQ(run_planner(args).exit_code, 0);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(cache.path())) {
    EXPECT_EQ(e.path().filename().string().rfind("sif-table-", 0), 0u) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 1u);
  const auto again = run_planner(args + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  // The second run reads the table: no "computing" note.
  EXPECT_EQ(again.stderr_text.find("computing the SIF table"), std::string::npos);
}

TEST(EvaluateCommand, WritesCsvAndPng) {
  TempDir dir;
  const auto r = run_planner("evaluate missions/examples/coastal_town.yaml --trajectory A --csv " +
                             shell_quote((dir / "a.csv").string()) + " --png " +
                             shell_quote((dir / "a.png").string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string csv = read_text(dir / "a.csv");
  EXPECT_EQ(csv.rfind("trajectory,method,primitive,", 0), 0u);
  EXPECT_NE(csv.find("A,dla,total,"), std::string::npos);
  const std::string png = read_text(dir / "a.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(EvaluateCommand, UnknownTrajectoryIsBadInputNamingTheChoices) {
  const auto r = run_planner("evaluate missions/examples/coastal_town.yaml --trajectory Z");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("A, B, C"), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace riskplan::test

namespace riskplan::test {
namespace {

// The coastal DLA risks are 6.7e-5 (A), 1.5e-4 (B) and 2.8e-4 (C) fatalities per flight hour
// (README); a limit of 1e-4 lies between A and B.
TEST(EvaluateCommand, MaxRiskExitsWithOneAndMarksTheTrajectoriesAboveIt) {
  const auto r = run_planner(
      "evaluate missions/examples/coastal_town.yaml --method dla --json "
      "--max-risk 1e-4");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  EXPECT_FALSE(json.at("within_max_risk").get<bool>());
  EXPECT_DOUBLE_EQ(json.at("max_risk_per_flight_hour").get<double>(), 1e-4);
  const auto& t = json.at("trajectories");
  ASSERT_EQ(t.size(), 3u);
  for (const auto& traj : t) {
    const bool below = traj.at("fatalities_per_flight_hour").get<double>() <= 1e-4;
    EXPECT_EQ(traj.at("within_max_risk").get<bool>(), below) << traj.at("name");
  }
  EXPECT_TRUE(t[0].at("within_max_risk").get<bool>());   // A
  EXPECT_FALSE(t[2].at("within_max_risk").get<bool>());  // C
}

TEST(EvaluateCommand, MaxRiskAboveEveryTrajectoryExitsWithZero) {
  const auto r = run_planner(
      "evaluate missions/examples/coastal_town.yaml --method dla "
      "--trajectory A --max-risk 1e-4");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(r.stdout_text.find("above --max-risk"), std::string::npos) << r.stdout_text;
}

TEST(EvaluateCommand, NonPositiveMaxRiskIsBadInput) {
  const auto r =
      run_planner("evaluate missions/examples/coastal_town.yaml --method dla --max-risk -1");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace riskplan::test
