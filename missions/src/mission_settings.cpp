#include "mission_settings.hpp"

#include <string>

#include "vehicle_yaml.hpp"

namespace riskplan::missions_detail {

RiskMapSpec read_risk_map(const YamlValue& v) {
  v.expect_map({"altitude_m", "airspeed_mps", "cell_m", "threshold_per_h"});
  RiskMapSpec spec;
  if (auto altitude = v.find("altitude_m"))
    spec.altitude_m = read_distribution(*altitude, ranges::altitude_m);
  if (auto airspeed = v.find("airspeed_mps")) {
    spec.airspeed_mps = read_distribution(*airspeed, ranges::speed_or_zero_mps);
    if (spec.airspeed_mps->mean() < 0.0)
      airspeed->fail("the mean airspeed must be >= 0, got " + spec.airspeed_mps->to_string());
  }
  if (auto cell = v.find("cell_m"))
    spec.cell_m = cell->in(ranges::cell_m);
  spec.threshold_per_h = v.in_or("threshold_per_h", ranges::risk_per_h, spec.threshold_per_h);
  return spec;
}

namespace {

std::vector<double> read_list_in(const YamlValue& list, const PhysicalRange& range) {
  std::vector<double> values;
  for (const YamlValue& item : list.items(true))
    values.push_back(item.in(range));
  return values;
}

// The flyability keys (issue 11 part 5): ranges as FlightLimits::validate checks them, refused
// here already so that the message names the file and line.
void read_flight_limits(const YamlValue& v, PlanningSpec& spec) {
  if (auto count = v.find("airspeed_count")) {
    const std::uint64_t n = count->unsigned_integer();
    if (n < 1 || n > 16)
      count->fail("must be 1 to 16 airspeeds, got " + std::to_string(n));
    spec.airspeed_count = static_cast<unsigned>(n);
  }
  spec.min_airspeed_mps = v.non_negative_or("min_airspeed_mps", spec.min_airspeed_mps);
  spec.max_airspeed_mps = v.non_negative_or("max_airspeed_mps", spec.max_airspeed_mps);
  if (spec.min_airspeed_mps > 0.0 && spec.max_airspeed_mps > 0.0 &&
      spec.min_airspeed_mps > spec.max_airspeed_mps) {
    v.at("min_airspeed_mps")
        .fail("must not exceed max_airspeed_mps (" + format_double(spec.max_airspeed_mps) +
              "), got " + format_double(spec.min_airspeed_mps));
  }
  if (auto f = v.find("power_reserve_fraction")) {
    spec.power_reserve_fraction = f->number();
    if (!(spec.power_reserve_fraction >= 0.0 && spec.power_reserve_fraction < 1.0))
      f->fail("must be in [0, 1), got " + format_double(spec.power_reserve_fraction));
  }
  if (auto bank = v.find("max_bank_deg")) {
    spec.max_bank_deg = bank->number();
    if (!(spec.max_bank_deg > 0.0 && spec.max_bank_deg < 90.0))
      bank->fail("must be in (0, 90) degrees, got " + format_double(spec.max_bank_deg));
  }
  spec.max_roll_rate_deg_s = v.positive_or("max_roll_rate_deg_s", spec.max_roll_rate_deg_s);
  spec.max_accel_mps2 = v.positive_or("max_accel_mps2", spec.max_accel_mps2);
  spec.min_primitive_s = v.positive_or("min_primitive_s", spec.min_primitive_s);
  if (auto lost = v.find("max_lost_mass_fraction"))
    spec.max_lost_mass_fraction = lost->number_in(0.0, 1.0);
  for (double speed : spec.airspeeds_mps) {
    const bool below = spec.min_airspeed_mps > 0.0 && speed < spec.min_airspeed_mps;
    const bool above = spec.max_airspeed_mps > 0.0 && speed > spec.max_airspeed_mps;
    if (below || above) {
      v.at("airspeeds_mps")
          .fail(format_double(speed) + " m/s lies outside the airspeed band [" +
                format_double(spec.min_airspeed_mps) + ", " +
                (spec.max_airspeed_mps > 0.0 ? format_double(spec.max_airspeed_mps) : "vehicle") +
                "] m/s of min_airspeed_mps / max_airspeed_mps");
    }
  }
}

}  // namespace

PlanningSpec read_planning(const YamlValue& v) {
  v.expect_map({"airspeeds_mps", "altitude_layers_m", "headings", "lattice_spacing_m",
                "lambda_per_s", "risk_budget_per_mission", "risk_budget_per_h",
                "terrain_clearance_m", "airspeed_count", "min_airspeed_mps", "max_airspeed_mps",
                "power_reserve_fraction", "max_bank_deg", "max_roll_rate_deg_s", "max_accel_mps2",
                "min_primitive_s", "max_lost_mass_fraction"});
  PlanningSpec spec;
  if (auto speeds = v.find("airspeeds_mps"))
    spec.airspeeds_mps = read_list_in(*speeds, ranges::speed_mps);
  if (auto layers = v.find("altitude_layers_m"))
    spec.altitude_layers_m = read_list_in(*layers, ranges::altitude_m);
  if (auto headings = v.find("headings")) {
    const std::uint64_t n = headings->unsigned_integer();
    // The lattice's headings point along small integer offsets that only exist for 4, 8 and 16
    // directions (optimizer/primitive_library.hpp).
    if (n != 4 && n != 8 && n != 16)
      headings->fail("must be 4, 8 or 16, got " + std::to_string(n));
    spec.headings = static_cast<unsigned>(n);
  }
  if (auto spacing = v.find("lattice_spacing_m"))
    spec.lattice_spacing_m = spacing->in(ranges::cell_m);
  spec.lambda_per_s = v.in_or("lambda_per_s", ranges::lambda_per_s, spec.lambda_per_s);
  if (v.has("risk_budget_per_mission") && v.has("risk_budget_per_h"))
    v.fail("give risk_budget_per_mission or risk_budget_per_h, not both");
  if (auto budget = v.find("risk_budget_per_mission"))
    spec.risk_budget_per_mission = budget->in(ranges::risk_per_mission);
  if (auto budget = v.find("risk_budget_per_h"))
    spec.risk_budget_per_h = budget->in(ranges::risk_per_h);
  spec.terrain_clearance_m =
      v.in_or("terrain_clearance_m", ranges::clearance_m, spec.terrain_clearance_m);
  read_flight_limits(v, spec);
  return spec;
}

void write_risk_map(YAML::Emitter& out, const RiskMapSpec& spec) {
  if (spec == RiskMapSpec{})
    return;
  out << YAML::Key << "risk_map" << YAML::Value << YAML::BeginMap;
  if (spec.altitude_m) {
    out << YAML::Key << "altitude_m" << YAML::Value;
    write_distribution(out, *spec.altitude_m);
  }
  if (spec.airspeed_mps) {
    out << YAML::Key << "airspeed_mps" << YAML::Value;
    write_distribution(out, *spec.airspeed_mps);
  }
  if (spec.cell_m > 0.0)
    emit_number(out, "cell_m", spec.cell_m);
  emit_number(out, "threshold_per_h", spec.threshold_per_h);
  out << YAML::EndMap;
}

namespace {

void write_list(YAML::Emitter& out, std::string_view key, const std::vector<double>& values) {
  if (values.empty())
    return;
  out << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double value : values)
    out << format_double(value);
  out << YAML::EndSeq;
}

}  // namespace

