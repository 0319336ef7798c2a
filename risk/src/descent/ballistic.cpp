#include "riskplan/risk/descent/ballistic.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fast_math.hpp"
#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

void BallisticParams::validate() const {
  require_positive(mass_kg, "ballistic mass_kg");
  require_positive(frontal_area_m2, "ballistic frontal_area_m2");
  require_positive(air_density_kgpm3, "ballistic air_density_kgpm3");
  require_positive(gravity_mps2, "ballistic gravity_mps2");
}

constexpr EnumName<BallisticMethod> kBallisticMethodNames[] = {
    {BallisticMethod::accurate, "accurate"},
    {BallisticMethod::printed_003, "003"},
    {BallisticMethod::semi_decoupled, "semi_decoupled"},
    {BallisticMethod::ode, "ode"},
    {BallisticMethod::accurate, "table"},
};

std::string_view to_string(BallisticMethod method) {
  return enum_name(method, kBallisticMethodNames);
}

BallisticMethod parse_ballistic_method(std::string_view text) {
  return parse_enum(text, kBallisticMethodNames, "ballistic method");
}

void BallisticTableOptions::validate() const {
  require_positive(max_vx, "ballistic table max_vx");
  require_positive(max_abs_vy, "ballistic table max_abs_vy");
  require_positive(min_height, "ballistic table min_height");
  require_positive(max_height, "ballistic table max_height");
  if (!(max_height > min_height)) {
    throw InputError("ballistic table max_height must exceed min_height, got " +
                     format_exact(max_height) + " <= " + format_exact(min_height));
  }
  require_positive(max_froude, "ballistic table max_froude");
  if (vx_nodes < 2 || vy_nodes < 2 || height_nodes < 2) {
    throw InputError("ballistic table needs at least 2 nodes per axis");
  }
  ode.validate();
}

namespace {

/// Drag-free drop time in unit scales (g = 1), written without cancellation.
double free_drop_time(double b, double height) {
  const double root = std::sqrt(b * b + 2.0 * height);
  return b > 0.0 ? 2.0 * height / (root + b) : root - b;
}

/// Drag-free vertical impact speed saturated at the terminal speed: w / sqrt(1 + w^2) with
/// w^2 = b^2 + 2H. Right for small H (w) and for large H (1).
double saturated_vy(double b, double height) {
  const double w2 = b * b + 2.0 * height;
  return std::sqrt(w2 / (1.0 + w2));
}

// Ratios at a=0 are limits: the node is integrated with this tiny horizontal speed instead.
constexpr double kTinyVx = 1e-9;

}  // namespace

BallisticTable::BallisticTable(const BallisticTableOptions& options) : options_(options) {
  options_.validate();
  const std::size_t na = options_.vx_nodes, nb = options_.vy_nodes, ns = options_.height_nodes;
  a_step_ = 1.0 / static_cast<double>(na - 1);
  b_step_ = 2.0 * options_.max_abs_vy / static_cast<double>(nb - 1);
  s_min_ = std::log(options_.min_height);
  s_step_ = (std::log(options_.max_height) - s_min_) / static_cast<double>(ns - 1);
  inv_max_vx_ = 1.0 / options_.max_vx;
  inv_b_step_ = 1.0 / b_step_;
  inv_s_step_ = 1.0 / s_step_;
  std::vector<double> levels(ns);
  for (std::size_t k = 0; k < ns; ++k)
    levels[k] = std::exp(s_min_ + s_step_ * k);
  levels.back() = options_.max_height;
  nodes_.resize(na * nb * ns);
  for (std::size_t i = 0; i < na; ++i) {
    const double zeta = a_step_ * static_cast<double>(i);
    const double a = std::max(options_.max_vx * zeta * zeta, kTinyVx);
    for (std::size_t j = 0; j < nb; ++j) {
      const double b = -options_.max_abs_vy + b_step_ * static_cast<double>(j);
      const auto store = [&](std::size_t k, const OdeCrossing<4>& hit) {
        const double h = levels[k];
        const double t = hit.t;
        auto& node = nodes_[index(i, j, k)];
        node[0] = static_cast<float>(t / (free_drop_time(b, h) + h));
        node[1] = static_cast<float>(hit.y[0] / (a * t / (1.0 + t)));
        node[2] = static_cast<float>(hit.y[2] / a);
        node[3] = static_cast<float>(hit.y[3] / saturated_vy(b, h));
      };
      integrate_through_levels<4>(UnitDragRhs{}, 0.0, OdeVector<4>{0.0, 0.0, a, b}, 1, levels,
                                  store, options_.ode);
    }
  }
}

