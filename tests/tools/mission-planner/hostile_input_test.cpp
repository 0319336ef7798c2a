// The hostile-input table (issue 13 part 7): each case feeds mission-planner one bad mission key,
// layer file, vector file, option, imported route or output path, and checks the exit code (no
// signal, no abort), that the message names the file, key or option and the value, and that
// every file in the case's folder (the mission, its layers, routes) is byte-identical afterwards.
//
// Cases whose fix came from another branch carry `needs` = that branch (safe-cli, now merged);
// every case runs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cli_test_support.hpp"
#include "riskplan_test/hostile.hpp"

namespace riskplan::test {
namespace {

using ::testing::HasSubstr;

struct HostileCase {
  std::string label;     // test name
  std::string from, to;  // one replacement in the copied coastal_town.yaml ("" : none)
  std::map<std::string, std::string> files;   // extra files in the case folder: name -> content
  std::map<std::string, std::string> copies;  // files copied in the case folder: new -> existing
  std::string args;                           // mission-planner arguments; {dir} is the case folder
  int exit_code = 2;                          // expected exit code
  std::vector<std::string> fragments;         // each must appear in stderr
  std::string needs;  // branch holding the fix, until merged ("" : this branch)
};

void PrintTo(const HostileCase& c, std::ostream* os) {
  *os << c.label;
}

std::string substituted(std::string text, const std::string& dir) {
  for (auto at = text.find("{dir}"); at != std::string::npos; at = text.find("{dir}"))
    text.replace(at, 5, dir);
  return text;
}

// ---- the table ---------------------------------------------------------------------------------

// A mission key replaced by a bad value, checked by `check`.
HostileCase key_case(const std::string& label, const std::string& from, const std::string& to,
                     std::vector<std::string> fragments) {
  HostileCase c;
  c.label = "mission_" + label;
  c.from = from;
  c.to = to;
  c.args = "check {dir}/mission.yaml";
  c.fragments = std::move(fragments);
  c.fragments.push_back("mission.yaml");
  return c;
}

void add_mission_cases(std::vector<HostileCase>& out) {
  struct Key {
    const char* label;
    const char* from;
    const char* key;
    const char* value_template;  // "%" is replaced by each bad value
  };
  const std::vector<Key> keys = {
      {"wind_speed", "speed_mps: 5,", "wind.speed_mps", "speed_mps: %,"},
      {"wind_std", "speed_std_mps: 1.5", "wind.speed_std_mps", "speed_std_mps: %"},
      {"wind_from", "from_deg: 90,", "wind.from_deg", "from_deg: %,"},
      {"wind_from_std", "from_std_deg: 15", "wind.from_std_deg", "from_std_deg: %"},
      {"rate_ballistic", "ballistic: 0.005", "failure_rates_per_h.ballistic", "ballistic: %"},
      {"rate_glide", "glide: 0.005", "failure_rates_per_h.glide", "glide: %"},
      {"rate_parachute", "parachute: 0.01", "failure_rates_per_h.parachute", "parachute: %"},
      {"rate_flyaway", "flyaway: 0.004", "failure_rates_per_h.flyaway", "flyaway: %"},
      {"start_altitude", "east_m: 120, altitude_m: 50", "start.altitude_m",
       "east_m: 120, altitude_m: %"},
      {"start_north", "start: {north_m: 100", "start.north_m", "start: {north_m: %"},
      {"reference_alt", "alt_m: 0}", "reference.alt_m", "alt_m: %}"},
      {"reference_lat", "lat_deg: 40.14", "reference.lat_deg", "lat_deg: %"},
      {"max_agl", "max_agl_m: 120", "altitude_limits.max_agl_m", "max_agl_m: %"},
      {"goal_tolerance", "position_tolerance_m: 25", "goal.position_tolerance_m",
       "position_tolerance_m: %"},
      {"primitive_airspeed",
       "{airspeed_mps: 20, climb_rate_mps: 0, turn_rate_deg_s: 0, duration_s: 25}",
       "trajectories[0].primitives[0].airspeed_mps",
       "{airspeed_mps: %, climb_rate_mps: 0, turn_rate_deg_s: 0, duration_s: 25}"},
      {"primitive_duration", "turn_rate_deg_s: 0, duration_s: 25}",
       "trajectories[0].primitives[0].duration_s", "turn_rate_deg_s: 0, duration_s: %}"},
      {"primitive_climb", "climb_rate_mps: 0, turn_rate_deg_s: 0, duration_s: 25}",
       "trajectories[0].primitives[0].climb_rate_mps",
       "climb_rate_mps: %, turn_rate_deg_s: 0, duration_s: 25}"},
      {"waypoint_airspeed", "    airspeed_mps: 20\n", "trajectories[1].airspeed_mps",
       "    airspeed_mps: %\n"},
  };
  // Values no physical input takes: beyond every range, non-finite, or a number written as text.
  const std::vector<std::pair<const char*, const char*>> values = {{"huge", "1e308"},
                                                                   {"nan", ".nan"},
                                                                   {"inf", ".inf"},
                                                                   {"quoted", "\"25\""},
                                                                   {"negative_huge", "-1e300"}};
  for (const Key& k : keys) {
    for (const auto& [name, value] : values) {
      std::string to = k.value_template;
      to.replace(to.find('%'), 1, value);
      std::string shown = value;
      if (shown == "\"25\"")
        shown = "'25'";
      out.push_back(key_case(std::string(k.label) + "_" + name, k.from, to, {k.key, shown}));
    }
  }
  // Vehicle overrides: every range of the vehicle keys.
  const std::vector<std::tuple<const char*, const char*, const char*>> vehicle = {
      {"mass", "mass_kg: 1e308", "(0, 10000] kg"},
      {"mass_zero", "mass_kg: 0", "(0, 10000] kg"},
      {"power", "max_power_w: 1e300", "(0, 100000000] W"},
      {"cruise", "cruise_speed_mps: 1e20", "(0, 300] m/s"},
      {"endurance", "endurance_s: 1e300", "[0, 1000000] s"},
      {"frontal_area", "descent: {frontal_area_m2: 1e300}", "(0, 1000] m^2"},
      {"drag", "descent: {ballistic_drag_coef: 1e300}", "[0, 10]"},
      {"drag_std", "descent: {ballistic_drag_coef: {mean: 0.7, std: 1e9}}", "[0, 10]"},
      {"glide_ratio", "descent: {glide_ratio: {min: 5, max: 1e9}}", "[0, 100]"},
      {"parachute_area", "descent: {parachute_area_m2: -1}", "[0, 1000] m^2"},
      {"deploy_delay", "descent: {parachute_deploy_delay_s: 1e9}", "[0, 1000] s"},
      {"radius", "descent: {characteristic_radius_m: 1e300}", "(0, 1000] m"},
      {"wing_area", "fixed_wing: {wing_area_m2: 1e300}", "(0, 1000] m^2"},
      {"cl_max", "fixed_wing: {cl_max: 1e300}", "(0, 10]"},
      {"load_factor", "fixed_wing: {load_factor_max: 0.5}", "[1, 20]"},
      {"quoted_mass", "mass_kg: \"3.75\"", "quoted text '3.75'"},
  };
  for (const auto& [name, override_text, range] : vehicle) {
    out.push_back(
        key_case(std::string("vehicle_") + name, "vehicle: Talon",
                 "vehicle: {catalogue: Talon, override: {" + std::string(override_text) + "}}",
                 {"vehicle.override", range}));
  }
  // Settings.
  const std::vector<std::tuple<const char*, const char*, const char*, const char*>> settings = {
      {"lambda", "planning: {lambda_per_s: 1e308}", "planning.lambda_per_s", "[0, 1000] per s"},
      {"lambda_negative", "planning: {lambda_per_s: -1}", "planning.lambda_per_s", "'-1'"},
      {"budget", "planning: {risk_budget_per_h: 1e300}", "planning.risk_budget_per_h", "1e300"},
      {"spacing", "planning: {lattice_spacing_m: 1e300}", "planning.lattice_spacing_m", "1e300"},
      {"airspeeds", "planning: {airspeeds_mps: [20, 1e300]}", "planning.airspeeds_mps[1]", "1e300"},
      {"layers", "planning: {altitude_layers_m: [50, 1e300]}", "planning.altitude_layers_m[1]",
       "1e300"},
      {"headings", "planning: {headings: 7}", "planning.headings", "4, 8 or 16"},
      {"clearance", "planning: {terrain_clearance_m: 1e300}", "planning.terrain_clearance_m",
       "1e300"},
      {"map_cell", "risk_map: {cell_m: 1e300}", "risk_map.cell_m", "1e300"},
      {"map_threshold", "risk_map: {threshold_per_h: 1e300}", "risk_map.threshold_per_h", "1e300"},
      {"map_altitude", "risk_map: {altitude_m: {mean: 50, std: 1e300}}", "risk_map.altitude_m",
       "1e300"},
      {"map_airspeed", "risk_map: {airspeed_mps: 1e300}", "risk_map.airspeed_mps", "1e300"},
      {"memory_zero", "memory: {max_gb: 0}", "memory.max_gb", "'0'"},
      {"memory_huge", "memory: {max_gb: 1e300}", "memory.max_gb", "1e300"},
      {"memory_text", "memory: {max_gb: lots}", "memory.max_gb", "'lots'"},
      {"memory_key", "memory: {max_mb: 1}", "memory.max_mb", "max_gb"},
      {"seed_negative", "seed: -1", "seed", "'-1'"},
      {"seed_quoted", "seed: \"42\"", "seed", "'42'"},
      {"seed_huge", "seed: 18446744073709551616", "seed", "18446744073709551616"},
  };
  for (const auto& [name, text, key, detail] : settings) {
    out.push_back(key_case(std::string("setting_") + name, "seed: 42", text, {key, detail}));
  }
  // Documents that are not missions.
  out.push_back(key_case("format", "riskplan-mission/1", "riskplan-mission/9", {"format", "9"}));
  out.push_back(key_case("unknown_key", "seed: 42", "sead: 42", {"sead", "seed"}));
  out.push_back(key_case("alias_bomb", "seed: 42",
                         "a: &a [x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a]\n"
                         "c: &c [*b, *b, *b, *b, *b, *b, *b, *b]\nseed: 42",
                         {"unknown key 'a'"}));
  HostileCase dev_zero;
  dev_zero.label = "mission_dev_zero";
  dev_zero.args = "check /dev/zero";
  dev_zero.fragments = {"/dev/zero", "not a regular file"};
  out.push_back(dev_zero);
  HostileCase folder;
  folder.label = "mission_is_a_folder";
  folder.args = "check {dir}/data";
  folder.fragments = {"data", "folder"};
  out.push_back(folder);
  HostileCase missing;
  missing.label = "mission_missing";
  missing.args = "check {dir}/nowhere.yaml";
  missing.fragments = {"nowhere.yaml"};
  out.push_back(missing);
  HostileCase fifo;
  fifo.label = "mission_fifo";
  fifo.args = "check {dir}/fifo";  // made by the test body (mkfifo) before the run
  fifo.fragments = {"fifo", "not a regular file"};
  out.push_back(fifo);
}

// A layer file replaced by hostile bytes.
HostileCase layer_case(const std::string& label, const std::string& layer_line_from,
                       const std::string& layer_line_to, const std::string& file,
                       const std::string& content, std::vector<std::string> fragments,
                       const std::string& needs = "") {
  HostileCase c;
  c.label = label;
  c.from = layer_line_from;
  c.to = layer_line_to;
  c.files = {{file, content}};
  c.args = "check {dir}/mission.yaml";
  c.fragments = std::move(fragments);
  c.fragments.push_back(file);
  c.needs = needs;
  return c;
}

HostileCase population_case(const std::string& label, const std::string& file,
                            const std::string& content, std::vector<std::string> fragments,
                            const std::string& units = "people_per_hectare",
                            const std::string& needs = "") {
  return layer_case("raster_" + label,
                    "population: {file: data/population.asc, units: people_per_hectare}",
                    "population: {file: " + file + ", units: " + units + "}", file, content,
                    std::move(fragments), needs);
}

std::string asc(const std::string& header, const std::string& body) {
  return header + body;
}

void add_raster_cases(std::vector<HostileCase>& out) {
  const std::string h2 = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 500\n";
  out.push_back(
      population_case("asc_claims_1e10_cells", "big.asc",
                      asc("ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n",
                          [] {
                            std::string values;  // 100 values where the header promises 1e10
                            for (int i = 0; i < 100; ++i)
                              values += "1 ";
                            return values + "\n";
                          }()),
                      {"big.asc", "GB"}));
  out.push_back(population_case("asc_too_few_values", "few.asc", asc(h2, "1 2 3\n"), {"few.asc"}));
  out.push_back(
      population_case("asc_too_many_values", "many.asc", asc(h2, "1 2\n3 4\n5\n"), {"many.asc"}));
  out.push_back(population_case("asc_text_value", "text.asc", asc(h2, "1 x\n3 4\n"), {"'x'"}));
  out.push_back(population_case("asc_nan_value", "nan.asc", asc(h2, "1 nan\n3 4\n"), {"nan.asc"}));
  out.push_back(population_case("asc_inf_value", "inf.asc", asc(h2, "1 inf\n3 4\n"), {"inf.asc"}));
  out.push_back(population_case("asc_huge_value", "huge.asc", asc(h2, "1 1e308\n3 4\n"),
                                {"4e+302", "[0, 100] people/m^2"}, "people_per_cell"));
  out.push_back(population_case("asc_two_huge_values", "huge2.asc", asc(h2, "1e308 1e308\n3 4\n"),
                                {"row 0, col 0", "4e+302"}, "people_per_cell"));
  out.push_back(
      population_case("asc_negative_value", "neg.asc", asc(h2, "1 -5\n3 4\n"), {"neg.asc"}));
  out.push_back(population_case(
      "asc_negative_cols", "negc.asc",
      asc("ncols -2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 500\n", "1 2\n3 4\n"),
      {"-2 x 2"}));
  out.push_back(population_case(
      "asc_fraction_rows", "fr.asc",
      asc("ncols 2\nnrows 2.5\nxllcorner 0\nyllcorner 0\ncellsize 500\n", "1 2\n3 4\n"),
      {"nrows"}));
  out.push_back(population_case(
      "asc_zero_cell", "zc.asc",
      asc("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0\n", "1 2\n3 4\n"), {"zc.asc"}));
  out.push_back(population_case("asc_no_header", "nh.asc", "1 2\n3 4\n", {"nh.asc"}));
  out.push_back(population_case("asc_empty", "empty.asc", "", {"empty.asc"}));
  out.push_back(
      population_case("asc_binary", "bin.asc", std::string("\x00\xff\x01\x02", 4), {"bin.asc"}));
  out.push_back(population_case("asc_unknown_key", "uk.asc",
                                asc("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 500\n"
                                    "rotation 5\n",
                                    "1 2\n3 4\n"),
                                {"rotation"}));
  const std::string csv_head = "east_m,north_m,value\n";
  std::string diagonal = csv_head;
  for (int i = 0; i < 20000; ++i)
    diagonal += std::to_string(i) + "," + std::to_string(i) + ",1\n";
  out.push_back(population_case("csv_sparse_diagonal_4e8_cells", "diag.csv", diagonal,
                                {"no value for the cell"}));
  out.push_back(population_case("csv_bad_header", "bh.csv", "x,y,z\n0,0,1\n", {"header"}));
  out.push_back(population_case("csv_text_value", "tv.csv", csv_head + "0,0,1\n10,0,x\n", {"'x'"}));
  out.push_back(population_case("csv_two_fields", "tf.csv", csv_head + "0,0\n", {"3 fields"}));
  out.push_back(population_case("csv_irregular", "ir.csv", csv_head + "0,0,1\n10,0,1\n25,0,1\n",
                                {"regular spacing"}));
  out.push_back(population_case("csv_duplicate", "dup.csv",
                                csv_head + "0,0,1\n10,0,1\n0,0,2\n10,10,1\n0,10,1\n",
                                {"repeats line"}));
  out.push_back(population_case("csv_inf_coordinate", "ic.csv", csv_head + "inf,0,1\n10,0,1\n",
                                {"bad coordinates"}));
  out.push_back(population_case("csv_huge_value", "hv.csv",
                                csv_head + "0,0,1e308\n10,0,1\n0,10,1\n10,10,1\n",
                                {"[0, 100] people/m^2"}, "people_per_cell"));
  out.push_back(population_case("csv_empty", "e.csv", "", {"empty"}));
  out.push_back(population_case("tif_garbage", "g.tif", "II*\0garbage", {"g.tif"}));
  out.push_back(population_case("tif_empty", "e.tif", "", {"e.tif"}));
  out.push_back(population_case("tif_text", "t.tif", "not a tiff at all\n", {"t.tif"}));
  out.push_back(layer_case("raster_sheltering_out_of_range",
                           "sheltering: {file: data/sheltering.asc}", "sheltering: {file: s.asc}",
                           "s.asc",
                           asc("ncols 10\nnrows 10\nxllcorner 0\nyllcorner 0\ncellsize 100\n",
                               [] {
                                 std::string b;
                                 for (int r = 0; r < 10; ++r)
                                   b += "11 11 11 11 11 11 11 11 11 11\n";
                                 return b;
                               }()),
                           {"layers.sheltering", "holds 11", "[0, 10]"}));
  out.push_back(layer_case("raster_terrain_huge", "terrain: {file: data/terrain.asc}",
                           "terrain: {file: t.asc}", "t.asc",
                           asc("ncols 10\nnrows 10\nxllcorner 0\nyllcorner 0\ncellsize 100\n",
                               [] {
                                 std::string b;
                                 for (int r = 0; r < 10; ++r)
                                   b += "1e300 0 0 0 0 0 0 0 0 0\n";
                                 return b;
                               }()),
                           {"[-1000, 10000] m"}));
  out.push_back(layer_case(
      "raster_grid_mismatch", "terrain: {file: data/terrain.asc}", "terrain: {file: t.asc}",
      "t.asc", asc("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 500\n", "0 0\n0 0\n"),
      {"does not match the grid"}));
}

HostileCase no_fly_case(const std::string& label, const std::string& file,
                        const std::string& content, std::vector<std::string> fragments) {
  return layer_case("vector_" + label, "no_fly: {file: data/no_fly.geojson}",
                    "no_fly: {file: " + file + "}", file, content, std::move(fragments));
}

void add_vector_cases(std::vector<HostileCase>& out) {
  out.push_back(no_fly_case("geojson_empty", "e.geojson", "", {"e.geojson"}));
  out.push_back(no_fly_case("geojson_not_json", "n.geojson", "{{{", {"n.geojson"}));
  out.push_back(no_fly_case("geojson_point", "p.geojson",
                            R"({"type":"Point","coordinates":[18.48,40.14]})", {"p.geojson"}));
  out.push_back(no_fly_case("geojson_two_point_ring", "r.geojson",
                            R"({"type":"Polygon","coordinates":[[[18.48,40.14],[18.49,40.14]]]})",
                            {"r.geojson"}));
  out.push_back(no_fly_case(
      "geojson_huge_coordinate", "h.geojson",
      R"({"type":"Polygon","coordinates":[[[1e308,40.14],[18.49,40.14],[18.49,40.15],[1e308,40.14]]]})",
      {"h.geojson"}));
  out.push_back(
      no_fly_case("geojson_nan", "nan.geojson",
                  R"({"type":"Polygon","coordinates":[[[NaN,40],[18,40],[18,41],[NaN,40]]]})",
                  {"nan.geojson"}));
  out.push_back(no_fly_case("kml_garbage", "g.kml", "<kml><Placemark>", {"g.kml"}));
  out.push_back(no_fly_case("kml_empty", "e.kml", "", {"e.kml"}));
  out.push_back(no_fly_case("kml_line", "l.kml",
                            "<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Placemark><LineString>"
                            "<coordinates>18.48,40.14 18.49,40.15</coordinates></LineString>"
                            "</Placemark></kml>",
                            {"l.kml"}));
  out.push_back(no_fly_case("shp_garbage", "g.shp", "garbage", {"g.shp"}));
  out.push_back(no_fly_case("shp_empty", "e.shp", "", {"e.shp"}));
  out.push_back(no_fly_case("gpkg_garbage", "g.gpkg", "SQLite format 3\0garbage", {"g.gpkg"}));
  out.push_back(no_fly_case("unknown_extension", "n.xyz", "x", {"unsupported file type"}));
  HostileCase obstacles = layer_case(
      "vector_obstacles_without_field", "no_fly: {file: data/no_fly.geojson}",
      "obstacles: {file: o.geojson}", "o.geojson",
      R"({"type":"Polygon","coordinates":[[[18.48,40.14],[18.49,40.14],[18.49,40.15],[18.48,40.14]]]})",
      {"value_field"});
  out.push_back(obstacles);
  out.push_back(layer_case(
      "vector_obstacles_text_height", "no_fly: {file: data/no_fly.geojson}",
      "obstacles: {file: o.geojson, value_field: h}", "o.geojson",
      R"({"type":"Feature","properties":{"h":"tall"},"geometry":{"type":"Polygon","coordinates":[[[18.48,40.14],[18.49,40.14],[18.49,40.15],[18.48,40.14]]]}})",
      {"o.geojson"}));
}

// A command-line option with a bad value.
HostileCase option_case(const std::string& label, const std::string& args,
                        std::vector<std::string> fragments, const std::string& needs = "") {
  HostileCase c;
  c.label = "option_" + label;
  c.args = args;
  c.fragments = std::move(fragments);
  c.needs = needs;
  return c;
}

void add_option_cases(std::vector<HostileCase>& out) {
  const std::string descent = "descent ballistic --vehicle Talon --altitude-m 100 ";
  const std::vector<std::pair<const char*, const char*>> options = {
      {"--mass-kg", "ballistic"},
      {"--frontal-area-m2", "ballistic"},
      {"--altitude-m", "ballistic"},
      {"--vx-mps", "ballistic"},
      {"--vy-mps", "ballistic"},
      {"--drag-coef", "ballistic"},
      {"--wind-speed-mps", "ballistic"},
      {"--heading-deg", "ballistic"},
      {"--wind-from-deg", "ballistic"},
      {"--glide-ratio", "glide"},
      {"--glide-speed-mps", "glide"},
      {"--parachute-area-m2", "parachute"},
      {"--parachute-drag-coef", "parachute"},
      {"--deploy-delay-s", "parachute"},
      {"--cruise-speed-mps", "flyaway"},
      {"--max-range-m", "flyaway"},
      {"--flyaway-beta", "flyaway"},
      {"--sigma-va-m", "flyaway"},
      {"--air-density-kgpm3", "ballistic"},
      {"--gravity-mps2", "ballistic"},
  };
  for (const auto& [name, model] : options) {
    const std::string base = std::string("descent ") + model + " --vehicle Talon " +
                             (std::string(name) == "--altitude-m" ? "" : "--altitude-m 100 ");
    const std::string flag(name);
    std::string stem = flag.substr(2);  // a test name takes letters, digits and '_' only
    std::replace(stem.begin(), stem.end(), '-', '_');
    out.push_back(option_case("descent_" + stem + "_huge", base + flag + " 1e300",
                              {flag, "1e+300", "outside the accepted range"}));
    // Options that must be > 0 are refused by the parser ("not a finite number > 0"), the rest
    // by their range: both name the option and the value.
    out.push_back(
        option_case("descent_" + stem + "_negative_huge", base + flag + " -1e300", {flag, "-1e"}));
    out.push_back(
        option_case("descent_" + stem + "_nan", base + flag + " nan", {flag}, "safe-cli"));
  }
  out.push_back(option_case("descent_samples_1e12", descent + "--samples 1e12",
                            {"--samples = 1e12", "GB", "memory budget"}));
  out.push_back(option_case("descent_samples_max", descent + "--samples 18446744073709551615",
                            {"--samples = 18446744073709551615", "GB"}));
  out.push_back(
      option_case("descent_samples_negative", descent + "--samples -1", {"--samples", "'-1'"}));
  out.push_back(option_case("descent_samples_budget", descent + "--samples 1e8 --max-memory-gb 1",
                            {"--samples = 1e8", "above the memory budget of 1 GB"}));
  out.push_back(
      option_case("descent_samples_text", descent + "--samples many", {"--samples", "'many'"}));
  out.push_back(
      option_case("descent_distribution_std", descent + "--vx-mps 20,1e300", {"--vx-mps (std)"}));
  out.push_back(option_case("descent_distribution_bounds", descent + "--vx-mps 0:1e300",
                            {"--vx-mps (high bound)"}));
  out.push_back(
      option_case("descent_distribution_text", descent + "--vx-mps fast", {"--vx-mps", "'fast'"}));
  const std::string m = "{dir}/mission.yaml";
  const std::vector<std::tuple<std::string, std::string, std::vector<std::string>, std::string>>
      commands = {
          {"map_cell_tiny",
           "map " + m + " --out {dir}/map --cell-m 1e-6",
           {"--cell-m = 1e-06", "GB", "memory budget"},
           ""},
          {"map_cell_half_metre_budget",
           "map " + m + " --out {dir}/map --cell-m 0.5 --max-memory-gb 4",
           {"--cell-m = 0.5", "above the memory budget of 4 GB"},
           ""},
          {"map_cell_zero", "map " + m + " --out {dir}/map --cell-m 0", {"--cell-m"}, ""},
          {"map_cell_huge",
           "map " + m + " --out {dir}/map --cell-m 1e300",
           {"--cell-m", "1e300"},
           ""},
          {"map_cell_nan", "map " + m + " --out {dir}/map --cell-m nan", {"--cell-m"}, ""},
          {"max_memory_zero", "check " + m + " --max-memory-gb 0", {"--max-memory-gb"}, ""},
          {"max_memory_negative", "check " + m + " --max-memory-gb -5", {"--max-memory-gb"}, ""},
          {"max_memory_nan", "check " + m + " --max-memory-gb nan", {"--max-memory-gb"}, ""},
          {"plan_lambda_huge", "plan " + m + " --lambda 1e308", {"--lambda", "1e308"}, ""},
          {"plan_lambda_negative", "plan " + m + " --lambda -1", {"--lambda"}, ""},
          {"plan_lambda_nan", "plan " + m + " --lambda nan", {"--lambda"}, ""},
          {"plan_budget_huge",
           "plan " + m + " --risk-budget 1e300",
           {"--risk-budget", "1e300"},
           ""},
          {"plan_pareto_huge",
           "plan " + m + " --pareto 0,1e308 --solver none",
           {"--pareto", "outside the accepted range"},
           ""},
          {"plan_pareto_text",
           "plan " + m + " --pareto 0,x --solver none",
           {"--pareto", "'x'"},
           ""},
          {"plan_max_risk_nan", "plan " + m + " --max-risk nan", {"--max-risk"}, ""},
          {"plan_time_limit_huge", "plan " + m + " --time-limit-s 1e300", {"--time-limit-s"}, ""},
          {"evaluate_max_risk_nan", "evaluate " + m + " --max-risk nan", {"--max-risk"}, ""},
          {"evaluate_max_risk_huge", "evaluate " + m + " --max-risk 1e300", {"--max-risk"}, ""},
          {"evaluate_sigma_h_huge",
           "evaluate " + m + " --method sif --sigma-h 1e300",
           {"--sigma-h", "1e300"},
           ""},
          {"evaluate_sigma_v_negative",
           "evaluate " + m + " --method sif --sigma-v -1",
           {"--sigma-v"},
           ""},
          {"evaluate_sif_samples_huge",
           "evaluate " + m + " --method sif --samples 1000000000000",
           {"--samples"},
           ""},
          {"evaluate_sif_samples_one",
           "evaluate " + m + " --method sif --samples 1",
           {"--samples"},
           ""},
          {"evaluate_pof_spacing_tiny",
           "evaluate " + m + " --method pof --pof-spacing ballistic=1e-300",
           {"--pof-spacing ballistic", "1e-300"},
           ""},
          {"evaluate_pof_spacing_text",
           "evaluate " + m + " --method pof --pof-spacing ballistic=x",
           {"--pof-spacing", "ballistic=x"},
           ""},
          {"evaluate_pof_unknown_event",
           "evaluate " + m + " --method pof --pof-cell rocket=5",
           {"rocket"},
           ""},
          {"evaluate_unknown_method", "evaluate " + m + " --method magic", {"magic"}, ""},
          {"evaluate_unknown_trajectory", "evaluate " + m + " --trajectory Z", {"'Z'"}, ""},
          {"export_step_huge",
           "export " + m + " {dir}/c.geojson --trajectory C --to geojson --sample-step-m 1e300",
           {"--sample-step-m"},
           ""},
          {"export_unknown_format",
           "export " + m + " {dir}/c.x --trajectory C --to x",
           {"--to"},
           ""},
          {"import_airspeed_huge",
           "import " + m +
               " {dir}/route.waypoints --name D --out {dir}/o.yaml --airspeed-mps 1e300",
           {"--airspeed-mps"},
           ""},
          {"seed_negative", "check " + m + " --seed -1", {"--seed"}, "safe-cli"},
          {"threads_huge", "check " + m + " --threads 100000", {"--threads"}, ""},
          {"png_size_huge",
           "evaluate " + m + " --png {dir}/e.png --png-size 100000",
           {"--png-size"},
           ""},
      };
  for (const auto& [label, args, fragments, needs] : commands)
    out.push_back(option_case(label, args, fragments, needs));
}

// An imported route file with hostile content.
HostileCase import_case(const std::string& label, const std::string& file,
                        const std::string& content, std::vector<std::string> fragments,
                        const std::string& needs = "") {
  HostileCase c;
  c.label = "import_" + label;
  c.files = {{file, content}};
  c.args = "import {dir}/mission.yaml {dir}/" + file + " --name D --out {dir}/out.yaml";
  c.fragments = std::move(fragments);
  // Refused while parsing: the message names the route file. Refused when the new mission is
  // checked (off the map, out of range): it names the new trajectory in the output instead.
  const bool checked_as_mission =
      c.fragments.size() == 1 && (c.fragments[0] == "leaves the map" || c.fragments[0] == "1e+300");
  c.fragments.push_back(checked_as_mission ? std::string("trajectories[4]") : file);
  c.needs = needs;
  return c;
}

std::string plan_with(const std::string& items) {
  return R"({"fileType": "Plan", "version": 1, "groundStation": "QGroundControl",
 "mission": {"version": 2, "firmwareType": 12, "vehicleType": 1, "cruiseSpeed": 20,
  "hoverSpeed": 5, "plannedHomePosition": [40.141, 18.48, 0], "items": [)" +
         items + "]}, \"geoFence\": {}, \"rallyPoints\": {}}";
}

std::string plan_item(const std::string& lat, const std::string& lon, const std::string& alt) {
  return R"({"type": "SimpleItem", "command": 16, "frame": 3, "doJumpId": 1, "autoContinue": true,
 "params": [0, 0, 0, null, )" +
         lat + ", " + lon + ", " + alt + "]}";
}

void add_import_cases(std::vector<HostileCase>& out) {
  const std::string good1 = plan_item("40.141", "18.480", "50");
  const std::string good2 = plan_item("40.143", "18.483", "50");
  out.push_back(import_case("plan_1e999", "r.plan",
                            plan_with(good1 + ", " + plan_item("1e999", "18.483", "50")),
                            {"r.plan"}, "safe-cli"));
  out.push_back(import_case("plan_not_json", "r.plan", "{\"fileType\": ", {"r.plan"}));
  out.push_back(import_case("plan_empty", "r.plan", "", {"r.plan"}));
  out.push_back(import_case("plan_wrong_type", "r.plan",
                            "{\"fileType\": \"Mission\", \"mission\": {}}", {"fileType"}));
  out.push_back(import_case("plan_one_waypoint", "r.plan", plan_with(good1), {"r.plan"}));
  out.push_back(import_case("plan_latitude_out_of_range", "r.plan",
                            plan_with(good1 + ", " + plan_item("95", "18.483", "50")), {"r.plan"}));
  out.push_back(import_case("plan_altitude_text", "r.plan",
                            plan_with(good1 + ", " + plan_item("40.143", "18.483", "\"high\"")),
                            {"r.plan"}));
  out.push_back(import_case("plan_deep_nesting", "r.plan", std::string(100000, '['), {"r.plan"}));
  out.push_back(import_case("plan_off_map", "r.plan",
                            plan_with(good1 + ", " + plan_item("41.5", "18.483", "50")),
                            {"leaves the map"}));
  out.push_back(import_case("plan_huge_altitude", "r.plan",
                            plan_with(good1 + ", " + plan_item("40.143", "18.483", "1e300")),
                            {"1e+300"}));
  out.push_back(import_case("plan_good_then_garbage", "r.plan",
                            plan_with(good1 + ", " + good2) + "garbage", {"r.plan"}));
  const std::string wpl_home = "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t40.141\t18.48\t0\t1\n";
  const std::string wpl_item = "1\t0\t3\t16\t0\t0\t0\t0\t40.141\t18.48\t50\t1\n";
  out.push_back(import_case("wpl_bad_header", "r.waypoints", "QGC WPL 999\n", {"QGC WPL 110"}));
  out.push_back(import_case("wpl_empty", "r.waypoints", "", {"r.waypoints"}));
  out.push_back(
      import_case("wpl_field_count", "r.waypoints", wpl_home + "1\t0\t3\t16\n", {"r.waypoints"}));
  out.push_back(import_case("wpl_text_field", "r.waypoints",
                            wpl_home + wpl_item + "2\t0\t3\t16\t0\t0\t0\t0\tx\t18.48\t50\t1\n",
                            {"r.waypoints"}));
  out.push_back(import_case("wpl_huge_latitude", "r.waypoints",
                            wpl_home + wpl_item + "2\t0\t3\t16\t0\t0\t0\t0\t1e300\t18.48\t50\t1\n",
                            {"r.waypoints"}));
  out.push_back(import_case("wpl_nan", "r.waypoints",
                            wpl_home + wpl_item + "2\t0\t3\t16\t0\t0\t0\t0\tnan\t18.48\t50\t1\n",
                            {"r.waypoints"}));
  out.push_back(
      import_case("wpl_one_waypoint", "r.waypoints", wpl_home + wpl_item, {"r.waypoints"}));
  out.push_back(import_case(
      "geojson_no_altitude", "r.geojson",
      R"({"type":"LineString","coordinates":[[18.48,40.141],[18.483,40.143]]})", {"r.geojson"}));
  out.push_back(import_case(
      "geojson_polygon", "r.geojson",
      R"({"type":"Polygon","coordinates":[[[18.48,40.14],[18.49,40.14],[18.48,40.14]]]})",
      {"r.geojson"}));
  out.push_back(import_case("geojson_two_lines", "r.geojson",
                            R"({"type":"FeatureCollection","features":[
{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[18.48,40.141,50],[18.483,40.143,50]]}},
{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[18.48,40.141,50],[18.483,40.143,50]]}}]})",
                            {"r.geojson"}));
  out.push_back(
      import_case("geojson_huge", "r.geojson",
                  R"({"type":"LineString","coordinates":[[18.48,40.141,50],[1e999,40.143,50]]})",
                  {"r.geojson"}, "safe-cli"));
  out.push_back(import_case("geojson_not_json", "r.geojson", "[[[", {"r.geojson"}));
  out.push_back(import_case("unknown_content", "r.txt", "hello\n", {"r.txt"}));
  out.push_back(import_case("binary", "r.bin",
                            std::string("\x7f"
                                        "ELF\x00\x01",
                                        6),
                            {"r.bin"}));
  HostileCase missing;
  missing.label = "import_missing_route";
  missing.args = "import {dir}/mission.yaml {dir}/none.plan --name D --out {dir}/out.yaml";
  missing.fragments = {"none.plan"};
  out.push_back(missing);
  HostileCase device;
  device.label = "import_route_dev_zero";
  device.args = "import {dir}/mission.yaml /dev/zero --name D --out {dir}/out.yaml";
  device.fragments = {"/dev/zero"};
  device.needs = "safe-cli";
  out.push_back(device);
  HostileCase duplicate;
  duplicate.label = "import_duplicate_name";
  duplicate.files = {
      {"r.geojson",
       R"({"type":"LineString","coordinates":[[18.48,40.141,50],[18.483,40.143,50]]})"}};
  duplicate.args = "import {dir}/mission.yaml {dir}/r.geojson --name C --out {dir}/out.yaml";
  duplicate.fragments = {"'C'"};
  out.push_back(duplicate);
}

