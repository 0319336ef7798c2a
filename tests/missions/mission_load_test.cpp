#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <vector>

#include "mission_fixture.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan_test/gdal_files.hpp"
#include "yaml_support.hpp"

namespace riskplan {
namespace {

using test::base_mission_yaml;
using test::MissionFolder;
using test::replaced;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// The fixture's mission file as messages name it.
std::string at_line(const MissionFolder& folder, int line) {
  return (folder / "mission.yaml").string() + ":" + std::to_string(line) + ":";
}

TEST(MissionLoad, FixtureLoadsWithEveryValue) {
  const MissionFolder folder;
  const Mission m = folder.load(base_mission_yaml());
  EXPECT_EQ(m.name, "Fixture");
  EXPECT_EQ(m.file, folder / "mission.yaml");
  EXPECT_EQ(m.reference.lat_deg, 44.4);
  EXPECT_EQ(m.vehicle_source, "Talon");
  EXPECT_EQ(m.vehicle, catalogue_vehicle("Talon"));
  EXPECT_EQ(m.wind.from_rad, deg_to_rad(270.0));
  EXPECT_EQ(m.wind.from_std_rad, deg_to_rad(10.0));
  EXPECT_EQ(m.wind.speed_mps, 5.0);
  EXPECT_EQ(m.wind.speed_std_mps, 0.0);  // default
  EXPECT_EQ(m.failure_rates.flyaway_per_h, 1e-5);
  EXPECT_EQ(m.start.position_ned_m, Vec3(100, 100, -50));
  EXPECT_EQ(m.start.heading_rad, deg_to_rad(90.0));
  EXPECT_FALSE(m.goal.has_value());
  EXPECT_EQ(m.altitude_limits, (AltitudeLimits{30.0, 120.0}));
  EXPECT_EQ(m.seed, 7u);
  ASSERT_EQ(m.trajectories.size(), 1u);
  EXPECT_EQ(m.trajectories[0].trajectory.start(), m.start);  // trajectory start defaults
  EXPECT_EQ(m.trajectories[0].trajectory.primitives()[0].climb_rate_mps, 0.0);
  ASSERT_EQ(m.layer_sources.size(), 1u);
  EXPECT_EQ(m.layer_sources[0].file, folder / "pop.asc");
  EXPECT_EQ(m.layer_sources[0].units, "people_per_hectare");
}

TEST(MissionLoad, PopulationUnitsConvertToPeoplePerSquareMetre) {
  const MissionFolder folder;
  // pop.asc holds 10 in every 100 m cell: 10 per hectare = 10 per cell = 1e-3 per m^2.
  const double expected_ppm2 = 1e-3;
  for (const char* units : {"people_per_hectare", "people_per_cell"}) {
    const Mission m = folder.load(replaced(base_mission_yaml(), "people_per_hectare", units));
    for (double v : m.layers.population_ppm2.values())
      EXPECT_DOUBLE_EQ(v, expected_ppm2) << units;
  }
  const Mission per_m2 =
      folder.load(replaced(base_mission_yaml(), "people_per_hectare", "people_per_m2"));
  for (double v : per_m2.layers.population_ppm2.values())
    EXPECT_EQ(v, 10.0);
}

TEST(MissionLoad, PeoplePerCellDependsOnTheCellSize) {
  const MissionFolder folder;
  test::write_text(folder / "fine.asc", test::uniform_asc(40, 40, 25.0, 5.0));
  const Mission m =
      folder.load(replaced(replaced(base_mission_yaml(), "people_per_hectare", "people_per_cell"),
                           "pop.asc", "fine.asc"));
  // 5 people in each 25 m x 25 m cell; DOUBLE_EQ allows the 4 ulps of one division.
  for (double v : m.layers.population_ppm2.values())
    EXPECT_DOUBLE_EQ(v, 5.0 / 625.0);
  EXPECT_EQ(m.layers.geometry().cell_m, 25.0);
}

// ---- refused input: each names the file, line, key and value ------------------------------------

struct BadInput {
  const char* label;
  const char* from;    // text of the fixture to replace
  const char* to;      // what to put there
  int line;            // line the message must name
  const char* key;     // key path the message must name
  const char* detail;  // the value or what is allowed
};

// gtest prints the label instead of the bytes of the struct.
void PrintTo(const BadInput& bad, std::ostream* os) {
  *os << bad.label;
}

class MissionLoadRefuses : public ::testing::TestWithParam<BadInput> {};

TEST_P(MissionLoadRefuses, NamingLineKeyAndValue) {
  const BadInput& bad = GetParam();
  const MissionFolder folder;
  const std::string message = folder.error_of(replaced(base_mission_yaml(), bad.from, bad.to));
  EXPECT_THAT(message, StartsWith(at_line(folder, bad.line))) << message;
  EXPECT_THAT(message, HasSubstr(bad.key)) << message;
  EXPECT_THAT(message, HasSubstr(bad.detail)) << message;
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, MissionLoadRefuses,
    ::testing::Values(
        BadInput{"unknown_top_key", "seed: 7", "sed: 7", 11, "unknown key 'sed'",
                 "did you mean 'seed'"},
        BadInput{"unknown_nested_key", "from_std_deg: 10", "from_sdt_deg: 10", 7,
                 "wind.from_sdt_deg", "did you mean 'from_std_deg'"},
        BadInput{"missing_key", ", flyaway: 1e-5", "", 8, "failure_rates_per_h.flyaway",
                 "missing required key"},
        BadInput{"missing_section", "wind: {from_deg: 270, from_std_deg: 10, speed_mps: 5}\n", "",
                 1, "'wind'", "missing required key"},
        BadInput{"wrong_type_text", "speed_mps: 5}", "speed_mps: fast}", 7, "wind.speed_mps",
                 "'fast'"},
        BadInput{"wrong_type_mapping", "reference: {lat_deg: 44.4, lon_deg: 8.93, alt_m: 0}",
                 "reference: [44.4, 8.93]", 3, "reference", "expected a mapping"},
        BadInput{"nan", "speed_mps: 5}", "speed_mps: .nan}", 7, "wind.speed_mps", "finite"},
        BadInput{"inf_duration", "duration_s: 10}", "duration_s: .inf}", 15,
                 "trajectories[0].primitives[0].duration_s", "finite"},
        BadInput{"negative_wind_speed", "speed_mps: 5}", "speed_mps: -5}", 7, "wind.speed_mps",
                 "must be in [0, 100] m/s, got '-5'"},
        BadInput{"negative_airspeed", "airspeed_mps: 20", "airspeed_mps: -20", 15,
                 "trajectories[0].primitives[0].airspeed_mps",
                 "must be in [0, 300] m/s, got '-20'"},
        BadInput{"negative_duration", "duration_s: 10}", "duration_s: -10}", 15,
                 "trajectories[0].primitives[0].duration_s",
                 "must be in (0, 1000000] s, got '-10'"},
        BadInput{"negative_failure_rate", "ballistic: 1e-4", "ballistic: -1e-4", 8,
                 "failure_rates_per_h.ballistic", "'-1e-4'"},
        BadInput{"unknown_vehicle", "vehicle: Talon", "vehicle: Talonn", 4,
                 "unknown vehicle 'Talonn'", "Phantom 4, Inspire 2"},
        BadInput{"wrong_format", "riskplan-mission/1", "riskplan-mission/2", 1, "format",
                 "'riskplan-mission/2'"},
        BadInput{"unknown_units", "people_per_hectare", "people_per_km2", 6,
                 "layers.population.units", "people_per_m2, people_per_hectare, people_per_cell"},
        BadInput{"missing_layer_file", "file: pop.asc", "file: nowhere.asc", 6,
                 "layers.population.file", "'nowhere.asc' not found"},
        BadInput{"unsupported_layer_type", "file: pop.asc", "file: pop.txt", 6,
                 "layers.population.file", "unsupported file type '.txt'"},
        BadInput{"crs", "{crs: local,", "{crs: EPSG:32633,", 5, "layers.crs",
                 "unsupported crs 'EPSG:32633'"},
        BadInput{"latitude", "lat_deg: 44.4", "lat_deg: 94.4", 3, "reference.lat_deg",
                 "must be in [-90, 90], got '94.4'"},
        BadInput{"wind_direction", "from_deg: 270", "from_deg: 400", 7, "wind.from_deg",
                 "must be in [0, 360]"},
        BadInput{"seed", "seed: 7", "seed: -7", 11, "seed", "expected a whole number"},
        BadInput{"altitude_limits", "max_agl_m: 120", "max_agl_m: 20", 10, "altitude_limits",
                 "must be above min_agl_m"},
        BadInput{"start_off_map", "north_m: 100, east_m: 100", "north_m: 100, east_m: 1100", 9,
                 "start", "north 100 m, east 1100 m) is outside the map"},
        BadInput{"start_too_low", "altitude_m: 50, heading_deg: 90}",
                 "altitude_m: 10, heading_deg: 90}", 9, "start", "10 m above ground"},
        BadInput{"trajectory_off_map", "duration_s: 10}", "duration_s: 100}", 15,
                 "trajectory 'T' leaves the map at t = 45 s", "north 100 m, east 1000 m"},
        BadInput{
            "trajectory_starts_off_map", "  - name: T\n",
            "  - name: T\n    start: {north_m: -5, east_m: 100, altitude_m: 50, heading_deg: 90}\n",
            13, "trajectory 'T' starts outside the map", "north -5 m, east 100 m"},
        BadInput{"hdot_above_airspeed", "turn_rate_deg_s: 0,", "climb_rate_mps: 30,", 15,
                 "trajectories[0].primitives[0]", "climb"},
        BadInput{"duplicate_trajectory", "  - name: T\n",
                 "  - name: T\n    primitives: [{airspeed_mps: 20, duration_s: 1}]\n  - name: T\n",
                 15, "trajectories[1].name", "duplicate trajectory name 'T'"},
        BadInput{"both_route_kinds", "    primitives:\n",
                 "    waypoints: [{north_m: 0, east_m: 0, altitude_m: 50}]\n    primitives:\n", 13,
                 "trajectories[0]", "exactly one of 'primitives' or 'waypoints'"},
        BadInput{"position_twice", "north_m: 100, east_m: 100,",
                 "north_m: 100, east_m: 100, lat_deg: 44.4, lon_deg: 8.9,", 9, "start", "not both"},
        BadInput{"duplicate_key", "seed: 7\n", "seed: 7\nseed: 8\n", 12, "duplicate key 'seed'",
                 "seed"},
        // Documented ranges (missions/README.md, "Accepted ranges"): no overflow downstream.
        BadInput{"huge_wind", "speed_mps: 5}", "speed_mps: 1e20}", 7, "wind.speed_mps",
                 "must be in [0, 100] m/s, got '1e20'"},
        BadInput{"huge_wind_std", "speed_mps: 5}", "speed_mps: 5, speed_std_mps: 1e9}", 7,
                 "wind.speed_std_mps", "[0, 50] m/s, got '1e9'"},
        BadInput{"huge_mass", "vehicle: Talon",
                 "vehicle: {catalogue: Talon, override: {mass_kg: 1e308}}", 4,
                 "vehicle.override.mass_kg", "must be in (0, 10000] kg, got '1e308'"},
        BadInput{"huge_failure_rate", "ballistic: 1e-4", "ballistic: 1e300", 8,
                 "failure_rates_per_h.ballistic", "[0, 100] per flight hour, got '1e300'"},
        BadInput{"huge_lambda", "seed: 7\n", "seed: 7\nplanning: {lambda_per_s: 1e308}\n", 12,
                 "planning.lambda_per_s", "must be in [0, 1000] per s, got '1e308'"},
        BadInput{"huge_altitude", "altitude_m: 50, heading_deg: 90}",
                 "altitude_m: 1e300, heading_deg: 90}", 9, "start.altitude_m",
                 "[-1000, 20000] m, got '1e300'"},
        BadInput{"huge_duration", "duration_s: 10}", "duration_s: 1e300}", 15,
                 "trajectories[0].primitives[0].duration_s", "(0, 1000000] s, got '1e300'"},
        BadInput{"quoted_number", "speed_mps: 5}", "speed_mps: \"25\"}", 7, "wind.speed_mps",
                 "expected a number, got the quoted text '25'"},
        BadInput{"quoted_seed", "seed: 7", "seed: '7'", 11, "seed", "quoted text '7'"},
        BadInput{"memory_zero", "seed: 7\n", "seed: 7\nmemory: {max_gb: 0}\n", 12, "memory.max_gb",
                 "(0, 1000000] GB, got '0'"},
        BadInput{"memory_unknown_key", "seed: 7\n", "seed: 7\nmemory: {max_mb: 5}\n", 12,
                 "memory.max_mb", "allowed keys here: max_gb"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.label); });

TEST(MissionLoad, YamlSyntaxErrorNamesFileLineAndColumn) {
  const MissionFolder folder;
  try {
    folder.load(replaced(base_mission_yaml(), "speed_mps: 5}", "speed_mps: 5"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_THAT(std::string(e.what()), StartsWith((folder / "mission.yaml").string() + ":"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("YAML syntax error"));
  }
}

TEST(MissionLoad, MemoryBudgetKeyIsRead) {
  const MissionFolder folder;
  EXPECT_FALSE(folder.load(base_mission_yaml()).max_memory_gb);
  const Mission m =
      folder.load(replaced(base_mission_yaml(), "seed: 7\n", "seed: 7\nmemory: {max_gb: 2.5}\n"));
  ASSERT_TRUE(m.max_memory_gb);
  EXPECT_EQ(*m.max_memory_gb, 2.5);
}

TEST(MissionLoad, DeviceAsMissionFileIsRefusedAtOnce) {
  // /dev/zero never ends: reading it "until the end" would fill the memory.
  try {
    load_mission("/dev/zero");
    FAIL() << "/dev/zero loaded";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/zero"));
    EXPECT_THAT(e.what(), HasSubstr("not a regular file"));
  }
}

TEST(MissionLoad, MissionFileAboveTheSizeLimitIsRefused) {
  const MissionFolder folder;
  const auto file = folder / "big.yaml";
  {
    std::ofstream out(file);
    out << base_mission_yaml() << "# " << std::string(kMaxMissionFileBytes, 'x') << "\n";
  }
  try {
    load_mission(file);
    FAIL() << "a mission above the limit loaded";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("big.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("limit"));
  }
}

TEST(MissionLoad, PopulationOutOfRangeNamesFileCellAndValue) {
  const MissionFolder folder;
  std::string asc = test::uniform_asc(10, 10, 100.0, 10.0);
  asc = replaced(asc, "10 10 10", "1e308 10 10");
  test::write_text(folder / "huge.asc", asc);
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "file: pop.asc, units: people_per_hectare",
                               "file: huge.asc, units: people_per_cell"));
  EXPECT_THAT(message, HasSubstr("huge.asc"));
  EXPECT_THAT(message, HasSubstr("row 0, col 0"));
  EXPECT_THAT(message, HasSubstr("[0, 100] people/m^2"));
}

TEST(MissionLoad, MissingMissionFileIsFileError) {
  const MissionFolder folder;
  EXPECT_THROW(load_mission(folder / "absent.yaml"), FileError);
}

TEST(MissionLoad, MissingLayerFileIsFileErrorNamingTheFile) {
  const MissionFolder folder;
  try {
    folder.load(replaced(base_mission_yaml(), "file: pop.asc", "file: data/none.asc"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr((folder / "data" / "none.asc").string()));
  }
}

TEST(MissionLoad, UnreadableLayerFileIsFileErrorWithTheRasterReason) {
  const MissionFolder folder;
  test::write_text(folder / "broken.asc", "ncols 10\nnrows 10\ncellsize 100\n1 2 3\n");
  try {
    folder.load(replaced(base_mission_yaml(), "file: pop.asc", "file: broken.asc"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, StartsWith(at_line(folder, 6)));
    EXPECT_THAT(message, HasSubstr("cannot read layer file 'broken.asc'"));
    EXPECT_THAT(message, HasSubstr("broken.asc"));
  }
}

TEST(MissionLoad, MismatchedRasterGridsNameBothLayersAndGrids) {
  const MissionFolder folder;
  test::write_text(folder / "shelter.asc", test::uniform_asc(10, 12, 100.0, 2.5));
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "layers: {crs: local,\n",
                               "layers: {crs: local,\n  sheltering: {file: shelter.asc},\n"));
  EXPECT_THAT(message, StartsWith(at_line(folder, 6)));
  EXPECT_THAT(message, HasSubstr("layers.sheltering"));
  EXPECT_THAT(message, HasSubstr("layers.population"));
  EXPECT_THAT(message, HasSubstr("shelter.asc"));
  EXPECT_THAT(message, HasSubstr("pop.asc"));
  GridGeometry population = test::make_geometry(10, 10, 100.0, 1000.0, 0.0);
  GridGeometry sheltering = test::make_geometry(10, 12, 100.0, 1000.0, 0.0);
  EXPECT_THAT(message, HasSubstr(population.describe()));
  EXPECT_THAT(message, HasSubstr(sheltering.describe()));
}

TEST(MissionLoad, LayerValuesOutOfRangeAreRefusedNamingTheFileAndCell) {
  const MissionFolder folder;
  test::write_text(folder / "shelter.asc", test::uniform_asc(10, 10, 100.0, 12.0));
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "layers: {crs: local,\n",
                               "layers: {crs: local,\n  sheltering: {file: shelter.asc},\n"));
  // At the layer's file entry (line 6), with the cell, its value and the accepted range.
  EXPECT_THAT(message, StartsWith(at_line(folder, 6)));
  EXPECT_THAT(message, HasSubstr("layers.sheltering.file: layer file 'shelter.asc': cell (row 0, "
                                 "col 0) holds 12, outside the accepted range [0, 10]"));
}

TEST(MissionLoad, VectorObstaclesNeedAValueField) {
  const MissionFolder folder;
  test::write_text(folder / "b.geojson", R"({"type": "FeatureCollection", "features": []})");
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "layers: {crs: local,\n",
                               "layers: {crs: local,\n  obstacles: {file: b.geojson},\n"));
  EXPECT_THAT(message, StartsWith(at_line(folder, 6)));
  EXPECT_THAT(message,
              HasSubstr("layers.obstacles: vector obstacles ('b.geojson') need value_field"));
}