std::optional<UnitImpact> BallisticTable::lookup(double a, double b, double height) const {
  const BallisticTableOptions& o = options_;
  if (!(a >= 0.0 && a <= o.max_vx && std::abs(b) <= o.max_abs_vy && height >= o.min_height &&
        height <= o.max_height && a * a <= o.max_froude * height)) {
    return std::nullopt;
  }
  const std::size_t na = o.vx_nodes, nb = o.vy_nodes, ns = o.height_nodes;
  const double fa = std::sqrt(a * inv_max_vx_) * static_cast<double>(na - 1);
  const double fb = (b + o.max_abs_vy) * inv_b_step_;
  const double fs = (detail::fast_log(height) - s_min_) * inv_s_step_;
  const std::size_t i = std::min(static_cast<std::size_t>(fa), na - 2);
  const std::size_t j = std::min(static_cast<std::size_t>(fb), nb - 2);
  const std::size_t k = std::min(static_cast<std::size_t>(std::max(fs, 0.0)), ns - 2);
  const double wa = fa - static_cast<double>(i), wb = fb - static_cast<double>(j);
  const double ws = fs - static_cast<double>(k);
  double q[4] = {0.0, 0.0, 0.0, 0.0};
  for (int di = 0; di < 2; ++di) {
    for (int dj = 0; dj < 2; ++dj) {
      const double wab = (di ? wa : 1.0 - wa) * (dj ? wb : 1.0 - wb);
      const auto& lo = nodes_[index(i + di, j + dj, k)];
      const auto& hi = nodes_[index(i + di, j + dj, k + 1)];
      const double w0 = wab * (1.0 - ws), w1 = wab * ws;
      for (int m = 0; m < 4; ++m)
        q[m] += w0 * lo[m] + w1 * hi[m];
    }
  }
  UnitImpact out;
  out.time = q[0] * (free_drop_time(b, height) + height);
  out.distance = q[1] * a * out.time / (1.0 + out.time);
  out.vx = q[2] * a;
  out.vy = q[3] * saturated_vy(b, height);
  out.angle_rad = detail::fast_atan2_right(out.vy, out.vx);
  return out;
}

std::shared_ptr<const BallisticTable> default_ballistic_table() {
  // Built once, on first use, by whichever thread gets here first (C++11 static init is
  // thread-safe); immutable afterwards, so sharing it is safe.
  static const std::shared_ptr<const BallisticTable> table =
      std::make_shared<const BallisticTable>();
  return table;
}

BallisticDescent::BallisticDescent(const BallisticParams& params, BallisticMethod method,
                                   std::shared_ptr<const BallisticTable> table)
    : params_(params), method_(method), table_(std::move(table)) {
  params_.validate();
  inv_mass_ = 1.0 / params_.mass_kg;
  if (method_ == BallisticMethod::accurate && !table_) {
    throw InputError("ballistic descent with method accurate needs a table, got none");
  }
}

namespace {

DescentResult from_solution(const DragDescentSolution& s, DescentMethod method, double mass_kg) {
  DescentResult r;
  r.distance_m = s.distance_m;
  r.time_s = s.time_s;
  r.impact_vx_mps = s.vx_mps;
  r.impact_vy_mps = s.vy_mps;
  r.method = method;
  finish_impact(r, mass_kg);
  return r;
}

}  // namespace

DescentResult BallisticDescent::by_ode(const DescentInput& input, double c) const {
  const DragDescentSolution s =
      solve_drag_descent({params_.mass_kg, c, params_.gravity_mps2, input.altitude_m,
                          input.airspeed_mps, input.vertical_speed_mps});
  return from_solution(s, c > 0.0 ? DescentMethod::ode : DescentMethod::closed_form,
                       params_.mass_kg);
}

