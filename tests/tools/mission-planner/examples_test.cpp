// Every subcommand on every example mission, as a ground station would call it: exit code, one
// JSON object on stdout with the documented keys. Settings are coarse where the subcommand allows
// (map cells, study values, plan without NLP) to keep the suite short; the subcommands' own test
// files check the numbers.

#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace riskplan {
namespace {

struct Example {
  std::string name;
  bool has_goal = true;
  std::string map_cell_m;  // a coarse cell for `map` [m]
};

void PrintTo(const Example& e, std::ostream* out) {
  *out << e.name;
}

class ExampleMission : public ::testing::TestWithParam<Example> {
 protected:
  std::string file() const { return "missions/examples/" + GetParam().name + ".yaml"; }
  // `check`'s exit code: the city examples' `straight` trajectories cross the no-fly squares.
  int check_exit() const { return GetParam().name.rfind("city_", 0) == 0 ? 1 : 0; }

  // Runs a subcommand with --json; checks the exit code and returns the parsed object.
  nlohmann::json run_json(const std::string& args, int expected_exit = 0) const {
    const auto r = test::run_planner(args + " --json");
    EXPECT_EQ(r.exit_code, expected_exit) << args << "\n" << r.stderr_text;
    try {
      return nlohmann::json::parse(r.stdout_text);  // throws unless stdout is exactly JSON
    } catch (const nlohmann::json::exception& e) {
      ADD_FAILURE() << args << ": stdout is not one JSON object: " << e.what() << "\n"
                    << r.stdout_text;
      return nlohmann::json::object();
    }
  }
};

void expect_keys(const nlohmann::json& json, const std::vector<std::string>& keys,
                 const std::string& what) {
  for (const auto& key : keys)
    EXPECT_TRUE(json.contains(key)) << what << " lacks \"" << key << "\": " << json.dump();
}

TEST_P(ExampleMission, CheckSaysValidAndFeasible) {
  const auto json = run_json("check " + file(), check_exit());
  expect_keys(json, {"valid", "feasible", "mission", "trajectories"}, "check");
  EXPECT_EQ(json.value("valid", false), true);
}

TEST_P(ExampleMission, EvaluateGivesFiniteRiskPerTrajectory) {
  const auto json = run_json("evaluate " + file() + " --method dla");
  expect_keys(json, {"method", "mission", "trajectories"}, "evaluate");
  ASSERT_FALSE(json["trajectories"].empty());
  for (const auto& t : json["trajectories"]) {
    ASSERT_TRUE(t["fatalities_per_flight_hour"].is_number()) << t.dump();  // null would be NaN
    EXPECT_GE(t["fatalities_per_flight_hour"].get<double>(), 0.0);
  }
}

TEST_P(ExampleMission, MapSummaryHasEveryEventAndTheFinalMap) {
  const test::TempDir out;
  const auto json = run_json("map " + file() + " --no-png --cell-m " + GetParam().map_cell_m +
                             " --out " + test::shell_quote(out.path().string()));
  expect_keys(json, {"cells", "seconds", "events", "final"}, "map");
  for (const char* event : {"ballistic", "glide", "parachute", "flyaway"})
    expect_keys(json["events"][event], {"min", "max", "mean"}, event);
  expect_keys(json["final"], {"min", "max", "mean", "share_below_threshold"}, "final");
}

TEST_P(ExampleMission, PlanFindsARouteOrSaysTheGoalIsMissing) {
  if (!GetParam().has_goal) {
    const auto json = run_json("plan " + file() + " --solver none", 2);
    EXPECT_NE(json.value("error", std::string()).find("goal"), std::string::npos) << json.dump();
    return;
  }
  const auto json = run_json("plan " + file() + " --solver none");
  expect_keys(json, {"method", "solver", "planned", "baselines", "lattice", "nlp"}, "plan");
  expect_keys(json["planned"],
              {"fatalities_per_mission", "fatalities_per_flight_hour", "duration_s", "length_m",
               "feasible", "primitives"},
              "planned");
  expect_keys(json["lattice"], {"expanded", "seconds"}, "lattice");
  expect_keys(json["nlp"], {"status", "iterations", "seconds", "improvement"}, "nlp");
  EXPECT_EQ(json["planned"].value("feasible", false), true);
}

TEST_P(ExampleMission, StudyHasRowsForEveryValue) {
  const auto json = run_json("study " + file() + " --vary altitude_m=60,80 --method dla");
  expect_keys(json, {"rows", "combinations", "methods", "vary"}, "study");
  EXPECT_FALSE(json["rows"].empty());
}

TEST_P(ExampleMission, ExportWritesGeoJsonThatParses) {
  const auto check = run_json("check " + file(), check_exit());
  ASSERT_FALSE(check["trajectories"].empty());
  const std::string name = check["trajectories"][0].value("name", std::string());
  const test::TempDir out;
  const auto file_out = out / "track.geojson";
  const auto r = test::run_planner("export " + file() + " --trajectory " + test::shell_quote(name) +
                                   " --to geojson " + test::shell_quote(file_out.string()) +
                                   " --allow-violations");  // city routes cross no-fly cells
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto geojson = nlohmann::json::parse(test::read_text(file_out));
  EXPECT_EQ(geojson.value("type", std::string()), "FeatureCollection");
}

// `report` on every example (issue 15 "Must show"): one HTML file that loads nothing from
// elsewhere (no <script src> or <link>: Leaflet and the charts are inlined) and names every
// trajectory the JSON reports.
TEST_P(ExampleMission, ReportWritesOneSelfContainedHtmlFileNamingEveryTrajectory) {
  const test::TempDir out;
  const auto html_file = out / "report.html";
  const auto json =
      run_json("report " + file() + " --method dla --out " + test::shell_quote(html_file.string()));
  ASSERT_TRUE(json.contains("trajectories")) << json.dump();
  const std::string html = test::read_text(html_file);
  EXPECT_NE(html.find("<html"), std::string::npos);
  EXPECT_EQ(html.find("<script src="), std::string::npos);
  EXPECT_EQ(html.find("<link "), std::string::npos);
  ASSERT_FALSE(json["trajectories"].empty());
  for (const auto& t : json["trajectories"]) {
    const std::string name = t.value("name", std::string());
    EXPECT_NE(html.find(name), std::string::npos) << name;
  }
}

// The EPSG:4326 population example against its twin written in the local frame (issue 12: the
// same risk to 1 %), and `check` saying how many people of the GeoTIFF fall outside the map.
TEST(Wgs84Example, GivesTheSameRiskAsTheSamePopulationInTheLocalFrame) {
  const auto run = [](const std::string& args) {
    const auto r = test::run_planner(args + " --json");
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.stderr_text;
    return nlohmann::json::parse(r.stdout_text);
  };
  const auto wgs84 = run("evaluate missions/examples/wgs84_town.yaml --method dla");
  const auto local = run("evaluate missions/examples/wgs84_town/local_twin.yaml --method dla");
  ASSERT_EQ(wgs84["trajectories"].size(), 2u);
  ASSERT_EQ(local["trajectories"].size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    const double a = wgs84["trajectories"][t]["fatalities_per_mission"].get<double>();
    const double b = local["trajectories"][t]["fatalities_per_mission"].get<double>();
    std::cout << wgs84["trajectories"][t]["name"] << ": EPSG:4326 " << a << ", local " << b
              << ", ratio " << a / b << "\n";
    EXPECT_GT(b, 0.0);
    EXPECT_NEAR(a / b, 1.0, 0.01);  // the 1 %
  }
  const auto check = run("check missions/examples/wgs84_town.yaml");
  const auto& source = check["mission"]["population_source"];
  EXPECT_TRUE(source["reprojected"].get<bool>());
  const double outside = source["people_outside_map"].get<double>();
  const double people = source["source_people"].get<double>();
  std::cout << "check: " << people << " people in the GeoTIFF, " << outside << " outside the map\n";
  EXPECT_GT(outside, 0.0);  // the 40 m grid leaves a strip of under one cell east and south
  EXPECT_LT(outside, 0.05 * people);
  EXPECT_NEAR(check["mission"]["people"].get<double>() + outside, people, 1e-6 * people);
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleMission,
                         ::testing::Values(Example{"coastal_town", true, "100"},
                                           Example{"city_center", true, "50"},
                                           Example{"city_crossing", true, "50"},
                                           Example{"kolding_aalborg", false, "1000"}),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace riskplan
