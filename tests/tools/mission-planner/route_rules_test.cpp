// End-to-end tests of the route rules (issue 11 items 3, 6, 7): `check` reports route
// violations, `plan` marks its baselines with them, `evaluate` reports and limits the impact
// probability that falls off the map. The examples, and a small mission written by the test: a
// 1 km square of 20 m cells, uniform population and one no-fly square on the line from the
// start to the goal.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

// 50 x 50 cells of 20 m: east 0..1000, north -1000..0; `value(north, east)` at cell centres.
template <typename F>
std::string asc(F value) {
  std::ostringstream out;
  out << "ncols 50\nnrows 50\nxllcorner 0\nyllcorner -1000\ncellsize 20\n";
  for (int r = 0; r < 50; ++r) {
    for (int c = 0; c < 50; ++c)
      out << (c ? " " : "") << value(-10.0 - 20.0 * r, 10.0 + 20.0 * c);
    out << "\n";
  }
  return out.str();
}

// The no-fly square: north -560..-440, east 440..560 (6 x 6 cells).
bool in_square(double n, double e) {
  return std::abs(n + 500.0) < 60.0 && std::abs(e - 500.0) < 60.0;
}

// The legal detour around the south of the square, start to goal.
constexpr const char* kAroundWaypoints = R"(    waypoints:
      - {north_m: -500, east_m: 100, altitude_m: 100}
      - {north_m: -800, east_m: 300, altitude_m: 100}
      - {north_m: -800, east_m: 700, altitude_m: 100}
      - {north_m: -500, east_m: 900, altitude_m: 100}
)";

std::string write_mission(const TempDir& dir) {
  write_text(dir / "population.asc", asc([](double, double) { return 1e-3; }));
  write_text(dir / "no_fly.asc",
             asc([](double n, double e) { return in_square(n, e) ? 1.0 : 0.0; }));
  write_text(dir / "mission.yaml", R"(format: riskplan-mission/1
name: Square crossing
reference: {lat_deg: 45, lon_deg: 7, alt_m: 0}
vehicle: Talon
layers:
  crs: local
  population: {file: population.asc, units: people_per_m2}
  no_fly: {file: no_fly.asc}
wind: {from_deg: 0, speed_mps: 0}
failure_rates_per_h: {ballistic: 0.001, glide: 0, parachute: 0, flyaway: 0}
start: {north_m: -500, east_m: 100, altitude_m: 100, heading_deg: 90}
goal: {north_m: -500, east_m: 900, altitude_m: 100, position_tolerance_m: 40,
       altitude_tolerance_m: 5}
altitude_limits: {min_agl_m: 60, max_agl_m: 120}
planning: {airspeeds_mps: [18], lattice_spacing_m: 40, lambda_per_s: 1.0e-9}
trajectories:
  # Start to goal through the square.
  - name: through
    waypoints:
      - {north_m: -500, east_m: 100, altitude_m: 100}
      - {north_m: -500, east_m: 900, altitude_m: 100}
    airspeed_mps: 18
  # Start to goal around the south of the square.
  - name: around
)" + std::string(kAroundWaypoints) + R"(    airspeed_mps: 18
    turn_rate_deg_s: 10
  # From the start, but it stops 600 m short of the goal.
  - name: short
    waypoints:
      - {north_m: -500, east_m: 100, altitude_m: 100}
      - {north_m: -500, east_m: 300, altitude_m: 100}
    airspeed_mps: 18
  # A reference route from elsewhere that runs up to 5 m from the east border.
  - name: border
    waypoints:
      - {north_m: -200, east_m: 100, altitude_m: 100}
      - {north_m: -200, east_m: 995, altitude_m: 100}
    airspeed_mps: 18
)");
  return (dir / "mission.yaml").string();
}

nlohmann::json parse(const CommandResult& r) {
  try {
    return nlohmann::json::parse(r.stdout_text);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.stdout_text;
    return nlohmann::json::object();
  }
}