TEST(MissionLoad, TerrainCountsInTheAltitudeAboveGround) {
  const MissionFolder folder;
  // Terrain 25 m high: the 50 m flight is 25 m above ground, below min_agl_m = 30.
  test::write_text(folder / "terrain.asc", test::uniform_asc(10, 10, 100.0, 25.0));
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "layers: {crs: local,\n",
                               "layers: {crs: local,\n  terrain: {file: terrain.asc},\n"));
  EXPECT_THAT(message, StartsWith(at_line(folder, 10)));  // line 9 + the inserted terrain line
  EXPECT_THAT(message, HasSubstr("start is 25 m above ground"));
}

TEST(MissionLoad, TerrainAboveSeaLevelOrTheEllipsoidIsReadAsHeightAboveTheReference) {
  const MissionFolder folder;
  // dem.asc holds 10 m in every cell; the reference is 45 m above the ellipsoid.
  const Mission plain = folder.load(test::mission_with_dem_yaml(folder, ""));
  EXPECT_EQ((*plain.layers.terrain_height_m)(9, 0), 10.0);  // "reference": as written
  const Mission ellipsoid =
      folder.load(test::mission_with_dem_yaml(folder, ", vertical_datum: ellipsoid"));
  EXPECT_EQ((*ellipsoid.layers.terrain_height_m)(4, 4), 10.0 - 45.0);
  const Mission egm96 = folder.load(test::mission_with_dem_yaml(folder, ", vertical_datum: egm96"));
  EXPECT_EQ(egm96.layer_sources[1].vertical_datum, "egm96");
  // H + N - 45 m, with N computed outside riskplan: each cell centre's latitude and longitude
  // with PROJ (`invproj +proj=aeqd +lat_0=44.4 +lon_0=8.93 +datum=WGS84` of east, north) and N
  // there with `cct +proj=vgridshift +grids=/usr/share/proj/egm96_15.gtx +multiplier=1`:
  //   north 50, east 50 m (row 9, col 0):    44.4004499620, 8.9306276300 -> N 44.723513
  //   north 950, east 950 m (row 0, col 9):  44.4085486829, 8.9419266159 -> N 44.679907
  //   north 150, east 50 m (row 8, col 0):   44.4013498895, 8.9306276397 -> N 44.719892
  // 1e-5 m covers cct's six decimals (the geoid test holds riskplan's N to PROJ's at 1e-5).
  const Grid<double>& t = *egm96.layers.terrain_height_m;
  EXPECT_NEAR(t(9, 0), 10.0 + 44.723513 - 45.0, 1e-5);
  EXPECT_NEAR(t(0, 9), 10.0 + 44.679907 - 45.0, 1e-5);
  EXPECT_NEAR(t(8, 0), 10.0 + 44.719892 - 45.0, 1e-5);
}