// Outputs aimed at a file the run reads.
void add_output_cases(std::vector<HostileCase>& out) {
  const std::string m = "{dir}/mission.yaml";
  const std::string route =
      R"({"type":"LineString","coordinates":[[18.4802,40.1412,50],[18.4830,40.1430,50]]})";
  const std::vector<std::tuple<std::string, std::string, std::vector<std::string>>> cases = {
      {"export_onto_mission",
       "export " + m + " " + m + " --trajectory C --to plan",
       {"mission.yaml", "input"}},
      {"export_onto_layer",
       "export " + m + " {dir}/data/no_fly.geojson --trajectory C --to geojson",
       {"no_fly.geojson", "input"}},
      {"import_out_onto_mission",
       "import " + m + " {dir}/r.geojson --name D --out " + m,
       {"mission.yaml", "input"}},
      {"import_out_onto_route",
       "import " + m + " {dir}/r.geojson --name D --out {dir}/r.geojson",
       {"r.geojson", "input"}},
      {"import_out_onto_layer",
       "import " + m + " {dir}/r.geojson --name D --out {dir}/data/population.asc",
       {"population.asc", "input"}},
      {"evaluate_csv_onto_mission", "evaluate " + m + " --csv " + m, {"mission.yaml", "input"}},
      {"evaluate_png_onto_layer",
       "evaluate " + m + " --png {dir}/data/terrain.asc",
       {"terrain.asc", "input"}},
      {"evaluate_csv_into_missing_folder",
       "evaluate " + m + " --csv {dir}/no/such/dir/r.csv",
       {"r.csv"}},
      {"export_into_missing_folder",
       "export " + m + " {dir}/mission.yaml/c.geojson --trajectory C --to geojson",
       {"c.geojson"}},
  };
  for (const auto& [label, args, fragments] : cases) {
    HostileCase c;
    c.label = "output_" + label;
    c.files = {{"r.geojson", route}};
    c.args = args;
    c.fragments = fragments;
    // Refusing outputs that overwrite inputs (by inode) is safe-cli's part of issue 13.
    c.needs = label.find("missing") == std::string::npos ? "safe-cli" : "";
    out.push_back(c);
  }
  // The issue's case: a population layer called final.tif in the folder `map --out` writes to.
  HostileCase into_data;
  into_data.label = "output_map_out_into_data";
  into_data.copies = {{"data/final.tif", "data/population.asc"}};  // GDAL reads it by content
  into_data.from = "population: {file: data/population.asc";
  into_data.to = "population: {file: data/final.tif";
  into_data.args = "map " + m + " --out {dir}/data --cell-m 100 --no-png";
  into_data.fragments = {"final.tif", "input"};
  out.push_back(into_data);
}

