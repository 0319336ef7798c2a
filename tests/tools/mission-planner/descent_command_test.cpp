#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

const char* const kTalonBallistic =
    "descent ballistic --mass-kg 3.75 --frontal-area-m2 0.1 --drag-coef 0.9 --altitude-m 100 "
    "--vx-mps 18 --vy-mps 0";

TEST(DescentCommand, SingleBallisticDescentPrintsEveryDocumentedKey) {
  const auto r = run_planner(std::string(kTalonBallistic) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  for (const char* key : {"distance_m", "cross_m", "time_s", "impact_speed_mps", "impact_vx_mps",
                          "impact_vy_mps", "impact_angle_deg", "impact_energy_j"}) {
    ASSERT_TRUE(json.contains(key)) << key;
    EXPECT_TRUE(std::isfinite(json.at(key).get<double>())) << key;
  }
  EXPECT_TRUE(json.contains("method"));
  // Physical sanity: it lands ahead of the event point, slower than terminal speed
  // sqrt(2 m g / (rho C_D A)) = 25.8 m/s plus a margin for the start speed, after at least the
  // drag-free fall time sqrt(2 h / g) = 4.5 s.
  EXPECT_GT(json.at("distance_m").get<double>(), 0.0);
  EXPECT_LT(json.at("impact_speed_mps").get<double>(), 27.0);
  EXPECT_GT(json.at("time_s").get<double>(), 4.5);
  const double energy = json.at("impact_energy_j").get<double>();
  const double speed = json.at("impact_speed_mps").get<double>();
  EXPECT_NEAR(energy, 0.5 * 3.75 * speed * speed, 1e-9 * energy);  // E = m v^2 / 2
}

TEST(DescentCommand, PrintedClosedFormIsSelectedByMethod003) {
  const auto r = run_planner(std::string(kTalonBallistic) + " --method 003 --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(nlohmann::json::parse(r.stdout_text).at("method"), "003");
}

TEST(DescentCommand, SamplesSummariseEachQuantityAndRepeatWithTheSeed) {
  const std::string cmd =
      "descent ballistic --mass-kg 3.75 --frontal-area-m2 0.1 --drag-coef 0.9,0.2 "
      "--altitude-m 100 --vx-mps 18,2.5 --vy-mps 0,1 --samples 500 --json";
  const auto a = run_planner(cmd + " --seed 11");
  const auto b = run_planner(cmd + " --seed 11");
  const auto c = run_planner(cmd + " --seed 12");
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  EXPECT_EQ(a.stdout_text, b.stdout_text);  // same seed, same numbers
  EXPECT_NE(a.stdout_text, c.stdout_text);
  const auto json = nlohmann::json::parse(a.stdout_text);
  EXPECT_EQ(json.at("samples").get<int>() + json.at("rejected").get<int>(), 500);
  const auto& d = json.at("distance_m");
  EXPECT_LE(d.at("p05").get<double>(), d.at("median").get<double>());
  EXPECT_LE(d.at("median").get<double>(), d.at("p95").get<double>());
  EXPECT_TRUE(json.contains("impact_energy_j"));
}

TEST(DescentCommand, WindFromTheNorthMovesAParachuteImpactSouth) {
  const auto r = run_planner(
      "descent parachute --vehicle Talon --altitude-m 60 --vx-mps 0 --wind-from-deg 0 "
      "--wind-speed-mps 5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  // Heading 0 (north): along-track is north, so the drift south is a negative distance.
  EXPECT_LT(nlohmann::json::parse(r.stdout_text).at("distance_m").get<double>(), -10.0);
}

TEST(DescentCommand, BadDistributionIsBadInputNamingTheOption) {
  const auto r = run_planner(
      "descent ballistic --mass-kg 3 --frontal-area-m2 0.1 "
      "--drag-coef 0.9,x --altitude-m 50");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("--drag-coef"), std::string::npos) << r.stderr_text;
}

TEST(DescentCommand, MethodForAModelWithoutChoicesIsRefused) {
  const auto r = run_planner("descent glide --vehicle Talon --altitude-m 50 --method 003");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("--method"), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace riskplan::test
