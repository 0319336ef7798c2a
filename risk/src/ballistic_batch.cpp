#include "riskplan/risk/ballistic_batch.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fast_math.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/ode.hpp"

namespace riskplan {
namespace {

// The same expressions as ballistic.cpp (operation for operation, so results are identical).
inline double free_drop_time(double b, double height) {
  const double root = std::sqrt(b * b + 2.0 * height);
  return b > 0.0 ? 2.0 * height / (root + b) : root - b;
}

inline double saturated_vy(double b, double height) {
  const double w2 = b * b + 2.0 * height;
  return std::sqrt(w2 / (1.0 + w2));
}

struct Check {
  const char* name;
  const DoubleView* view;
  bool positive;  // > 0; else >= 0 (or only finite for vy)
  bool sign_free;
};

// Throws for the first sample outside the model's domain, naming quantity, index and value.
void validate(const BallisticBatchInput& in, const BallisticBatchOutput& out) {
  const Check checks[] = {{"mass_kg", &in.mass_kg, true, false},
                          {"frontal_area_m2", &in.frontal_area_m2, true, false},
                          {"drag_coef", &in.drag_coef, false, false},
                          {"altitude_m", &in.altitude_m, false, false},
                          {"vx_mps", &in.vx_mps, false, false},
                          {"vy_mps", &in.vy_mps, false, true},
                          {"air_density_kgpm3", &in.air_density_kgpm3, true, false},
                          {"gravity_mps2", &in.gravity_mps2, true, false}};
  for (const Check& c : checks) {
    if (!c.view->data)
      throw InputError(std::string("ballistic batch: no ") + c.name + " values");
  }
  if (!out.distance_m || !out.time_s || !out.impact_speed_mps)
    throw InputError("ballistic batch: distance_m, time_s and impact_speed_mps need outputs");
  for (const Check& c : checks) {
    const DoubleView v = *c.view;
    const std::size_t n = v.stride == 0 ? std::min<std::size_t>(in.count, 1) : in.count;
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = v[i];
      ok &= c.sign_free ? std::isfinite(x) : (c.positive ? x > 0.0 : x >= 0.0) && std::isfinite(x);
    }
    if (ok)
      continue;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string what = std::string(c.name) + "[" + std::to_string(i) + "]";
      if (c.sign_free)
        require_finite(v[i], what);
      else if (c.positive)
        require_positive(v[i], what);
      else
        require_non_negative(v[i], what);
    }
  }
}

}  // namespace

std::size_t ballistic_descent_batch(const BallisticBatchInput& in, const BallisticBatchOutput& out,
                                    const BallisticTable& table) {
  validate(in, out);
  const BallisticTableOptions& o = table.options_;
  const std::size_t na = o.vx_nodes, nb = o.vy_nodes, ns = o.height_nodes;
  const double max_vx = o.max_vx, max_abs_vy = o.max_abs_vy, min_height = o.min_height,
               max_height = o.max_height, max_froude = o.max_froude;
  const double inv_max_vx = table.inv_max_vx_, inv_b_step = table.inv_b_step_,
               inv_s_step = table.inv_s_step_, s_min = table.s_min_;
  const double a_scale = static_cast<double>(na - 1);
  const auto* nodes = table.nodes_.data();
  const std::size_t stride_i = nb * ns;
  std::size_t integrated = 0;
  for (std::size_t n = 0; n < in.count; ++n) {
    const double m = in.mass_kg[n], g = in.gravity_mps2[n], h = in.altitude_m[n];
    const double vx = in.vx_mps[n], vy = in.vy_mps[n];
    const double c = 0.5 * in.air_density_kgpm3[n] * in.drag_coef[n] * in.frontal_area_m2[n];
    double distance = 0.0, time = 0.0, ivx = 0.0, ivy = 0.0;
    bool done = false;
    if (h != 0.0 && c != 0.0) {
      const double inv_c = 1.0 / c;
      const double gamma = std::sqrt(m * g * inv_c);
      const double inv_gamma = 1.0 / gamma;
      const double a = vx * inv_gamma, b = vy * inv_gamma, height = c * h * (1.0 / m);
      if (a >= 0.0 && a <= max_vx && std::abs(b) <= max_abs_vy && height >= min_height &&
          height <= max_height && a * a <= max_froude * height) {
        const double fa = std::sqrt(a * inv_max_vx) * a_scale;
        const double fb = (b + max_abs_vy) * inv_b_step;
        const double fs = (detail::fast_log(height) - s_min) * inv_s_step;
        const std::size_t i = std::min(static_cast<std::size_t>(fa), na - 2);
        const std::size_t j = std::min(static_cast<std::size_t>(fb), nb - 2);
        const std::size_t k = std::min(static_cast<std::size_t>(std::max(fs, 0.0)), ns - 2);
        const double wa = fa - static_cast<double>(i), wb = fb - static_cast<double>(j);
        const double ws = fs - static_cast<double>(k);
        double q[4] = {0.0, 0.0, 0.0, 0.0};
        const std::size_t base = (i * nb + j) * ns + k;
        for (int di = 0; di < 2; ++di) {
          for (int dj = 0; dj < 2; ++dj) {
            const double wab = (di ? wa : 1.0 - wa) * (dj ? wb : 1.0 - wb);
            const auto& lo = nodes[base + di * stride_i + dj * ns];
            const auto& hi = nodes[base + di * stride_i + dj * ns + 1];
            const double w0 = wab * (1.0 - ws), w1 = wab * ws;
            for (int e = 0; e < 4; ++e)
              q[e] += w0 * lo[e] + w1 * hi[e];
          }
        }
        const double t_unit = q[0] * (free_drop_time(b, height) + height);
        const double d_unit = q[1] * a * t_unit / (1.0 + t_unit);
        distance = d_unit * m * inv_c;
        time = t_unit * gamma * (1.0 / g);
        ivx = q[2] * a * gamma;
        ivy = q[3] * saturated_vy(b, height) * gamma;
        done = true;
      }
    }
    if (!done) {  // off the table, h = 0 or drag-free: as BallisticDescent::by_ode
      const DragDescentSolution s = solve_drag_descent({m, c, g, h, vx, vy});
      distance = s.distance_m;
      time = s.time_s;
      ivx = s.vx_mps;
      ivy = s.vy_mps;
      ++integrated;
    }
    out.distance_m[n] = distance;
    out.time_s[n] = time;
    out.impact_speed_mps[n] = std::sqrt(ivx * ivx + ivy * ivy);
    if (out.impact_vx_mps)
      out.impact_vx_mps[n] = ivx;
    if (out.impact_vy_mps)
      out.impact_vy_mps[n] = ivy;
  }
  return integrated;
}

}  // namespace riskplan