DescentResult BallisticDescent::descend(const DescentInput& input) const {
  input.validate();
  if (!(input.drag_coef >= 0.0))
    require_non_negative(input.drag_coef, "ballistic drag_coef");
  const double m = params_.mass_kg, g = params_.gravity_mps2, h = input.altitude_m;
  const double vx = input.airspeed_mps, vy = input.vertical_speed_mps;
  const double c = drag_factor(input.drag_coef);
  if (h == 0.0 || c == 0.0)
    return by_ode(input, c);  // exact closed forms (ode.cpp)
  switch (method_) {
    case BallisticMethod::accurate: {
      const double inv_c = 1.0 / c;
      const double gamma = std::sqrt(m * g * inv_c);
      const double inv_gamma = 1.0 / gamma;
      const auto u = table_->lookup(vx * inv_gamma, vy * inv_gamma, c * h * inv_mass_);
      if (!u)
        return by_ode(input, c);
      DescentResult r;
      r.distance_m = u->distance * m * inv_c;
      r.time_s = u->time * gamma * (1.0 / g);
      r.impact_vx_mps = u->vx * gamma;
      r.impact_vy_mps = u->vy * gamma;
      const double speed2 = r.impact_vx_mps * r.impact_vx_mps + r.impact_vy_mps * r.impact_vy_mps;
      r.impact_speed_mps = std::sqrt(speed2);
      r.impact_angle_rad = u->angle_rad;
      r.impact_energy_j = 0.5 * m * speed2;
      r.method = DescentMethod::table;
      return r;
    }
    case BallisticMethod::printed_003:
      if (auto s = ballistic_printed_003(m, c, g, h, vx, vy)) {
        return from_solution(*s, DescentMethod::printed_003, m);
      }
      return by_ode(input, c);
    case BallisticMethod::semi_decoupled:
      if (auto s = ballistic_semi_decoupled(m, c, g, h, vx, vy)) {
        return from_solution(*s, DescentMethod::semi_decoupled, m);
      }
      return by_ode(input, c);
    case BallisticMethod::ode:
      return by_ode(input, c);
  }
  return by_ode(input, c);
}

namespace {

bool all_finite(const DragDescentSolution& s) {
  return std::isfinite(s.time_s) && std::isfinite(s.distance_m) && std::isfinite(s.vx_mps) &&
         std::isfinite(s.vy_mps);
}

/// acosh(exp(z)) for z >= 0 without overflowing exp.
double acosh_exp(double z) {
  return z + std::log1p(std::sqrt(-std::expm1(-2.0 * z)));
}

}  // namespace

std::optional<DragDescentSolution> ballistic_printed_003(double m, double c, double g, double h,
                                                         double vx, double vy) {
  // 003 II-C "actual calculations", symbol for symbol (H_d there is printed as arctan; it is
  // the arctanh of eq 7).
  const double gamma_t = std::sqrt(m * g / c);  // Gamma, terminal speed
  const double gam = 1.0 / gamma_t;             // gamma
  const double v_hat = std::max(0.0, vy), v_neg = std::min(0.0, vy);
  if (v_hat * gam >= 1.0)
    return std::nullopt;  // H_d and G_d complex
  const double hd = std::atanh(v_hat * gam);
  const double gd = -0.5 * std::log1p(-(v_hat * gam) * (v_hat * gam));
  const double t_top = -(gamma_t / g) * std::atan(gam * v_neg);  // eq 21
  const double x1 = (m / c) * std::log1p(vx * c * t_top / m);    // eq 17 at t_top
  const double tc = m *
                    (g * t_top - gamma_t * hd + vx * (1.0 + std::pow(hd - g * gam * t_top, 2))) /
                    (m * g + c * vx * (g * t_top - gamma_t * hd));  // eq 14
  const double y_top = -(m / (2.0 * c)) * std::log1p((gam * v_neg) * (gam * v_neg));
  const double t_drop = (gamma_t / g) * (acosh_exp(c * (h - y_top) / m + gd) - hd);  // eq 13
  const double t_im = t_top + t_drop;                                                // eq 22
  const double vx_top = m * vx / (m + vx * c * t_top);
  const double x2 = (m / c) * std::log1p(c * vx_top * (std::min(t_im, tc) - t_top) / m);
  const double vx_c = m * vx / (m + vx * c * tc);
  const double vy_c = gamma_t * std::tanh(g * gam * (tc - t_top) + hd);
  const double hc = std::atanh(gam * vy_c);
  const double exp_gc = std::cosh(hc);  // e^{G_c}, G_c = ln cosh H_c
  const double x3 =
      t_im > tc ? vx_c * exp_gc * gamma_t / g *
                      (std::atan(std::sinh(g * gam * (t_im - tc) + hc)) - std::asin(gam * vy_c))
                : 0.0;
  DragDescentSolution s;
  s.time_s = t_im;
  s.distance_m = x1 + x2 + x3;  // eq 23
  s.vx_mps = t_im <= tc ? m * vx / (m + vx * c * t_im)
                        : vx_c * exp_gc / std::cosh(g * gam * (t_im - tc) + hc);
  s.vy_mps = gamma_t * std::tanh(g / gamma_t * (t_im - t_top) + hd);
  if (!all_finite(s))
    return std::nullopt;
  return s;
}