TEST(MissionLoad, AVerticalDatumIsCheckedByName) {
  const MissionFolder folder;
  std::string message =
      folder.error_of(test::mission_with_dem_yaml(folder, ", vertical_datum: navd88"));
  EXPECT_THAT(message, StartsWith(at_line(folder, 6)));
  EXPECT_THAT(message, HasSubstr("layers.terrain.vertical_datum: unknown vertical_datum 'navd88'"));
  EXPECT_THAT(message, HasSubstr("allowed: reference"));
  message = folder.error_of(test::mission_with_dem_yaml(folder, ", geoid_file: g.gtx"));
  EXPECT_THAT(message,
              HasSubstr("layers.terrain.geoid_file: applies only with vertical_datum: egm96"));
  // A geoid grid that cannot be read is a file error naming it.
  const std::string missing =
      test::mission_with_dem_yaml(folder, ", vertical_datum: egm96, geoid_file: missing.gtx");
  try {
    folder.load(missing);
    ADD_FAILURE() << "loaded";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("layers.terrain.geoid_file"));
    EXPECT_THAT(e.what(), HasSubstr("missing.gtx"));
  }
  // Only the terrain has a vertical datum.
  message = folder.error_of(replaced(base_mission_yaml(), "units: people_per_hectare}",
                                     "units: people_per_hectare, vertical_datum: egm96}"));
  EXPECT_THAT(message, HasSubstr("vertical_datum"));
}

