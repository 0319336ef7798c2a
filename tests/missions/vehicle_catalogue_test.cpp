#include "riskplan/missions/vehicle_catalogue.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan_test/support.hpp"
#include "vehicle_yaml.hpp"
#include "yaml_support.hpp"

namespace riskplan {
namespace {

using ::testing::HasSubstr;

TEST(VehicleCatalogue, HasTheAircraftOfTheSourceTables) {
  const auto names = catalogue_vehicle_names();
  for (const char* expected : {"Talon", "Phantom 4", "Inspire 2", "Disco", "Mavic", "Bebop",
                               "Talon (003)", "Phantom 4 (003)", "Penguin C"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size())
      << "names must be unique";
}

TEST(VehicleCatalogue, EveryVehicleValidatesAndNamesItsAssumptions) {
  for (const std::string& name : catalogue_vehicle_names()) {
    const Vehicle v = catalogue_vehicle(name);
    EXPECT_EQ(v.name, name);
    EXPECT_NO_THROW(v.validate()) << name;
    EXPECT_THAT(v.notes, HasSubstr("Assumed")) << name;
  }
}

TEST(VehicleCatalogue, KeepsTheTableValues) {
  const Vehicle talon = catalogue_vehicle("Talon");  // 001 Table 2
  EXPECT_EQ(talon.type, VehicleType::fixed_wing);
  EXPECT_EQ(talon.mass_kg, 3.75);
  EXPECT_EQ(talon.descent.frontal_area_m2, 0.1);
  EXPECT_EQ(talon.descent.characteristic_radius_m, 0.88);
  EXPECT_EQ(talon.descent.initial_speed_mps, Distribution::normal(18, 2.5));
  EXPECT_EQ(talon.descent.glide_ratio, Distribution::normal(12, 2));
  EXPECT_EQ(talon.endurance_s, 1.25 * 3600.0);
  const Vehicle talon3 = catalogue_vehicle("Talon (003)");  // 003 Table I
  EXPECT_EQ(talon3.descent.initial_speed_mps, Distribution::normal(18, 3));
  EXPECT_EQ(talon3.descent.initial_vertical_speed_mps, Distribution::normal(0, 4));
  const Vehicle phantom = catalogue_vehicle("Phantom 4");
  EXPECT_EQ(phantom.type, VehicleType::rotorcraft);
  EXPECT_EQ(phantom.descent.initial_speed_mps, Distribution::uniform(0, 15));
  EXPECT_EQ(phantom.rotorcraft.max_speed_mps, 15.0);
  const Vehicle phantom3 = catalogue_vehicle("Phantom 4 (003)");
  EXPECT_EQ(phantom3.descent.initial_speed_mps, Distribution::normal(10, 3));
  EXPECT_EQ(phantom3.descent.initial_vertical_speed_mps, Distribution::normal(0, 2));
  const Vehicle bebop = catalogue_vehicle("Bebop");
  EXPECT_EQ(bebop.descent.parachute_drag_coef, Distribution::normal(0.3, 0.2));
  const Vehicle penguin = catalogue_vehicle("Penguin C");  // 004 Table 2
  EXPECT_EQ(penguin.mass_kg, 16.0);
  EXPECT_EQ(penguin.cruise_speed_mps, 21.0);
  EXPECT_EQ(penguin.descent.parachute_area_m2, 12.57);
  EXPECT_EQ(penguin.descent.parachute_drag_coef, Distribution::normal(1.14, 0.2));
  EXPECT_EQ(penguin.descent.impact_area_ballistic_m2, 0.02);
  EXPECT_EQ(penguin.descent.impact_area_glide_m2, 0.005);
  EXPECT_EQ(penguin.endurance_s, 4.0 * 3600.0);
}

// Reference altitude 0 and flight at 50 m: the conditions of the coastal example (000).
constexpr double kFlightAltitudeM = 50.0;

PrimitiveFeasibility feasibility_of(const Vehicle& v, double speed_mps, double turn_deg_s) {
  Primitive p;
  p.airspeed_mps = speed_mps;
  p.turn_rate_radps = deg_to_rad(turn_deg_s);
  p.duration_s = 10.0;
  return check_feasibility(p, v, FlightConditions{kFlightAltitudeM, kStandardGravity_mps2});
}

TEST(VehicleCatalogue, FixedWingsCruiseAndTurnWithinTheirLimits) {
  for (const std::string& name : catalogue_vehicle_names()) {
    const Vehicle v = catalogue_vehicle(name);
    if (v.type != VehicleType::fixed_wing)
      continue;
    for (double turn_deg_s : {0.0, 10.0, -10.0}) {
      const auto f = feasibility_of(v, v.cruise_speed_mps, turn_deg_s);
      EXPECT_TRUE(f.feasible) << name << " at " << turn_deg_s << " deg/s: " << f.reason;
      ASSERT_TRUE(f.lift_coefficient.has_value());
      EXPECT_LT(*f.lift_coefficient, v.fixed_wing.cl_max) << name;
      EXPECT_LT(f.power_required_w, v.max_power_w) << name;
    }
    // 001 gives each fixed wing an uncontrolled glide speed; the wing must hold it level too.
    EXPECT_TRUE(feasibility_of(v, v.descent.glide_speed_mps, 0.0).feasible) << name;
  }
}

TEST(VehicleCatalogue, RotorcraftHoverCruiseAndReachTopSpeed) {
  for (const std::string& name : catalogue_vehicle_names()) {
    const Vehicle v = catalogue_vehicle(name);
    if (v.type != VehicleType::rotorcraft)
      continue;
    for (double speed : {0.0, v.cruise_speed_mps, v.rotorcraft.max_speed_mps}) {
      const auto f = feasibility_of(v, speed, 0.0);
      EXPECT_TRUE(f.feasible) << name << " at " << speed << " m/s: " << f.reason;
      EXPECT_GT(f.power_margin_w, 0.0) << name;
    }
  }
}

TEST(VehicleCatalogue, UnknownNameListsTheCatalogue) {
  try {
    catalogue_vehicle("Talonn");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr("unknown vehicle 'Talonn'"));
    EXPECT_THAT(message, HasSubstr("did you mean 'Talon'"));
    for (const std::string& name : catalogue_vehicle_names()) {
      EXPECT_THAT(message, HasSubstr(name));
    }
  }
  EXPECT_THROW(catalogue_vehicle("talon"), InputError);  // names are case-sensitive
}

TEST(VehicleCatalogue, EmbeddedCopyMatchesTheSourceFile) {
  // The library carries the catalogue compiled in; it must be the file in the source tree.
  const auto path = test::source_dir() / "missions" / "data" / "vehicles.yaml";
  const std::string text = test::read_text(path);
  const missions_detail::YamlValue root(missions_detail::parse_yaml_text(text, path.string()),
                                        path.string());
  const auto entries = root.at("vehicles").items(true);
  const auto names = catalogue_vehicle_names();
  ASSERT_EQ(entries.size(), names.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(missions_detail::read_vehicle(entries[i]), catalogue_vehicle(names[i]));
  }
}

}  // namespace
}  // namespace riskplan
