// End-to-end tests of `mission-planner export`: every format for every example mission, parsed
// back.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

using nlohmann::json;

// The example missions with their first trajectory's name.
std::vector<std::pair<std::string, std::string>> example_missions() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "missions/examples")) {
    if (e.path().extension() != ".yaml")
      continue;
    const auto r = run_planner("check " + shell_quote(e.path().string()) + " --json");
    const json j = json::parse(r.stdout_text);
    if (j.contains("trajectories") && !j["trajectories"].empty())
      out.emplace_back(e.path().string(), j["trajectories"][0].at("name").get<std::string>());
  }
  return out;
}

TEST(ExportCommand, EveryFormatOfEveryExampleMissionIsWrittenAndReported) {
  TempDir dir;
  const auto missions = example_missions();
  ASSERT_FALSE(missions.empty());
  for (const auto& [mission, trajectory] : missions) {
    for (const char* format : {"geojson", "kml", "csv", "plan", "waypoints"}) {
      const auto file = dir / (std::string("out.") + format);
      const auto r = run_planner("export " + shell_quote(mission) + " --trajectory " +
                                 shell_quote(trajectory) + " --to " + format + " " +
                                 shell_quote(file.string()) + " --json");
      ASSERT_EQ(r.exit_code, 0) << mission << " " << format << ": " << r.stderr_text;
      const json j = json::parse(r.stdout_text);
      EXPECT_EQ(j.at("format"), format);
      EXPECT_EQ(j.at("trajectory"), trajectory);
      EXPECT_GE(j.at("waypoints").get<int>(), 2);
      for (const auto& f : j.at("files"))
        EXPECT_FALSE(read_text(f.get<std::string>()).empty()) << f;
      EXPECT_FALSE(j.contains("method"));  // no --method: no risk
    }
  }
}

TEST(ExportCommand, PlanHasTheRequiredKeysAndTheCoastalNoFlyZoneAsGeofence) {
  TempDir dir;
  const auto r =
      run_planner("export missions/examples/coastal_town.yaml --trajectory C --to plan " +
                  shell_quote((dir / "c.plan").string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_TRUE(r.stdout_text.empty());  // --quiet
  const json plan = json::parse(read_text(dir / "c.plan"));
  EXPECT_EQ(plan.at("fileType"), "Plan");
  EXPECT_TRUE(plan.contains("version"));
  EXPECT_FALSE(plan.at("mission").at("items").empty());
  EXPECT_EQ(plan.at("mission").at("items")[0].at("command"), 22);  // takeoff
  EXPECT_FALSE(plan.at("geoFence").at("polygons").empty());  // the coastal map has no-fly cells
  EXPECT_TRUE(plan.at("rallyPoints").at("points").empty());
}

TEST(ExportCommand, WithMethodThePrimitivesCarryTheEvaluatedRisk) {
  TempDir dir;
  const auto file = dir / "c.geojson";
  const auto r = run_planner(
      "export missions/examples/coastal_town.yaml --trajectory C --to "
      "geojson " +
      shell_quote(file.string()) + " --method dla --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json out = json::parse(r.stdout_text);
  ASSERT_EQ(out.at("method"), "dla");
  const auto e = run_planner(
      "evaluate missions/examples/coastal_town.yaml --trajectory C --method dla --json");
  ASSERT_EQ(e.exit_code, 0) << e.stderr_text;
  const json evaluated = json::parse(e.stdout_text).at("trajectories")[0];
  const json doc = json::parse(read_text(file));
  std::size_t primitives = 0, corridors = 0;
  for (const json& f : doc.at("features")) {
    const json& p = f.at("properties");
    if (p.at("kind") == "corridor")
      ++corridors;
    if (p.at("kind") != "primitive")
      continue;
    ++primitives;
    const std::size_t k = p.at("index");
    // The same evaluation as `evaluate`: the numbers agree to the digits JSON prints.
    EXPECT_DOUBLE_EQ(p.at("fatalities_per_mission").get<double>(),
                     evaluated.at("primitives")[k].at("fatalities_per_mission").get<double>());
  }
  EXPECT_EQ(primitives, evaluated.at("primitives").size());
  EXPECT_GT(corridors, 0u);
}

TEST(ExportCommand, RefusesAnUnknownTrajectoryAndFormat) {
  TempDir dir;
  const auto r = run_planner("export missions/examples/coastal_town.yaml --trajectory Z --to kml " +
                             shell_quote((dir / "z.kml").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("no trajectory named 'Z'"), std::string::npos) << r.stderr_text;
  const auto f = run_planner("export missions/examples/coastal_town.yaml --trajectory C --to gpx " +
                             shell_quote((dir / "c.gpx").string()));
  EXPECT_EQ(f.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "z.kml"));
}

}  // namespace
}  // namespace riskplan::test
