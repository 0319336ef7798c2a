// End-to-end tests of `mission-planner plan` on a small mission written by the test: a 1 km
// square of 20 m cells with a dense population blob between start and goal and a no-fly square.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include <vector>
#include "riskplan/missions/mission.hpp"

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

std::string asc(const std::function<double(double, double)>& value) {
  std::ostringstream out;
  out << "ncols 50\nnrows 50\nxllcorner 0\nyllcorner -1000\ncellsize 20\n";
  out.precision(10);
  for (int r = 0; r < 50; ++r) {
    for (int c = 0; c < 50; ++c)
      out << (c ? " " : "") << value(-10.0 - 20.0 * r, 10.0 + 20.0 * c);
    out << "\n";
  }
  return out.str();
}

// Writes the mission (goal as given) and its layers into `dir`; returns the mission file.
std::string write_mission(const TempDir& dir, const std::string& goal,
                          const std::string& extra = "") {
  write_text(dir / "population.asc", asc([](double n, double e) {
               const double d2 = (n + 500.0) * (n + 500.0) + (e - 500.0) * (e - 500.0);
               return 1e-5 + 3e-3 * std::exp(-0.5 * d2 / (150.0 * 150.0));
             }));
  // No-fly square of 120 m around (north -150, east 500), north of the blob.
  write_text(dir / "no_fly.asc", asc([](double n, double e) {
               return std::abs(n + 150.0) < 60.0 && std::abs(e - 500.0) < 60.0 ? 1.0 : 0.0;
             }));
  const std::string text = R"(format: riskplan-mission/1
name: Blob crossing
reference: {lat_deg: 45, lon_deg: 7, alt_m: 0}
vehicle: Talon
layers:
  crs: local
  population: {file: population.asc, units: people_per_m2}
  no_fly: {file: no_fly.asc}
wind: {from_deg: 0, speed_mps: 0}
failure_rates_per_h: {ballistic: 0.001, glide: 0, parachute: 0, flyaway: 0}
start: {north_m: -500, east_m: 100, altitude_m: 100, heading_deg: 90}
)" + goal + R"(
altitude_limits: {min_agl_m: 60, max_agl_m: 120}
planning: {airspeeds_mps: [18], lattice_spacing_m: 40, lambda_per_s: 1.0e-9}
trajectories:
  - name: straight
    waypoints:
      - {north_m: -500, east_m: 100, altitude_m: 100}
      - {north_m: -500, east_m: 900, altitude_m: 100}
    airspeed_mps: 18
)" + extra;
  write_text(dir / "mission.yaml", text);
  return (dir / "mission.yaml").string();
}

const char* kGoal =
    "goal: {north_m: -500, east_m: 900, altitude_m: 100, position_tolerance_m: 40, "
    "altitude_tolerance_m: 5}";

TEST(PlanCommand, JsonHasTheIssueKeysAndTheRouteBeatsTheStraightLine) {
  TempDir dir;
  const auto r = run_planner("plan " + shell_quote(write_mission(dir, kGoal)) +
                             " --json --solver nlopt --nlp-iterations 20");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text << r.stdout_text;
  const auto j = nlohmann::json::parse(r.stdout_text);
  EXPECT_EQ(j.at("method"), "dla");
  EXPECT_EQ(j.at("solver"), "nlopt");
  const auto& planned = j.at("planned");
  for (const char* key : {"fatalities_per_mission", "fatalities_per_flight_hour", "duration_s",
                          "length_m", "feasible", "primitives"})
    EXPECT_TRUE(planned.contains(key)) << key;
  EXPECT_TRUE(planned.at("feasible").get<bool>());
  ASSERT_FALSE(planned.at("primitives").empty());
  for (const char* key : {"airspeed_mps", "climb_rate_mps", "turn_rate_radps", "duration_s"})
    EXPECT_TRUE(planned.at("primitives")[0].contains(key)) << key;
  EXPECT_GT(j.at("lattice").at("expanded").get<int>(), 0);
  EXPECT_EQ(j.at("lattice").at("status"), "found");
  for (const char* key : {"status", "iterations", "seconds", "improvement"})
    EXPECT_TRUE(j.at("nlp").contains(key)) << key;
  EXPECT_GE(j.at("nlp").at("improvement").get<double>(), 0.0);  // never worse than the lattice
  // One entry per round, their iterations adding up to the NLP's.
  const auto& round_log = j.at("nlp").at("round_log");
  ASSERT_EQ(round_log.size(), j.at("nlp").at("rounds").get<std::size_t>());
  std::size_t iterations = 0;
  for (const auto& round : round_log) {
    for (const char* key : {"status", "accepted", "start_objective", "final_objective",
                            "start_violations", "trust_fraction", "clearance_m"})
      EXPECT_TRUE(round.contains(key)) << key;
    EXPECT_TRUE(round.at("start_violations").is_number_unsigned());
    iterations += round.at("iterations").get<std::size_t>();
  }
  EXPECT_EQ(iterations, j.at("nlp").at("iterations").get<std::size_t>());
  // Baselines: the mission's trajectory and the straight line, both through the blob.
  const auto& baselines = j.at("baselines");
  ASSERT_EQ(baselines.size(), 2u);
  EXPECT_EQ(baselines[0].at("name"), "straight");
  EXPECT_EQ(baselines[1].at("name"), "straight line");
  const double straight = baselines[1].at("fatalities_per_mission").get<double>();
  // The flyable lattice (issue 11 part 5: 2 s primitives, turns rolled in from wings level)
  // turns wider than the issue 6 lattice did: 4.8 times less risk than the straight line
  // instead of 5.
  EXPECT_LT(planned.at("fatalities_per_mission").get<double>(), straight / 4.0);
}

