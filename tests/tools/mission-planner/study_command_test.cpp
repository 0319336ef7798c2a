// End-to-end tests of `mission-planner study`: rows per combination, the direction of the DLA's
// altitude dependence, thread-count independence and refusal of bad --vary text.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

const std::string kCoastal = "missions/examples/coastal_town.yaml";
// 000's three routes (the example also holds around_hospital, the planner's baseline).
const std::string kRoutesABC = " --trajectory A --trajectory B --trajectory C";

nlohmann::json run_json(const std::string& args, int expected_exit = 0) {
  const CommandResult r = run_planner("study " + args + " --json --quiet");
  EXPECT_EQ(r.exit_code, expected_exit) << r.stderr_text;
  return nlohmann::json::parse(r.stdout_text);
}

// Rows of one event ("total") keyed by the given fields.
std::vector<nlohmann::json> totals(const nlohmann::json& out) {
  std::vector<nlohmann::json> rows;
  for (const auto& row : out.at("rows"))
    if (row.at("event") == "total")
      rows.push_back(row);
  return rows;
}

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');)
      fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

TEST(StudyCommand, AltitudeStudyWritesOneCsvRowPerValueAndMethodAndTheCharts) {
  TempDir dir;
  const CommandResult r = run_planner(
      "study " + kCoastal + " --vary altitude_m=30:120:30 --method dla,sif " +
      "--trajectory C --samples 400 --quiet --cache-dir " + shell_quote((dir / "cache").string()) +
      " --out " + shell_quote((dir / "out").string()));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto csv = read_csv(dir / "out" / "study.csv");
  ASSERT_FALSE(csv.empty());
  const std::vector<std::string> header = csv[0];
  ASSERT_GE(header.size(), 6u);
  EXPECT_EQ(header[0], "vehicle");
  EXPECT_EQ(header[1], "altitude_m");
  EXPECT_EQ(header[3], "method");
  EXPECT_EQ(header[4], "event");
  std::map<std::pair<std::string, std::string>, int> seen;  // (altitude, method) -> total rows
  for (std::size_t i = 1; i < csv.size(); ++i) {
    ASSERT_GE(csv[i].size(), 8u) << "row " << i;
    if (csv[i][4] == "total")
      ++seen[{csv[i][1], csv[i][3]}];
  }
  EXPECT_EQ(seen.size(), 8u);  // 4 altitudes x 2 methods
  for (const std::string alt : {"30", "60", "90", "120"})
    for (const std::string method : {"dla", "sif"})
      EXPECT_EQ((seen[{alt, method}]), 1) << alt << " " << method;
  // One chart per method and event, each a PNG file.
  for (const std::string name : {"risk_dla_total.png", "risk_sif_total.png"}) {
    std::ifstream png(dir / "out" / name, std::ios::binary);
    char magic[8] = {};
    png.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << name;
  }
}

// 000's DLA: the lethal strip is the stadium a falling vehicle sweeps through a person's height
// h_p over its last segment, d = h_p / tan(gamma), with gamma the impact angle below the
// horizontal. A drag-free fall from higher up hits more steeply (tan gamma = sqrt(2 g h) / V),
// so d and with it the lethal area A_l = sqrt7 (b + 2 r_p + d) x sqrt7 (b + 2 r_p) shrink as the
// altitude grows: the DLA risk per flight hour FALLS with altitude. (A longer footprint with
// altitude would be a glide model's ground distance h / tan(gamma_glide), which is not what the
// DLA measures.) The corridor also shifts ahead by the fall distance V sqrt(2 h / g) over the
// coastal town's density; on all three routes the shrinking area wins.
TEST(StudyCommand, CoastalDlaRiskFallsWithAltitudeAsTheImpactSteepens) {
  const auto out =
      run_json(kCoastal + kRoutesABC + " --vary altitude_m=30:120:30 --method dla --threads 2");
  std::map<std::string, std::vector<double>> by_route;
  for (const auto& row : totals(out))
    by_route[row.at("trajectory")].push_back(row.at("fatalities_per_flight_hour"));
  ASSERT_EQ(by_route.size(), 3u);
  for (const auto& [route, risk] : by_route) {
    ASSERT_EQ(risk.size(), 4u) << route;
    for (std::size_t i = 1; i < risk.size(); ++i)
      EXPECT_LT(risk[i], risk[i - 1]) << "route " << route << " at step " << i;
  }
}

