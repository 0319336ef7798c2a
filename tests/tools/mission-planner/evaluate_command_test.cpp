// End-to-end tests of `mission-planner evaluate` (DLA and SIF corridors of 000, path POF of 004).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "riskplan/risk/evaluators/sora.hpp"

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
    ASSERT_EQ(t.size(), 4u);  // A, B, C and around_hospital
    EXPECT_EQ(t[3].at("name"), "around_hospital");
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

TEST(EvaluateCommand, FiguresFollowFormatAndExtensionWithARouteChartPerTrajectory) {
  TempDir dir;
  // --format svg overrides the .png name; a .pdf name gives PDF by itself.
  const auto svg = run_planner(
      "evaluate missions/examples/coastal_town.yaml --trajectory A "
      "--trajectory B --png " +
      shell_quote((dir / "m.png").string()) + " --format svg --quiet");
  ASSERT_EQ(svg.exit_code, 0) << svg.stderr_text;
  EXPECT_NE(read_text(dir / "m.png").find("<svg"), std::string::npos);
  for (const char* t : {"A", "B"}) {
    const std::string chart = read_text(dir / ("m_route_" + std::string(t) + ".svg"));
    EXPECT_NE(chart.find("<svg"), std::string::npos) << t;
  }
  const auto pdf = run_planner(
      "evaluate missions/examples/coastal_town.yaml --trajectory A "
      "--method pof --png " +
      shell_quote((dir / "p.pdf").string()) + " --quiet");
  ASSERT_EQ(pdf.exit_code, 0) << pdf.stderr_text;
  EXPECT_EQ(read_text(dir / "p.pdf").rfind("%PDF", 0), 0u);
  EXPECT_EQ(read_text(dir / "p_route_A.pdf").rfind("%PDF", 0), 0u);
  const auto bad = run_planner("evaluate missions/examples/coastal_town.yaml --png " +
                               shell_quote((dir / "x.png").string()) + " --format gif");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.stderr_text.find("--format"), std::string::npos) << bad.stderr_text;
}

TEST(EvaluateCommand, JsonHasTheSoraClassOfEachTrajectoryFromItsOwnInputs) {
  const auto r = run_planner("evaluate missions/examples/city_center.yaml --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  for (const auto& t : json.at("trajectories")) {
    const auto& s = t.at("sora");
    // The city's Talon flies at 50 m: the 1:1 buffer is 50 m.
    EXPECT_DOUBLE_EQ(s.at("ground_risk_buffer_m").get<double>(),
                     s.at("max_height_agl_m").get<double>());
    // The class is Table 2's cell of the reported column and row.
    const int column = s.at("column").get<int>(), row = s.at("row").get<int>();
    ASSERT_TRUE(sora_table_cell(column, row).has_value());
    EXPECT_EQ(s.at("igrc").get<int>(), *sora_table_cell(column, row));
    // The column holds the reported dimension and speed, the previous one does not.
    const SoraColumn& c = kSoraColumns[static_cast<std::size_t>(column)];
    const double dim = s.at("characteristic_dimension_m"), speed = s.at("max_speed_mps");
    EXPECT_LE(dim, c.max_dimension_m);
    EXPECT_LE(speed, c.max_speed_mps);
    if (column > 0) {
      const SoraColumn& prev = kSoraColumns[static_cast<std::size_t>(column - 1)];
      EXPECT_TRUE(dim > prev.max_dimension_m || speed > prev.max_speed_mps);
    }
    // Annex F from the reported density and critical area.
    const double d_ppm2 = s.at("max_population_density_ppkm2").get<double>() * 1e-6;
    const double expected =
        1.0 - std::log10(1e-6 / (d_ppm2 * s.at("critical_area_m2").get<double>()));
    EXPECT_NEAR(s.at("raw_igrc").get<double>(), expected, 1e-9);
  }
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
  ASSERT_EQ(t.size(), 4u);  // A, B, C and around_hospital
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

TEST(EvaluateCommand, PofJsonHasTheFourEventsSummingToTheJointPerTrajectory) {
  const auto r = run_planner(
      "evaluate missions/examples/kolding_aalborg.yaml --method pof --json --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);  // stdout holds only the JSON
  EXPECT_EQ(json.at("method"), "pof");
  const auto& t = json.at("trajectories");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].at("name"), "original");
  EXPECT_EQ(t[1].at("name"), "modified");
  for (const auto& traj : t) {
    const auto& events = traj.at("events");
    double sum = 0.0;
    for (const char* e : {"ballistic", "glide", "parachute", "flyaway"}) {
      ASSERT_TRUE(events.contains(e)) << e;
      EXPECT_GT(events.at(e).get<double>(), 0.0) << e;
      sum += events.at(e).get<double>();
    }
    EXPECT_EQ(events.size(), 4u);
    // 004 3.4: the joint POF is the sum of the events (rounding only).
    const double joint = traj.at("fatalities_per_flight_hour").get<double>();
    EXPECT_NEAR(joint, sum, 1e-12 * joint);
    // Per mission is per hour times the flight's hours, and the sum of the primitives.
    const double hours = traj.at("duration_s").get<double>() / 3600.0;
    EXPECT_NEAR(traj.at("fatalities_per_mission").get<double>(), joint * hours, 1e-9 * joint);
    double primitives = 0.0;
    for (const auto& p : traj.at("primitives"))
      primitives += p.at("fatalities_per_mission").get<double>();
    EXPECT_NEAR(primitives, joint * hours, 1e-9 * joint);
    // The synthetic map is a corridor along the route: most flyaway impacts land off it.
    const double lost = traj.at("lost_mass").get<double>();
    EXPECT_GT(lost, 0.0);
    EXPECT_LT(lost, 1.0);
  }
  // 004 Table 6: the modified path lowers the joint POF.
  EXPECT_LT(t[1].at("fatalities_per_flight_hour").get<double>(),
            t[0].at("fatalities_per_flight_hour").get<double>());
}