// A population (EPSG:4326) and a DEM of 10 m whose GeoTIFF declares `dem_crs`, both on 0.001 deg
// cells around the fixture's reference (lat 44.39..44.42, lon 8.92..8.96), and the fixture's
// mission on them (the reference 45 m above the ellipsoid), its terrain entry ending with
// `terrain_keys`.
std::string mission_on_a_declared_dem(const MissionFolder& folder, const std::string& dem_crs,
                                      const std::string& terrain_keys) {
  const std::array<double, 6> gt = {8.92, 0.001, 0.0, 44.42, 0.0, -0.001};
  test::write_tiff_with_gdal(folder / "pop.tif", gt, std::vector<double>(30 * 40, 10.0), 40, 30,
                             std::nullopt, "EPSG:4326");
  test::write_tiff_with_gdal(folder / "dem.tif", gt, std::vector<double>(30 * 40, 10.0), 40, 30,
                             std::nullopt, dem_crs);
  const std::string yaml = replaced(base_mission_yaml(), "alt_m: 0}", "alt_m: 45}");
  return replaced(yaml,
                  "layers: {crs: local,\n  population: {file: pop.asc, units: people_per_hectare}}",
                  "layers: {grid: {cell_m: 100},\n  population: {file: pop.tif, units: "
                  "people_per_hectare}, terrain: {file: dem.tif" +
                      terrain_keys + "}}");
}

