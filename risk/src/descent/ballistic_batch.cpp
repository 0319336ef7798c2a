#include "riskplan/risk/descent/ballistic_batch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "fast_math.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/ode.hpp"

namespace riskplan {
namespace {

// The same expressions as ballistic.cpp (operation for operation, so results are identical).
// Both branches are computed and one is selected, so that loops over it vectorise.
inline double free_drop_time(double b, double height) {
  const double root = std::sqrt(b * b + 2.0 * height);
  const double falling = 2.0 * height / (root + b);
  const double rising = root - b;
  return b > 0.0 ? falling : rising;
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

namespace {

constexpr std::size_t kBlock = 256;  // samples per block: the block's scratch stays in L1

// One block's scratch, structure of arrays.
struct Block {
  double m[kBlock], g[kBlock], h[kBlock], vx[kBlock], vy[kBlock], c[kBlock];
  double inv_c[kBlock], gamma[kBlock], a[kBlock], b[kBlock], height[kBlock];
  double fa[kBlock], fb[kBlock], fs[kBlock];
  double q0[kBlock], q1[kBlock], q2[kBlock], q3[kBlock];
  double distance[kBlock], time[kBlock], ivx[kBlock], ivy[kBlock];
  double inside[kBlock];  // 1: the table serves the sample, 0: the ODE does
  std::int32_t ia[kBlock], ib[kBlock], is[kBlock];
};

// detail::fast_log written without a branch so that loops over it vectorise; the same operations
// in the same order, hence the same result.
inline double fast_log_lanes(double x) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  // The biased exponent as a double without an integer conversion: 2^52 + e, minus 2^52 (exact).
  const std::uint64_t e_bits = ((bits >> 52) & 0x7ff) | 0x4330000000000000ULL;
  double biased = 0.0;
  std::memcpy(&biased, &e_bits, sizeof biased);
  bits = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
  double m = 0.0;
  std::memcpy(&m, &bits, sizeof m);
  const bool high = m > 1.4142135623730951;
  m = high ? m * 0.5 : m;
  // Integers below 2^53: every step is exact, so this equals the int exponent of fast_log.
  const double exponent = (biased - 4503599627370496.0) - 1023.0 + (high ? 1.0 : 0.0);
  const double z = (m - 1.0) / (m + 1.0);
  const double z2 = z * z;
  const double series =
      2.0 +
      z2 * (2.0 / 3 +
            z2 * (2.0 / 5 + z2 * (2.0 / 7 + z2 * (2.0 / 9 + z2 * (2.0 / 11 + z2 * (2.0 / 13))))));
  return z * series + exponent * 0.6931471805599453;
}

}  // namespace

// Compiled twice, for AVX2 (4 doubles a vector) and the x86-64 baseline (2), chosen at load time.
// AVX2 brings no fused multiply-add (that is the separate FMA extension), so both give the same
// bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
std::size_t
ballistic_descent_batch(const BallisticBatchInput& in, const BallisticBatchOutput& out,
                        const BallisticTable& table) {
  validate(in, out);
  const BallisticTableOptions& o = table.options_;
  const std::size_t na = o.vx_nodes, nb = o.vy_nodes, ns = o.height_nodes;
  const double max_vx = o.max_vx, max_abs_vy = o.max_abs_vy, min_height = o.min_height,
               max_height = o.max_height, max_froude = o.max_froude;
  const double inv_max_vx = table.inv_max_vx_, inv_b_step = table.inv_b_step_,
               inv_s_step = table.inv_s_step_, s_min = table.s_min_;
  const double a_scale = static_cast<double>(na - 1);
  const std::int32_t last_a = static_cast<std::int32_t>(na - 2),
                     last_b = static_cast<std::int32_t>(nb - 2),
                     last_s = static_cast<std::int32_t>(ns - 2);
  const auto* nodes = table.nodes_.data();
  const std::size_t stride_i = nb * ns;
  std::size_t integrated = 0;
  Block blk;
  for (std::size_t first = 0; first < in.count; first += kBlock) {
    const std::size_t len = std::min(kBlock, in.count - first);
    // 1. Inputs and the non-dimensional state (lookup's arguments), branch-free.
    for (std::size_t n = 0; n < len; ++n) {
      const std::size_t s = first + n;
      const double m = in.mass_kg[s], g = in.gravity_mps2[s], h = in.altitude_m[s];
      const double vx = in.vx_mps[s], vy = in.vy_mps[s];
      const double c = 0.5 * in.air_density_kgpm3[s] * in.drag_coef[s] * in.frontal_area_m2[s];
      blk.m[n] = m;
      blk.g[n] = g;
      blk.h[n] = h;
      blk.vx[n] = vx;
      blk.vy[n] = vy;
      blk.c[n] = c;
    }
    for (std::size_t n = 0; n < len; ++n) {
      const double m = blk.m[n], g = blk.g[n], h = blk.h[n], c = blk.c[n];
      const bool drag = (h != 0.0) & (c != 0.0);
      const double cc = drag ? c : 1.0;  // keeps the unused lanes finite
      const double inv_c = 1.0 / cc;
      const double gamma = std::sqrt(m * g * inv_c);
      const double inv_gamma = 1.0 / gamma;
      const double a = blk.vx[n] * inv_gamma, b = blk.vy[n] * inv_gamma;
      const double height = cc * h * (1.0 / m);
      // & rather than &&: no branches, so the loop vectorises.
      const bool inside = drag & (a >= 0.0) & (a <= max_vx) & (std::abs(b) <= max_abs_vy) &
                          (height >= min_height) & (height <= max_height) &
                          (a * a <= max_froude * height);
      const double ha = inside ? a : 0.0, hb = inside ? b : 0.0, hh = inside ? height : 1.0;
      blk.inv_c[n] = inv_c;
      blk.gamma[n] = gamma;
      blk.a[n] = ha;
      blk.b[n] = hb;
      blk.height[n] = hh;
      blk.inside[n] = inside ? 1.0 : 0.0;
      const double fa = std::sqrt(ha * inv_max_vx) * a_scale;
      const double fb = (hb + max_abs_vy) * inv_b_step;
      blk.fa[n] = fa;
      blk.fb[n] = fb;
    }
    for (std::size_t n = 0; n < len; ++n)
      blk.fs[n] = (fast_log_lanes(blk.height[n]) - s_min) * inv_s_step;
    // 2. Cell indices, and the table nodes fetched ahead of the interpolation.
    for (std::size_t n = 0; n < len; ++n) {
      blk.ia[n] = std::min(static_cast<std::int32_t>(blk.fa[n]), last_a);
      blk.ib[n] = std::min(static_cast<std::int32_t>(blk.fb[n]), last_b);
      blk.is[n] = std::min(static_cast<std::int32_t>(blk.fs[n] > 0.0 ? blk.fs[n] : 0.0), last_s);
      const std::size_t base =
          (static_cast<std::size_t>(blk.ia[n]) * nb + static_cast<std::size_t>(blk.ib[n])) * ns +
          static_cast<std::size_t>(blk.is[n]);
      __builtin_prefetch(&nodes[base]);
      __builtin_prefetch(&nodes[base + ns]);
      __builtin_prefetch(&nodes[base + stride_i]);
      __builtin_prefetch(&nodes[base + stride_i + ns]);
    }
    // 3. Trilinear interpolation (BallisticTable::lookup, same order of operations).
    for (std::size_t n = 0; n < len; ++n) {
      const std::size_t i = static_cast<std::size_t>(blk.ia[n]);
      const std::size_t j = static_cast<std::size_t>(blk.ib[n]);
      const std::size_t k = static_cast<std::size_t>(blk.is[n]);
      const double wa = blk.fa[n] - static_cast<double>(i), wb = blk.fb[n] - static_cast<double>(j);
      const double ws = blk.fs[n] - static_cast<double>(k);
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
      blk.q0[n] = q[0];
      blk.q1[n] = q[1];
      blk.q2[n] = q[2];
      blk.q3[n] = q[3];
    }
    // 4. Back to dimensions (BallisticDescent::descend), branch-free.
    for (std::size_t n = 0; n < len; ++n) {
      const double a = blk.a[n], b = blk.b[n], height = blk.height[n], gamma = blk.gamma[n];
      const double t_unit = blk.q0[n] * (free_drop_time(b, height) + height);
      const double d_unit = blk.q1[n] * a * t_unit / (1.0 + t_unit);
      blk.distance[n] = d_unit * blk.m[n] * blk.inv_c[n];
      blk.time[n] = t_unit * gamma * (1.0 / blk.g[n]);
      blk.ivx[n] = blk.q2[n] * a * gamma;
      blk.ivy[n] = blk.q3[n] * saturated_vy(b, height) * gamma;
    }
    // 5. Off the table, h = 0 or drag-free: the ODE or its closed forms (BallisticDescent::by_ode).
    for (std::size_t n = 0; n < len; ++n) {
      if (blk.inside[n] != 0.0)
        continue;
      const DragDescentSolution s =
          solve_drag_descent({blk.m[n], blk.c[n], blk.g[n], blk.h[n], blk.vx[n], blk.vy[n]});
      blk.distance[n] = s.distance_m;
      blk.time[n] = s.time_s;
      blk.ivx[n] = s.vx_mps;
      blk.ivy[n] = s.vy_mps;
      ++integrated;
    }
    for (std::size_t n = 0; n < len; ++n) {
      const std::size_t s = first + n;
      out.distance_m[s] = blk.distance[n];
      out.time_s[s] = blk.time[n];
      out.impact_speed_mps[s] = std::sqrt(blk.ivx[n] * blk.ivx[n] + blk.ivy[n] * blk.ivy[n]);
    }
    if (out.impact_vx_mps)
      std::copy(blk.ivx, blk.ivx + len, out.impact_vx_mps + first);
    if (out.impact_vy_mps)
      std::copy(blk.ivy, blk.ivy + len, out.impact_vy_mps + first);
  }
  return integrated;
}

}  // namespace riskplan