TEST(PlanCommand, WritesThePrimitivesTheMissionTheMapAndThePareto) {
  TempDir dir;
  const auto out = dir / "out";
  const auto r =
      run_planner("plan " + shell_quote(write_mission(dir, kGoal)) +
                  " --solver none --pareto 0,1e-8,1e-6 --out " + shell_quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("planned route"), std::string::npos) << r.stdout_text;
  EXPECT_NE(r.stdout_text.find("states expanded"), std::string::npos);
  for (const char* f :
       {"plan_primitives.csv", "plan_mission.yaml", "plan_map.png", "pareto.csv", "pareto.png"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const std::string mission = read_text(out / "plan_mission.yaml");
  EXPECT_NE(mission.find("name: planned"), std::string::npos);
  // The saved mission is a valid mission: `check` reads it back.
  const auto check = run_planner("check " + shell_quote((out / "plan_mission.yaml").string()));
  EXPECT_NE(check.exit_code, 2) << check.stderr_text;
  const std::string csv = read_text(out / "pareto.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header + 3 lambdas
}

// The front reaches a caller without --out too: JSON `pareto` has one entry per lambda, as
// pareto.csv's rows, and the text prints it (before, --pareto without --out was computed and
// dropped, and --json never carried it); null without --pareto.
TEST(PlanCommand, TheParetoFrontIsInTheJsonAndTheText) {
  TempDir dir;
  const std::string mission = shell_quote(write_mission(dir, kGoal));
  const auto r = run_planner("plan " + mission + " --solver none --pareto 0,1e-6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const nlohmann::json out = nlohmann::json::parse(r.stdout_text);
  const nlohmann::json& front = out.at("pareto");
  ASSERT_EQ(front.size(), 2u);
  EXPECT_EQ(front[0].at("lambda_per_s").get<double>(), 0.0);
  EXPECT_EQ(front[1].at("lambda_per_s").get<double>(), 1e-6);
  for (const nlohmann::json& p : front) {
    EXPECT_EQ(p.at("status"), "planned");
    EXPECT_GT(p.at("exact_fatalities_per_mission").get<double>(), 0.0);
    EXPECT_GT(p.at("duration_s").get<double>(), 0.0);
  }
  // Each point is the lattice's optimum at its weight: the lattice risk cannot fall as lambda
  // grows, nor the flight time rise (1e-12: rounding of the edge sums).
  const double r0 = front[0].at("fatalities_per_mission").get<double>();
  EXPECT_LE(r0, front[1].at("fatalities_per_mission").get<double>() * (1.0 + 1e-12));
  const double t0 = front[0].at("duration_s").get<double>();
  EXPECT_LE(front[1].at("duration_s").get<double>(), t0 * (1.0 + 1e-12));
  const auto text = run_planner("plan " + mission + " --solver none --pareto 0,1e-6");
  ASSERT_EQ(text.exit_code, 0) << text.stderr_text;
  EXPECT_NE(text.stdout_text.find("Pareto front"), std::string::npos) << text.stdout_text;
  const auto none = run_planner("plan " + mission + " --solver none --json");
  ASSERT_EQ(none.exit_code, 0) << none.stderr_text;
  EXPECT_TRUE(nlohmann::json::parse(none.stdout_text).at("pareto").is_null());
}

// The coastal town on a hill ten times as high as the example's terrain (0-113 m, falling to the
// sea in the east): the routes fly at 150 m, the goal is at (900 m, `goal_east_m`) and 100 m,
// the lattice has `layers`. Returns the mission file.
std::filesystem::path hilly_coastal_town(const TempDir& dir, double goal_east_m,
                                         const std::string& layers) {
  const auto mission = copy_coastal_town(dir.path());
  std::istringstream in(read_text(dir / "data" / "terrain.asc"));
  std::ostringstream out;
  std::string line;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i < 5) {  // the header
      out << line << "\n";
      continue;
    }
    std::istringstream cells(line);
    double h = 0.0;
    for (bool first = true; cells >> h; first = false)
      out << (first ? "" : " ") << 10.0 * h;
    out << "\n";
  }
  write_text(dir / "data" / "terrain.asc", out.str());
  std::string text = read_text(mission);
  for (std::size_t at = text.find("altitude_m: 50"); at != std::string::npos;
       at = text.find("altitude_m: 50", at))
    text.replace(at, 14, "altitude_m: 150");
  const std::string goal = "goal: {north_m: 900, east_m: 600, altitude_m: 150";
  text.replace(text.find(goal), goal.size(),
               "goal: {north_m: 900, east_m: " + std::to_string(goal_east_m) + ", altitude_m: 100");
  write_text(mission, text + "planning: {altitude_layers_m: " + layers + "}\n");
  return mission;
}

TEST(PlanCommand, OnHillyTerrainTheRouteKeepsTheAltitudeLimitsAboveTheGround) {
  // Before the lattice kept altitude_limits cell by cell, the first mission's route descended
  // over the hill to 2 m above ground (min_agl_m 30) and was returned as planned (exit 0).
  for (const auto& [goal_east_m, layers] : std::vector<std::pair<double, std::string>>{
           {600.0, "[100, 150]"}, {700.0, "[100, 125, 150]"}}) {
    TempDir dir;
    const auto mission = hilly_coastal_town(dir, goal_east_m, layers);
    const auto r = run_planner("plan " + shell_quote(mission.string()) + " --json --out " +
                               shell_quote((dir / "out").string()));
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.stderr_text;
    if (goal_east_m == 700.0) {
      ASSERT_EQ(r.exit_code, 0) << "a route within the limits exists: " << r.stderr_text;
    }
    if (r.exit_code == 3)
      continue;  // no route: the honest answer when none keeps the limits on the lattice
    const auto check = run_planner(
        "check " + shell_quote((dir / "out" / "plan_mission.yaml").string()) + " --json");
    const auto checked = nlohmann::json::parse(check.stdout_text);
    bool found = false;
    for (const auto& t : checked.at("trajectories")) {
      if (t.at("name").get<std::string>() != "planned")
        continue;
      found = true;
      EXPECT_TRUE(t.at("feasible").get<bool>()) << t.at("reasons").dump();
      // 1e-6 m: the check's own rounding slack; the limits are 30-120 m (the example's).
      EXPECT_GE(t.at("min_agl_m").get<double>(), 30.0 - 1e-6);
      EXPECT_LE(t.at("max_agl_m").get<double>(), 120.0 + 1e-6);
      EXPECT_TRUE(t.at("violations").empty()) << t.at("violations").dump();
    }
    EXPECT_TRUE(found) << check.stdout_text;
  }
}

TEST(PlanCommand, AGoalInANoFlyZoneExitsWithCodeTwoNamingTheBlock) {
  TempDir dir;
  const auto r =
      run_planner("plan " +
                  shell_quote(write_mission(dir,
                                            "goal: {north_m: -150, east_m: 500, altitude_m: 100, "
                                            "position_tolerance_m: 20}")) +
                  " --solver none");
  EXPECT_EQ(r.exit_code, 2) << r.stdout_text;
  EXPECT_NE(r.stderr_text.find("goal_blocked"), std::string::npos) << r.stderr_text;
}

TEST(PlanCommand, ABudgetBelowTheMinimumRiskExitsWithCodeThree) {
  TempDir dir;
  const auto r = run_planner("plan " + shell_quote(write_mission(dir, kGoal)) +
                             " --solver none --risk-budget-per-mission 1e-15");
  EXPECT_EQ(r.exit_code, 3) << r.stdout_text;
  EXPECT_NE(r.stderr_text.find("exceeds the risk budget"), std::string::npos) << r.stderr_text;
}

// Timing fields removed (recursively), for byte comparisons of two runs.
nlohmann::json without_timing(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() != "seconds")
        out[it.key()] = without_timing(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    for (auto& v : j)
      v = without_timing(v);
  }
  return j;
}

// Busy-loops on every core of the machine while it lives, so that a run beside it sees another
// load than a run on a quiet machine.
class CpuLoad {
 public:
  CpuLoad() {
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned i = 0; i < n; ++i) {
      spinners_.emplace_back([this] {
        volatile unsigned long spins = 0;
        while (!stop_.load(std::memory_order_relaxed))
          spins = spins + 1;
      });
    }
  }
  ~CpuLoad() {
    stop_ = true;
    for (auto& t : spinners_)
      t.join();
  }
  CpuLoad(const CpuLoad&) = delete;
  CpuLoad& operator=(const CpuLoad&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> spinners_;
};

// Issue 11 part 4: no clock in the NLP by default, so two runs, any thread count and another
// process loading every core give the same JSON.
TEST(PlanCommand, TwoRunsAndOneOrTwoThreadsGiveTheSameJson) {
  TempDir dir;
  const std::string base = "plan " + shell_quote(write_mission(dir, kGoal)) +
                           " --json --solver nlopt --nlp-iterations 30 --seed 7";
  const auto a = run_planner(base + " --threads 1");
  const auto b = run_planner(base + " --threads 1");
  const auto c = [&] {
    const CpuLoad load;
    return run_planner(base + " --threads 2");
  }();
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  ASSERT_EQ(c.exit_code, 0) << c.stderr_text;
  const auto ja = without_timing(nlohmann::json::parse(a.stdout_text));
  EXPECT_EQ(ja.dump(), without_timing(nlohmann::json::parse(b.stdout_text)).dump());
  EXPECT_EQ(ja.dump(), without_timing(nlohmann::json::parse(c.stdout_text)).dump());
  EXPECT_NE(ja.at("nlp").at("status"), "time_limit");
}

// Issue 11 parts 1-2: the surrogate is reported next to the exact risk, and a budget bounds the
// exact risk of the returned route (or the exit code is 3 with the lowest risk found).
TEST(PlanCommand, ABudgetBoundsTheExactRiskOrExitsThreeWithTheLowestRiskFound) {
  TempDir dir;
  const std::string mission = shell_quote(write_mission(dir, kGoal));
  const auto free = run_planner("plan " + mission + " --json --lambda 0 --nlp-iterations 40");
  ASSERT_EQ(free.exit_code, 0) << free.stderr_text;
  const auto jf = nlohmann::json::parse(free.stdout_text);
  const double optimum = jf.at("planned").at("fatalities_per_mission").get<double>();
  const double surrogate = jf.at("planned").at("surrogate_fatalities_per_mission").get<double>();
  // Corrected by the exact per-primitive risks, the surrogate is within 5% at the route.
  EXPECT_NEAR(surrogate, optimum, 0.05 * optimum);
  EXPECT_NEAR(jf.at("planned").at("surrogate_error_relative").get<double>(),
              (surrogate - optimum) / optimum, 1e-12);  // the same two numbers
  std::ostringstream just_above;
  just_above.precision(17);
  just_above << 1.02 * optimum;
  const auto met = run_planner("plan " + mission + " --json --nlp-iterations 40" +
                               " --risk-budget-per-mission " + just_above.str());
  ASSERT_EQ(met.exit_code, 0) << met.stderr_text;
  EXPECT_LE(nlohmann::json::parse(met.stdout_text)
                .at("planned")
                .at("fatalities_per_mission")
                .get<double>(),
            1.02 * optimum);
  std::ostringstream below;
  below.precision(17);
  below << 0.5 * optimum;
  const auto over = run_planner("plan " + mission + " --json --nlp-iterations 40" +
                                " --risk-budget-per-mission " + below.str());
  EXPECT_EQ(over.exit_code, 3) << over.stdout_text;
  const auto jo = nlohmann::json::parse(over.stdout_text);
  EXPECT_EQ(jo.at("status"), "over_budget");
  EXPECT_GT(jo.at("planned").at("fatalities_per_mission").get<double>(), 0.5 * optimum);
  EXPECT_FALSE(jo.at("planned").at("primitives").empty());
}

// Plans `mission` under each budget of `flag`, loosest last: each route's exact risk is within
// its budget and no looser budget gives a slower route.
void expect_looser_budgets_never_slower(const std::string& mission, const std::string& flag,
                                        const std::vector<std::string>& budgets) {
  double previous_s = std::numeric_limits<double>::infinity();
  for (const std::string& budget : budgets) {
    const auto r = run_planner("plan " + mission + " --json " + flag + " " + budget);
    ASSERT_EQ(r.exit_code, 0) << budget << ": " << r.stderr_text;
    const auto planned = nlohmann::json::parse(r.stdout_text).at("planned");
    const std::string risk_key =
        flag == "--risk-budget" ? "fatalities_per_flight_hour" : "fatalities_per_mission";
    EXPECT_LE(planned.at(risk_key).get<double>(), std::stod(budget)) << budget;
    const double duration_s = planned.at("duration_s").get<double>();
    EXPECT_LE(duration_s, previous_s) << budget;
    previous_s = duration_s;
  }
}

// "Fastest route under this risk": on the coastal town a looser budget never gives a slower
// route, and each route's exact risk is within its budget. Before the budget's slack was traded
// for time, 1e-6 returned a slower route than 8.68e-7 (the minimum-risk route, 40.9 s against
// 39.6 s).
TEST(PlanCommand, ALooserBudgetNeverGivesASlowerRoute) {
  expect_looser_budgets_never_slower("missions/examples/coastal_town.yaml",
                                     "--risk-budget-per-mission", {"8.68e-7", "1e-6", "1.365e-6"});
}

// The same per flight hour on the city crossing, where the minimum-risk lattice route meets both
// budgets: before the quick route was solved beside the bracket, 6e-4 gave a 226.4 s route and
// the tighter 5.6e-4 a 190.3 s one (the bracket's NLP stopped at a local optimum); now 177.1 s
// and 187.2 s.
TEST(PlanCommand, ALooserPerHourBudgetNeverGivesASlowerRoute) {
  expect_looser_budgets_never_slower("missions/examples/city_crossing.yaml", "--risk-budget",
                                     {"5.6e-4", "6e-4"});
}

// Issue 14 part 5: `plan --from-state NAME@T` re-plans from the state T seconds along a mission
// trajectory (here the route `plan --out` saved as "planned"): the JSON names that state, the new
// route starts there, and the rest of the old route is a legal start-to-goal baseline. A time
// beyond the route or a malformed value exits 2 naming the flag or the trajectory.
TEST(PlanCommand, FromStateReplansAlongTheSavedRouteAndComparesWithFlyingOn) {
  TempDir dir;
  const auto first =
      run_planner("plan " + shell_quote(write_mission(dir, kGoal)) +
                  " --solver none --quiet --out " + shell_quote((dir / "p").string()));
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  const std::string saved = shell_quote((dir / "p" / "plan_mission.yaml").string());
  const auto r = run_planner("plan " + saved + " --solver none --json --from-state planned@20");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = nlohmann::json::parse(r.stdout_text);
  const auto& from = j.at("from_state");
  EXPECT_EQ(from.at("trajectory"), "planned");
  EXPECT_EQ(from.at("time_s").get<double>(), 20.0);
  bool compared = false;
  for (const auto& b : j.at("baselines")) {
    if (b.at("name") == "planned from 20 s") {
      compared = b.at("start_to_goal").get<bool>() && b.at("legal").get<bool>();
    }
  }
  EXPECT_TRUE(compared) << j.at("baselines").dump();
  const auto late = run_planner("plan " + saved + " --solver none --from-state planned@100000");
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_NE(late.stderr_text.find("trajectory 'planned'"), std::string::npos) << late.stderr_text;
  const auto bad = run_planner("plan " + saved + " --solver none --from-state planned");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.stderr_text.find("--from-state"), std::string::npos) << bad.stderr_text;
}

