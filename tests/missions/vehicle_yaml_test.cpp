#include "vehicle_yaml.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "riskplan/core/error.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"

namespace riskplan::missions_detail {
namespace {

using ::testing::HasSubstr;

YamlValue doc(const std::string& text) {
  return YamlValue(parse_yaml_text(text, "v.yaml"), "v.yaml");
}

std::string error_reading(const std::string& text) {
  try {
    read_vehicle(doc(text));
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the vehicle was accepted:\n" << text;
  return "";
}

// A complete rotorcraft; tests break one line of it (the line numbers are fixed).
const std::string kQuad =
    "name: Quad\n"           // 1
    "type: rotorcraft\n"     // 2
    "mass_kg: 1.2\n"         // 3
    "max_power_w: 300\n"     // 4
    "cruise_speed_mps: 8\n"  // 5
    "rotorcraft: {rotor_radius_m: 0.1, rotor_count: 4, parasite_drag_area_m2: 0.01,"
    " max_speed_mps: 12}\n"                              // 6
    "descent:\n"                                         // 7
    "  frontal_area_m2: 0.02\n"                          // 8
    "  ballistic_drag_coef: {mean: 0.7, std: 0.2}\n"     // 9
    "  initial_speed_mps: {min: 0, max: 12}\n"           // 10
    "  initial_vertical_speed_mps: {mean: 0, std: 1}\n"  // 11
    "  glide_speed_mps: 7\n"                             // 12
    "  glide_ratio: 2.5\n"                               // 13
    "  impact_area_ballistic_m2: 0.004\n"                // 14
    "  impact_area_glide_m2: 0.001\n"                    // 15
    "  characteristic_radius_m: 0.2\n";                  // 16

std::string with(const std::string& from, const std::string& to) {
  std::string text = kQuad;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos)
    text.replace(at, from.size(), to);
  return text;
}

TEST(VehicleYaml, ReadsACompleteRotorcraftWithDefaults) {
  const Vehicle v = read_vehicle(doc(kQuad));
  EXPECT_EQ(v.name, "Quad");
  EXPECT_EQ(v.type, VehicleType::rotorcraft);
  EXPECT_EQ(v.rotorcraft.rotor_count, 4);
  EXPECT_EQ(v.rotorcraft.induced_power_factor, RotorcraftParams{}.induced_power_factor);
  EXPECT_EQ(v.descent.initial_speed_mps, Distribution::uniform(0, 12));
  EXPECT_EQ(v.descent.ballistic_drag_coef, Distribution::normal(0.7, 0.2));
  EXPECT_EQ(v.descent.glide_ratio, Distribution::fixed(2.5));
  EXPECT_EQ(v.descent.parachute_area_m2, 0.0);  // no parachute unless given
  EXPECT_EQ(v.endurance_s, 0.0);                // unknown unless given
}

TEST(VehicleYaml, MissingFieldIsNamed) {
  const std::string message = error_reading(with("  glide_speed_mps: 7\n", ""));
  EXPECT_THAT(message, HasSubstr("v.yaml:8:3: missing required key 'descent.glide_speed_mps'"));
}

TEST(VehicleYaml, OtherTypeSectionIsRefused) {
  const std::string message = error_reading(with("type: rotorcraft", "type: fixed_wing"));
  EXPECT_THAT(message, HasSubstr("v.yaml:6:"));
  EXPECT_THAT(message, HasSubstr("a fixed_wing vehicle takes a 'fixed_wing' section"));
}

TEST(VehicleYaml, UnknownTypeListsTheTypes) {
  const std::string message = error_reading(with("type: rotorcraft", "type: blimp"));
  EXPECT_THAT(message, HasSubstr("v.yaml:2:7: type: unknown vehicle type 'blimp'"));
  EXPECT_THAT(message, HasSubstr("fixed_wing, rotorcraft"));
}

TEST(VehicleYaml, RotorCountMustBeAWholeNumber) {
  EXPECT_THAT(error_reading(with("rotor_count: 4", "rotor_count: 3.5")),
              HasSubstr("rotorcraft.rotor_count: expected a whole number"));
  EXPECT_THAT(error_reading(with("rotor_count: 4", "rotor_count: 0")),
              HasSubstr("rotorcraft.rotor_count: must be a whole number in [1, 64]"));
}

TEST(VehicleYaml, DistributionsAreCheckedWithTheirKey) {
  EXPECT_THAT(
      error_reading(with("{mean: 0.7, std: 0.2}", "{mean: 0.7, std: -0.2}")),
      HasSubstr("v.yaml:9:41: descent.ballistic_drag_coef.std: must be in [0, 10], got '-0.2'"));
  EXPECT_THAT(error_reading(with("{min: 0, max: 12}", "{min: 5, max: 1}")),
              HasSubstr("descent.initial_speed_mps: max must be >= min"));
  EXPECT_THAT(error_reading(with("{min: 0, max: 12}", "{min: 0, mean: 12}")),
              HasSubstr("unknown key 'descent.initial_speed_mps.min'"));
  EXPECT_THAT(error_reading(with("glide_ratio: 2.5", "glide_ratio: [2.5]")),
              HasSubstr("descent.glide_ratio: expected a number, {mean: .., std: ..}"));
}

TEST(VehicleYaml, ParachuteFieldsAreRequiredWithACanopy) {
  const std::string message =
      error_reading(with("  glide_ratio: 2.5\n", "  glide_ratio: 2.5\n  parachute_area_m2: 0.5\n"));
  EXPECT_THAT(message, HasSubstr("missing required key 'descent.parachute_drag_coef'"));
}

TEST(VehicleYaml, VehicleValidateMessageGetsFileAndLine) {
  // Each value is in range on its own; Vehicle::validate sees the cruise above the top speed.
  const std::string message = error_reading(with("cruise_speed_mps: 8", "cruise_speed_mps: 20"));
  EXPECT_EQ(message.rfind("v.yaml:1:1: vehicle 'Quad' is not valid: ", 0), 0u) << message;
  EXPECT_THAT(message, HasSubstr("max_speed_mps"));
}

TEST(VehicleYaml, NegativeAndNonFiniteValuesAreRefused) {
  EXPECT_THAT(error_reading(with("mass_kg: 1.2", "mass_kg: -1.2")),
              HasSubstr("v.yaml:3:10: mass_kg: must be in (0, 10000] kg, got '-1.2'"));
  EXPECT_THAT(error_reading(with("max_power_w: 300", "max_power_w: .inf")),
              HasSubstr("max_power_w: must be a finite number, got '.inf'"));
}

TEST(VehicleYaml, PartialKeysChangeOnlyWhatIsGiven) {
  Vehicle v = catalogue_vehicle("Talon");
  const Vehicle before = v;
  read_vehicle_into(doc("mass_kg: 4.2\ndescent: {glide_speed_mps: 15}\n"), VehicleKeys::partial, v);
  EXPECT_EQ(v.mass_kg, 4.2);
  EXPECT_EQ(v.descent.glide_speed_mps, 15.0);
  v.mass_kg = before.mass_kg;
  v.descent.glide_speed_mps = before.descent.glide_speed_mps;
  EXPECT_EQ(v, before);
}

TEST(VehicleYaml, WriteThenReadGivesTheSameVehicle) {
  std::vector<Vehicle> vehicles;
  for (const std::string& name : catalogue_vehicle_names())
    vehicles.push_back(catalogue_vehicle(name));
  vehicles.back().notes = "two\nlines: with # and 'quotes'\n";
  for (const Vehicle& v : vehicles) {
    // Nested and followed by another key, as in a mission file.
    YAML::Emitter out;
    out << YAML::BeginMap << YAML::Key << "vehicle" << YAML::Value;
    write_vehicle(out, v);
    out << YAML::Key << "after" << YAML::Value << 1 << YAML::EndMap;
    ASSERT_TRUE(out.good()) << out.GetLastError();
    const Vehicle back = read_vehicle(doc(out.c_str()).at("vehicle"));
    EXPECT_EQ(back.notes, v.notes);
    EXPECT_EQ(back, v) << out.c_str();
  }
}

}  // namespace
}  // namespace riskplan::missions_detail