void write_planning(YAML::Emitter& out, const PlanningSpec& spec) {
  if (spec == PlanningSpec{})
    return;
  out << YAML::Key << "planning" << YAML::Value << YAML::BeginMap;
  write_list(out, "airspeeds_mps", spec.airspeeds_mps);
  write_list(out, "altitude_layers_m", spec.altitude_layers_m);
  out << YAML::Key << "headings" << YAML::Value << spec.headings;
  if (spec.lattice_spacing_m > 0.0)
    emit_number(out, "lattice_spacing_m", spec.lattice_spacing_m);
  emit_number(out, "lambda_per_s", spec.lambda_per_s);
  if (spec.risk_budget_per_mission)
    emit_number(out, "risk_budget_per_mission", *spec.risk_budget_per_mission);
  if (spec.risk_budget_per_h)
    emit_number(out, "risk_budget_per_h", *spec.risk_budget_per_h);
  emit_number(out, "terrain_clearance_m", spec.terrain_clearance_m);
  out << YAML::Key << "airspeed_count" << YAML::Value << spec.airspeed_count;
  if (spec.min_airspeed_mps > 0.0)
    emit_number(out, "min_airspeed_mps", spec.min_airspeed_mps);
  if (spec.max_airspeed_mps > 0.0)
    emit_number(out, "max_airspeed_mps", spec.max_airspeed_mps);
  emit_number(out, "power_reserve_fraction", spec.power_reserve_fraction);
  emit_number(out, "max_bank_deg", spec.max_bank_deg);
  emit_number(out, "max_roll_rate_deg_s", spec.max_roll_rate_deg_s);
  emit_number(out, "max_accel_mps2", spec.max_accel_mps2);
  emit_number(out, "min_primitive_s", spec.min_primitive_s);
  emit_number(out, "max_lost_mass_fraction", spec.max_lost_mass_fraction);
  out << YAML::EndMap;
}

}  // namespace riskplan::missions_detail
