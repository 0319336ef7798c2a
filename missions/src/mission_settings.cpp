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

}  // namespace

PlanningSpec read_planning(const YamlValue& v) {
  v.expect_map({"airspeeds_mps", "altitude_layers_m", "headings", "lattice_spacing_m",
                "lambda_per_s", "risk_budget_per_mission", "risk_budget_per_h",
                "terrain_clearance_m"});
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
  out << YAML::EndMap;
}

}  // namespace riskplan::missions_detail
