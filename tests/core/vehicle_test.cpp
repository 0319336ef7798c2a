#include "riskplan/core/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "riskplan/core/error.hpp"

#include "riskplan_test/vehicles.hpp"
namespace riskplan {
namespace {

using test::phantom;
using test::talon;

std::string validation_message(const Vehicle& v) {
  try {
    v.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

bool mentions(const std::string& message, const std::string& fragment) {
  return message.find(fragment) != std::string::npos;
}

TEST(Vehicle, ToStringNamesEachType) {
  EXPECT_EQ(to_string(VehicleType::fixed_wing), "fixed_wing");
  EXPECT_EQ(to_string(VehicleType::rotorcraft), "rotorcraft");
}

TEST(Vehicle, ValidateAcceptsTheTable2Vehicles) {
  EXPECT_NO_THROW(talon().validate());
  EXPECT_NO_THROW(phantom().validate());
}

TEST(Vehicle, ValidateNamesVehicleFieldAndValue) {
  Vehicle v = talon();
  v.fixed_wing.wing_area_m2 = 0.0;
  EXPECT_EQ(validation_message(v), "vehicle 'Talon': fixed_wing.wing_area_m2 must be > 0, got 0");
}

TEST(Vehicle, ValidateListsEveryBadFieldInOneMessage) {
  Vehicle v = talon();
  v.mass_kg = -1.0;
  v.fixed_wing.load_factor_max = 0.5;
  v.descent.glide_speed_mps = std::nan("");
  const std::string message = validation_message(v);
  EXPECT_TRUE(mentions(message, "vehicle 'Talon': mass_kg must be > 0, got -1")) << message;
  EXPECT_TRUE(mentions(message, "fixed_wing.load_factor_max must be finite and >= 1, got 0.5"))
      << message;
  EXPECT_TRUE(mentions(message, "descent.glide_speed_mps must be finite, got nan")) << message;
}

TEST(Vehicle, ValidateRefusesEachBadTopLevelField) {
  const auto refused = [](void (*change)(Vehicle&), const std::string& field) {
    Vehicle v = talon();
    change(v);
    const std::string message = validation_message(v);
    EXPECT_TRUE(mentions(message, "vehicle 'Talon': " + field)) << message;
  };
  refused([](Vehicle& v) { v.max_power_w = 0.0; }, "max_power_w");
  refused([](Vehicle& v) { v.cruise_speed_mps = -3.0; }, "cruise_speed_mps");
  refused([](Vehicle& v) { v.endurance_s = -1.0; }, "endurance_s");
  refused([](Vehicle& v) { v.mass_kg = std::numeric_limits<double>::infinity(); }, "mass_kg");
  refused([](Vehicle& v) { v.fixed_wing.wing_span_m = 0.0; }, "fixed_wing.wing_span_m");
  refused([](Vehicle& v) { v.fixed_wing.cd0 = -0.01; }, "fixed_wing.cd0");
  refused([](Vehicle& v) { v.fixed_wing.induced_drag_k = std::nan(""); },
          "fixed_wing.induced_drag_k");
  refused([](Vehicle& v) { v.fixed_wing.cl_max = 0.0; }, "fixed_wing.cl_max");
  refused([](Vehicle& v) { v.descent.frontal_area_m2 = 0.0; }, "descent.frontal_area_m2");
  refused([](Vehicle& v) { v.descent.parachute_area_m2 = -1.0; }, "descent.parachute_area_m2");
  refused([](Vehicle& v) { v.descent.parachute_deploy_delay_s = -2.0; },
          "descent.parachute_deploy_delay_s");
  refused([](Vehicle& v) { v.descent.impact_area_ballistic_m2 = -0.1; },
          "descent.impact_area_ballistic_m2");
  refused([](Vehicle& v) { v.descent.impact_area_glide_m2 = std::nan(""); },
          "descent.impact_area_glide_m2");
  refused([](Vehicle& v) { v.descent.characteristic_radius_m = -0.88; },
          "descent.characteristic_radius_m");
}

TEST(Vehicle, RotorcraftFieldsAreCheckedOnlyForRotorcraft) {
  // talon() leaves every rotorcraft field at zero, which would be invalid for a rotorcraft.
  Vehicle fixed = talon();
  EXPECT_EQ(validation_message(fixed), "(accepted)");
  fixed.type = VehicleType::rotorcraft;
  const std::string message = validation_message(fixed);
  EXPECT_TRUE(mentions(message, "rotorcraft.rotor_radius_m must be > 0, got 0")) << message;
  EXPECT_TRUE(mentions(message, "rotorcraft.rotor_count must be >= 1, got 0")) << message;
  EXPECT_TRUE(mentions(message, "rotorcraft.max_speed_mps")) << message;
  EXPECT_FALSE(mentions(message, "fixed_wing.")) << message;
}

TEST(Vehicle, FixedWingFieldsAreCheckedOnlyForFixedWings) {
  Vehicle rotor = phantom();
  EXPECT_EQ(validation_message(rotor), "(accepted)");
  rotor.type = VehicleType::fixed_wing;
  const std::string message = validation_message(rotor);
  EXPECT_TRUE(mentions(message, "vehicle 'Phantom 4': fixed_wing.wing_area_m2 must be > 0"))
      << message;
  EXPECT_FALSE(mentions(message, "rotorcraft.")) << message;
}

TEST(Vehicle, RotorcraftRefusesBadRotorDataAndCruiseAboveTopSpeed) {
  Vehicle v = phantom();
  v.rotorcraft.induced_power_factor = 0.9;
  v.rotorcraft.parasite_drag_area_m2 = -0.01;
  v.cruise_speed_mps = 21.0;  // the shared Phantom's top speed is 20 m/s
  const std::string message = validation_message(v);
  EXPECT_TRUE(mentions(message, "rotorcraft.induced_power_factor must be finite and >= 1, got 0.9"))
      << message;
  EXPECT_TRUE(mentions(message, "rotorcraft.parasite_drag_area_m2")) << message;
  EXPECT_TRUE(mentions(message, "cruise_speed_mps 21 exceeds rotorcraft.max_speed_mps 20"))
      << message;
}

TEST(Vehicle, DistributionsAreValidatedUnderTheirFieldNames) {
  Vehicle v = talon();
  v.descent.ballistic_drag_coef = Distribution::normal(0.9, -0.2);
  EXPECT_TRUE(mentions(validation_message(v), "descent.ballistic_drag_coef"))
      << validation_message(v);
  v = talon();
  v.descent.initial_speed_mps = Distribution::uniform(15.0, 5.0);
  EXPECT_TRUE(mentions(validation_message(v), "descent.initial_speed_mps"));
  v = talon();
  v.descent.initial_vertical_speed_mps = Distribution::fixed(std::nan(""));
  EXPECT_TRUE(mentions(validation_message(v), "descent.initial_vertical_speed_mps"));
  v = talon();
  v.descent.glide_ratio = Distribution::fixed(0.0);
  EXPECT_TRUE(mentions(validation_message(v), "descent.glide_ratio mean must be > 0, got 0"))
      << validation_message(v);
  v = talon();
  v.descent.initial_speed_mps = Distribution::uniform(-2.0, 15.0);
  EXPECT_TRUE(mentions(validation_message(v), "descent.initial_speed_mps lower bound must be >= 0"))
      << validation_message(v);
}

TEST(Vehicle, ParachuteDragIsCheckedOnlyWithAParachute) {
  Vehicle v = talon();
  v.descent.parachute_drag_coef = Distribution::fixed(0.0);
  EXPECT_TRUE(mentions(validation_message(v), "descent.parachute_drag_coef"));
  v.descent.parachute_area_m2 = 0.0;
  EXPECT_EQ(validation_message(v), "(accepted)");
}

}  // namespace
}  // namespace riskplan