TEST(EvaluateCommand, PofFlagsChangeTheSettingsAndThreadsDoNotChangeTheNumbers) {
  const std::string base =
      "evaluate missions/examples/kolding_aalborg.yaml --method pof --json --trajectory modified";
  const auto one = run_planner(base + " --threads 1");
  const auto two = run_planner(base + " --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.stderr_text;
  ASSERT_EQ(two.exit_code, 0) << two.stderr_text;
  const auto a = nlohmann::json::parse(one.stdout_text).at("trajectories")[0].at("events");
  const auto b = nlohmann::json::parse(two.stdout_text).at("trajectories")[0].at("events");
  EXPECT_EQ(a, b);  // per-sample slots: bit for bit
  const auto coarse = run_planner(base + " --pof-spacing flyaway=4000 --pof-cell glide=100");
  ASSERT_EQ(coarse.exit_code, 0) << coarse.stderr_text;
  const auto c = nlohmann::json::parse(coarse.stdout_text).at("trajectories")[0].at("events");
  EXPECT_NE(c.at("flyaway"), a.at("flyaway"));
  EXPECT_NE(c.at("glide"), a.at("glide"));
  EXPECT_EQ(c.at("ballistic"), a.at("ballistic"));  // untouched events are computed the same
}

TEST(EvaluateCommand, PofRefusesBadFlagsNamingThem) {
  const std::string base = "evaluate missions/examples/kolding_aalborg.yaml --method pof ";
  const auto bad_event = run_planner(base + "--pof-spacing gliding=50");
  EXPECT_EQ(bad_event.exit_code, 2);
  EXPECT_NE(bad_event.stderr_text.find("gliding"), std::string::npos) << bad_event.stderr_text;
  const auto bad_value = run_planner(base + "--pof-cell ballistic=-5");
  EXPECT_EQ(bad_value.exit_code, 2);
  EXPECT_NE(bad_value.stderr_text.find("--pof-cell"), std::string::npos) << bad_value.stderr_text;
  const auto no_equals = run_planner(base + "--pof-population-cell 250");
  EXPECT_EQ(no_equals.exit_code, 2);
  EXPECT_NE(no_equals.stderr_text.find("EVENT=VALUE"), std::string::npos);
  const auto sheltering = run_planner(base + "--sheltering fatality_001 --json");
  EXPECT_EQ(sheltering.exit_code, 2);
  EXPECT_FALSE(nlohmann::json::parse(sheltering.stdout_text).at("valid").get<bool>());
}

TEST(EvaluateCommand, PofHumanOutputNamesTheMethodAndEvents) {
  const auto r = run_planner(
      "evaluate missions/examples/kolding_aalborg.yaml --method pof --trajectory original");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("probability of fatality along the path (004)"), std::string::npos);
  for (const char* e : {"ballistic", "glide", "parachute", "flyaway"})
    EXPECT_NE(r.stdout_text.find(e), std::string::npos) << e;
}