TEST(MissionLoad, ADemThatDeclaresItsVerticalCrsMustAgreeWithVerticalDatum) {
  const MissionFolder folder;
  // EGM96 heights (EPSG:5773) read as heights above the reference point: refused.
  std::string message = folder.error_of(mission_on_a_declared_dem(folder, "EPSG:4326+5773", ""));
  EXPECT_THAT(message, StartsWith(at_line(folder, 6)));
  EXPECT_THAT(message,
              HasSubstr("'dem.tif' declares heights above the EGM96 geoid ('EGM96 height')"));
  EXPECT_THAT(message, HasSubstr("set vertical_datum: egm96"));
  message = folder.error_of(
      mission_on_a_declared_dem(folder, "EPSG:4326+5773", ", vertical_datum: ellipsoid"));
  EXPECT_THAT(message, HasSubstr("but vertical_datum 'ellipsoid'"));
  // With egm96: 10 m + N (44.68-44.73 m over the map) - 45 m.
  const Mission m =
      folder.load(mission_on_a_declared_dem(folder, "EPSG:4326+5773", ", vertical_datum: egm96"));
  const auto terrain = m.layers.terrain_at(m.start.position_ned_m.head<2>());
  ASSERT_TRUE(terrain);
  EXPECT_NEAR(*terrain, 10.0 + 44.72 - 45.0, 0.05);
  // Another geoid (EGM2008, EPSG:3855) is read as EGM96 only when the entry says so.
  message = folder.error_of(mission_on_a_declared_dem(folder, "EPSG:4326+3855", ""));
  EXPECT_THAT(message, HasSubstr("declares heights in the vertical CRS 'EGM2008 height'"));
  EXPECT_NO_THROW(
      folder.load(mission_on_a_declared_dem(folder, "EPSG:4326+3855", ", vertical_datum: egm96")));
}

TEST(MissionLoad, InfeasiblePrimitiveIsRefusedWhenFeasibilityIsRequired) {
  const MissionFolder folder;
  // 8 m/s is below the Talon's stall speed: the lift coefficient exceeds C_Lmax.
  const std::string yaml = replaced(base_mission_yaml(), "airspeed_mps: 20", "airspeed_mps: 8");
  const std::string message = folder.error_of(yaml, {.require_feasible = true});
  EXPECT_THAT(message, StartsWith(at_line(folder, 15))) << message;
  EXPECT_THAT(message, HasSubstr("trajectory 'T' primitive 0")) << message;
  EXPECT_THAT(message, HasSubstr("lift coefficient")) << message;
}

TEST(MissionLoad, InfeasibleOrTooLowTrajectoriesLoadByDefault) {
  const MissionFolder folder;
  // The verdict on these belongs to check_mission (exit code 1 of `check`), not to input errors.
  const std::string slow = replaced(base_mission_yaml(), "airspeed_mps: 20", "airspeed_mps: 8");
  EXPECT_NO_THROW(folder.load(slow));
  const std::string low = replaced(
      base_mission_yaml(), "turn_rate_deg_s: 0, duration_s: 10}",
      "turn_rate_deg_s: 0, duration_s: 10}\n      - {airspeed_mps: 20, climb_rate_mps: -2, "
      "duration_s: 15}");
  EXPECT_NO_THROW(folder.load(low));
}

// The flight before the start (a re-plan's saved mission) must lead to the start; it was flown,
// so only its place on the map is checked.
TEST(MissionLoad, FlownBeforeMustEndAtTheStartAndStayOnTheMap) {
  const MissionFolder folder;
  const Mission m = folder.load(test::mission_flown_before_yaml(4.0));
  ASSERT_TRUE(m.flown_before.has_value());
  EXPECT_DOUBLE_EQ(m.flown_before->duration_s(), 4.0);
  EXPECT_NEAR((m.flown_before->end().position_ned_m - m.start.position_ned_m).norm(), 0.0, 1e-9);
  EXPECT_FALSE(folder.load(base_mission_yaml()).flown_before.has_value());

  const std::string short_of = folder.error_of(test::mission_flown_before_yaml(3.0));
  EXPECT_THAT(short_of, StartsWith(at_line(folder, 17))) << short_of;  // its mapping
  EXPECT_THAT(short_of, HasSubstr("flown_before: must end where the mission starts: it ends 20 m "
                                  "from the start"))
      << short_of;
  const std::string no_start = folder.error_of(
      replaced(test::mission_flown_before_yaml(4.0),
               "  start: {north_m: 100, east_m: 20, altitude_m: 50, heading_deg: 90}\n", ""));
  EXPECT_THAT(no_start, HasSubstr("start")) << no_start;
  const std::string off_map = folder.error_of(
      replaced(replaced(test::mission_flown_before_yaml(4.0), "east_m: 20,", "east_m: -20,"),
               "duration_s: 4}", "duration_s: 6}"));
  EXPECT_THAT(off_map, HasSubstr("trajectory 'flown_before' starts outside the map")) << off_map;
  // It was flown: a primitive below the Talon's stall speed is not refused, even when
  // feasibility is required of the trajectories.
  EXPECT_NO_THROW(folder.load(replaced(test::mission_flown_before_yaml(4.0),
                                       "airspeed_mps: 20, turn_rate_deg_s: 0, duration_s: 4}",
                                       "airspeed_mps: 8, turn_rate_deg_s: 0, duration_s: 10}"),
                              {.require_feasible = true}));
}

TEST(MissionLoad, TrajectoryBelowTheLimitNamesTimeAndPoint) {
  const MissionFolder folder;
  const std::string yaml = replaced(
      base_mission_yaml(), "turn_rate_deg_s: 0, duration_s: 10}",
      "turn_rate_deg_s: 0, duration_s: 10}\n      - {airspeed_mps: 20, climb_rate_mps: -2, "
      "duration_s: 15}");
  const std::string message = folder.error_of(yaml, {.require_feasible = true});
  // 50 m, descending at 2 m/s from t = 10 s: 30 m is crossed at t = 20 s, 200 m + 10 s of the
  // ground speed sqrt(20^2 - 2^2) = 19.8997 m/s east of the start.
  EXPECT_THAT(message, StartsWith(at_line(folder, 16)));
  EXPECT_THAT(message, HasSubstr("trajectory 'T' leaves altitude_limits [30, 120] m above ground"
                                 " at t = 20 s (north 100 m, east 498.997 m, primitive 1)"));
}