// --repair-first: with --from-state and a solver the JSON says it was asked for and whether the
// new lattice route was refined (here the straight line's rest runs through the blob, so its
// repair loses to the lattice route, which is refined too); without --from-state, with --solver
// none or under a risk budget it exits 2 naming what stands in the way.
TEST(PlanCommand, RepairFirstNeedsFromStateAndASolverAndNoBudget) {
  TempDir dir;
  const std::string mission = shell_quote(write_mission(dir, kGoal));
  const auto r = run_planner("plan " + mission +
                             " --json --solver nlopt --nlp-iterations 20 --from-state straight@5 "
                             "--repair-first");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = nlohmann::json::parse(r.stdout_text);
  EXPECT_EQ(j.at("from_state").at("repair_first"), true);
  const auto& nlp = j.at("nlp");
  EXPECT_EQ(nlp.at("lattice_route_refined"), nlp.at("started_from") == "lattice");
  const auto no_state = run_planner("plan " + mission + " --repair-first");
  EXPECT_EQ(no_state.exit_code, 2);
  EXPECT_NE(no_state.stderr_text.find("--from-state"), std::string::npos) << no_state.stderr_text;
  const auto no_solver =
      run_planner("plan " + mission + " --solver none --from-state straight@5 --repair-first");
  EXPECT_EQ(no_solver.exit_code, 2);
  EXPECT_NE(no_solver.stderr_text.find("--repair-first needs an NLP solver"), std::string::npos)
      << no_solver.stderr_text;
  const auto budget =
      run_planner("plan " + mission + " --from-state straight@5 --repair-first --risk-budget 1");
  EXPECT_EQ(budget.exit_code, 2);
  EXPECT_NE(budget.stderr_text.find("--risk-budget"), std::string::npos) << budget.stderr_text;
}

