#include "riskplan_test/vehicles.hpp"

namespace riskplan::test {

Vehicle talon() {
  Vehicle v;
  v.name = "Talon";
  v.type = VehicleType::fixed_wing;
  v.mass_kg = 3.75;
  v.max_power_w = 500.0;
  v.cruise_speed_mps = 18.0;
  v.endurance_s = 1.25 * 3600.0;
  v.fixed_wing = {0.8, 1.718, 0.03, 0.045, 1.3, 3.0};
  v.descent.frontal_area_m2 = 0.1;
  v.descent.ballistic_drag_coef = Distribution::normal(0.9, 0.2);
  v.descent.initial_speed_mps = Distribution::normal(18.0, 2.5);
  v.descent.initial_vertical_speed_mps = Distribution::normal(0.0, 1.0);
  v.descent.glide_speed_mps = 16.0;
  v.descent.glide_ratio = Distribution::normal(12.0, 2.0);
  v.descent.parachute_area_m2 = 1.0;
  v.descent.parachute_drag_coef = Distribution::normal(1.3, 0.2);
  v.descent.parachute_deploy_delay_s = 2.0;
  v.descent.impact_area_ballistic_m2 = 0.02;
  v.descent.impact_area_glide_m2 = 0.005;
  v.descent.characteristic_radius_m = 0.88;
  return v;
}

Vehicle phantom() {
  Vehicle v;
  v.name = "Phantom 4";
  v.type = VehicleType::rotorcraft;
  v.mass_kg = 1.4;
  v.max_power_w = 200.0;
  v.cruise_speed_mps = 10.0;
  v.endurance_s = 20.0 * 60.0;
  v.rotorcraft = {0.12, 4, 1.15, 0.02, 20.0};
  v.descent.frontal_area_m2 = 0.02;
  v.descent.ballistic_drag_coef = Distribution::normal(0.7, 0.2);
  v.descent.initial_speed_mps = Distribution::uniform(0.0, 15.0);
  v.descent.initial_vertical_speed_mps = Distribution::normal(0.0, 1.0);
  v.descent.glide_speed_mps = 7.5;
  v.descent.glide_ratio = Distribution::normal(2.7, 0.8);
  v.descent.parachute_area_m2 = 0.5;
  v.descent.parachute_drag_coef = Distribution::normal(0.9, 0.2);
  v.descent.parachute_deploy_delay_s = 2.0;
  v.descent.impact_area_ballistic_m2 = 0.004;
  v.descent.impact_area_glide_m2 = 0.001;
  v.descent.characteristic_radius_m = 0.2;
  return v;
}

}  // namespace riskplan::test
