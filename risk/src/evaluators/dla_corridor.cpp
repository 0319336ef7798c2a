#include "riskplan/risk/evaluators/dla_corridor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "riskplan/core/atmosphere.hpp"
#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

constexpr double kSecondsPerHour = 3600.0;
constexpr std::size_t kMaxPieces = 1'000'000;

Vec2 along_unit(double heading_rad) {
  return {std::cos(heading_rad), std::sin(heading_rad)};
}
Vec2 right_unit(double heading_rad) {
  return {-std::sin(heading_rad), std::cos(heading_rad)};
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string point_text(const Vec2& p) {
  return "(north " + num(p.x()) + " m, east " + num(p.y()) + " m)";
}

// A gentle turn whose track bends by less than a micrometre over the primitive is straight.
bool is_turning(const Primitive& p, double ground_speed) {
  if (p.turn_rate_radps == 0.0)
    return false;
  if (ground_speed == 0.0)
    return true;
  const double sagitta = ground_speed * p.duration_s * std::abs(p.heading_change_rad()) / 8.0;
  return sagitta > 1e-6;
}

CorridorSample make_sample(const Trajectory& trajectory, std::size_t k, double tau0, double tau1,
                           const RiskScene& scene, const DescentModel& fall, double drag_coef) {
  CorridorSample s;
  s.tau0_s = tau0;
  s.tau1_s = tau1;
  s.start = trajectory.state_in_primitive(k, tau0);
  s.end = trajectory.state_in_primitive(k, tau1);
  s.mid = trajectory.state_in_primitive(k, 0.5 * (tau0 + tau1));
  const auto terrain = scene.layers.terrain_at(s.mid.position_ne());
  if (!terrain) {
    throw InputError("trajectory leaves the map at " + point_text(s.mid.position_ne()) + ", t = " +
                     num(s.mid.time_s) + " s (map: " + scene.layers.geometry().describe() + ")");
  }
  s.altitude_agl_m = s.mid.altitude_m() - *terrain;
  if (!(s.altitude_agl_m > 0.0)) {
    throw InputError("height above ground at t = " + num(s.mid.time_s) + " s (primitive " +
                     std::to_string(k) + ", " + point_text(s.mid.position_ne()) + ") is " +
                     num(s.altitude_agl_m) + " m; the corridor methods need it > 0");
  }
  const Primitive& p = trajectory.primitives()[k];
  DescentInput in;
  in.altitude_m = s.altitude_agl_m;
  in.airspeed_mps = p.ground_speed_mps();
  in.vertical_speed_mps = -p.climb_rate_mps;
  in.heading_rad = s.mid.heading_rad;
  in.drag_coef = drag_coef;
  s.fall = fall.descend(in);
  return s;
}

}  // namespace

constexpr EnumName<FallModel> kFallModelNames[] = {
    {FallModel::parabolic, "parabolic"},
    {FallModel::ballistic, "ballistic"},
};

std::string_view to_string(FallModel model) {
  return enum_name(model, kFallModelNames);
}

FallModel parse_fall_model(std::string_view text) {
  return parse_enum(text, kFallModelNames, "fall model");
}

constexpr EnumName<FailureRateSource> kFailureRateSourceNames[] = {
    {FailureRateSource::ballistic, "ballistic"},
    {FailureRateSource::total, "total"},
};

std::string_view to_string(FailureRateSource source) {
  return enum_name(source, kFailureRateSourceNames);
}

FailureRateSource parse_failure_rate_source(std::string_view text) {
  return parse_enum(text, kFailureRateSourceNames, "failure rate source");
}

double corridor_failure_rate_per_h(const FailureRates& rates, FailureRateSource source) {
  require_non_negative(rates.ballistic_per_h, "failure rate ballistic_per_h");
  if (source == FailureRateSource::ballistic)
    return rates.ballistic_per_h;
  require_non_negative(rates.glide_per_h, "failure rate glide_per_h");
  require_non_negative(rates.parachute_per_h, "failure rate parachute_per_h");
  require_non_negative(rates.flyaway_per_h, "failure rate flyaway_per_h");
  return rates.total_per_h();
}

void CorridorOptions::validate() const {
  person.validate();
  require_non_negative(vehicle_width_m, "corridor vehicle_width_m");
  require_positive(spatial_step_m, "corridor spatial_step_m");
  require_positive(piece_length_m, "corridor piece_length_m");
  require_non_negative(air_density_kgpm3, "corridor air_density_kgpm3");
}