std::optional<DragDescentSolution> ballistic_semi_decoupled(double m, double c, double g, double h,
                                                            double vx, double vy) {
  const double gamma_t = std::sqrt(m * g / c);
  const double tau = gamma_t / g;  // time scale
  const double k = c / m;
  if (vy >= gamma_t)
    return std::nullopt;
  // Climb to the top (eqs 4, 6, 9, 17): v_x > v_y throughout since v_y < 0.
  const double t_top = vy < 0.0 ? tau * std::atan(-vy / gamma_t) : 0.0;
  const double x1 = std::log1p(vx * k * t_top) / k;
  const double y_top = vy < 0.0 ? -0.5 / k * std::log1p((vy / gamma_t) * (vy / gamma_t)) : 0.0;
  const double v0x = vx / (1.0 + vx * k * t_top);
  const double v0y = std::max(vy, 0.0);
  const double hd = std::atanh(v0y / gamma_t);
  const double gd = -0.5 * std::log1p(-(v0y / gamma_t) * (v0y / gamma_t));
  const double t_drop = tau * (acosh_exp(k * (h - y_top) + gd) - hd);  // eq 13 from the top
  // Crossing v_x(t) = v_y(t): f is strictly decreasing, so bisection with Newton steps finds it.
  const auto f = [&](double t) {
    return v0x / (1.0 + v0x * k * t) - gamma_t * std::tanh(t / tau + hd);
  };
  double tc = 0.0;
  if (f(0.0) > 0.0) {
    double lo = 0.0, hi = tau;
    while (f(hi) > 0.0) {
      lo = hi;
      hi *= 2.0;
    }
    double t = 0.5 * (lo + hi);
    for (int iter = 0; iter < 200 && hi - lo > 1e-14 * hi; ++iter) {
      const double ft = f(t);
      if (ft > 0.0) {
        lo = t;
      } else {
        hi = t;
      }
      const double sech = 1.0 / std::cosh(t / tau + hd);
      const double d =
          -v0x * v0x * k / std::pow(1.0 + v0x * k * t, 2) - gamma_t / tau * sech * sech;
      double next = t - ft / d;
      if (!(next > lo && next < hi))
        next = 0.5 * (lo + hi);
      t = next;
    }
    tc = t;
  }
  DragDescentSolution s;
  s.time_s = t_top + t_drop;
  s.vy_mps = gamma_t * std::tanh(t_drop / tau + hd);
  if (t_drop <= tc) {
    s.distance_m = x1 + std::log1p(v0x * k * t_drop) / k;
    s.vx_mps = v0x / (1.0 + v0x * k * t_drop);
  } else {
    const double x2 = std::log1p(v0x * k * tc) / k;
    const double vxc = v0x / (1.0 + v0x * k * tc);
    const double u1 = tc / tau + hd, u2 = t_drop / tau + hd;  // H_c = u1 (eq 7 at t_c)
    // x3 = v_xc cosh(H_c) tau (gd(u2) - gd(u1)) (eq 18 after the crossing), written with
    // gd(u) = pi/2 - 2 atan(e^-u) so that large u neither overflows nor cancels.
    const double x3 = u1 > 300.0 ? vxc * tau * -std::expm1(u1 - u2)
                                 : vxc * tau * std::cosh(u1) * 2.0 *
                                       (std::atan(std::exp(-u1)) - std::atan(std::exp(-u2)));
    s.distance_m = x1 + x2 + x3;
    s.vx_mps = vxc * std::exp(u1 - u2) * (1.0 + std::exp(-2.0 * u1)) / (1.0 + std::exp(-2.0 * u2));
  }
  if (!all_finite(s))
    return std::nullopt;
  return s;
}

}  // namespace riskplan