TEST(MissionLoad, WaypointRoutesLoadFromLocalAndGeographicPoints) {
  const MissionFolder folder;
  const GeoFrame frame(GeoPoint{44.4, 8.93, 0.0});
  const Vec3 second(300.0, 400.0, -60.0);
  const GeoPoint geo = frame.to_geo(second);
  const std::string route =
      "  - name: W\n"
      "    waypoints:\n"
      "      - {north_m: 100, east_m: 100, altitude_m: 50}\n"
      "      - {lat_deg: " +
      missions_detail::format_double(geo.lat_deg) +
      ", lon_deg: " + missions_detail::format_double(geo.lon_deg) +
      ", altitude_m: 60}\n"
      "      - {north_m: 700, east_m: 300, altitude_m: 60}\n"
      "    airspeed_mps: 20\n"
      "    turn_rate_deg_s: 11.5\n";
  const Mission m = folder.load(base_mission_yaml() + route);
  const NamedTrajectory* w = m.find_trajectory("W");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->source, "waypoints");
  ASSERT_EQ(w->waypoints_ned_m.size(), 3u);
  // lat/lon give the horizontal position through the mission frame's projection, independent of
  // the height; the bound covers the 17-digit decimal form of the degrees (about 1e-9 m) with
  // room for the projection's round trip (nanometres).
  EXPECT_NEAR(w->waypoints_ned_m[1].x(), second.x(), 1e-5);
  EXPECT_NEAR(w->waypoints_ned_m[1].y(), second.y(), 1e-5);
  EXPECT_EQ(w->waypoints_ned_m[1].z(), -60.0);  // altitude is taken as written
  EXPECT_EQ(w->waypoint_options.airspeed_mps, 20.0);
  EXPECT_EQ(w->waypoint_options.turn_rate_radps, deg_to_rad(11.5));
  // The route starts at the first waypoint heading for the second.
  EXPECT_EQ(w->trajectory.start().position_ned_m, Vec3(100, 100, -50));
  EXPECT_NEAR(w->trajectory.start().heading_rad, std::atan2(300.0, 200.0), 1e-9);
  EXPECT_GT(w->trajectory.size(), 2u);
}

TEST(MissionLoad, WaypointRouteErrorsNameTheRoute) {
  const MissionFolder folder;
  const std::string one_point =
      "  - name: W\n    waypoints: [{north_m: 100, east_m: 100, altitude_m: 50}]\n"
      "    airspeed_mps: 20\n";
  const std::string message = folder.error_of(base_mission_yaml() + one_point);
  EXPECT_THAT(message, StartsWith(at_line(folder, 17)));
  EXPECT_THAT(message, HasSubstr("trajectories[1].waypoints"));
  const std::string with_start =
      "  - name: W\n    start: {north_m: 1, east_m: 1, altitude_m: 50, heading_deg: 0}\n"
      "    waypoints: [{north_m: 100, east_m: 100, altitude_m: 50}]\n    airspeed_mps: 20\n";
  EXPECT_THAT(folder.error_of(base_mission_yaml() + with_start),
              HasSubstr("a waypoint route starts at its first waypoint"));
}

TEST(MissionLoad, StartMayBeGivenInLatitudeAndLongitude) {
  const MissionFolder folder;
  const GeoFrame frame(GeoPoint{44.4, 8.93, 0.0});
  const GeoPoint geo = frame.to_geo(Vec3(100.0, 100.0, -50.0));
  const std::string start = "lat_deg: " + missions_detail::format_double(geo.lat_deg) +
                            ", lon_deg: " + missions_detail::format_double(geo.lon_deg) + ",";
  const Mission m = folder.load(replaced(base_mission_yaml(), "north_m: 100, east_m: 100,", start));
  // As for waypoints above: at 141 m from the reference the offset is 2e-7 m (1e-6 m bound).
  EXPECT_NEAR(m.start.position_ned_m.x(), 100.0, 1e-6);
  EXPECT_NEAR(m.start.position_ned_m.y(), 100.0, 1e-6);
  EXPECT_EQ(m.start.position_ned_m.z(), -50.0);
}

TEST(MissionLoad, GoalHeadingComesWithItsTolerance) {
  const MissionFolder folder;
  const std::string goal = "goal: {north_m: 800, east_m: 800, altitude_m: 50}\n";
  const Mission any_heading = folder.load(base_mission_yaml() + goal);
  ASSERT_TRUE(any_heading.goal.has_value());
  EXPECT_FALSE(any_heading.goal->heading_tolerance_rad.has_value());
  EXPECT_EQ(any_heading.goal->position_tolerance_m, GoalSpec{}.position_tolerance_m);
  const Mission headed = folder.load(base_mission_yaml() +
                                     "goal: {north_m: 800, east_m: 800, altitude_m: 50, "
                                     "heading_deg: 180, heading_tolerance_deg: 20}\n");
  EXPECT_EQ(headed.goal->pose.heading_rad, deg_to_rad(180.0));
  EXPECT_EQ(headed.goal->heading_tolerance_rad, deg_to_rad(20.0));
  const std::string message = folder.error_of(
      base_mission_yaml() + "goal: {north_m: 800, east_m: 800, altitude_m: 50, heading_deg: 1}\n");
  EXPECT_THAT(message, StartsWith(at_line(folder, 16)));
  EXPECT_THAT(message, HasSubstr("heading_tolerance_deg"));
  // 0 and negative tolerances are refused with one range, the one the README gives.
  for (const char* bad : {"0", "-1", "180.5"}) {
    EXPECT_THAT(folder.error_of(base_mission_yaml() +
                                "goal: {north_m: 800, east_m: 800, altitude_m: 50, heading_deg: "
                                "1, heading_tolerance_deg: " +
                                bad + "}\n"),
                HasSubstr(std::string("heading_tolerance_deg: must be in (0, 180] deg, got '") +
                          bad + "'"));
  }
}