DlaFootprint dla_footprint(const DescentResult& fall, double vehicle_width_m,
                           const PersonSize& person) {
  const RectangleArea rect = dla_rectangle(vehicle_width_m, fall.impact_angle_rad, person);
  DlaFootprint f;
  f.fall_distance_m = fall.distance_m;
  f.cross_m = fall.cross_m;
  f.fall_time_s = fall.time_s;
  f.impact_angle_rad = fall.impact_angle_rad;
  f.impact_energy_j = fall.impact_energy_j;
  f.final_segment_m = glide_path_length_m(person.height_m, fall.impact_angle_rad);
  f.half_width_m = 0.5 * rect.width_m;
  f.length_m = rect.length_m;
  f.width_m = rect.width_m;
  f.area_m2 = rect.area_m2;
  // Rear edge: the final segment d behind the impact point plus the half width (000 eq 8, L_r);
  // the rest of the length (the (sqrt7 - 1) d of skidding plus L_s, L_b) lies beyond it.
  f.along_lo_m = f.fall_distance_m - f.final_segment_m - f.half_width_m;
  f.along_hi_m = f.along_lo_m + f.length_m;
  return f;
}

double dla_straight_exposure_s(const DlaFootprint& dla, double ground_speed_mps) {
  require_positive(ground_speed_mps, "DLA straight exposure ground speed");
  return dla.length_m / ground_speed_mps;
}

double dla_turn_exposure_s(const DlaFootprint& dla, double ground_speed_mps,
                           double turn_rate_radps) {
  require_non_negative(ground_speed_mps, "DLA turn exposure ground speed");
  require_finite(turn_rate_radps, "DLA turn exposure turn rate");
  if (turn_rate_radps == 0.0)
    throw InputError("DLA turn exposure needs a non-zero turn rate");
  const double radius = ground_speed_mps / turn_rate_radps;
  const AnnulusRadii r =
      rectangle_turn_radii(dla.along_lo_m, dla.along_hi_m, dla.cross_m - dla.half_width_m,
                           dla.cross_m + dla.half_width_m, radius);
  return 2.0 * dla.area_m2 /
         (std::abs(turn_rate_radps) * (r.outer_m * r.outer_m - r.inner_m * r.inner_m));
}

double corridor_vehicle_width_m(const Vehicle& vehicle, const CorridorOptions& options) {
  if (options.vehicle_width_m > 0.0)
    return options.vehicle_width_m;
  if (vehicle.type == VehicleType::fixed_wing) {
    require_positive(vehicle.fixed_wing.wing_span_m,
                     "vehicle '" + vehicle.name + "' fixed_wing.wing_span_m (the DLA's b)");
    return vehicle.fixed_wing.wing_span_m;
  }
  require_positive(vehicle.descent.characteristic_radius_m,
                   "vehicle '" + vehicle.name + "' descent.characteristic_radius_m (b / 2)");
  return 2.0 * vehicle.descent.characteristic_radius_m;
}

double corridor_air_density_kgpm3(const RiskScene& scene, const CorridorOptions& options) {
  if (options.air_density_kgpm3 > 0.0)
    return options.air_density_kgpm3;
  return isa_density_kgpm3(scene.reference_alt_msl_m);
}

std::unique_ptr<DescentModel> make_corridor_fall_model(const CorridorOptions& options,
                                                       const Vehicle& vehicle,
                                                       double air_density_kgpm3) {
  require_positive(vehicle.mass_kg, "vehicle '" + vehicle.name + "' mass_kg");
  if (options.fall_model == FallModel::parabolic)
    return std::make_unique<ParabolicDescent>(ParabolicParams{vehicle.mass_kg});
  BallisticParams params;
  params.mass_kg = vehicle.mass_kg;
  params.frontal_area_m2 = vehicle.descent.frontal_area_m2;
  params.air_density_kgpm3 = air_density_kgpm3;
  return std::make_unique<BallisticDescent>(params, options.ballistic_method);
}