// Over uniform density the DLA risk is p_F rho A_l per unit time, so the ratio between two
// altitudes is the ratio of the lethal lengths b + 2 r_p + d(h), d = h_p / tan(gamma(h)).
TEST(StudyCommand, UniformDensityRiskFollowsTheLethalLength) {
  TempDir dir;
  std::string grid = "ncols 40\nnrows 40\nxllcorner -1000\nyllcorner -1000\ncellsize 50\n";
  for (int r = 0; r < 40; ++r) {
    for (int c = 0; c < 40; ++c)
      grid += c ? " 20" : "20";
    grid += "\n";
  }
  write_text(dir / "population.asc", grid);
  write_text(dir / "uniform.yaml",
             "format: riskplan-mission/1\nname: Uniform\n"
             "reference: {lat_deg: 40, lon_deg: 18, alt_m: 0}\nvehicle: Talon\n"
             "layers:\n  crs: local\n"
             "  population: {file: population.asc, units: people_per_hectare}\n"
             "wind: {from_deg: 0, speed_mps: 0}\n"
             "failure_rates_per_h: {ballistic: 0.005, glide: 0.005, parachute: 0.01, "
             "flyaway: 0.004}\n"
             "start: {north_m: -200, east_m: 0, altitude_m: 50, heading_deg: 0}\n"
             "altitude_limits: {min_agl_m: 10, max_agl_m: 200}\n"
             "trajectories:\n  - name: S\n"
             "    start: {north_m: -200, east_m: 0, altitude_m: 50, heading_deg: 0}\n"
             "    primitives:\n"
             "      - {airspeed_mps: 20, climb_rate_mps: 0, turn_rate_deg_s: 0, duration_s: 20}\n");
  const auto out = run_json(shell_quote((dir / "uniform.yaml").string()) +
                            " --vary altitude_m=20,80,180 --method dla --sheltering none");
  const auto rows = totals(out);
  ASSERT_EQ(rows.size(), 3u);
  // 000 symbols with this project's values: b = Talon span, r_p = 0.3 m, h_p = 1.8 m
  // (dla_corridor.hpp PersonSize), V = 20 m/s, g = 9.80665 m/s^2.
  const double b = 1.718, r_p = 0.3, h_p = 1.8, V = 20.0, g = 9.80665;
  auto lethal_length = [&](double h) { return b + 2 * r_p + h_p / (std::sqrt(2 * g * h) / V); };
  const double r20 = rows[0].at("fatalities_per_flight_hour");
  for (std::size_t i = 1; i < 3; ++i) {
    const double h = rows[i].at("altitude_m");
    const double ratio = rows[i].at("fatalities_per_flight_hour").get<double>() / r20;
    // Uniform density and a straight level track: sum A_c t_e = A_l dt holds exactly
    // (dla_corridor.hpp), so only rounding separates the ratios.
    EXPECT_NEAR(ratio, lethal_length(h) / lethal_length(20.0), 1e-9) << "h = " << h;
  }
}

TEST(StudyCommand, ThreadCountDoesNotChangeTheResults) {
  TempDir dir;
  const std::string args = kCoastal + kRoutesABC +
                           " --vary altitude_m=40:100:20 --vary airspeed_mps=16,22 "
                           "--method dla,sif --samples 400 --cache-dir " +
                           shell_quote((dir / "cache").string());
  const auto one = run_json(args + " --threads 1");
  const auto three = run_json(args + " --threads 3");
  ASSERT_EQ(one.at("rows").size(), 4u * 2 * 3 * 2 * 2);  // alt x speed x routes x methods x events
  EXPECT_EQ(one.at("rows"), three.at("rows"));
}

// The risk map of 001 is computed for a flight altitude, so the study rebuilds it per value:
// from higher up the impact PDFs spread wider (longer falls and glides) and the map changes.
TEST(StudyCommand, RiskMapIsRebuiltAtEveryStudiedAltitudeOnAnyThreadCount) {
  const std::string args = kCoastal + " --vary altitude_m=40,100 --trajectory C --method map";
  const auto one = run_json(args + " --threads 1");
  const auto two = run_json(args + " --threads 2");
  EXPECT_EQ(one.at("rows"), two.at("rows"));
  const auto rows = totals(one);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("error"), "");
  EXPECT_NE(rows[0].at("fatalities_per_flight_hour"), rows[1].at("fatalities_per_flight_hour"));
}