TEST(MissionLoad, CatalogueVehicleWithOverride) {
  const MissionFolder folder;
  const Mission m = folder.load(replaced(
      base_mission_yaml(), "vehicle: Talon",
      "vehicle: {catalogue: Talon, override: {mass_kg: 4.5, descent: {glide_speed_mps: 15}}}"));
  Vehicle expected = catalogue_vehicle("Talon");
  expected.mass_kg = 4.5;
  expected.descent.glide_speed_mps = 15.0;
  EXPECT_EQ(m.vehicle, expected);
  EXPECT_EQ(m.vehicle_source, "");  // no longer the catalogue's Talon
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "vehicle: Talon",
                               "vehicle: {catalogue: Talon, override: {mass_kg: -4.5}}"));
  EXPECT_THAT(message, StartsWith(at_line(folder, 4)));
  EXPECT_THAT(message, HasSubstr("vehicle.override.mass_kg: must be in (0, 10000] kg, got '-4.5'"));
}

TEST(MissionLoad, InlineVehicleIsReadInFull) {
  const MissionFolder folder;
  const std::string inline_vehicle =
      "vehicle:\n"
      "  name: Wing\n"
      "  type: fixed_wing\n"
      "  mass_kg: 2\n"
      "  max_power_w: 200\n"
      "  cruise_speed_mps: 18\n"
      "  fixed_wing: {wing_area_m2: 0.4, wing_span_m: 1.6, cd0: 0.03, induced_drag_k: 0.06,"
      " cl_max: 1.2, load_factor_max: 3}\n"
      "  descent:\n"
      "    frontal_area_m2: 0.08\n"
      "    ballistic_drag_coef: {mean: 0.9, std: 0.2}\n"
      "    initial_speed_mps: {mean: 18, std: 2}\n"
      "    initial_vertical_speed_mps: {mean: 0, std: 1}\n"
      "    glide_speed_mps: 15\n"
      "    glide_ratio: {mean: 10, std: 2}\n"
      "    impact_area_ballistic_m2: 0.016\n"
      "    impact_area_glide_m2: 0.004\n"
      "    characteristic_radius_m: 0.8\n";
  const Mission m = folder.load(replaced(base_mission_yaml(), "vehicle: Talon\n", inline_vehicle));
  EXPECT_EQ(m.vehicle.name, "Wing");
  EXPECT_EQ(m.vehicle.fixed_wing.wing_area_m2, 0.4);
  EXPECT_EQ(m.vehicle_source, "");
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "vehicle: Talon\n",
                               replaced(inline_vehicle, "    glide_speed_mps: 15\n", "")));
  EXPECT_THAT(message, StartsWith(at_line(folder, 12)));
  EXPECT_THAT(message, HasSubstr("missing required key 'vehicle.descent.glide_speed_mps'"));
}

TEST(MissionLoad, NoFlyFeaturesCoveringNoCellOrEveryCellAreWarnedAbout) {
  const MissionFolder folder;
  // Feature 0: the whole world. Feature 1: a degree square far from the map (0..1 E, 0..1 N).
  test::write_text(
      folder / "nofly.geojson",
      R"({"type":"FeatureCollection","features":[)"
      R"({"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":)"
      R"([[[-180,-90],[180,-90],[180,90],[-180,90],[-180,-90]]]}},)"
      R"({"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":)"
      R"([[[0,0],[1,0],[1,1],[0,1],[0,0]]]}}]})");
  const Mission m =
      folder.load(replaced(base_mission_yaml(), "layers: {crs: local,\n",
                           "layers: {crs: local,\n  no_fly: {file: nofly.geojson},\n"));
  ASSERT_TRUE(m.layers.no_fly.has_value());
  for (const double v : m.layers.no_fly->values())
    ASSERT_EQ(v, 1.0);  // the whole world covers every cell
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_THAT(m.warnings[0], HasSubstr("layers.no_fly: 'nofly.geojson' layer 'nofly', feature 0 "
                                       "covers every cell of the map"));
  EXPECT_THAT(m.warnings[1], HasSubstr("feature 1 covers no cell of the map"));
}

TEST(MissionLoad, ANoFlyPolygonInLocalMetresIsRefusedNamingFileAndFeature) {
  const MissionFolder folder;
  test::write_text(folder / "nofly.geojson",
                   R"({"type":"FeatureCollection","features":[)"
                   R"({"type":"Feature","properties":{},"geometry":{"type":"Polygon",)"
                   R"("coordinates":[[[100,100],[300,100],[300,300],[100,300],[100,100]]]}}]})");
  const std::string message =
      folder.error_of(replaced(base_mission_yaml(), "layers: {crs: local,\n",
                               "layers: {crs: local,\n  no_fly: {file: nofly.geojson},\n"));
  EXPECT_THAT(message, HasSubstr("layers.no_fly.file"));
  EXPECT_THAT(message, HasSubstr("feature 0"));
  EXPECT_THAT(message, HasSubstr("not a longitude/latitude"));
}

TEST(MissionLoad, VectorNoFlyIsRasterisedOntoThePopulationGrid) {
  const MissionFolder folder;
  const GeoFrame frame(GeoPoint{44.4, 8.93, 0.0});
  // A square 10 m inside the cell north 500-600 m, east 200-300 m (row 4, column 2).
  std::string ring;
  for (const Vec2& ne :
       {Vec2(510, 210), Vec2(510, 290), Vec2(590, 290), Vec2(590, 210), Vec2(510, 210)}) {
    const GeoPoint p = frame.to_geo(Vec3(ne.x(), ne.y(), 0.0));
    ring += std::string(ring.empty() ? "" : ",") + "[" + missions_detail::format_double(p.lon_deg) +
            "," + missions_detail::format_double(p.lat_deg) + "]";
  }
  test::write_text(folder / "nofly.geojson",
                   R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},)"
                   R"("geometry":{"type":"Polygon","coordinates":[[)" +
                       ring + "]]}}]}");
  const Mission m =
      folder.load(replaced(base_mission_yaml(), "layers: {crs: local,\n",
                           "layers: {crs: local,\n  no_fly: {file: nofly.geojson},\n"));
  ASSERT_TRUE(m.layers.no_fly.has_value());
  double marked = 0.0;
  for (double v : m.layers.no_fly->values())
    marked += v;
  EXPECT_EQ(marked, 1.0);
  EXPECT_EQ((*m.layers.no_fly)(4, 2), 1.0);
  ASSERT_EQ(m.layer_sources.size(), 2u);
  EXPECT_EQ(m.layer_sources[1].layer, "no_fly");
  EXPECT_TRUE(m.warnings.empty());
}

