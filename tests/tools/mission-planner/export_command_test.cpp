// End-to-end tests of `mission-planner export`: every format for every example mission, parsed
// back; altitudes computed by hand, the cross-track tolerance, the route check, and the risk of
// the exported polyline against the scored route.

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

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
                                 shell_quote(file.string()) + " --json --allow-violations");
      ASSERT_EQ(r.exit_code, 0) << mission << " " << format << ": " << r.stderr_text;
      const json j = json::parse(r.stdout_text);
      EXPECT_EQ(j.at("format"), format);
      EXPECT_LE(j.at("max_deviation_m").get<double>(), j.at("tolerance_m").get<double>());
      EXPECT_EQ(j.at("tolerance_m"), 1.0);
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

// The relative heights of the items with a position (not the speed changes).
std::vector<double> plan_altitudes(const json& plan) {
  std::vector<double> out;
  for (const json& item : plan.at("mission").at("items"))
    if (item.at("command") != 178)
      out.push_back(item.at("params")[6].get<double>());
  return out;
}

TEST(ExportCommand, KoldingAalborgPlanAltitudesAreTheHeightsAboveTheGroundAtTheStart) {
  TempDir dir;
  const auto file = dir / "o.plan";
  const auto r = run_planner(
      "export missions/examples/kolding_aalborg.yaml --trajectory original "
      "--to plan " +
      shell_quote(file.string()) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json out = json::parse(r.stdout_text);
  EXPECT_EQ(out.at("mav_frame"), 3);
  const json plan = json::parse(read_text(file));
  const auto alts = plan_altitudes(plan);
  ASSERT_FALSE(alts.empty());
  // By hand from the mission file: no terrain layer, so home is the ground at the reference
  // height and the altitude above home is the file's altitude_m: 20 m at the start, 150 m at the
  // highest waypoint (the fly-by arc there is level at its altitude), never below 0 m (0.1 m,
  // the tolerance; the old tangent-plane export gave 88-625 m).
  EXPECT_NEAR(alts.front(), 20.0, 0.1);
  EXPECT_NEAR(*std::max_element(alts.begin(), alts.end()), 150.0, 0.1);
  EXPECT_GE(*std::min_element(alts.begin(), alts.end()), -0.1);
  for (const json& item : plan.at("mission").at("items"))
    if (item.at("command") != 178) {
      EXPECT_EQ(item.at("frame"), 3);
    }
}

TEST(ExportCommand, ADemAboveSeaLevelPutsHomeOnItAndTheRouteAtItsScoredHeight) {
  TempDir dir;
  const auto mission = copy_coastal_town_on_a_dem(dir.path());
  auto exported = [&](const std::string& frame) {
    const auto file = dir / (frame + ".plan");
    const auto r =
        run_planner("export " + shell_quote(mission.string()) + " --trajectory A --to plan " +
                    shell_quote(file.string()) + " --altitude-frame " + frame + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
    return json::parse(read_text(file));
  };
  // By hand: A starts at north 850, east 50 m (the centre of the DEM's cell in row 1, column 0,
  // which holds 11.2 m), 50 m above the reference. PROJ gives that point as 40.1476550770 N,
  // 18.4785867880 E (invproj +proj=aeqd +lat_0=40.14 +lon_0=18.478 +datum=WGS84) and EGM96's N
  // there as 37.699362 m (cct +proj=vgridshift +grids=/usr/share/proj/egm96_15.gtx), so the
  // start is 40 + 50 - 37.699362 = 52.300638 m above sea level, 41.100638 m above the ground.
  // 1e-4 m covers the printed decimals.
  const json amsl = exported("amsl");
  EXPECT_NEAR(amsl.at("mission").at("plannedHomePosition")[2].get<double>(), 11.2, 1e-4);
  EXPECT_NEAR(plan_altitudes(amsl).front(), 52.300638, 1e-4);
  const json relative = exported("relative");
  EXPECT_NEAR(plan_altitudes(relative).front(), 41.100638, 1e-4);
}

TEST(ExportCommand, AmslFrameAndTighterToleranceAreReported) {
  TempDir dir;
  const auto file = dir / "a.waypoints";
  const auto r =
      run_planner("export missions/examples/coastal_town.yaml --trajectory A --to waypoints " +
                  shell_quote(file.string()) + " --altitude-frame amsl --tolerance-m 0.1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json out = json::parse(r.stdout_text);
  EXPECT_EQ(out.at("mav_frame"), 0);
  EXPECT_EQ(out.at("altitude_frame"), "amsl");
  EXPECT_LE(out.at("max_deviation_m").get<double>(), 0.1);
  const auto loose = run_planner(
      "export missions/examples/coastal_town.yaml --trajectory A --to "
      "waypoints " +
      shell_quote((dir / "b.waypoints").string()) + " --json");
  ASSERT_EQ(loose.exit_code, 0) << loose.stderr_text;
  EXPECT_GT(out.at("waypoints").get<int>(),
            json::parse(loose.stdout_text).at("waypoints").get<int>());
  // Every item but the speed changes (frame 2) is in MAV_FRAME_GLOBAL.
  const std::string text = read_text(file);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    int index = 0, current = 0, frame = -1;
    f >> index >> current >> frame;
    EXPECT_TRUE(frame == 0 || frame == 2) << line;
  }
}

TEST(ExportCommand, RouteThroughANoFlyZoneIsRefusedUnlessAllowed) {
  TempDir dir;
  const auto file = dir / "s.plan";
  const std::string base =
      "export missions/examples/city_center.yaml --trajectory straight --to "
      "plan " +
      shell_quote(file.string());
  const auto refused = run_planner(base);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.stderr_text.find("no_fly at primitive 0"), std::string::npos)
      << refused.stderr_text;
  EXPECT_NE(refused.stderr_text.find("no-fly cell (row"), std::string::npos);
  EXPECT_NE(refused.stderr_text.find("--allow-violations"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(file));
  const auto allowed = run_planner(base + " --allow-violations --json");
  ASSERT_EQ(allowed.exit_code, 0) << allowed.stderr_text;
  const json out = json::parse(allowed.stdout_text);
  ASSERT_FALSE(out.at("violations").empty());
  EXPECT_EQ(out.at("violations")[0].at("kind"), "no_fly");
  EXPECT_TRUE(std::filesystem::exists(file));
}

TEST(ExportCommand, ExportedPolylineHasTheDlaRiskOfTheScoredRoute) {
  // Coastal A's 90 deg turn becomes 8 chords. Imported back as a waypoint route it flies those
  // chords (fly-by arcs at 24 deg/s, a quarter of the scored radius, cut each corner by
  // 0.2 m): the DLA risk of the exported polyline must be within 1% of A's.
  TempDir dir;
  const auto plan = dir / "a.plan";
  ASSERT_EQ(run_planner("export missions/examples/coastal_town.yaml --trajectory A --to plan " +
                        shell_quote(plan.string()) + " --quiet")
                .exit_code,
            0);
  const auto mission = dir / "with_a2.yaml";
  const auto imported =
      run_planner("import missions/examples/coastal_town.yaml " + shell_quote(plan.string()) +
                  " --name A2 --turn-rate-deg-s 24 --out " + shell_quote(mission.string()));
  ASSERT_EQ(imported.exit_code, 0) << imported.stderr_text;
  const auto e = run_planner("evaluate " + shell_quote(mission.string()) +
                             " --trajectory A --trajectory A2 --method dla --json");
  ASSERT_EQ(e.exit_code, 0) << e.stderr_text;
  const json t = json::parse(e.stdout_text).at("trajectories");
  ASSERT_EQ(t.size(), 2u);
  const double a = t[0].at("fatalities_per_mission").get<double>();
  const double a2 = t[1].at("fatalities_per_mission").get<double>();
  EXPECT_GT(a, 0.0);
  EXPECT_NEAR(a2, a, 0.01 * a);
}

}  // namespace
}  // namespace riskplan::test