TEST(StudyCommand, TwoParametersAndVehiclesMakeTheFullGrid) {
  const auto out = run_json(kCoastal +
                            " --vary altitude_m=40,60 --vary wind_speed_mps=0,8 --vehicle Talon "
                            "--vehicle Disco --trajectory A --method dla");
  const auto rows = totals(out);
  ASSERT_EQ(rows.size(), 2u * 2 * 2);  // vehicles x altitudes x winds
  std::set<std::string> vehicles;
  std::map<std::tuple<std::string, double>, std::set<double>> risk_by_wind;
  for (const auto& row : rows) {
    for (const char* key : {"vehicle", "altitude_m", "wind_speed_mps", "trajectory", "method",
                            "event", "fatalities_per_flight_hour", "fatalities_per_mission",
                            "duration_s", "feasible", "infeasible_reason", "error"})
      EXPECT_TRUE(row.contains(key)) << key;
    vehicles.insert(row.at("vehicle"));
    risk_by_wind[{row.at("vehicle"), row.at("altitude_m")}].insert(
        row.at("fatalities_per_flight_hour").get<double>());
  }
  EXPECT_EQ(vehicles, (std::set<std::string>{"Talon", "Disco"}));
  // 000's DLA ignores the mean wind: both wind speeds give the same risk.
  for (const auto& [key, values] : risk_by_wind)
    EXPECT_EQ(values.size(), 1u) << std::get<0>(key) << " at " << std::get<1>(key) << " m";
}

// The airspeed keeps the route: flying it at 10 m/s instead of 20 m/s takes twice as long.
TEST(StudyCommand, AirspeedStudyFliesTheSameTrackAtTheNewSpeed) {
  const auto out = run_json(kCoastal + " --vary airspeed_mps=10,20 --trajectory A --method dla");
  const auto rows = totals(out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[0].at("duration_s").get<double>(), 2.0 * rows[1].at("duration_s").get<double>(),
              1e-9);  // durations are exact quotients of the given ones
  EXPECT_NEAR(rows[1].at("duration_s").get<double>(), 40.0, 1e-9);
}

TEST(StudyCommand, BadVaryTextExitsWithTwoNamingTheValue) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"altitude_m=30:abc:10", "abc"},
      {"height=30:150:10", "height"},
      {"altitude_m=30:150:0", "altitude_m=30:150:0"},
      {"altitude_m=150:30:10", "altitude_m=150:30:10"},
      {"altitude_m", "altitude_m"},
      {"airspeed_mps=-5,10", "-5"},
      {"altitude_m=30:150", "30:150"}};
  for (const auto& [vary, fragment] : cases) {
    const CommandResult r = run_planner("study " + kCoastal + " --vary " + shell_quote(vary));
    EXPECT_EQ(r.exit_code, 2) << vary;
    EXPECT_NE(r.stderr_text.find(fragment), std::string::npos) << vary << ": " << r.stderr_text;
  }
  const CommandResult unknown =
      run_planner("study " + kCoastal + " --vary altitude_m=50 --vehicle 'No Such Drone'");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.stderr_text.find("No Such Drone"), std::string::npos) << unknown.stderr_text;
  const CommandResult method =
      run_planner("study " + kCoastal + " --vary altitude_m=50 --method dla,nope");
  EXPECT_EQ(method.exit_code, 2);
  EXPECT_NE(method.stderr_text.find("nope"), std::string::npos) << method.stderr_text;
}

TEST(StudyCommand, JsonBadInputIsOneObjectWithTheError) {
  const CommandResult r = run_planner("study " + kCoastal + " --vary altitude_m=1:2:x --json");
  EXPECT_EQ(r.exit_code, 2);
  const auto out = nlohmann::json::parse(r.stdout_text);
  EXPECT_EQ(out.at("valid"), false);
  EXPECT_NE(out.at("error").get<std::string>().find("x"), std::string::npos);
}

// A combination the model cannot evaluate (a flyaway in wind faster than the Talon's 18 m/s
// cruise) is a row not evaluated: exit 1, and in JSON its figures are null beside its error.
// Before, their NaN made the whole JSON output a refusal (exit 2).
TEST(StudyCommand, JsonRowsNotEvaluatedHaveNullFiguresAndTheirError) {
  const nlohmann::json out =
      run_json(kCoastal + " --vary wind_speed_mps=0,25 --method pof --trajectory A", 1);
  EXPECT_EQ(out.at("rows_not_evaluated"), 1);
  std::size_t evaluated = 0;
  for (const nlohmann::json& row : out.at("rows")) {
    if (row.at("wind_speed_mps").get<double>() == 0.0) {
      ++evaluated;
      EXPECT_EQ(row.at("error"), "");
      EXPECT_TRUE(row.at("fatalities_per_mission").is_number());
      EXPECT_TRUE(row.at("duration_s").is_number());
      continue;
    }
    EXPECT_NE(row.at("error").get<std::string>().find("wind"), std::string::npos) << row;
    for (const char* key : {"fatalities_per_flight_hour", "fatalities_per_mission", "duration_s"})
      EXPECT_TRUE(row.at(key).is_null()) << key;
  }
  EXPECT_EQ(evaluated, 5u);  // the total and the four events
}

}  // namespace
}  // namespace riskplan::test
