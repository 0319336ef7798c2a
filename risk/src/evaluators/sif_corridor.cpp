#include "riskplan/risk/evaluators/sif_corridor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/risk/evaluators/sif_table.hpp"

namespace riskplan {
namespace {

constexpr double kSecondsPerHour = 3600.0;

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

void check_state(const SifState& state) {
  require_non_negative(state.ground_speed_mps, "SIF state ground_speed_mps");
  require_positive(state.altitude_m, "SIF state altitude_m");
  require_finite(state.climb_rate_mps, "SIF state climb_rate_mps");
}

// Integral of sqrt(1 - u^2) from 0 to u, and of u sqrt(1 - u^2); u in [-1, 1].
double semi_ellipse_f(double u) {
  return 0.5 * (u * std::sqrt(1.0 - u * u) + std::asin(u));
}
double semi_ellipse_g(double u) {
  return -std::pow(1.0 - u * u, 1.5) / 3.0;
}

struct Ellipses {
  double sigma_along = 0.0;  // sigma_x
  double sigma_cross = 0.0;  // sigma_y
  double along_scale = 0.0;  // sigma_x sqrt(1 - rho^2): half chord of ellipse 1 at y = 0
  double area1 = 0.0;        // A_sigma = pi sigma_x sigma_y sqrt(1 - rho^2)
};

Ellipses ellipses_of(const SifStats& s) {
  if (!(s.sigma_along_m > 0.0) || !(s.sigma_cross_m > 0.0) || !std::isfinite(s.sigma_along_m) ||
      !std::isfinite(s.sigma_cross_m)) {
    throw InputError("the SIF has no area: sigma_x = " + num(s.sigma_along_m) + " m, sigma_y = " +
                     num(s.sigma_cross_m) + " m (increase the navigation errors)");
  }
  if (!(std::abs(s.correlation) < 1.0)) {
    throw InputError("the SIF is degenerate: along/cross correlation " + num(s.correlation));
  }
  Ellipses e;
  e.sigma_along = s.sigma_along_m;
  e.sigma_cross = s.sigma_cross_m;
  e.along_scale = s.sigma_along_m * std::sqrt(1.0 - s.correlation * s.correlation);
  e.area1 = kPi * e.along_scale * e.sigma_cross;
  return e;
}

// Mass density of ring k (0-based) under the conserving weighting.
double ring_density(const std::array<double, 3>& p, const Ellipses& e, int k) {
  return p[static_cast<std::size_t>(k)] / ((2.0 * k + 1.0) * e.area1);
}

// Combines the average exposures tbar[k][m] (ellipse k, net corridor m, 0-based) into t_e,c_m.
std::array<double, 3> combine(const std::array<std::array<double, 3>, 3>& tbar,
                              const std::array<double, 3>& p, const Ellipses& e,
                              SifWeighting weighting) {
  std::array<double, 3> w{};
  for (int m = 0; m < 3; ++m) {
    double sum = 0.0;
    for (int k = m; k < 3; ++k) {
      const double inner = k > 0 ? tbar[k - 1][m] : 0.0;
      const double ring_time = tbar[k][m] - inner;
      sum += (weighting == SifWeighting::conserving ? ring_density(p, e, k)
                                                    : p[static_cast<std::size_t>(k)]) *
             ring_time;
    }
    if (weighting == SifWeighting::printed_000)
      sum /= (m + 1.0) * (m + 1.0) * e.area1;
    w[static_cast<std::size_t>(m)] = sum;
  }
  return w;
}

// The point of ellipse k (1-based scale) at parameter angle t (given as cos t, sin t) in the
// body frame (along, cross): the mean plus k L (cos t, sin t), L the Cholesky factor of the
// covariance.
Vec2 ellipse_point(const SifStats& s, double k, const std::array<double, 2>& cs) {
  const double root = std::sqrt(1.0 - s.correlation * s.correlation);
  return {s.mean_along_m + k * s.sigma_along_m * cs[0],
          s.mean_cross_m + k * s.sigma_cross_m * (s.correlation * cs[0] + root * cs[1])};
}

// Body frame (along, cross) to world (north, east) at a pose.
struct BodyFrame {
  Vec2 origin;
  Vec2 along;
  Vec2 right;
  BodyFrame(const Vec2& o, double heading)
      : origin(o), along(along_unit(heading)), right(right_unit(heading)) {}
  Vec2 operator()(const Vec2& body) const { return origin + body.x() * along + body.y() * right; }
};

struct SifContext {
  const SifOptions* options = nullptr;
  double rate_per_s = 0.0;
  double width_m = 0.0;
  std::array<double, 3> p{};
  std::vector<std::array<double, 2>> circle;  // (cos, sin) of the ellipse_points angles, and 1 more
};

// The three rings of the SIF held for the whole primitive.
void add_stationary(const PrimitivePlan& plan, const SifStats& s, const DlaFootprint& f,
                    const SifContext& ctx, CorridorAccumulator& acc) {
  const std::size_t n = ctx.options->ellipse_points;
  const BodyFrame frame(plan.whole.mid.position_ne(), plan.whole.mid.heading_rad);
  const double dt = plan.primitive.duration_s;
  const Vec2 center = frame({s.mean_along_m, s.mean_cross_m});
  std::array<std::vector<Quad>, 3> rings;
  for (std::size_t j = 0; j < n; ++j) {
    Vec2 inner_a = center, inner_b = center;
    for (int k = 1; k <= 3; ++k) {
      const Vec2 outer_a = frame(ellipse_point(s, k, ctx.circle[j]));
      const Vec2 outer_b = frame(ellipse_point(s, k, ctx.circle[j + 1]));
      rings[static_cast<std::size_t>(k - 1)].push_back({inner_a, outer_a, outer_b, inner_b});
      inner_a = outer_a;
      inner_b = outer_b;
    }
  }
  for (std::size_t m = 0; m < 3; ++m) {
    double area = 0.0;
    for (const Quad& q : rings[m])
      area += polygon_area_m2(q);
    const double exposure = f.area_m2 * ctx.p[m] * dt / area;
    for (const Quad& q : rings[m]) {
      acc.add(plan.index, static_cast<int>(m) + 1, q, ctx.rate_per_s * exposure, exposure,
              f.impact_energy_j);
    }
  }
}

void add_straight_piece(const PrimitivePlan& plan, const CorridorSample& piece, const SifStats& s,
                        const DlaFootprint& f, const SifContext& ctx, CorridorAccumulator& acc) {
  const SifStraightWeights w =
      sif_straight_weights(s, ctx.p, ctx.options->weighting, plan.ground_speed_mps);
  const double heading = piece.start.heading_rad;
  const Vec2 shift = s.mean_along_m * along_unit(heading) + s.mean_cross_m * right_unit(heading);
  const Vec2 a = piece.start.position_ne() + shift, b = piece.end.position_ne() + shift;
  const double sy = s.sigma_cross_m;
  for (int m = 1; m <= 3; ++m) {
    const double exposure = f.area_m2 * w.weight_s_per_m2[static_cast<std::size_t>(m - 1)];
    const Quad right = band_quad(a, b, heading, (m - 1) * sy, m * sy);
    const Quad left = band_quad(a, b, heading, -m * sy, -(m - 1) * sy);
    acc.add(plan.index, m, right, ctx.rate_per_s * exposure, exposure, f.impact_energy_j);
    acc.add(plan.index, m, left, ctx.rate_per_s * exposure, exposure, f.impact_energy_j);
  }
}

// The rings of a turning SIF: radii of the three ellipses about the turn centre.
struct TurnRings {
  Vec2 center;
  double phi0 = 0.0;
  std::array<double, 3> inner{}, outer{};
  std::array<double, 3> peak_s{};  // T_k of the semi-elliptic profile
};

TurnRings turn_rings(const PrimitivePlan& plan, const State& at, const SifStats& s,
                     const Ellipses& e, const SifContext& ctx) {
  TurnRings t;
  const BodyFrame frame(at.position_ne(), at.heading_rad);
  t.center = frame.origin + plan.signed_turn_radius_m * frame.right;
  const Vec2 mid = frame({s.mean_along_m, s.mean_cross_m});
  t.phi0 = std::atan2(mid.y() - t.center.y(), mid.x() - t.center.x());
  const std::size_t points = ctx.options->ellipse_points;
  std::vector<Vec2> poly(points);
  for (int k = 1; k <= 3; ++k) {
    for (std::size_t j = 0; j < points; ++j)
      poly[j] = frame(ellipse_point(s, k, ctx.circle[j]));
    const AnnulusRadii r = polygon_turn_radii(poly, t.center);
    const auto i = static_cast<std::size_t>(k - 1);
    // The ellipses are nested; min/max only remove rounding differences between their samples.
    t.inner[i] = i > 0 ? std::min(r.inner_m, t.inner[i - 1]) : r.inner_m;
    t.outer[i] = i > 0 ? std::max(r.outer_m, t.outer[i - 1]) : r.outer_m;
    const double half = 0.5 * (t.outer[i] - t.inner[i]);
    const double mean_r = 0.5 * (t.outer[i] + t.inner[i]);
    const double area = k * k * e.area1;  // A_k sigma
    t.peak_s[i] = area / (std::abs(plan.primitive.turn_rate_radps) * 0.5 * kPi * half * mean_r);
  }
  return t;
}

// Integral of ellipse k's exposure profile times r dr over [r1, r2] [s m^2 / rad].
double profile_integral(const TurnRings& t, std::size_t k, double r1, double r2) {
  const double half = 0.5 * (t.outer[k] - t.inner[k]);
  const double mean_r = 0.5 * (t.outer[k] + t.inner[k]);
  const double u1 = std::clamp((r1 - mean_r) / half, -1.0, 1.0);
  const double u2 = std::clamp((r2 - mean_r) / half, -1.0, 1.0);
  return t.peak_s[k] * half *
         (mean_r * (semi_ellipse_f(u2) - semi_ellipse_f(u1)) +
          half * (semi_ellipse_g(u2) - semi_ellipse_g(u1)));
}

void add_turning_piece(const PrimitivePlan& plan, const CorridorSample& piece, const SifStats& s,
                       const DlaFootprint& f, const SifContext& ctx, CorridorAccumulator& acc) {
  const Ellipses e = ellipses_of(s);
  const TurnRings t = turn_rings(plan, piece.start, s, e, ctx);
  const double dphi = plan.primitive.turn_rate_radps * (piece.tau1_s - piece.tau0_s);
  std::array<std::vector<Quad>, 3> quads;
  std::array<std::array<double, 3>, 3> tbar{};
  for (std::size_t m = 0; m < 3; ++m) {
    // Net corridor m: the ring between annulus m-1 and annulus m, inside and outside.
    std::array<std::array<double, 2>, 2> parts{};
    std::size_t count = 0;
    if (m == 0) {
      parts[count++] = {t.inner[0], t.outer[0]};
    } else {
      parts[count++] = {t.inner[m], t.inner[m - 1]};
      parts[count++] = {t.outer[m - 1], t.outer[m]};
    }
    double area = 0.0;
    std::array<double, 3> integral{};
    for (std::size_t i = 0; i < count; ++i) {
      if (!(parts[i][1] > parts[i][0]))
        continue;
      auto q = annulus_sector_quads(t.center, parts[i][0], parts[i][1], t.phi0, dphi,
                                    ctx.options->corridor.spatial_step_m);
      for (const Quad& qq : q)
        area += polygon_area_m2(qq);
      quads[m].insert(quads[m].end(), q.begin(), q.end());
      for (std::size_t k = 0; k < 3; ++k)
        integral[k] += std::abs(dphi) * profile_integral(t, k, parts[i][0], parts[i][1]);
    }
    for (std::size_t k = 0; k < 3; ++k)
      tbar[k][m] = area > 0.0 ? integral[k] / area : 0.0;
  }
  const std::array<double, 3> w = combine(tbar, ctx.p, e, ctx.options->weighting);
  for (std::size_t m = 0; m < 3; ++m) {
    const double exposure = f.area_m2 * w[m];
    for (const Quad& q : quads[m]) {
      acc.add(plan.index, static_cast<int>(m) + 1, q, ctx.rate_per_s * exposure, exposure,
              f.impact_energy_j);
    }
  }
}

// True when the 3 sigma ellipse would pass a point in more time than the primitive lasts.
bool use_stationary(const PrimitivePlan& plan, const SifStats& s, const SifContext& ctx) {
  const Ellipses e = ellipses_of(s);
  const double dt = plan.primitive.duration_s;
  if (!plan.turning)
    return plan.ground_speed_mps * dt < 6.0 * e.along_scale;
  const TurnRings t = turn_rings(plan, plan.whole.mid, s, e, ctx);
  return t.peak_s[2] > dt;
}

SifState state_of(const PrimitivePlan& plan, const CorridorSample& s) {
  return {plan.ground_speed_mps, s.altitude_agl_m, plan.primitive.climb_rate_mps};
}

}  // namespace

constexpr EnumName<SifTailMass> kSifTailMassNames[] = {
    {SifTailMass::spread, "spread"},
    {SifTailMass::drop, "drop"},
};

std::string_view to_string(SifTailMass tail) {
  return enum_name(tail, kSifTailMassNames);
}

SifTailMass parse_sif_tail_mass(std::string_view text) {
  return parse_enum(text, kSifTailMassNames, "SIF tail mass handling");
}

constexpr EnumName<SifWeighting> kSifWeightingNames[] = {
    {SifWeighting::conserving, "conserving"},
    {SifWeighting::printed_000, "printed_000"},
};

std::string_view to_string(SifWeighting weighting) {
  return enum_name(weighting, kSifWeightingNames);
}

SifWeighting parse_sif_weighting(std::string_view text) {
  return parse_enum(text, kSifWeightingNames, "SIF weighting");
}

void SifOptions::validate() const {
  corridor.validate();
  require_non_negative(sigma_altitude_m, "SIF sigma_altitude_m");
  require_non_negative(sigma_airspeed_mps, "SIF sigma_airspeed_mps");
  require_non_negative(sigma_climb_rate_mps, "SIF sigma_climb_rate_mps");
  require_non_negative(sigma_cross_track_m, "SIF sigma_cross_track_m");
  require_non_negative(sigma_cross_speed_mps, "SIF sigma_cross_speed_mps");
  if (sigma_altitude_m == 0.0 && sigma_airspeed_mps == 0.0 && sigma_climb_rate_mps == 0.0) {
    throw InputError(
        "SIF sigma_altitude_m, sigma_airspeed_mps and sigma_climb_rate_mps are all "
        "0: the footprint would have no along-track extent");
  }
  if (sigma_cross_track_m == 0.0 && sigma_cross_speed_mps == 0.0) {
    throw InputError(
        "SIF sigma_cross_track_m and sigma_cross_speed_mps are both 0: the "
        "footprint would have no cross-track extent");
  }
  if (samples < 100)
    throw InputError("SIF samples must be >= 100, got " + std::to_string(samples));
  if (ellipse_points < 8)
    throw InputError("SIF ellipse_points must be >= 8, got " + std::to_string(ellipse_points));
}

std::array<double, 3> sif_ring_masses() {
  const double e1 = std::exp(-0.5), e2 = std::exp(-2.0), e3 = std::exp(-4.5);
  return {1.0 - e1, e1 - e2, e2 - e3};
}

std::vector<std::array<double, 5>> sif_standard_draws(std::size_t samples, std::uint64_t seed) {
  if (samples < 2)
    throw InputError("SIF Monte Carlo needs at least 2 samples, got " + std::to_string(samples));
  Rng rng(seed);
  std::vector<std::array<double, 5>> draws(samples);
  for (auto& d : draws)
    for (double& z : d)
      z = rng.normal();
  return draws;
}

SifStats sif_monte_carlo(const SifState& state, const SifOptions& options, const DescentModel& fall,
                         double drag_coef, std::uint64_t seed) {
  return sif_monte_carlo(state, options, fall, drag_coef,
                         sif_standard_draws(options.samples, seed));
}

SifStats sif_monte_carlo(const SifState& state, const SifOptions& options, const DescentModel& fall,
                         double drag_coef, const std::vector<std::array<double, 5>>& draws) {
  check_state(state);
  if (draws.size() < 2)
    throw InputError("SIF Monte Carlo needs at least 2 draws, got " + std::to_string(draws.size()));
  SifStats out;
  double sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  // Shifted sums (about the nominal drag-free impact) keep the variance free of cancellation.
  const double shift =
      state.ground_speed_mps * std::sqrt(2.0 * state.altitude_m / kStandardGravity_mps2);
  DescentInput in;
  in.drag_coef = drag_coef;
  for (const auto& z : draws) {
    const double h = state.altitude_m + options.sigma_altitude_m * z[0];
    const double vx = state.ground_speed_mps + options.sigma_airspeed_mps * z[1];
    const double hdot = state.climb_rate_mps + options.sigma_climb_rate_mps * z[2];
    const double s = options.sigma_cross_track_m * z[3];
    const double vy = options.sigma_cross_speed_mps * z[4];
    double x = 0.0, y = s;
    if (h > 0.0) {
      const double speed = std::hypot(vx, vy);
      in.altitude_m = h;
      in.airspeed_mps = speed;
      in.vertical_speed_mps = -hdot;
      const DescentResult r = fall.descend(in);
      const double c = speed > 0.0 ? vx / speed : 1.0, sn = speed > 0.0 ? vy / speed : 0.0;
      x = r.distance_m * c - r.cross_m * sn;
      y = s + r.distance_m * sn + r.cross_m * c;
    } else {
      ++out.below_ground_draws;
    }
    x -= shift;
    sx += x;
    sy += y;
    sxx += x * x;
    syy += y * y;
    sxy += x * y;
  }
  const auto n = static_cast<double>(draws.size());
  const double mx = sx / n, my = sy / n;
  const double vxx = std::max(0.0, (sxx - n * mx * mx) / (n - 1.0));
  const double vyy = std::max(0.0, (syy - n * my * my) / (n - 1.0));
  const double vxy = (sxy - n * mx * my) / (n - 1.0);
  out.mean_along_m = mx + shift;
  out.mean_cross_m = my;
  out.sigma_along_m = std::sqrt(vxx);
  out.sigma_cross_m = std::sqrt(vyy);
  out.correlation = vxx > 0.0 && vyy > 0.0 ? vxy / std::sqrt(vxx * vyy) : 0.0;
  return out;
}

SifStats sif_linearised_parabolic(const SifState& state, const SifOptions& options,
                                  double gravity_mps2) {
  check_state(state);
  require_positive(gravity_mps2, "SIF gravity_mps2");
  const double g = gravity_mps2, h = state.altitude_m, hd = state.climb_rate_mps;
  const double w = std::sqrt(hd * hd + 2.0 * g * h);
  const double t = (hd + w) / g;
  const double var_t = (options.sigma_altitude_m * options.sigma_altitude_m +
                        t * t * options.sigma_climb_rate_mps * options.sigma_climb_rate_mps) /
                       (w * w);
  const double v = state.ground_speed_mps;
  SifStats s;
  s.mean_along_m = v * t;
  s.sigma_along_m = std::sqrt(v * v * var_t + options.sigma_airspeed_mps *
                                                  options.sigma_airspeed_mps * (t * t + var_t));
  s.sigma_cross_m =
      std::sqrt(options.sigma_cross_track_m * options.sigma_cross_track_m +
                options.sigma_cross_speed_mps * options.sigma_cross_speed_mps * (t * t + var_t));
  return s;
}

SifStraightWeights sif_straight_weights(const SifStats& stats, const std::array<double, 3>& p,
                                        SifWeighting weighting, double ground_speed_mps) {
  require_positive(ground_speed_mps, "SIF straight piece ground speed");
  const Ellipses e = ellipses_of(stats);
  // Average over net corridor m (|y| in [m-1, m] sigma_y) of L_k(y) / V, L_k(y) = 2 k
  // along_scale sqrt(1 - (y / (k sigma_y))^2): 2 k^2 along_scale (F(m/k) - F((m-1)/k)) / V.
  std::array<std::array<double, 3>, 3> tbar{};
  for (int k = 1; k <= 3; ++k) {
    for (int m = 1; m <= k; ++m) {
      const double df = semi_ellipse_f(static_cast<double>(m) / k) -
                        semi_ellipse_f(static_cast<double>(m - 1) / k);
      tbar[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(m - 1)] =
          2.0 * k * k * e.along_scale * df / ground_speed_mps;
    }
  }
  SifStraightWeights w;
  w.weight_s_per_m2 = combine(tbar, p, e, weighting);
  return w;
}

SifCorridorEvaluator::SifCorridorEvaluator(const SifOptions& options,
                                           std::shared_ptr<const SifTable> table)
    : options_(options), table_(std::move(table)) {
  options_.validate();
}

RiskResult SifCorridorEvaluator::evaluate(const Trajectory& trajectory,
                                          const RiskScene& scene) const {
  return run(trajectory, scene, false).result;
}

CorridorEvaluation SifCorridorEvaluator::evaluate_with_corridors(const Trajectory& trajectory,
                                                                 const RiskScene& scene) const {
  return run(trajectory, scene, true);
}

CorridorEvaluation SifCorridorEvaluator::run(const Trajectory& trajectory, const RiskScene& scene,
                                             bool keep_pieces) const {
  const auto t0 = std::chrono::steady_clock::now();
  const CorridorOptions& co = options_.corridor;
  if (table_) {
    const SifTableSpec expected = sif_table_spec(options_, scene, table_->spec().axes);
    if (expected.key() != table_->spec().key()) {
      throw InputError("the SIF table was built for other inputs: table key '" +
                       table_->spec().key() + "', this evaluation needs '" + expected.key() + "'");
    }
  }
  SifContext ctx;
  ctx.options = &options_;
  const double rate_per_h = corridor_failure_rate_per_h(scene.failure_rates, co.failure_rate);
  ctx.rate_per_s = rate_per_h / kSecondsPerHour;
  ctx.width_m = corridor_vehicle_width_m(scene.vehicle, co);
  ctx.p = sif_ring_masses();
  for (std::size_t j = 0; j <= options_.ellipse_points; ++j) {
    const double t =
        2.0 * kPi * static_cast<double>(j) / static_cast<double>(options_.ellipse_points);
    ctx.circle.push_back({std::cos(t), std::sin(t)});
  }
  const double mass = ctx.p[0] + ctx.p[1] + ctx.p[2];
  if (options_.tail_mass == SifTailMass::spread)
    for (double& v : ctx.p)
      v /= mass;
  const double density = co.fall_model == FallModel::ballistic
                             ? corridor_air_density_kgpm3(scene, co)
                             : kSeaLevelDensity_kgpm3;
  const auto fall = make_corridor_fall_model(co, scene.vehicle, density);
  const double drag_coef = scene.vehicle.descent.ballistic_drag_coef.mean();
  const auto plans = plan_corridor(trajectory, scene, co, *fall, drag_coef);

  std::vector<std::array<double, 5>> draws;
  std::map<std::array<double, 3>, SifStats> fresh;
  std::size_t table_hits = 0;
  auto stats_for = [&](const SifState& st) {
    if (table_) {
      if (auto s = table_->lookup(st)) {
        ++table_hits;
        return *s;
      }
    }
    const std::array<double, 3> key{st.ground_speed_mps, st.altitude_m, st.climb_rate_mps};
    auto it = fresh.find(key);
    if (it == fresh.end()) {
      if (draws.empty())
        draws = sif_standard_draws(options_.samples, scene.seed);
      it = fresh.emplace(key, sif_monte_carlo(st, options_, *fall, drag_coef, draws)).first;
    }
    return it->second;
  };

  CorridorAccumulator acc(scene.layers, co.sheltering, co.keep_cells, keep_pieces);
  CorridorEvaluation out;
  RiskResult& result = out.result;
  result.method = "sif";
  double sigma_x_max = 0.0, sigma_y_max = 0.0;
  for (const PrimitivePlan& plan : plans) {
    const SifStats whole = stats_for(state_of(plan, plan.whole));
    if (use_stationary(plan, whole, ctx)) {
      add_stationary(plan, whole, dla_footprint(plan.whole.fall, ctx.width_m, co.person), ctx, acc);
      sigma_x_max = std::max(sigma_x_max, whole.sigma_along_m);
      sigma_y_max = std::max(sigma_y_max, whole.sigma_cross_m);
    } else {
      for (const CorridorSample& piece : plan.pieces) {
        const SifStats s = stats_for(state_of(plan, piece));
        const DlaFootprint f = dla_footprint(piece.fall, ctx.width_m, co.person);
        sigma_x_max = std::max(sigma_x_max, s.sigma_along_m);
        sigma_y_max = std::max(sigma_y_max, s.sigma_cross_m);
        if (plan.turning)
          add_turning_piece(plan, piece, s, f, ctx, acc);
        else
          add_straight_piece(plan, piece, s, f, ctx, acc);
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
  result.lost_mass_by_event[co.failure_rate == FailureRateSource::ballistic ? "ballistic" : "all"] =
      result.lost_mass;
  if (co.failure_rate == FailureRateSource::ballistic)
    result.events_per_flight_hour["ballistic"] = result.fatalities_per_flight_hour;
  std::ostringstream report;
  report << "SIF corridor (000): p_F = " << num(rate_per_h) << " /h (" << to_string(co.failure_rate)
         << " rate), " << to_string(co.fall_model) << " fall, navigation errors sigma_h "
         << num(options_.sigma_altitude_m) << " m, sigma_V " << num(options_.sigma_airspeed_mps)
         << " m/s, sigma_hdot " << num(options_.sigma_climb_rate_mps) << " m/s, sigma_s "
         << num(options_.sigma_cross_track_m) << " m, sigma_v "
         << num(options_.sigma_cross_speed_mps) << " m/s; sigma_x up to " << num(sigma_x_max)
         << " m, sigma_y up to " << num(sigma_y_max) << " m; " << table_hits
         << " states from the table, " << fresh.size() << " by fresh Monte Carlo ("
         << options_.samples << " draws); "
         << (options_.tail_mass == SifTailMass::spread
                 ? "the 1.1% outside 3 sigma spread over the rings"
                 : "the 1.1% outside 3 sigma dropped (totals are 0.989 of the full footprint)")
         << "; " << to_string(options_.weighting) << " weighting; " << num(100.0 * result.lost_mass)
         << "% of the exposure outside the map";
  result.report = report.str();
  out.pieces = acc.take_pieces();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace riskplan