std::vector<PrimitivePlan> plan_corridor(const Trajectory& trajectory, const RiskScene& scene,
                                         const CorridorOptions& options, const DescentModel& fall,
                                         double drag_coef) {
  if (trajectory.empty())
    throw InputError("the trajectory has no primitives: nothing to evaluate");
  const GridGeometry& geometry = scene.layers.geometry();
  for (const Vec2& p : trajectory.ground_track(options.spatial_step_m)) {
    if (!geometry.contains(p)) {
      throw InputError("trajectory leaves the map at " + point_text(p) +
                       " (map: " + geometry.describe() + ")");
    }
  }
  const bool terrain = scene.layers.terrain_height_m.has_value();
  std::vector<PrimitivePlan> plans;
  plans.reserve(trajectory.size());
  std::size_t total_pieces = 0;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    PrimitivePlan plan;
    plan.index = k;
    plan.primitive = trajectory.primitives()[k];
    const Primitive& p = plan.primitive;
    plan.ground_speed_mps = p.ground_speed_mps();
    plan.turning = is_turning(p, plan.ground_speed_mps);
    plan.signed_turn_radius_m = plan.turning ? plan.ground_speed_mps / p.turn_rate_radps : 0.0;
    const double length = plan.ground_speed_mps * p.duration_s;
    const bool varies = p.climb_rate_mps != 0.0 || terrain;
    const double count = varies && length > options.piece_length_m
                             ? std::ceil(length / options.piece_length_m)
                             : 1.0;
    total_pieces += static_cast<std::size_t>(std::min(count, 2.0 * kMaxPieces));
    if (total_pieces > kMaxPieces) {
      throw InputError("the trajectory needs more than " + std::to_string(kMaxPieces) +
                       " corridor pieces; use a longer piece_length_m than " +
                       num(options.piece_length_m) + " m");
    }
    plan.whole = make_sample(trajectory, k, 0.0, p.duration_s, scene, fall, drag_coef);
    const auto n = static_cast<std::size_t>(count);
    if (n == 1) {
      plan.pieces.push_back(plan.whole);
    } else {
      plan.pieces.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        const double tau0 = p.duration_s * static_cast<double>(i) / count;
        const double tau1 =
            i + 1 == n ? p.duration_s : p.duration_s * static_cast<double>(i + 1) / count;
        plan.pieces.push_back(make_sample(trajectory, k, tau0, tau1, scene, fall, drag_coef));
      }
    }
    plans.push_back(std::move(plan));
  }
  return plans;
}

void finish_corridor_result(RiskResult& result, const Trajectory& trajectory) {
  result.duration_s = trajectory.duration_s();
  double total = 0.0;
  for (PrimitiveRisk& p : result.primitives) {
    total += p.fatalities_per_mission;
    p.fatalities_per_flight_hour =
        p.duration_s > 0.0 ? p.fatalities_per_mission / (p.duration_s / kSecondsPerHour) : 0.0;
  }
  result.fatalities_per_mission = total;
  result.fatalities_per_flight_hour =
      result.duration_s > 0.0 ? total / (result.duration_s / kSecondsPerHour) : 0.0;
}

namespace {

struct DlaContext {
  double rate_per_s = 0.0;
  double width_m = 0.0;
  const CorridorOptions* options = nullptr;
};

DlaFootprint footprint_of(const CorridorSample& s, const DlaContext& ctx) {
  return dla_footprint(s.fall, ctx.width_m, ctx.options->person);
}

// The DLA itself, held for the whole primitive (slow or hovering primitives).
void add_stationary(const PrimitivePlan& plan, const DlaFootprint& f, const DlaContext& ctx,
                    CorridorAccumulator& acc) {
  const double dt = plan.primitive.duration_s;
  const Quad q =
      body_rectangle(plan.whole.mid.position_ne(), plan.whole.mid.heading_rad, f.along_lo_m,
                     f.along_hi_m, f.cross_m - f.half_width_m, f.cross_m + f.half_width_m);
  acc.add(plan.index, 0, q, ctx.rate_per_s * dt, dt, f.impact_energy_j);
}

void add_straight_piece(const PrimitivePlan& plan, const CorridorSample& s, const DlaFootprint& f,
                        const DlaContext& ctx, CorridorAccumulator& acc) {
  const double heading = s.start.heading_rad;
  const Vec2 shift = f.center_along_m() * along_unit(heading);
  const Quad q = band_quad(s.start.position_ne() + shift, s.end.position_ne() + shift, heading,
                           f.cross_m - f.half_width_m, f.cross_m + f.half_width_m);
  const double te = dla_straight_exposure_s(f, plan.ground_speed_mps);
  acc.add(plan.index, 0, q, ctx.rate_per_s * te, te, f.impact_energy_j);
}

void add_turning_piece(const PrimitivePlan& plan, const CorridorSample& s, const DlaFootprint& f,
                       const DlaContext& ctx, CorridorAccumulator& acc) {
  const double radius = plan.signed_turn_radius_m;
  const double heading = s.start.heading_rad;
  const Vec2 p0 = s.start.position_ne();
  const Vec2 center = p0 + radius * right_unit(heading);
  const AnnulusRadii r = rectangle_turn_radii(
      f.along_lo_m, f.along_hi_m, f.cross_m - f.half_width_m, f.cross_m + f.half_width_m, radius);
  const Vec2 ref = p0 + f.center_along_m() * along_unit(heading) + f.cross_m * right_unit(heading);
  const double phi0 = std::atan2(ref.y() - center.y(), ref.x() - center.x());
  const double dtau = s.tau1_s - s.tau0_s;
  const auto quads =
      annulus_sector_quads(center, r.inner_m, r.outer_m, phi0,
                           plan.primitive.turn_rate_radps * dtau, ctx.options->spatial_step_m);
  double area = 0.0;
  for (const Quad& q : quads)
    area += polygon_area_m2(q);
  if (!(area > 0.0))
    return;
  // Area-weighted mean exposure over the sector as drawn: sum A_c t_e = A_l dt exactly.
  const double te = f.area_m2 * dtau / area;
  for (const Quad& q : quads)
    acc.add(plan.index, 0, q, ctx.rate_per_s * te, te, f.impact_energy_j);
}

bool use_stationary(const PrimitivePlan& plan, const DlaFootprint& f) {
  const double dt = plan.primitive.duration_s;
  if (!plan.turning)
    return plan.ground_speed_mps * dt < f.length_m;
  const AnnulusRadii r =
      rectangle_turn_radii(f.along_lo_m, f.along_hi_m, f.cross_m - f.half_width_m,
                           f.cross_m + f.half_width_m, plan.signed_turn_radius_m);
  const double sector = 0.5 * std::abs(plan.primitive.heading_change_rad()) *
                        (r.outer_m * r.outer_m - r.inner_m * r.inner_m);
  return sector < f.area_m2;
}

}  // namespace

