#include "vehicle_yaml.hpp"

#include <limits>
#include <string>

#include "riskplan/core/error.hpp"

namespace riskplan::missions_detail {
namespace {

// Sets `target` from `key` when present; a complete mapping must have the key unless it is
// optional (a documented default).
void read_number(const YamlValue& map, std::string_view key, VehicleKeys keys,
                 const PhysicalRange& range, double& target, bool optional = false) {
  if (keys == VehicleKeys::complete && !optional) {
    target = map.at(key).in(range);
  } else if (auto value = map.find(key)) {
    target = value->in(range);
  }
}

void read_dist(const YamlValue& map, std::string_view key, VehicleKeys keys,
               const PhysicalRange& range, Distribution& target, bool optional = false) {
  if (keys == VehicleKeys::complete && !optional) {
    target = read_distribution(map.at(key), range);
  } else if (auto value = map.find(key)) {
    target = read_distribution(*value, range);
  }
}

VehicleType read_type(const YamlValue& value) {
  const std::string text = value.text();
  if (text == "fixed_wing")
    return VehicleType::fixed_wing;
  if (text == "rotorcraft")
    return VehicleType::rotorcraft;
  value.fail("unknown vehicle type '" + text + "'; allowed: fixed_wing, rotorcraft");
}

void read_fixed_wing(const YamlValue& map, VehicleKeys keys, FixedWingParams& p) {
  map.expect_map(
      {"wing_area_m2", "wing_span_m", "cd0", "induced_drag_k", "cl_max", "load_factor_max"});
  read_number(map, "wing_area_m2", keys, ranges::area_m2, p.wing_area_m2);
  read_number(map, "wing_span_m", keys, ranges::length_m, p.wing_span_m);
  read_number(map, "cd0", keys, ranges::drag_coef, p.cd0);
  read_number(map, "induced_drag_k", keys, ranges::drag_coef, p.induced_drag_k);
  read_number(map, "cl_max", keys, ranges::lift_coef, p.cl_max);
  read_number(map, "load_factor_max", keys, ranges::load_factor, p.load_factor_max);
}

void read_rotorcraft(const YamlValue& map, VehicleKeys keys, RotorcraftParams& p) {
  map.expect_map({"rotor_radius_m", "rotor_count", "induced_power_factor", "parasite_drag_area_m2",
                  "max_speed_mps"});
  read_number(map, "rotor_radius_m", keys, ranges::length_m, p.rotor_radius_m);
  const auto count = keys == VehicleKeys::complete ? std::optional(map.at("rotor_count"))
                                                   : map.find("rotor_count");
  if (count) {
    const std::uint64_t n = count->unsigned_integer();
    if (n < 1 || n > 64)
      count->fail("must be a whole number in [1, 64], got " + count->text());
    p.rotor_count = static_cast<int>(n);
  }
  read_number(map, "induced_power_factor", keys, ranges::power_factor, p.induced_power_factor,
              true);
  read_number(map, "parasite_drag_area_m2", keys, ranges::area_or_zero_m2, p.parasite_drag_area_m2);
  read_number(map, "max_speed_mps", keys, ranges::speed_mps, p.max_speed_mps);
}

void read_descent(const YamlValue& map, VehicleKeys keys, DescentParams& d) {
  map.expect_map({"frontal_area_m2", "ballistic_drag_coef", "initial_speed_mps",
                  "initial_vertical_speed_mps", "glide_speed_mps", "glide_ratio",
                  "parachute_area_m2", "parachute_drag_coef", "parachute_deploy_delay_s",
                  "impact_area_ballistic_m2", "impact_area_glide_m2", "characteristic_radius_m"});
  read_number(map, "frontal_area_m2", keys, ranges::area_m2, d.frontal_area_m2);
  read_dist(map, "ballistic_drag_coef", keys, ranges::drag_coef, d.ballistic_drag_coef);
  read_dist(map, "initial_speed_mps", keys, ranges::speed_or_zero_mps, d.initial_speed_mps);
  read_dist(map, "initial_vertical_speed_mps", keys, ranges::vertical_speed_mps,
            d.initial_vertical_speed_mps);
  read_number(map, "glide_speed_mps", keys, ranges::speed_mps, d.glide_speed_mps);
  read_dist(map, "glide_ratio", keys, ranges::glide_ratio, d.glide_ratio);
  read_number(map, "parachute_area_m2", keys, ranges::area_or_zero_m2, d.parachute_area_m2, true);
  // Without a canopy (area 0) its drag coefficient and delay mean nothing and may be left out.
  const bool has_parachute = d.parachute_area_m2 > 0.0;
  read_dist(map, "parachute_drag_coef", keys, ranges::drag_coef, d.parachute_drag_coef,
            !has_parachute);
  read_number(map, "parachute_deploy_delay_s", keys, ranges::delay_s, d.parachute_deploy_delay_s,
              !has_parachute);
  read_number(map, "impact_area_ballistic_m2", keys, ranges::area_m2, d.impact_area_ballistic_m2);
  read_number(map, "impact_area_glide_m2", keys, ranges::area_m2, d.impact_area_glide_m2);
  read_number(map, "characteristic_radius_m", keys, ranges::length_m, d.characteristic_radius_m);
}

// The section for the vehicle's own type is read; the other type's section is refused so that
// nothing in the file is silently ignored.
void read_performance(const YamlValue& value, VehicleKeys keys, Vehicle& v) {
  const bool fixed = v.type == VehicleType::fixed_wing;
  const std::string_view own = fixed ? "fixed_wing" : "rotorcraft";
  const std::string_view other = fixed ? "rotorcraft" : "fixed_wing";
  if (auto wrong = value.find(other)) {
    wrong->fail("a " + to_string(v.type) + " vehicle takes a '" + std::string(own) +
                "' section, not '" + std::string(other) + "'");
  }
  const auto section =
      keys == VehicleKeys::complete ? std::optional(value.at(own)) : value.find(own);
  if (!section)
    return;
  if (fixed) {
    read_fixed_wing(*section, keys, v.fixed_wing);
  } else {
    read_rotorcraft(*section, keys, v.rotorcraft);
  }
}

}  // namespace

Distribution read_distribution(const YamlValue& value, const PhysicalRange& range) {
  // The spread may not exceed the width of the range, so mean + k std stays far from overflow.
  const PhysicalRange spread{0.0, range.hi - range.lo, range.unit};
  Distribution d;
  if (value.is_scalar()) {
    d = Distribution::fixed(value.in(range));
  } else if (value.is_map() && value.has("mean")) {
    value.expect_map({"mean", "std"});
    d = Distribution::normal(value.at("mean").in(range), value.at("std").in(spread));
  } else if (value.is_map() && (value.has("min") || value.has("max"))) {
    value.expect_map({"min", "max"});
    d = Distribution::uniform(value.at("min").in(range), value.at("max").in(range));
    if (d.b < d.a)
      value.fail("max must be >= min, got " + d.to_string());
  } else {
    value.fail("expected a number, {mean: .., std: ..} (normal) or {min: .., max: ..} (uniform)");
  }
  return d;
}

void read_vehicle_into(const YamlValue& value, VehicleKeys keys, Vehicle& v) {
  value.expect_map({"name", "type", "mass_kg", "max_power_w", "cruise_speed_mps", "endurance_s",
                    "fixed_wing", "rotorcraft", "descent", "notes"});
  const bool complete = keys == VehicleKeys::complete;
  if (complete || value.has("name"))
    v.name = value.text("name");
  if (v.name.empty())
    value.fail("the vehicle name must not be empty");
  if (complete || value.has("type"))
    v.type = read_type(value.at("type"));
  read_number(value, "mass_kg", keys, ranges::mass_kg, v.mass_kg);
  read_number(value, "max_power_w", keys, ranges::power_w, v.max_power_w);
  read_number(value, "cruise_speed_mps", keys, ranges::speed_mps, v.cruise_speed_mps);
  read_number(value, "endurance_s", keys, ranges::duration_or_zero_s, v.endurance_s, true);
  read_performance(value, keys, v);
  if (complete || value.has("descent"))
    read_descent(value.at("descent"), keys, v.descent);
  if (auto notes = value.find("notes"))
    v.notes = notes->text();
  try {
    v.validate();
  } catch (const Error& e) {
    value.fail(std::string("vehicle '") + v.name + "' is not valid: " + e.what());
  }
}

Vehicle read_vehicle(const YamlValue& value) {
  Vehicle v;
  read_vehicle_into(value, VehicleKeys::complete, v);
  return v;
}

void write_distribution(YAML::Emitter& out, const Distribution& d) {
  switch (d.kind) {
    case Distribution::Kind::fixed:
      out << format_double(d.a);
      return;
    case Distribution::Kind::normal:
      out << YAML::Flow << YAML::BeginMap;
      emit_number(out, "mean", d.a);
      emit_number(out, "std", d.b);
      out << YAML::EndMap;
      return;
    case Distribution::Kind::uniform:
      out << YAML::Flow << YAML::BeginMap;
      emit_number(out, "min", d.a);
      emit_number(out, "max", d.b);
      out << YAML::EndMap;
      return;
  }
}

namespace {

void write_dist(YAML::Emitter& out, std::string_view key, const Distribution& d) {
  out << YAML::Key << std::string(key) << YAML::Value;
  write_distribution(out, d);
}

void write_performance(YAML::Emitter& out, const Vehicle& v) {
  if (v.type == VehicleType::fixed_wing) {
    const FixedWingParams& p = v.fixed_wing;
    out << YAML::Key << "fixed_wing" << YAML::Value << YAML::BeginMap;
    emit_number(out, "wing_area_m2", p.wing_area_m2);
    emit_number(out, "wing_span_m", p.wing_span_m);
    emit_number(out, "cd0", p.cd0);
    emit_number(out, "induced_drag_k", p.induced_drag_k);
    emit_number(out, "cl_max", p.cl_max);
    emit_number(out, "load_factor_max", p.load_factor_max);
    out << YAML::EndMap;
    return;
  }
  const RotorcraftParams& p = v.rotorcraft;
  out << YAML::Key << "rotorcraft" << YAML::Value << YAML::BeginMap;
  emit_number(out, "rotor_radius_m", p.rotor_radius_m);
  out << YAML::Key << "rotor_count" << YAML::Value << p.rotor_count;
  emit_number(out, "induced_power_factor", p.induced_power_factor);
  emit_number(out, "parasite_drag_area_m2", p.parasite_drag_area_m2);
  emit_number(out, "max_speed_mps", p.max_speed_mps);
  out << YAML::EndMap;
}

void write_descent(YAML::Emitter& out, const DescentParams& d) {
  out << YAML::Key << "descent" << YAML::Value << YAML::BeginMap;
  emit_number(out, "frontal_area_m2", d.frontal_area_m2);
  write_dist(out, "ballistic_drag_coef", d.ballistic_drag_coef);
  write_dist(out, "initial_speed_mps", d.initial_speed_mps);
  write_dist(out, "initial_vertical_speed_mps", d.initial_vertical_speed_mps);
  emit_number(out, "glide_speed_mps", d.glide_speed_mps);
  write_dist(out, "glide_ratio", d.glide_ratio);
  emit_number(out, "parachute_area_m2", d.parachute_area_m2);
  write_dist(out, "parachute_drag_coef", d.parachute_drag_coef);
  emit_number(out, "parachute_deploy_delay_s", d.parachute_deploy_delay_s);
  emit_number(out, "impact_area_ballistic_m2", d.impact_area_ballistic_m2);
  emit_number(out, "impact_area_glide_m2", d.impact_area_glide_m2);
  emit_number(out, "characteristic_radius_m", d.characteristic_radius_m);
  out << YAML::EndMap;
}

}  // namespace

void write_vehicle(YAML::Emitter& out, const Vehicle& v) {
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << v.name;
  out << YAML::Key << "type" << YAML::Value << to_string(v.type);
  emit_number(out, "mass_kg", v.mass_kg);
  emit_number(out, "max_power_w", v.max_power_w);
  emit_number(out, "cruise_speed_mps", v.cruise_speed_mps);
  emit_number(out, "endurance_s", v.endurance_s);
  write_performance(out, v);
  write_descent(out, v.descent);
  // Plain or quoted, never a block scalar: a block scalar's final line break depends on what
  // follows it, so the notes would not read back exactly.
  if (!v.notes.empty())
    out << YAML::Key << "notes" << YAML::Value << v.notes;
  out << YAML::EndMap;
}

}  // namespace riskplan::missions_detail