TEST(EvaluateCommand, MapMethodIntegratesTheRiskMapWithItsEvents) {
  const auto r = run_planner(
      "evaluate missions/examples/city_center.yaml --method map --json --trajectory straight");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  EXPECT_EQ(json.at("method"), "map");
  const auto& t = json.at("trajectories").at(0);
  double sum = 0.0;
  for (const auto& [name, value] : t.at("events").items())
    sum += value.get<double>();
  const double joint = t.at("fatalities_per_flight_hour").get<double>();
  EXPECT_GT(joint, 0.0);
  EXPECT_NEAR(joint, sum, 1e-9 * joint);  // the map is the sum of the event maps (001 eq 13)
}

// A mission saved by a re-plan holds the flight before its start (flown_before): evaluate gives
// that part's risk and, for the trajectory that continues it (the planned route, from the
// mission's start), the whole flight, the figure a per-mission budget of the flight covers: the
// same as the re-plan's own whole_flight. Lattice routes only, to be short.
TEST(EvaluateCommand, ATrajectoryThatContinuesTheFlightFlownBeforeGetsTheWholeFlight) {
  TempDir dir;
  const CommandResult replan = replan_coastal_town_at_10_s(dir.path());
  ASSERT_EQ(replan.exit_code, 0) << replan.stderr_text;
  const nlohmann::json whole = nlohmann::json::parse(replan.stdout_text).at("whole_flight");
  const std::string saved = shell_quote((dir / "p2" / "plan_mission.yaml").string());
  const std::string csv = (dir / "risk.csv").string();
  const auto r = run_planner("evaluate " + saved + " --json --csv " + shell_quote(csv));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const nlohmann::json out = nlohmann::json::parse(r.stdout_text);
  // The same evaluator on the same primitives (saved exactly): equal to rounding of the sums.
  const double flown = whole.at("flown_fatalities_per_mission").get<double>();
  ASSERT_GT(flown, 0.0);
  EXPECT_NEAR(out.at("flown_before").at("fatalities_per_mission").get<double>(), flown,
              1e-12 * flown);
  EXPECT_NEAR(out.at("flown_before").at("duration_s").get<double>(),
              whole.at("flown_s").get<double>(), 1e-9);
  std::vector<std::string> continuing;
  for (const nlohmann::json& t : out.at("trajectories")) {
    const nlohmann::json& w = t.at("whole_flight");
    const std::string name = t.at("name").get<std::string>();
    // The new route and the rest of the old one start at the mission's start; A, B, C and the
    // first plan's route (kept as "planned (earlier)") elsewhere.
    if (name != "planned" && name != "planned from 10 s") {
      EXPECT_TRUE(w.is_null()) << name;
      continue;
    }
    ASSERT_FALSE(w.is_null()) << name;  // from the mission's start
    continuing.push_back(name);
    const double risk = w.at("fatalities_per_mission").get<double>();
    EXPECT_NEAR(risk, flown + t.at("fatalities_per_mission").get<double>(), 1e-12 * risk);
    if (name != "planned")
      continue;
    EXPECT_NEAR(risk, whole.at("fatalities_per_mission").get<double>(), 1e-12 * risk);
    EXPECT_NEAR(w.at("duration_s").get<double>(), whole.at("duration_s").get<double>(), 1e-9);
    EXPECT_NEAR(w.at("fatalities_per_flight_hour").get<double>(),
                whole.at("fatalities_per_flight_hour").get<double>(), 1e-12 * risk * 3600.0);
  }
  EXPECT_EQ(continuing, (std::vector<std::string>{"planned", "planned from 10 s"}));
  EXPECT_NE(read_text(csv).find("planned,dla,whole_flight,"), std::string::npos);
  const auto human = run_planner("evaluate " + saved + " --trajectory planned");
  ASSERT_EQ(human.exit_code, 0) << human.stderr_text;
  EXPECT_NE(human.stdout_text.find("whole flight: "), std::string::npos) << human.stdout_text;
  // A mission whose flight begins at its start has neither.
  const auto plain = run_planner("evaluate missions/examples/coastal_town.yaml --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.stderr_text;
  const nlohmann::json p = nlohmann::json::parse(plain.stdout_text);
  EXPECT_TRUE(p.at("flown_before").is_null());
  for (const nlohmann::json& t : p.at("trajectories"))
    EXPECT_TRUE(t.at("whole_flight").is_null()) << t.at("name");
}

}  // namespace
}  // namespace riskplan::test