DlaCorridorEvaluator::DlaCorridorEvaluator(const CorridorOptions& options) : options_(options) {
  options_.validate();
}

RiskResult DlaCorridorEvaluator::evaluate(const Trajectory& trajectory,
                                          const RiskScene& scene) const {
  return run(trajectory, scene, false).result;
}

CorridorEvaluation DlaCorridorEvaluator::evaluate_with_corridors(const Trajectory& trajectory,
                                                                 const RiskScene& scene) const {
  return run(trajectory, scene, true);
}

CorridorEvaluation DlaCorridorEvaluator::run(const Trajectory& trajectory, const RiskScene& scene,
                                             bool keep_pieces) const {
  const auto t0 = std::chrono::steady_clock::now();
  DlaContext ctx;
  ctx.options = &options_;
  const double rate_per_h = corridor_failure_rate_per_h(scene.failure_rates, options_.failure_rate);
  ctx.rate_per_s = rate_per_h / kSecondsPerHour;
  ctx.width_m = corridor_vehicle_width_m(scene.vehicle, options_);
  const double density = options_.fall_model == FallModel::ballistic
                             ? corridor_air_density_kgpm3(scene, options_)
                             : kSeaLevelDensity_kgpm3;
  const auto fall = make_corridor_fall_model(options_, scene.vehicle, density);
  const double drag_coef = scene.vehicle.descent.ballistic_drag_coef.mean();
  const auto plans = plan_corridor(trajectory, scene, options_, *fall, drag_coef);

  CorridorAccumulator acc(scene.layers, options_.sheltering, options_.keep_cells, keep_pieces);
  CorridorEvaluation out;
  RiskResult& result = out.result;
  result.method = "dla";
  double area_min = INFINITY, area_max = 0.0;
  std::size_t pieces = 0;
  for (const PrimitivePlan& plan : plans) {
    const DlaFootprint whole = footprint_of(plan.whole, ctx);
    if (use_stationary(plan, whole)) {
      add_stationary(plan, whole, ctx, acc);
      area_min = std::min(area_min, whole.area_m2);
      area_max = std::max(area_max, whole.area_m2);
      ++pieces;
    } else {
      for (const CorridorSample& s : plan.pieces) {
        const DlaFootprint f = footprint_of(s, ctx);
        area_min = std::min(area_min, f.area_m2);
        area_max = std::max(area_max, f.area_m2);
        if (plan.turning)
          add_turning_piece(plan, s, f, ctx, acc);
        else
          add_straight_piece(plan, s, f, ctx, acc);
        ++pieces;
      }
    }
    PrimitiveRisk pr;
    pr.index = plan.index;
    pr.duration_s = plan.primitive.duration_s;
    acc.finish_primitive(pr);
    result.primitives.push_back(std::move(pr));
  }
  finish_corridor_result(result, trajectory);
  result.lost_mass = acc.lost_fraction();
  result.lost_mass_by_event[options_.failure_rate == FailureRateSource::ballistic ? "ballistic"
                                                                                  : "all"] =
      result.lost_mass;
  if (options_.failure_rate == FailureRateSource::ballistic)
    result.events_per_flight_hour["ballistic"] = result.fatalities_per_flight_hour;
  std::ostringstream report;
  report << "DLA corridor (000): p_F = " << num(rate_per_h) << " /h ("
         << to_string(options_.failure_rate) << " rate), " << to_string(options_.fall_model)
         << " fall, b = " << num(ctx.width_m) << " m, lethal area " << num(area_min) << "-"
         << num(area_max) << " m^2, " << pieces << " corridor pieces, "
         << num(100.0 * result.lost_mass) << "% of the exposure outside the map";
  result.report = report.str();
  out.pieces = acc.take_pieces();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace riskplan