const nlohmann::json& by_name(const nlohmann::json& list, const std::string& name) {
  for (const auto& item : list) {
    if (item.at("name") == name)
      return item;
  }
  ADD_FAILURE() << "no entry named " << name << " in " << list.dump();
  static const nlohmann::json none = nlohmann::json::object();
  return none;
}

// ---- check ----------------------------------------------------------------------------------

TEST(CheckRoute, NoFlyCrossingAndGoalMissExitOneAndAreListedPerTrajectory) {
  TempDir dir;
  const auto r = run_planner("check " + shell_quote(write_mission(dir)) + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  const auto j = parse(r);
  EXPECT_TRUE(j.at("valid").get<bool>());
  EXPECT_TRUE(j.at("feasible").get<bool>());  // the vehicle can fly all of them
  EXPECT_FALSE(j.at("route_clear").get<bool>());
  const auto& t = j.at("trajectories");
  const auto& through = by_name(t, "through").at("violations");
  ASSERT_EQ(through.size(), 1u) << through.dump();
  EXPECT_EQ(through[0].at("kind"), "no_fly");
  EXPECT_EQ(through[0].at("primitive"), 0);
  // East 440 m is 340 m from the start at 18 m/s; the square is 120 m wide. Bisection locates
  // the edges to a microsecond (2e-5 m at 18 m/s).
  EXPECT_NEAR(through[0].at("time_s").get<double>(), 340.0 / 18.0, 1e-5);
  EXPECT_NEAR(through[0].at("end_time_s").get<double>(), 460.0 / 18.0, 1e-5);
  EXPECT_NEAR(through[0].at("east_m").get<double>(), 440.0, 1e-3);
  EXPECT_NEAR(through[0].at("north_m").get<double>(), -500.0, 1e-6);
  EXPECT_EQ(through[0].at("zone"), "row 25, col 22");  // north -500 is a cell line: row 24|25
  for (const char* key : {"altitude_m", "message"})
    EXPECT_TRUE(through[0].contains(key)) << key;

  const auto& shortfall = by_name(t, "short").at("violations");
  ASSERT_EQ(shortfall.size(), 1u) << shortfall.dump();
  EXPECT_EQ(shortfall[0].at("kind"), "goal");
  EXPECT_NE(shortfall[0].at("message").get<std::string>().find("ends 600.0 m from the goal"),
            std::string::npos);
  EXPECT_TRUE(by_name(t, "around").at("violations").empty());
  EXPECT_TRUE(by_name(t, "border").at("violations").empty());  // not from the start: no goal
}

TEST(CheckRoute, HumanOutputNamesTrajectoryZoneTimeAndPosition) {
  TempDir dir;
  const auto r = run_planner("check " + shell_quote(write_mission(dir)));
  EXPECT_EQ(r.exit_code, 1);
  const std::string& out = r.stdout_text;
  EXPECT_NE(out.find("trajectory 'through' enters no-fly zone (row 25, col 22) at t = 18.9 s "
                     "(primitive 0, north -500.0 m, east 440.0 m, altitude 100.0 m) for 6.7 s"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("valid and feasible, but the route breaks 2 rules (through, short)"),
            std::string::npos)
      << out;
}

TEST(CheckRoute, CityStraightTrajectoriesCrossTheNoFlySquares) {
  // city_center: the straight line crosses square A; city_crossing: squares A and B.
  const auto center = run_planner("check missions/examples/city_center.yaml --json");
  EXPECT_EQ(center.exit_code, 1) << center.stderr_text;
  const auto c = parse(center);
  const auto& straight = by_name(c.at("trajectories"), "straight").at("violations");
  ASSERT_FALSE(straight.empty());
  EXPECT_EQ(straight[0].at("kind"), "no_fly");
  EXPECT_TRUE(by_name(c.at("trajectories"), "south_bypass").at("violations").empty());

  const auto crossing = run_planner("check missions/examples/city_crossing.yaml --json");
  EXPECT_EQ(crossing.exit_code, 1) << crossing.stderr_text;
  const auto x = parse(crossing);
  double no_fly_s = 0.0;
  int squares = 0;
  for (const auto& v : by_name(x.at("trajectories"), "straight").at("violations")) {
    if (v.at("kind") != "no_fly")
      continue;
    ++squares;
    no_fly_s += v.at("end_time_s").get<double>() - v.at("time_s").get<double>();
  }
  EXPECT_EQ(squares, 2);
  // Chords of a 200 m and a 160 m square at 18 m/s: between one side each (20 s) and both
  // diagonals (28.3 s) when crossed through the middle; the issue measured 21 s.
  EXPECT_GT(no_fly_s, 19.0);
  EXPECT_LT(no_fly_s, 28.3);
}

TEST(CheckRoute, CoastalTownRoutesAreClear) {
  const auto r = run_planner("check missions/examples/coastal_town.yaml --json");
  EXPECT_EQ(r.exit_code, 0) << r.stdout_text;
  const auto j = parse(r);
  for (const auto& t : j.at("trajectories"))
    EXPECT_TRUE(t.at("violations").empty()) << t.at("violations").dump();
}

// ---- plan baselines -------------------------------------------------------------------------

TEST(PlanBaselines, OnlyLegalStartToGoalRoutesAreComparedAndTheOthersAreListed) {
  TempDir dir;
  const auto r = run_planner("plan " + shell_quote(write_mission(dir)) + " --solver none --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = parse(r);
  const auto& baselines = j.at("baselines");
  ASSERT_EQ(baselines.size(), 3u) << baselines.dump();
  const auto& through = by_name(baselines, "through");
  EXPECT_TRUE(through.at("start_to_goal").get<bool>());
  EXPECT_FALSE(through.at("legal").get<bool>());
  ASSERT_EQ(through.at("violations").size(), 1u);
  EXPECT_EQ(through.at("violations")[0].at("kind"), "no_fly");
  const auto& around = by_name(baselines, "around");
  EXPECT_TRUE(around.at("start_to_goal").get<bool>());
  EXPECT_TRUE(around.at("legal").get<bool>());
  EXPECT_TRUE(around.at("violations").empty());
  const auto& line = by_name(baselines, "straight line");
  EXPECT_EQ(line.at("kind"), "straight_line");
  EXPECT_TRUE(line.at("start_to_goal").get<bool>());
  EXPECT_FALSE(line.at("legal").get<bool>());  // through the square too
  EXPECT_EQ(line.at("violations").at(0).at("kind"), "no_fly");
  // Flown at the planned route's mean airspeed: the lattice has 18 m/s only.
  EXPECT_NEAR(line.at("duration_s").get<double>(), 800.0 / 18.0, 1e-9);

  const auto& others = j.at("other_routes");
  ASSERT_EQ(others.size(), 2u) << others.dump();
  EXPECT_FALSE(by_name(others, "short").at("start_to_goal").get<bool>());
  EXPECT_FALSE(by_name(others, "border").at("start_to_goal").get<bool>());
  // Over uniform density risk grows with track length: the plan beats the legal detour.
  EXPECT_LE(j.at("planned").at("fatalities_per_mission").get<double>(),
            around.at("fatalities_per_mission").get<double>());
}

TEST(PlanBaselines, TextComparesLegalBaselinesAndSaysWhyTheOthersAreNot) {
  TempDir dir;
  const auto r = run_planner("plan " + shell_quote(write_mission(dir)) + " --solver none");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string& out = r.stdout_text;
  EXPECT_NE(out.find("baselines (legal, from the start to the goal):\n  around: "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("not compared: straight line: "), std::string::npos) << out;
  EXPECT_NE(out.find("enters no-fly zone"), std::string::npos) << out;
  EXPECT_NE(out.find("other routes (not from the planning start to the goal, not compared):\n"
                     "  short: "),
            std::string::npos)
      << out;
}

// A legal route (no no-fly cell, feasible, start to goal) can still break the mission's planning
// limits, which the planner holds every route it returns to: `plan` compares it and names the
// rule, so that a baseline less risky than the plan does not look like a route the planner missed.
TEST(PlanBaselines, ALegalBaselineThatBreaksThePlannersRulesIsComparedWithTheRuleNamed) {
  TempDir dir;
  const std::string file = write_mission(dir);
  // "around" again with 30 deg/s fly-by turns: at 18 m/s that banks 43.9 deg (max_bank_deg 30)
  // and each turn lasts 1.88 s (min_primitive_s 2), both within what the Talon can fly.
  write_text(file, read_text(file) + "  - name: sharp\n" + kAroundWaypoints +
                       "    airspeed_mps: 18\n    turn_rate_deg_s: 30\n");
  const auto r = run_planner("plan " + shell_quote(file) + " --solver none --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = parse(r);
  const auto& sharp = by_name(j.at("baselines"), "sharp");
  EXPECT_TRUE(sharp.at("legal").get<bool>()) << sharp.dump();
  const auto& refusals = sharp.at("planner_refusals");
  ASSERT_FALSE(refusals.empty()) << sharp.dump();
  bool bank = false;
  bool duration = false;
  for (const auto& m : refusals) {
    bank = bank || m.get<std::string>().find("beyond max_bank_deg 30") != std::string::npos;
    duration = duration || m.get<std::string>().find("below min_primitive_s") != std::string::npos;
  }
  EXPECT_TRUE(bank) << refusals.dump();
  EXPECT_TRUE(duration) << refusals.dump();
  // The 10 deg/s detour keeps every limit; a route the route checker refuses is not judged.
  EXPECT_TRUE(by_name(j.at("baselines"), "around").at("planner_refusals").empty());
  EXPECT_TRUE(by_name(j.at("baselines"), "straight line").at("planner_refusals").empty());

  const auto text = run_planner("plan " + shell_quote(file) + " --solver none");
  ASSERT_EQ(text.exit_code, 0) << text.stderr_text;
  EXPECT_NE(text.stdout_text.find("  sharp: "), std::string::npos) << text.stdout_text;
  EXPECT_NE(text.stdout_text.find("; breaks the planner's rules, so it cannot be the plan: "),
            std::string::npos)
      << text.stdout_text;
}

// ---- evaluate lost mass ---------------------------------------------------------------------

TEST(EvaluateLostMass, ReportedPerTrajectoryEventAndPrimitive) {
  TempDir dir;
  const auto r = run_planner("evaluate " + shell_quote(write_mission(dir)) +
                             " --method dla --trajectory around --trajectory border --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = parse(r);
  EXPECT_DOUBLE_EQ(j.at("lost_mass_tolerance").get<double>(), 1e-3);
  const auto& around = by_name(j.at("trajectories"), "around");
  // 300 m from every border: nothing off the map but the rounding of 1 - inside / total
  // (the examples show up to 1e-13).
  EXPECT_LT(around.at("lost_mass").get<double>(), 1e-12);
  EXPECT_LT(around.at("lost_mass_by_event").at("ballistic").get<double>(), 1e-12);
  const auto& border = by_name(j.at("trajectories"), "border");
  const double lost = border.at("lost_mass").get<double>();
  // The DLA footprint reaches beyond the impact point (000: (sqrt 7 - 1) d ahead), so near
  // the end, 5 m from the east border, part of it is off the map; most of the route is not.
  EXPECT_GT(lost, 0.0);
  EXPECT_LT(lost, 0.5);
  EXPECT_DOUBLE_EQ(border.at("lost_mass_by_event").at("ballistic").get<double>(), lost);
  const auto& prims = border.at("primitives");
  EXPECT_GT(prims.back().at("lost_mass").get<double>(), 0.0);
  EXPECT_GE(border.at("lost_mass_worst").get<double>(), lost);
  // The warning names the trajectory; the one clear of the border gets none.
  EXPECT_NE(r.stderr_text.find("warning: trajectory border"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("trajectory around"), std::string::npos) << r.stderr_text;
}

TEST(EvaluateLostMass, MaxLostMassExitsOneAboveTheLimitOnly) {
  TempDir dir;
  const std::string mission = shell_quote(write_mission(dir));
  const auto clear = run_planner("evaluate " + mission +
                                 " --method dla --trajectory around --max-lost-mass 1e-9 --json");
  EXPECT_EQ(clear.exit_code, 0) << clear.stderr_text;
  EXPECT_TRUE(parse(clear).at("within_max_lost_mass").get<bool>());
  const auto near = run_planner("evaluate " + mission +
                                " --method dla --trajectory border --max-lost-mass 1e-6 --json");
  EXPECT_EQ(near.exit_code, 1) << near.stderr_text;
  const auto j = parse(near);
  EXPECT_FALSE(j.at("within_max_lost_mass").get<bool>());
  EXPECT_FALSE(j.at("trajectories")[0].at("within_max_lost_mass").get<bool>());
  const auto loose = run_planner("evaluate " + mission +
                                 " --method dla --trajectory border --max-lost-mass 0.9 --quiet");
  EXPECT_EQ(loose.exit_code, 0) << loose.stderr_text;
  EXPECT_TRUE(loose.stderr_text.empty()) << loose.stderr_text;  // --quiet: no warning either
}

TEST(EvaluateLostMass, PofGivesEveryEventsLostMass) {
  TempDir dir;
  const auto r = run_planner("evaluate " + shell_quote(write_mission(dir)) +
                             " --method pof --trajectory border --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = parse(r);
  const auto& t = j.at("trajectories")[0];
  const auto& by_event = t.at("lost_mass_by_event");
  for (const char* e : {"ballistic", "glide", "parachute", "flyaway"}) {
    ASSERT_TRUE(by_event.contains(e)) << e;
    EXPECT_GE(by_event.at(e).get<double>(), 0.0);
    EXPECT_LE(by_event.at(e).get<double>(), 1.0);
  }
  // Only the ballistic rate is non-zero: the rate-weighted total is the ballistic share.
  EXPECT_NEAR(t.at("lost_mass").get<double>(), by_event.at("ballistic").get<double>(), 1e-15);
  EXPECT_GT(t.at("lost_mass").get<double>(), 0.0);
}

TEST(EvaluateLostMass, MapMethodAveragesTheMapsLostMassAlongTheTrack) {
  TempDir dir;
  const auto r = run_planner("evaluate " + shell_quote(write_mission(dir)) +
                             " --method map --trajectory around --trajectory border --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = parse(r);
  const auto& border = by_name(j.at("trajectories"), "border");
  const auto& by_event = border.at("lost_mass_by_event");
  EXPECT_EQ(by_event.size(), 4u);
  // Cells within a ballistic range of the east border lose part of their kernel.
  const double ballistic = by_event.at("ballistic").get<double>();
  EXPECT_GT(ballistic, 0.0);
  // Only the ballistic rate is non-zero; one primitive: its share is the trajectory's.
  EXPECT_NEAR(border.at("lost_mass").get<double>(), ballistic, 1e-12);
  ASSERT_EQ(border.at("primitives").size(), 1u);
  EXPECT_NEAR(border.at("primitives")[0].at("lost_mass").get<double>(), ballistic, 1e-12);
  // 200 m and more from every border the kernel stays on the map.
  EXPECT_LT(by_name(j.at("trajectories"), "around").at("lost_mass").get<double>(), ballistic);
}

}  // namespace
}  // namespace riskplan::test
