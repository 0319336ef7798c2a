#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

TEST(CheckCommand, CoastalExampleIsValidAndFeasibleWithTrajectoriesABCAndTheBaseline) {
  const auto r = run_planner("check missions/examples/coastal_town.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);  // stdout holds only the JSON object
  EXPECT_TRUE(json.at("valid").get<bool>());
  EXPECT_TRUE(json.at("feasible").get<bool>());
  const auto& trajectories = json.at("trajectories");
  ASSERT_EQ(trajectories.size(), 4u);
  const char* names[] = {"A", "B", "C", "around_hospital"};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& t = trajectories[i];
    EXPECT_EQ(t.at("name"), names[i]);
    EXPECT_TRUE(t.at("feasible").get<bool>());
    EXPECT_GT(t.at("duration_s").get<double>(), 0.0);
    EXPECT_GT(t.at("length_m").get<double>(), 0.0);
    ASSERT_FALSE(t.at("primitives").empty());
    for (const auto& p : t.at("primitives")) {
      for (const char* key :
           {"index", "feasible", "reason", "load_factor", "lift_coefficient", "power_required_w"}) {
        EXPECT_TRUE(p.contains(key)) << key;
      }
      EXPECT_TRUE(p.at("feasible").get<bool>());
      EXPECT_GE(p.at("load_factor").get<double>(), 0.99);  // straight or turning flight: n >= ~1
    }
  }
}

TEST(CheckCommand, SaysWhatTheTerrainsHeightsAreMeasuredFrom) {
  const auto plain = run_planner("check missions/examples/coastal_town.yaml --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.stderr_text;
  const auto terrain = nlohmann::json::parse(plain.stdout_text).at("mission").at("terrain_source");
  EXPECT_EQ(terrain.at("vertical_datum"), "reference");
  EXPECT_NE(terrain.at("file").get<std::string>().find("terrain.asc"), std::string::npos);
  TempDir dir;
  const auto dem = copy_coastal_town_on_a_dem(dir.path());
  const auto json = run_planner("check " + shell_quote(dem.string()) + " --json");
  ASSERT_EQ(json.exit_code, 0) << json.stderr_text;
  EXPECT_EQ(nlohmann::json::parse(json.stdout_text)
                .at("mission")
                .at("terrain_source")
                .at("vertical_datum"),
            "egm96");
  const auto human = run_planner("check " + shell_quote(dem.string()));
  ASSERT_EQ(human.exit_code, 0) << human.stderr_text;
  EXPECT_NE(human.stdout_text.find("terrain    terrain.asc: heights above mean sea level (EGM96), "
                                   "held above the reference point"),
            std::string::npos)
      << human.stdout_text;
  // Without a terrain layer: null (the city centre's straight line breaks a rule: exit 1).
  const auto flat = run_planner("check missions/examples/city_center.yaml --json");
  ASSERT_EQ(flat.exit_code, 1) << flat.stderr_text;
  EXPECT_TRUE(nlohmann::json::parse(flat.stdout_text).at("mission").at("terrain_source").is_null());
}

TEST(CheckCommand, HumanOutputNamesEveryTrajectory) {
  const auto r = run_planner("check missions/examples/coastal_town.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  for (const char* name :
       {"Trajectory A", "Trajectory B", "Trajectory C", "Trajectory around_hospital"}) {
    EXPECT_NE(r.stdout_text.find(name), std::string::npos) << name;
  }
}

TEST(CheckCommand, MissingFileIsBadInputWithTheFileNamedOnStderr) {
  const auto r = run_planner("check no/such/mission.yaml --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("no/such/mission.yaml"), std::string::npos) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  EXPECT_FALSE(json.at("valid").get<bool>());
}

TEST(CheckCommand, InfeasibleTrajectoryExitsWithOneAndNamesTheLimit) {
  TempDir dir;
  // The coastal mission with trajectory A's first primitive flown at 8 m/s, below the Talon's
  // stall speed; the layer files are referred to where the example keeps them.
  std::string text = read_text(source_dir() / "missions/examples/coastal_town.yaml");
  const std::string data_dir = (source_dir() / "missions/examples/data").string();
  for (auto pos = text.find("file: data/"); pos != std::string::npos;
       pos = text.find("file: data/", pos)) {
    text.replace(pos, 11, "file: " + data_dir + "/");
    pos += data_dir.size();
  }
  const auto slow = text.find("airspeed_mps: 20");
  ASSERT_NE(slow, std::string::npos);
  text.replace(slow, 16, "airspeed_mps: 8");
  const auto mission = dir / "slow.yaml";
  write_text(mission, text);

  const auto r = run_planner("check " + shell_quote(mission.string()) + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  EXPECT_TRUE(json.at("valid").get<bool>());
  EXPECT_FALSE(json.at("feasible").get<bool>());
  const auto& a = json.at("trajectories").at(0);
  EXPECT_EQ(a.at("name"), "A");
  EXPECT_FALSE(a.at("feasible").get<bool>());
  const auto& p0 = a.at("primitives").at(0);
  EXPECT_FALSE(p0.at("feasible").get<bool>());
  EXPECT_NE(p0.at("reason").get<std::string>().find("lift coefficient"), std::string::npos);
  EXPECT_TRUE(json.at("trajectories").at(2).at("feasible").get<bool>());  // C is untouched
}

// A mission saved by a re-plan continues a flight: check says so, with the time flown before the
// start and where that flight took off (JSON mission.flown_before); null for a mission whose
// flight begins at its start.
TEST(CheckCommand, SaysWhenTheMissionContinuesAFlightFlownBefore) {
  TempDir dir;
  const CommandResult replan = replan_coastal_town_at_10_s(dir.path());
  ASSERT_EQ(replan.exit_code, 0) << replan.stderr_text;
  const std::string saved = shell_quote((dir / "p2" / "plan_mission.yaml").string());
  const auto json = run_planner("check " + saved + " --json");
  ASSERT_NE(json.exit_code, 2) << json.stderr_text;
  const nlohmann::json flown =
      nlohmann::json::parse(json.stdout_text).at("mission").at("flown_before");
  EXPECT_NEAR(flown.at("duration_s").get<double>(), 10.0, 1e-9);
  // The coastal town's planning start, where the first plan's route took off.
  EXPECT_EQ(flown.at("start").at("north_m").get<double>(), 100.0);
  EXPECT_EQ(flown.at("start").at("east_m").get<double>(), 120.0);
  EXPECT_EQ(flown.at("start").at("altitude_m").get<double>(), 50.0);
  const auto text = run_planner("check " + saved);
  EXPECT_NE(text.stdout_text.find("  flown      10 s ("), std::string::npos) << text.stdout_text;
  const auto plain = run_planner("check missions/examples/coastal_town.yaml --json");
  EXPECT_TRUE(nlohmann::json::parse(plain.stdout_text).at("mission").at("flown_before").is_null());
}

}  // namespace
}  // namespace riskplan::test