// A re-plan 20 s into the coastal town's route: the new lattice's start connector leaves the map
// (start_blocked), and the refined rest of the old route is the route. The text says so, and
// does not name --repair-first, which was not given.
TEST(PlanCommand, AReplanWhoseLatticeFindsNoRouteReturnsTheRepairedOldRouteNoWorseThanFlyingOn) {
  TempDir dir;
  const auto first = run_planner("plan missions/examples/coastal_town.yaml --quiet --out " +
                                 shell_quote((dir / "p").string()));
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  const std::string saved = shell_quote((dir / "p" / "plan_mission.yaml").string());
  const auto r = run_planner("plan " + saved + " --from-state planned@20");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("lattice: no route (start_blocked"), std::string::npos)
      << r.stdout_text;
  EXPECT_NE(r.stdout_text.find("from the rest of the old route"), std::string::npos);
  EXPECT_EQ(r.stdout_text.find("--repair-first"), std::string::npos) << r.stdout_text;
  const auto j = run_planner("plan " + saved + " --from-state planned@20 --json");
  ASSERT_EQ(j.exit_code, 0) << j.stderr_text;
  const auto json = nlohmann::json::parse(j.stdout_text);
  EXPECT_EQ(json.at("status"), "planned");
  EXPECT_EQ(json.at("lattice").at("status"), "start_blocked");
  EXPECT_EQ(json.at("nlp").at("started_from"), "warm_start");
  EXPECT_TRUE(json.at("planned").at("feasible").get<bool>());
  // Never worse than flying on: the rest of the old route is a legal baseline, and the re-plan
  // is judged by the rules it was planned under (the mission start's altitude layer; a layer at
  // the state's 68 m alone made the old route illegal, and the re-plan came out 21% riskier).
  // lambda is 0, so the objective is the exact risk; both figures come from the same evaluator.
  const auto& fly_on = json.at("baselines").at(0);
  ASSERT_EQ(fly_on.at("name"), "planned from 20 s");
  ASSERT_TRUE(fly_on.at("legal").get<bool>());
  EXPECT_LE(json.at("planned").at("fatalities_per_mission").get<double>(),
            fly_on.at("fatalities_per_mission").get<double>());
}

