// End-to-end tests of `mission-planner import`: an exported route comes back as a waypoints
// trajectory of a new, loadable mission.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

using nlohmann::json;

TEST(ImportCommand, ExportedRoutesOfEveryFormatComeBackAsALoadableTrajectory) {
  TempDir dir;
  for (const char* format : {"plan", "waypoints", "geojson"}) {
    const auto route = dir / (std::string("b.") + format);
    ASSERT_EQ(run_planner("export missions/examples/coastal_town.yaml --trajectory B --to " +
                          std::string(format) + " " + shell_quote(route.string()) + " --quiet")
                  .exit_code,
              0);
    const auto out = dir / (std::string("with_") + format + ".yaml");
    const auto r =
        run_planner("import missions/examples/coastal_town.yaml " + shell_quote(route.string()) +
                    " --name B2 --out " + shell_quote(out.string()) + " --json");
    ASSERT_EQ(r.exit_code, 0) << format << ": " << r.stderr_text;
    const json j = json::parse(r.stdout_text);
    EXPECT_EQ(j.at("name"), "B2");
    // B's route: its start and the end of each of its primitives.
    EXPECT_GE(j.at("waypoints").get<int>(), 3);
    if (std::string(format) != "geojson") {  // the speed item of the QGroundControl formats
      EXPECT_EQ(j.at("airspeed_mps").get<double>(), 20.0);
    }
    const auto e = run_planner("evaluate " + shell_quote(out.string()) +
                               " --trajectory B --trajectory B2 --json");
    ASSERT_EQ(e.exit_code, 0) << e.stderr_text;
    const json t = json::parse(e.stdout_text).at("trajectories");
    ASSERT_EQ(t.size(), 2u);
    // B2 flies through B's primitive ends with fly-by arcs at the mission format's default turn
    // rate, so it is about as long and as risky as B: within 10% (the arcs cut B's corners).
    const double b = t[0].at("fatalities_per_mission").get<double>();
    const double b2 = t[1].at("fatalities_per_mission").get<double>();
    EXPECT_NEAR(b2, b, 0.1 * b) << format;
  }
}

TEST(ImportCommand, RefusesATakenNameAndABadFile) {
  TempDir dir;
  const auto route = dir / "c.plan";
  ASSERT_EQ(run_planner("export missions/examples/coastal_town.yaml --trajectory C --to plan " +
                        shell_quote(route.string()) + " --quiet")
                .exit_code,
            0);
  const auto out = dir / "out.yaml";
  const auto taken =
      run_planner("import missions/examples/coastal_town.yaml " + shell_quote(route.string()) +
                  " --name C --out " + shell_quote(out.string()));
  EXPECT_EQ(taken.exit_code, 2);
  EXPECT_NE(taken.stderr_text.find("'C'"), std::string::npos) << taken.stderr_text;
  write_text(dir / "bad.waypoints", "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t40\t18\n");
  const auto bad = run_planner("import missions/examples/coastal_town.yaml " +
                               shell_quote((dir / "bad.waypoints").string()) + " --name D --out " +
                               shell_quote(out.string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.stderr_text.find("bad.waypoints:2"), std::string::npos) << bad.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// A route that cannot join the mission (it leaves the map) is refused naming the route file and
// saying the mission was not written: before, the message began with a line of that unwritten
// file, as if it existed.
TEST(ImportCommand, ARouteOffTheMapIsRefusedNamingTheRouteAndNoWrittenFile) {
  TempDir dir;
  const auto route = dir / "away.geojson";
  // From inside the coastal town's 1 km map to 10 km east of it, 50 m up.
  write_text(route,
             R"({"type": "Feature", "properties": {}, "geometry": {"type": "LineString",)"
             R"( "coordinates": [[18.48, 40.141, 50], [18.49, 40.145, 50], [18.6, 40.145, 50]]}})");
  const auto out = dir / "out.yaml";
  const auto r =
      run_planner("import missions/examples/coastal_town.yaml " + shell_quote(route.string()) +
                  " --name away --out " + shell_quote(out.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.stderr_text.find("mission-planner: " + route.string() + ": "), 0u) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("was not written"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("leaves the map"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace riskplan::test
