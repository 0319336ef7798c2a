// Ballistic descents per second on one core: the accurate (tabulated exact) model, the printed
// 003 closed form and the ODE, over random inputs spanning the issue-3 grid (masses 0.5-25 kg,
// areas 0.02-0.2 m^2, C_D 0.5-1.2, altitudes 10-400 m, speeds 0-30 m/s, v_y -5..5 m/s).
// Prints medians of repeated timed runs on one line (not asserted anywhere).

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan/risk/descent/ballistic.hpp"

namespace {

using riskplan::BallisticDescent;
using riskplan::BallisticMethod;
using riskplan::DescentInput;

/// 64 vehicles (mass, area drawn over the grid) and failures drawn over the grid, each failure
/// with its vehicle: what a kernel or a risk map evaluates.
struct Cases {
  std::vector<std::unique_ptr<BallisticDescent>> models;
  std::vector<std::pair<std::size_t, DescentInput>> inputs;
};

Cases make_cases(std::size_t n, BallisticMethod method) {
  riskplan::Rng rng(2024);
  Cases cases;
  for (int i = 0; i < 64; ++i) {
    const double m = rng.uniform(0.5, 25.0), a = rng.uniform(0.02, 0.2);
    cases.models.push_back(
        std::make_unique<BallisticDescent>(riskplan::BallisticParams{m, a, 1.225, 9.81}, method));
  }
  for (std::size_t i = 0; i < n; ++i) {
    DescentInput in;
    in.drag_coef = rng.uniform(0.5, 1.2);
    in.altitude_m = rng.uniform(10.0, 400.0);
    in.airspeed_mps = rng.uniform(0.0, 30.0);
    in.vertical_speed_mps = rng.uniform(-5.0, 5.0);
    cases.inputs.push_back({static_cast<std::size_t>(rng.uniform(0.0, 64.0)), in});
  }
  return cases;
}

/// CPU time of this thread [s]: the machine is shared, so wall time would count other
/// processes' time slices against us.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Median over `repeats` of descents per CPU second through all cases.
double rate(const Cases& cases, int repeats, double& sink) {
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_seconds();
    for (const auto& [model, input] : cases.inputs) {
      sink += cases.models[model]->descend(input).distance_m;
    }
    const double t1 = thread_seconds();
    rates.push_back(static_cast<double>(cases.inputs.size()) / (t1 - t0));
  }
  std::nth_element(rates.begin(), rates.begin() + repeats / 2, rates.end());
  return rates[repeats / 2];
}

}  // namespace

int main() {
  const double t0 = thread_seconds();
  const auto table = riskplan::default_ballistic_table();
  const double build_s = thread_seconds() - t0;
  double sink = 0.0;
  const auto accurate = make_cases(1 << 18, BallisticMethod::accurate);
  const auto printed = make_cases(1 << 18, BallisticMethod::printed_003);
  const auto ode = make_cases(2000, BallisticMethod::ode);
  const double r_acc = rate(accurate, 9, sink);
  const double r_003 = rate(printed, 9, sink);
  const double r_ode = rate(ode, 5, sink);
  std::printf(
      "ballistic accurate (table): %.1f M/s; printed 003: %.1f M/s; ode: %.1f k/s; ratio "
      "accurate/ode %.0fx; table build %.2f s (one core, CPU time; checksum %.3g)\n",
      r_acc / 1e6, r_003 / 1e6, r_ode / 1e3, r_acc / r_ode, build_s, sink);
  return 0;
}
