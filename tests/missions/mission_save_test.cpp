#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mission_fixture.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/geoid.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"

namespace riskplan {
namespace {

using test::base_mission_yaml;
using test::expect_same_mission;
using test::MissionFolder;
using test::replaced;
using ::testing::HasSubstr;
using ::testing::Not;

std::filesystem::path example_file() {
  return test::source_dir() / "missions" / "examples" / "coastal_town.yaml";
}

TEST(MissionSave, ExampleRoundTripsToAnEqualMission) {
  const Mission original = load_mission(example_file());
  const test::TempDir out;
  save_mission(original, out / "saved.yaml");
  const Mission reloaded = load_mission(out / "saved.yaml");
  expect_same_mission(original, reloaded);
  // Saving the reloaded mission writes the same text again: nothing drifts from save to save.
  save_mission(reloaded, out / "again.yaml");
  EXPECT_EQ(test::read_text(out / "saved.yaml"), test::read_text(out / "again.yaml"));
}

TEST(MissionSave, ATerrainsVerticalDatumAndGeoidRoundTrip) {
  const MissionFolder folder;
  std::filesystem::copy_file(kDefaultGeoidFile, folder / "geoid.gtx");
  const Mission original = folder.load(
      test::mission_with_dem_yaml(folder, ", vertical_datum: egm96, geoid_file: geoid.gtx"));
  const test::TempDir out;
  save_mission(original, out / "saved.yaml");
  const std::string text = test::read_text(out / "saved.yaml");
  EXPECT_THAT(text, HasSubstr("vertical_datum: egm96"));
  EXPECT_THAT(text, HasSubstr("geoid.gtx"));
  const Mission reloaded = load_mission(out / "saved.yaml");
  expect_same_mission(original, reloaded);  // layer sources and terrain heights alike
  EXPECT_EQ(reloaded.layer_sources[1].geoid_file, folder / "geoid.gtx");
}

TEST(MissionSave, AReprojectedPopulationRoundTripsWithItsGrid) {
  const Mission original =
      load_mission(test::source_dir() / "missions" / "examples" / "wgs84_town.yaml");
  ASSERT_TRUE(original.layer_sources.front().reprojected);
  const test::TempDir out;
  save_mission(original, out / "saved.yaml");
  const std::string text = test::read_text(out / "saved.yaml");
  EXPECT_THAT(text, HasSubstr("grid: {cell_m: 40"));
  EXPECT_THAT(text, Not(HasSubstr("crs: local")));  // the GeoTIFF declares its CRS
  const Mission reloaded = load_mission(out / "saved.yaml");
  EXPECT_EQ(reloaded.layers.geometry(), original.layers.geometry());
  expect_same_mission(original, reloaded);
}

TEST(MissionSave, LayerPathsAreRelativeToTheOutputFolder) {
  const Mission m = load_mission(example_file());
  const auto data = test::source_dir() / "missions" / "examples";
  const std::string beside = mission_to_yaml(m, data);
  EXPECT_THAT(beside, HasSubstr("file: data/population.asc"));
  EXPECT_THAT(beside, HasSubstr("file: data/no_fly.geojson"));
  const std::string below = mission_to_yaml(m, data / "deeper" / "folder");
  EXPECT_THAT(below, HasSubstr("file: ../../data/population.asc"));
}

TEST(MissionSave, CatalogueVehicleIsWrittenByName) {
  const MissionFolder folder;
  const Mission m = folder.load(base_mission_yaml());
  const std::string text = mission_to_yaml(m, folder.path());
  EXPECT_THAT(text, HasSubstr("vehicle: Talon\n"));
}

TEST(MissionSave, ChangedVehicleIsWrittenInFullAndRoundTrips) {
  const MissionFolder folder;
  Mission m = folder.load(base_mission_yaml());
  m.vehicle.mass_kg = 3.9;  // no longer the catalogue's Talon although vehicle_source says so
  save_mission(m, folder / "out.yaml");
  const std::string text = test::read_text(folder / "out.yaml");
  EXPECT_THAT(text, HasSubstr("mass_kg: 3.9"));
  EXPECT_THAT(text, HasSubstr("wing_span_m: 1.718"));
  const Mission reloaded = load_mission(folder / "out.yaml");
  EXPECT_EQ(reloaded.vehicle, m.vehicle);
  EXPECT_EQ(reloaded.vehicle_source, "");
}

TEST(MissionSave, OverridesGoalsAndWaypointsRoundTrip) {
  const MissionFolder folder;
  const std::string yaml =
      replaced(base_mission_yaml(), "vehicle: Talon",
               "vehicle: {catalogue: Phantom 4, override: {descent: {glide_speed_mps: 6.25}}}") +
      "  - name: W\n"
      "    waypoints:\n"
      "      - {north_m: 100.125, east_m: 100, altitude_m: 50}\n"
      "      - {north_m: 300, east_m: 400.3, altitude_m: 60}\n"
      "      - {north_m: 700, east_m: 300, altitude_m: 60}\n"
      "    airspeed_mps: 9.5\n"
      "    turn_rate_deg_s: 13.7\n"
      "goal: {north_m: 800.5, east_m: 800, altitude_m: 55, heading_deg: 33.3,"
      " heading_tolerance_deg: 12.1, position_tolerance_m: 30}\n";
  const Mission m = folder.load(replaced(replaced(yaml, "heading_deg: 90}", "heading_deg: 77.7}"),
                                         "airspeed_mps: 20, turn_rate_deg_s: 0",
                                         "airspeed_mps: 12, turn_rate_deg_s: 0.5"));
  std::filesystem::create_directories(folder / "sub");
  save_mission(m, folder / "sub" / "out.yaml");
  const Mission reloaded = load_mission(folder / "sub" / "out.yaml");
  expect_same_mission(m, reloaded);
  EXPECT_THAT(test::read_text(folder / "sub" / "out.yaml"), HasSubstr("file: ../pop.asc"));
}

TEST(MissionSave, FlownBeforeRoundTrips) {
  const MissionFolder folder;
  const Mission m = folder.load(test::mission_flown_before_yaml(4.0));
  save_mission(m, folder / "out.yaml");
  const Mission reloaded = load_mission(folder / "out.yaml");
  ASSERT_TRUE(reloaded.flown_before.has_value());
  expect_same_mission(m, reloaded);
}

TEST(MissionSave, MissionWithoutLayerSourcesIsRefused) {
  const MissionFolder folder;
  Mission m = folder.load(base_mission_yaml());
  m.layer_sources.clear();
  try {
    mission_to_yaml(m, folder.path());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()),
                HasSubstr("layer 'population' has no entry in layer_sources"));
  }
}

TEST(MissionSave, UnwritableFileIsFileError) {
  const MissionFolder folder;
  const Mission m = folder.load(base_mission_yaml());
  EXPECT_THROW(save_mission(m, folder / "no" / "such" / "folder" / "m.yaml"), FileError);
}

}  // namespace
}  // namespace riskplan
