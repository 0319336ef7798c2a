#include "riskplan/core/vehicle.hpp"

#include <charconv>
#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

namespace {

// Collects every problem of a vehicle so that one message lists all bad fields at once.
class FieldChecker {
 public:
  void positive(double value, const std::string& field) {
    if (!(value > 0.0))
      add(field + " must be > 0, got " + format_exact(value));
  }
  void non_negative(double value, const std::string& field) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      add(field + " must be finite and >= 0, got " + format_exact(value));
    }
  }
  void at_least(double value, double minimum, const std::string& field) {
    if (!(value >= minimum) || !std::isfinite(value)) {
      add(field + " must be finite and >= " + format_exact(minimum) + ", got " +
          format_exact(value));
    }
  }
  void finite_positive(double value, const std::string& field) {
    if (!std::isfinite(value)) {
      add(field + " must be finite, got " + format_exact(value));
    } else {
      positive(value, field);
    }
  }
  // The distribution is well formed; when `mean_positive`, its mean must be > 0, otherwise
  // >= 0. A uniform distribution must not reach below zero either way.
  void distribution(const Distribution& d, const std::string& field, bool mean_positive) {
    try {
      d.validate(field);
    } catch (const InputError& e) {
      add(e.what());
      return;
    }
    const double mean = d.mean();
    if (mean_positive && !(mean > 0.0)) {
      add(field + " mean must be > 0, got " + d.to_string());
    } else if (!(mean >= 0.0)) {
      add(field + " mean must be >= 0, got " + d.to_string());
    }
    if (d.kind == Distribution::Kind::uniform && d.a < 0.0) {
      add(field + " lower bound must be >= 0, got " + d.to_string());
    }
  }
  void add(const std::string& problem) { problems_.push_back(problem); }

  void throw_if_any(const std::string& vehicle_name) const {
    if (problems_.empty())
      return;
    std::string message = "vehicle '" + vehicle_name + "': ";
    for (std::size_t i = 0; i < problems_.size(); ++i) {
      message += (i > 0 ? "; " : "") + problems_[i];
    }
    throw InputError(message);
  }

 private:
  std::vector<std::string> problems_;
};

void check_fixed_wing(const FixedWingParams& p, FieldChecker& check) {
  check.finite_positive(p.wing_area_m2, "fixed_wing.wing_area_m2");
  check.finite_positive(p.wing_span_m, "fixed_wing.wing_span_m");
  check.non_negative(p.cd0, "fixed_wing.cd0");
  check.non_negative(p.induced_drag_k, "fixed_wing.induced_drag_k");
  check.finite_positive(p.cl_max, "fixed_wing.cl_max");
  check.at_least(p.load_factor_max, 1.0, "fixed_wing.load_factor_max");
}

void check_rotorcraft(const RotorcraftParams& p, double cruise_speed_mps, FieldChecker& check) {
  check.finite_positive(p.rotor_radius_m, "rotorcraft.rotor_radius_m");
  if (p.rotor_count < 1) {
    check.add("rotorcraft.rotor_count must be >= 1, got " + std::to_string(p.rotor_count));
  }
  check.at_least(p.induced_power_factor, 1.0, "rotorcraft.induced_power_factor");
  check.non_negative(p.parasite_drag_area_m2, "rotorcraft.parasite_drag_area_m2");
  check.finite_positive(p.max_speed_mps, "rotorcraft.max_speed_mps");
  if (std::isfinite(p.max_speed_mps) && cruise_speed_mps > p.max_speed_mps) {
    check.add("cruise_speed_mps " + format_exact(cruise_speed_mps) +
              " exceeds rotorcraft.max_speed_mps " + format_exact(p.max_speed_mps));
  }
}

void check_descent(const DescentParams& p, FieldChecker& check) {
  check.finite_positive(p.frontal_area_m2, "descent.frontal_area_m2");
  check.distribution(p.ballistic_drag_coef, "descent.ballistic_drag_coef", true);
  check.distribution(p.initial_speed_mps, "descent.initial_speed_mps", false);
  try {
    p.initial_vertical_speed_mps.validate("descent.initial_vertical_speed_mps");
  } catch (const InputError& e) {
    check.add(e.what());
  }
  check.finite_positive(p.glide_speed_mps, "descent.glide_speed_mps");
  check.distribution(p.glide_ratio, "descent.glide_ratio", true);
  check.non_negative(p.parachute_area_m2, "descent.parachute_area_m2");
  // Without a canopy its drag coefficient is never used.
  if (p.parachute_area_m2 > 0.0) {
    check.distribution(p.parachute_drag_coef, "descent.parachute_drag_coef", true);
  }
  check.non_negative(p.parachute_deploy_delay_s, "descent.parachute_deploy_delay_s");
  check.non_negative(p.impact_area_ballistic_m2, "descent.impact_area_ballistic_m2");
  check.non_negative(p.impact_area_glide_m2, "descent.impact_area_glide_m2");
  check.non_negative(p.characteristic_radius_m, "descent.characteristic_radius_m");
}

}  // namespace

std::string to_string(VehicleType type) {
  switch (type) {
    case VehicleType::fixed_wing:
      return "fixed_wing";
    case VehicleType::rotorcraft:
      return "rotorcraft";
  }
  throw InputError("unknown vehicle type " + std::to_string(static_cast<int>(type)));
}

void Vehicle::validate() const {
  FieldChecker check;
  check.finite_positive(mass_kg, "mass_kg");
  check.finite_positive(max_power_w, "max_power_w");
  check.finite_positive(cruise_speed_mps, "cruise_speed_mps");
  check.non_negative(endurance_s, "endurance_s");
  switch (type) {
    case VehicleType::fixed_wing:
      check_fixed_wing(fixed_wing, check);
      break;
    case VehicleType::rotorcraft:
      check_rotorcraft(rotorcraft, cruise_speed_mps, check);
      break;
    default:
      check.add("type " + std::to_string(static_cast<int>(type)) +
                " is neither fixed_wing nor rotorcraft");
  }
  check_descent(descent, check);
  check.throw_if_any(name);
}

}  // namespace riskplan
