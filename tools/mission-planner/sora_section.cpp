#include "sora_section.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cli_common.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/optimizer/primitive_library.hpp"
#include "riskplan/risk/harm/lethal_area.hpp"

namespace riskplan::cli {
namespace {

// Wingspan of a fixed wing, rotor-tip to rotor-tip of a rotorcraft (twice the characteristic
// radius of 001; the rotor diameter when that is not given) [m].
double characteristic_dimension_m(const Vehicle& v) {
  if (v.type == VehicleType::fixed_wing)
    return v.fixed_wing.wing_span_m;
  if (v.descent.characteristic_radius_m > 0.0)
    return 2.0 * v.descent.characteristic_radius_m;
  return 2.0 * v.rotorcraft.rotor_radius_m;
}

// The highest height above ground along the trajectory [m] (primitive ends and samples).
double max_height_agl_m(const Mission& m, const Trajectory& t, double step_m) {
  double highest = 0.0;
  for (const State& s : t.sample_by_distance(step_m)) {
    const Vec2 p = s.position_ned_m.head<2>();
    highest = std::max(highest, -s.position_ned_m.z() - m.layers.terrain_at(p).value_or(0.0));
  }
  return highest;
}

}  // namespace

SoraAssessment assess_sora(const Mission& m, const NamedTrajectory& named, double tlos_per_h) {
  const Vehicle& v = m.vehicle;
  const Trajectory& t = named.trajectory;
  const GridGeometry& g = m.layers.geometry();
  SoraAssessment a;
  a.tlos_per_h = tlos_per_h;
  a.inputs.characteristic_dimension_m = characteristic_dimension_m(v);
  a.inputs.mass_kg = v.mass_kg;
  a.max_height_agl_m = max_height_agl_m(m, t, 0.5 * g.cell_m);
  if (v.type == VehicleType::rotorcraft) {
    a.inputs.max_speed_mps = v.rotorcraft.max_speed_mps;
    a.speed_source = "rotorcraft max_speed_mps";
  } else {
    // The fixed wing's fastest level flight on its power, as the planner's primitive library
    // resolves the top of the airspeed band, with no power reserve: the speed it can reach.
    PrimitiveLibraryOptions o;
    o.limits.power_reserve_fraction = 0.0;
    o.altitude_layers_m = {std::max(1.0, a.max_height_agl_m)};
    o.headings = 4;
    o.airspeed_count = 1;
    o.reference_alt_msl_m = m.reference.alt_m;
    const PrimitiveLibrary library(v, o);
    a.inputs.max_speed_mps = library.max_airspeed_mps();
    a.speed_source =
        "power-limited top level speed (optimizer primitive library, no power reserve)";
  }
  // Ground risk buffer by the 1:1 rule: as wide as the highest height above ground flown.
  a.ground_risk_buffer_m = a.max_height_agl_m;
  const double reach = a.ground_risk_buffer_m + 0.5 * g.cell_m;
  const auto cells = static_cast<long>(std::ceil(reach / g.cell_m));
  for (const Vec2& p : t.ground_track(0.5 * g.cell_m)) {
    const auto centre = g.cell_of(p);
    const long r0 = centre ? static_cast<long>(centre->row)
                           : static_cast<long>(std::floor((g.north_m - p.x()) / g.cell_m));
    const long c0 = centre ? static_cast<long>(centre->col)
                           : static_cast<long>(std::floor((p.y() - g.west_m) / g.cell_m));
    for (long r = std::max(0L, r0 - cells); r <= std::min<long>(g.rows - 1, r0 + cells); ++r) {
      for (long c = std::max(0L, c0 - cells); c <= std::min<long>(g.cols - 1, c0 + cells); ++c) {
        const CellIndex cell{static_cast<std::size_t>(r), static_cast<std::size_t>(c)};
        if ((g.cell_center(cell) - p).norm() <= a.ground_risk_buffer_m + 1e-9 ||
            (centre && centre->row == cell.row && centre->col == cell.col))
          a.max_density_ppm2 =
              std::max(a.max_density_ppm2, m.layers.population_ppm2(cell.row, cell.col));
      }
    }
  }
  a.inputs.max_population_density_ppkm2 = a.max_density_ppm2 * 1e6;
  a.igrc = sora_igrc(a.inputs);
  a.critical_area_m2 =
      exposed_area_001_m2(0.5 * a.inputs.characteristic_dimension_m,
                          kSoraImpactAngleDeg * std::numbers::pi / 180.0, PersonSize{});
  a.raw_igrc = sora_raw_igrc(a.max_density_ppm2, a.critical_area_m2, tlos_per_h);
  return a;
}

nlohmann::json sora_json(const SoraAssessment& a) {
  const SoraIgrc& i = a.igrc;
  nlohmann::json j = {
      {"standard", "JARUS SORA 2.5 Main Body Table 2; Annex F"},
      {"igrc", i.igrc ? nlohmann::json(*i.igrc) : nlohmann::json(nullptr)},
      {"column", i.column ? nlohmann::json(*i.column) : nlohmann::json(nullptr)},
      {"column_label", i.column ? nlohmann::json(std::string(kSoraColumns[*i.column].label))
                                : nlohmann::json(nullptr)},
      {"row", i.row},
      {"row_label", std::string(kSoraRows[static_cast<std::size_t>(i.row)])},
      {"small_ua_rule", i.small_ua_rule},
      {"description", i.describe()},
      {"characteristic_dimension_m", a.inputs.characteristic_dimension_m},
      {"max_speed_mps", number_or_null(a.inputs.max_speed_mps)},
      {"max_speed_source", a.speed_source},
      {"mass_kg", a.inputs.mass_kg},
      {"max_height_agl_m", number_or_null(a.max_height_agl_m)},
      {"ground_risk_buffer_m", number_or_null(a.ground_risk_buffer_m)},
      {"ground_risk_buffer_rule", "1:1 (buffer = highest height above ground flown)"},
      {"max_population_density_ppkm2", number_or_null(a.inputs.max_population_density_ppkm2)},
      {"critical_area_m2", number_or_null(a.critical_area_m2)},
      {"critical_area_model",
       "001 eq 6 at 35 deg impact angle, r_uav = dimension / 2, person "
       "r 0.3 m, h 1.8 m"},
      {"tlos_per_flight_hour", a.tlos_per_h},
      {"raw_igrc", a.raw_igrc ? nlohmann::json(*a.raw_igrc) : nlohmann::json(nullptr)}};
  return j;
}

}  // namespace riskplan::cli
