#include "riskplan/risk/descent/quadrature.hpp"

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw InputError("normal quantile needs p in (0, 1), got " + format_exact(p));
  }
  // Acklam's coefficients.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x = 0.0;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p brings the 1e-9 approximation to machine precision.
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2.0 * kPi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

namespace {

double standard_normal_pdf(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
}

}  // namespace

std::vector<WeightedValue> quadrature_nodes(const Distribution& distribution, std::size_t n) {
  distribution.validate("quadrature distribution");
  if (n == 0)
    throw InputError("quadrature needs at least one node, got 0");
  using Kind = Distribution::Kind;
  if (distribution.kind == Kind::fixed || distribution.stddev() == 0.0 || n == 1) {
    return {{distribution.mean(), 1.0}};
  }
  std::vector<WeightedValue> nodes(n);
  const double w = 1.0 / static_cast<double>(n);
  if (distribution.kind == Kind::uniform) {
    for (std::size_t i = 0; i < n; ++i) {
      nodes[i] = {distribution.a + (distribution.b - distribution.a) * (i + 0.5) * w, w};
    }
    return nodes;
  }
  // Normal: the conditional mean of stratum [z_i, z_{i+1}] is mu + sigma (phi(z_i) -
  // phi(z_{i+1})) / (Phi(z_{i+1}) - Phi(z_i)) = mu + sigma n (phi(z_i) - phi(z_{i+1})).
  double pdf_lo = 0.0;  // phi(-inf)
  for (std::size_t i = 0; i < n; ++i) {
    const double pdf_hi =
        i + 1 < n ? standard_normal_pdf(normal_quantile((i + 1) * w)) : 0.0;  // phi(+inf)
    const double z_mean = (pdf_lo - pdf_hi) * static_cast<double>(n);
    nodes[i] = {distribution.a + distribution.b * z_mean, w};
    pdf_lo = pdf_hi;
  }
  // The strata are symmetric; enforce it exactly so the mean is exact to rounding.
  for (std::size_t i = 0; i < n / 2; ++i) {
    const double half = 0.5 * (nodes[n - 1 - i].value - nodes[i].value);
    nodes[i].value = distribution.a - half;
    nodes[n - 1 - i].value = distribution.a + half;
  }
  if (n % 2 == 1)
    nodes[n / 2].value = distribution.a;
  return nodes;
}

ConditionedNodes quadrature_nodes_above(const Distribution& d, std::size_t n, double lower) {
  d.validate("quadrature distribution");
  if (n == 0)
    throw InputError("quadrature needs at least one node, got 0");
  if (std::isnan(lower))
    throw InputError("quadrature lower bound is NaN");
  using Kind = Distribution::Kind;
  ConditionedNodes out;
  const bool spread = d.kind != Kind::fixed && d.stddev() > 0.0;
  if (!spread) {
    if (d.mean() < lower) {
      out.rejected = 1.0;
    } else {
      out.nodes = {{d.mean(), 1.0}};
    }
    return out;
  }
  const double w = 1.0 / static_cast<double>(n);
  if (d.kind == Kind::uniform) {
    const double lo = std::max(d.a, lower);
    if (lo >= d.b) {
      out.rejected = 1.0;
      return out;
    }
    out.rejected = (lo - d.a) / (d.b - d.a);
    for (std::size_t i = 0; i < n; ++i)
      out.nodes.push_back({lo + (d.b - lo) * (i + 0.5) * w, w});
    return out;
  }
  const double z0 = (lower - d.a) / d.b;
  out.rejected = std::isinf(z0) ? (z0 < 0 ? 0.0 : 1.0) : normal_cdf(z0);
  if (out.rejected == 0.0) {
    out.nodes = quadrature_nodes(d, n);
    return out;
  }
  const double kept = 1.0 - out.rejected;
  if (!(kept > 1e-12)) {
    out.rejected = 1.0;
    return out;
  }
  // Strata of [P0, 1] in probability; conditional means as in quadrature_nodes with the stratum
  // probability kept / n.
  double pdf_lo = standard_normal_pdf(z0);
  for (std::size_t i = 0; i < n; ++i) {
    const double p_hi = out.rejected + kept * static_cast<double>(i + 1) * w;
    const double pdf_hi =
        i + 1 < n && p_hi < 1.0 ? standard_normal_pdf(normal_quantile(p_hi)) : 0.0;
    const double z_mean = (pdf_lo - pdf_hi) / (kept * w);
    out.nodes.push_back({std::max(lower, d.a + d.b * z_mean), w});
    pdf_lo = pdf_hi;
  }
  return out;
}

double quadrature_span(const Distribution& distribution, std::size_t n) {
  const auto nodes = quadrature_nodes(distribution, n);
  return nodes.back().value - nodes.front().value;
}

}  // namespace riskplan