TEST(MissionLoad, ParseMissionResolvesAgainstTheBaseFolder) {
  const MissionFolder folder;
  const Mission m = parse_mission(base_mission_yaml(), folder.path(), "inline text");
  EXPECT_EQ(m.layer_sources[0].file, folder / "pop.asc");
  EXPECT_TRUE(m.file.empty());
  try {
    parse_mission(replaced(base_mission_yaml(), "seed: 7", "seed: x"), folder.path(), "inline");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), StartsWith("inline:11:7: seed: "));
  }
}

// ---- layers in other CRSs

const char* const kWgs84Prj =
    R"(GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563]],)"
    R"(PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]])";

// 20 x 10 cells of 0.001 deg around the fixture reference (44.4 N, 8.93 E), 5 people each.
void write_wgs84_population(const MissionFolder& folder, const std::string& name) {
  std::string text = "ncols 20\nnrows 10\nxllcorner 8.92\nyllcorner 44.395\ncellsize 0.001\n";
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 20; ++c)
      text += c > 0 ? " 5" : "5";
    text += "\n";
  }
  test::write_text(folder / (name + ".asc"), text);
  test::write_text(folder / (name + ".prj"), kWgs84Prj);
}

std::string with_population(const std::string& file, const std::string& units,
                            const std::string& crs_line = "{") {
  std::string yaml = replaced(base_mission_yaml(), "{file: pop.asc, units: people_per_hectare}",
                              "{file: " + file + ", units: " + units + "}");
  return replaced(yaml, "layers: {crs: local,", "layers: " + crs_line);
}

TEST(MissionLoad, APopulationInWgs84IsReprojectedOntoTheFootprintGrid) {
  const MissionFolder folder;
  write_wgs84_population(folder, "pop4326");
  const Mission m = folder.load(with_population("pop4326.asc", "people_per_cell"));
  const LayerSource& s = m.layer_sources.front();
  EXPECT_TRUE(s.reprojected);
  EXPECT_FALSE(m.layers_crs_local);
  ASSERT_TRUE(s.source_people && s.people_outside_map);
  EXPECT_NEAR(*s.source_people, 1000.0, 1e-9);  // 200 cells of 5 people
  const GridGeometry& g = m.layers.geometry();
  // The source cell: 111.12 m of latitude by 79.67 m of longitude at 44.4 N, sqrt = 94.1 m.
  EXPECT_EQ(g.cell_m, 94.1);
  double in_map = 0.0;
  for (const double d : m.layers.population_ppm2.values())
    in_map += d * g.cell_area_m2();
  // The grid inside the footprint loses under one cell along each edge: 1.59 km x 1.11 km less
  // 94 m each way keeps more than (1 - 94/1590)(1 - 94/1110) = 86 % of the people.
  EXPECT_GT(in_map, 0.86 * 1000.0);
  EXPECT_NEAR(in_map + *s.people_outside_map, 1000.0, 1e-6);
}

TEST(MissionLoad, AGridKeyGivesTheMissionGridOfAReprojectedPopulation) {
  const MissionFolder folder;
  write_wgs84_population(folder, "pop4326");
  const Mission m = folder.load(with_population(
      "pop4326.asc", "people_per_cell",
      "{grid: {cell_m: 50, west_m: -500, south_m: -300, east_m: 500, north_m: 300},"));
  EXPECT_EQ(m.layers.geometry(), (GridGeometry{300.0, -500.0, 50.0, 12, 20}));
  // 1000 m x 600 m of a 0.02 x 0.01 deg raster of (nearly) uniform people; a degree is 79665 m
  // east and 111120 m north at 44.4 N on WGS84.
  double in_map = 0.0;
  for (const double d : m.layers.population_ppm2.values())
    in_map += d * 2500.0;
  const double share = 1000.0 * 600.0 / (0.02 * 79665.0 * 0.01 * 111120.0);
  EXPECT_NEAR(in_map, 1000.0 * share, 0.005 * 1000.0 * share);  // the issue's 0.5 %
  const std::string bad =
      folder.error_of(with_population("pop4326.asc", "people_per_cell",
                                      "{grid: {cell_m: 30, west_m: 0, south_m: 0, east_m: 100, "
                                      "north_m: 90},"));
  EXPECT_THAT(bad, HasSubstr("layers.grid.east_m"));
  EXPECT_THAT(bad, HasSubstr("whole number"));
}

TEST(MissionLoad, ARasterWithoutCrsNeedsCrsLocal) {
  const MissionFolder folder;
  const std::string message = folder.error_of(with_population("pop.asc", "people_per_hectare"));
  EXPECT_THAT(message, HasSubstr("layers.population.file"));
  EXPECT_THAT(message, HasSubstr("'pop.asc' declares no CRS"));
  EXPECT_THAT(message, HasSubstr("crs: local"));
}

TEST(MissionLoad, CrsLocalRefusesARasterInAnotherCrs) {
  const MissionFolder folder;
  write_wgs84_population(folder, "pop4326");
  const std::string message =
      folder.error_of(with_population("pop4326.asc", "people_per_cell", "{crs: local,"));
  EXPECT_THAT(message, HasSubstr("'pop4326.asc' declares a CRS other than the mission frame"));
}

TEST(MissionLoad, ARasterInTheMissionFrameCrsIsReadAsItIs) {
  const MissionFolder folder;
  test::write_text(folder / "framed.asc", test::uniform_asc(10, 10, 100.0, 10.0));
  test::write_text(folder / "framed.prj", GeoFrame({44.4, 8.93, 0.0}).crs_wkt());
  const Mission m = folder.load(with_population("framed.asc", "people_per_hectare"));
  EXPECT_FALSE(m.layer_sources.front().reprojected);
  EXPECT_EQ(m.layers.geometry(), (GridGeometry{1000.0, 0.0, 100.0, 10, 10}));
  EXPECT_EQ(m.layers.population_ppm2(3, 3), 10.0 / 1e4);
}

}  // namespace
}  // namespace riskplan