// A per-mission budget is the whole flight's: a re-plan's route gets what the part flown before
// the state left of it, so flown part + route stay within the budget (before, the route got the
// whole budget again). One the flown part has spent is refused, naming both figures. The lattice
// finds no route from most of these states (start_blocked near the map border): flying on, when
// it meets the budget, is the answer (before, the re-plan failed).
TEST(PlanCommand, AReplanUnderAPerMissionBudgetKeepsTheWholeFlightWithinIt) {
  TempDir dir;
  const double budget = 9e-7;  // the coastal town's plan carries 8.6e-7
  const auto first = run_planner(
      "plan missions/examples/coastal_town.yaml --quiet --risk-budget-per-mission 9e-7 --out " +
      shell_quote((dir / "p").string()));
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  const std::string saved = shell_quote((dir / "p" / "plan_mission.yaml").string());
  const auto r = run_planner("plan " + saved +
                             " --from-state planned@20 --risk-budget-per-mission 9e-7 --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  const auto& whole = json.at("whole_flight");
  const double flown = whole.at("flown_fatalities_per_mission").get<double>();
  const double planned = json.at("planned").at("fatalities_per_mission").get<double>();
  EXPECT_NEAR(whole.at("flown_s").get<double>(), 20.0, 1e-9);  // a sum of primitive durations
  EXPECT_GT(flown, 0.0);
  EXPECT_DOUBLE_EQ(whole.at("risk_budget_per_mission").get<double>(), budget);
  EXPECT_DOUBLE_EQ(whole.at("risk_budget_per_mission_left").get<double>(), budget - flown);
  EXPECT_LE(planned, budget - flown);
  EXPECT_DOUBLE_EQ(whole.at("fatalities_per_mission").get<double>(), flown + planned);
  EXPECT_LE(whole.at("fatalities_per_mission").get<double>(), budget);
  EXPECT_NEAR(whole.at("duration_s").get<double>(),
              20.0 + json.at("planned").at("duration_s").get<double>(), 1e-9);
  // The flown part and the rest of the old route are the old route: their risks add up to the
  // first plan's. The corridor integrates each primitive on its own samples, and the state
  // splits the primitive under way, which moves them: 2.0e-5 relative measured, 1e-4 allowed.
  const auto plan_json = run_planner("evaluate " + saved + " --trajectory planned --json");
  ASSERT_EQ(plan_json.exit_code, 0) << plan_json.stderr_text;
  const double old_route = nlohmann::json::parse(plan_json.stdout_text)
                               .at("trajectories")
                               .at(0)
                               .at("fatalities_per_mission")
                               .get<double>();
  const auto& fly_on = json.at("baselines").at(0);
  ASSERT_EQ(fly_on.at("name"), "planned from 20 s");
  EXPECT_NEAR(flown + fly_on.at("fatalities_per_mission").get<double>(), old_route,
              1e-4 * old_route);

  // Saved, the re-planned mission holds the 20 s flown as flown_before and keeps the whole
  // flight's budget: a re-plan of it 10 s along counts all the flight since take-off, with the
  // budget from the file or given again (before, the file carried what was left, and giving the
  // original budget again handed the rest of the flight all of it).
  const auto saved_again = run_planner("plan " + saved +
                                       " --from-state planned@20 --risk-budget-per-mission 9e-7 "
                                       "--quiet --out " +
                                       shell_quote((dir / "p2").string()));
  ASSERT_EQ(saved_again.exit_code, 0) << saved_again.stderr_text;
  const Mission second = load_mission(dir / "p2" / "plan_mission.yaml");
  ASSERT_TRUE(second.planning.risk_budget_per_mission.has_value());
  EXPECT_DOUBLE_EQ(*second.planning.risk_budget_per_mission, budget);
  ASSERT_TRUE(second.flown_before.has_value());
  EXPECT_NEAR(second.flown_before->duration_s(), 20.0, 1e-9);
  for (const std::string flag : {"", " --risk-budget-per-mission 9e-7"}) {
    const auto chained =
        run_planner("plan " + shell_quote((dir / "p2" / "plan_mission.yaml").string()) +
                    " --from-state planned@10 --json" + flag);
    ASSERT_EQ(chained.exit_code, 0) << flag << ": " << chained.stderr_text;
    const auto chain = nlohmann::json::parse(chained.stdout_text);
    const auto& all = chain.at("whole_flight");
    const double replanned_at = chain.at("from_state").at("time_s").get<double>();
    EXPECT_GE(replanned_at, 10.0) << flag;
    EXPECT_NEAR(all.at("flown_s").get<double>(), 20.0 + replanned_at, 1e-9) << flag;
    EXPECT_NEAR(all.at("requested_flown_s").get<double>(), 30.0, 1e-9) << flag;
    EXPECT_GT(all.at("flown_fatalities_per_mission").get<double>(), flown) << flag;
    EXPECT_DOUBLE_EQ(all.at("risk_budget_per_mission").get<double>(), budget) << flag;
    EXPECT_LE(all.at("fatalities_per_mission").get<double>(), budget) << flag;
  }
  // A plan of the saved mission from its start counts the flight before it too.
  const auto from_start = run_planner(
      "plan " + shell_quote((dir / "p2" / "plan_mission.yaml").string()) + " --solver none --json");
  ASSERT_EQ(from_start.exit_code, 0) << from_start.stderr_text;
  const auto start_json = nlohmann::json::parse(from_start.stdout_text);
  EXPECT_NEAR(start_json.at("whole_flight").at("flown_s").get<double>(), 20.0, 1e-9);
  EXPECT_TRUE(start_json.at("from_state").is_null());

  // At 15 s the primitive under way has 1.9 s left, below min_primitive_s: the re-plan starts
  // at its end (before, flying on was refused and no route was found, with or without a budget).
  const auto late = run_planner("plan " + saved +
                                " --from-state planned@15 --risk-budget-per-mission 9e-7 --json");
  ASSERT_EQ(late.exit_code, 0) << late.stderr_text;
  const auto late_json = nlohmann::json::parse(late.stdout_text);
  EXPECT_GT(late_json.at("from_state").at("time_s").get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(late_json.at("from_state").at("requested_time_s").get<double>(), 15.0);
  EXPECT_LE(late_json.at("whole_flight").at("fatalities_per_mission").get<double>(), budget);

  const auto spent =
      run_planner("plan " + saved + " --from-state planned@20 --risk-budget-per-mission 1e-7");
  EXPECT_EQ(spent.exit_code, 2) << spent.stdout_text;
  EXPECT_NE(spent.stderr_text.find("no re-planned route keeps the flight within it"),
            std::string::npos)
      << spent.stderr_text;
  // A plan from the mission's start has no flown part.
  const auto plain = run_planner("plan missions/examples/coastal_town.yaml --solver none --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.stderr_text;
  EXPECT_TRUE(nlohmann::json::parse(plain.stdout_text).at("whole_flight").is_null());
}

// A ground station re-plans and then plans the saved mission again: each saved mission loads
// (the earlier route is renamed "planned (earlier)", so no name is doubled), and the plan of a
// mission that starts at the re-plan's state is no worse than the route saved from there (the
// lattice alone found one 3.3 times riskier: 1.857e-6 against 5.663e-7).
TEST(PlanCommand, ReplansChainAndAPlanIsNoWorseThanTheMissionsLegalRoutes) {
  TempDir dir;
  const auto saved = [&](const char* run) {
    return shell_quote((dir / run / "plan_mission.yaml").string());
  };
  const auto out = [&](const char* run) {
    return " --quiet --out " + shell_quote((dir / run).string());
  };
  ASSERT_EQ(run_planner("plan missions/examples/coastal_town.yaml" + out("p1")).exit_code, 0);
  const auto second = run_planner("plan " + saved("p1") + " --from-state planned@10" + out("p2"));
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  const auto third = run_planner("plan " + saved("p2") + " --from-state planned@5" + out("p3"));
  ASSERT_EQ(third.exit_code, 0) << third.stderr_text;
  const auto j = run_planner("plan " + saved("p3") + " --json");
  ASSERT_EQ(j.exit_code, 0) << j.stderr_text;
  const auto json = nlohmann::json::parse(j.stdout_text);
  const double planned = json.at("planned").at("fatalities_per_mission").get<double>();
  std::size_t legal = 0;
  for (const auto& b : json.at("baselines")) {
    if (!b.at("legal").get<bool>())
      continue;
    ++legal;
    EXPECT_LE(planned, b.at("fatalities_per_mission").get<double>()) << b.at("name");
  }
  EXPECT_EQ(legal, 2u);  // the route saved by the last re-plan, and the rest of the one before
  EXPECT_EQ(json.at("reference_route"), "planned (earlier) (3)");
  EXPECT_EQ(json.at("nlp").at("started_from"), "reference_route");
  std::vector<std::string> others;
  for (const auto& b : json.at("other_routes"))
    others.push_back(b.at("name"));
  for (const char* name : {"planned (earlier)", "planned (earlier) (2)"})
    EXPECT_NE(std::find(others.begin(), others.end(), name), others.end()) << name;
  // The re-plan at 10 s starts at 10 s or, when less than min_primitive_s of the primitive
  // under way is left there, at its end (api::committed_state).
  EXPECT_TRUE(std::any_of(others.begin(), others.end(), [](const std::string& n) {
    return n.rfind("planned from ", 0) == 0;
  })) << nlohmann::json(others).dump();
}

// Flying on can beat every re-plan: the city centre re-planned at 60 s and its saved route
// re-planned at 30 s. There the NLP found nothing better than the rest of the old route
// (1.509e-5 against 1.496e-5, 2026-12-24) and the refined lattice route is worse, so the route
// is the rest of the old one as it is (before this session: the refined lattice route, riskier
// than flying on). With the re-plan at 60 s starting at the end of the primitive under way, the
// saved route holds a primitive 2e-16 s short of min_primitive_s, which the NLP's start blended
// away: the blend broke a rule and its refinement, 2.4% riskier than flying on, was returned.
TEST(PlanCommand, AReplanThatNothingBeatsFliesOn) {
  TempDir dir;
  const auto out = [&](const char* run) {
    return " --quiet --out " + shell_quote((dir / run).string());
  };
  const auto saved = [&](const char* run) {
    return shell_quote((dir / run / "plan_mission.yaml").string());
  };
  ASSERT_EQ(run_planner("plan missions/examples/city_center.yaml" + out("p1")).exit_code, 0);
  ASSERT_EQ(run_planner("plan " + saved("p1") + " --from-state planned@60" + out("p2")).exit_code,
            0);
  const auto r = run_planner("plan " + saved("p2") + " --from-state planned@30 --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  const auto& fly_on = json.at("baselines").at(0);
  ASSERT_EQ(fly_on.at("name"), "planned from 30 s");
  ASSERT_TRUE(fly_on.at("legal").get<bool>());
  const double planned = json.at("planned").at("fatalities_per_mission").get<double>();
  EXPECT_LE(planned, fly_on.at("fatalities_per_mission").get<double>());
  // The case this covers: the NLP did not improve the rest of the old route.
  ASSERT_FALSE(json.at("nlp").at("improved").get<bool>()) << json.at("nlp").dump();
  EXPECT_EQ(json.at("nlp").at("started_from"), "warm_start");
  EXPECT_EQ(planned, fly_on.at("fatalities_per_mission").get<double>());
  EXPECT_TRUE(json.at("reference_route").is_null());  // no second solve from the same route
  const auto text = run_planner("plan " + saved("p2") + " --from-state planned@30");
  EXPECT_NE(text.stdout_text.find("no re-planned route beats flying on"), std::string::npos)
      << text.stdout_text;
}

TEST(PlanCommand, AMissionWithoutAGoalIsRefused) {
  TempDir dir;
  const auto r = run_planner("plan " + shell_quote(write_mission(dir, "")) + " --solver none");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("no goal"), std::string::npos) << r.stderr_text;
}

}  // namespace
// --max-risk turns a route above the limit into exit code 1 (result outside limits), as for
// evaluate; the coastal town's planned route is about 9e-5 fatalities per flight hour (DLA).
TEST(PlanCommand, MaxRiskGivesExitCodeOneAboveTheLimitOnly) {
  const std::string mission = "missions/examples/coastal_town.yaml --solver none --quiet";
  EXPECT_EQ(run_planner("plan " + mission + " --max-risk 1e-9").exit_code, 1);
  EXPECT_EQ(run_planner("plan " + mission + " --max-risk 1").exit_code, 0);
  EXPECT_EQ(run_planner("plan " + mission + " --max-risk -1").exit_code, 2);
}

// The lattice's surrogate applies the sheltering of the evaluator the user chose (issue 11 part
// 1): on the city map (a sheltering layer, no terrain layer) the DLA stencils are exact, so the
// lattice route's surrogate equals its exact risk for --sheltering none and linear alike, and
// the two differ by the sheltering factor (with none, the layer's 1 - S/10 must not reach the
// surrogate). 1e-9: both sum the same clipped areas in frames whose corners differ (rounding of
// coordinates of order 1e3 m, ~1e-13 relative per area).
TEST(PlanCommand, TheLatticeSurrogateAppliesTheShelteringOfTheChosenEvaluator) {
  std::vector<double> exact;
  for (const char* sheltering : {"none", "linear"}) {
    const auto r = run_planner(
        std::string("plan missions/examples/city_center.yaml --json --solver none --sheltering ") +
        sheltering);
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    const auto planned = nlohmann::json::parse(r.stdout_text).at("planned");
    const double risk = planned.at("fatalities_per_mission").get<double>();
    EXPECT_NEAR(planned.at("surrogate_fatalities_per_mission").get<double>(), risk, 1e-9 * risk)
        << sheltering;
    exact.push_back(risk);
  }
  ASSERT_EQ(exact.size(), 2u);
  // Sheltering 2.5-7.5 everywhere: the open-air risk is well above the sheltered one.
  EXPECT_GT(exact[0], 1.3 * exact[1]);
}

}  // namespace riskplan::test