std::vector<HostileCase> hostile_cases() {
  std::vector<HostileCase> out;
  add_mission_cases(out);
  add_raster_cases(out);
  add_vector_cases(out);
  add_option_cases(out);
  add_import_cases(out);
  add_output_cases(out);
  return out;
}

// ---- the test ----------------------------------------------------------------------------------

class HostileInput : public ::testing::TestWithParam<HostileCase> {};

TEST_P(HostileInput, RefusedByNameWithInputsUnchanged) {
  const HostileCase& c = GetParam();
  const ExampleCopy copy(c.from, c.to);
  for (const auto& [name, content] : c.files)
    write_text(copy / name, content);
  for (const auto& [name, existing] : c.copies)
    std::filesystem::copy_file(copy / existing, copy / name);
  if (c.label == "mission_fifo") {
    ASSERT_EQ(run_command("mkfifo " + shell_quote((copy / "fifo").string())).exit_code, 0);
  }
  const auto before = hash_tree(copy.path());
  const CommandResult r = run_planner(substituted(c.args, copy.path().string()));
  EXPECT_EQ(r.exit_code, c.exit_code) << "stderr: " << r.stderr_text;
  for (const std::string& fragment : c.fragments)
    EXPECT_THAT(r.stderr_text, HasSubstr(fragment)) << c.args;
  for (const auto& [file, hash] : before)
    EXPECT_EQ(file_hash(file), hash) << file << " changed";
  // Refused before anything large was allocated: the child's peak resident size stays far
  // below any budget (the cases that would need GB are refused at 1-8 GB budgets).
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 1'000'000) << "peak resident size " << usage.ru_maxrss << " kB";
}

INSTANTIATE_TEST_SUITE_P(Table, HostileInput, ::testing::ValuesIn(hostile_cases()),
                         [](const ::testing::TestParamInfo<HostileCase>& info) {
                           return info.param.label;
                         });

TEST(HostileInputTable, HasAtLeast200Cases) {
  EXPECT_GE(hostile_cases().size(), 200u);
}

}  // namespace
}  // namespace riskplan::test
