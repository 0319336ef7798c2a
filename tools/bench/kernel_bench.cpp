// Time to build each event's impact kernel for the Penguin C of 004 (Tables 2-3) at the 004
// Table 4 impact-PDF cell sizes, with the Table 3 wind, from 100 m. Prints medians of repeated
// builds on one line (not asserted anywhere).

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <vector>

#include "riskplan/core/wind.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan/risk/harm/impact_kernel.hpp"

namespace {

using namespace riskplan;

/// CPU time of this thread [ms] (the machine is shared; wall time would count other processes).
double thread_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median_ms(const std::function<ImpactKernel()>& build, int repeats, double& sink) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_ms();
    const ImpactKernel k = build();
    const double t1 = thread_ms();
    sink += k.mass() + static_cast<double>(k.geometry().size());
    ms.push_back(t1 - t0);
  }
  std::nth_element(ms.begin(), ms.begin() + repeats / 2, ms.end());
  return ms[repeats / 2];
}

}  // namespace

int main() {
  // 004 Table 3: wind speed N(7, 3), direction N(0.44, 0.17) as psi (moving to, ccw from east).
  const WindModel wind(Distribution::normal(7.0, 3.0),
                       Distribution::normal(meteorological_from_psi(0.44), 0.17));
  DescentUncertainty u;
  u.altitude_m = Distribution::fixed(100.0);
  u.airspeed_mps = Distribution::fixed(21.0);  // cruise speed (004 Table 2)
  u.heading_rad = Distribution::fixed(0.5);
  u.drag_coef = Distribution::normal(0.9, 0.2);
  u.glide_ratio = Distribution::normal(12.0, 2.0);
  u.parachute_drag_coef = Distribution::normal(1.14, 0.2);
  const BallisticDescent ballistic({16.0, 0.1, 1.225, kStandardGravity_mps2});
  const GlideDescent glide({16.0, 16.0});
  const ParachuteDescent parachute({16.0, 0.1, 12.57, 2.0, 1.225, kStandardGravity_mps2});
  FlyawayParams fp;
  fp.max_range_m = 4.0 * 3600.0 * 21.0;  // full tank: 4 h at 21 m/s
  fp.cruise_speed_mps = 21.0;
  fp.beta = 0.01;
  fp.sigma_va_m = 4000.0;
  fp.wind_ne = wind.mean_velocity_ne();
  fp.mass_kg = 16.0;
  fp.impact_speed_mps = 16.0;
  fp.impact_angle_rad = 1.0 / 12.0;
  const FlyawayDensity flyaway(fp);
  double sink = 0.0;
  const auto opts = [](DescentEvent e) { return KernelOptions::for_event(e); };
  const double b = median_ms(
      [&] { return build_kernel(ballistic, u, wind, opts(DescentEvent::ballistic)); }, 11, sink);
  const double g =
      median_ms([&] { return build_kernel(glide, u, wind, opts(DescentEvent::glide)); }, 11, sink);
  const double p = median_ms(
      [&] { return build_kernel(parachute, u, wind, opts(DescentEvent::parachute)); }, 11, sink);
  const double f = median_ms(
      [&] { return build_flyaway_kernel(flyaway, opts(DescentEvent::flyaway)); }, 5, sink);
  std::printf(
      "kernel build, Penguin C with wind, 004 Table 4 cells: ballistic %.2f ms (5 m); glide %.2f "
      "ms (50 m); parachute %.2f ms (20 m); flyaway %.1f ms (1000 m) (CPU time; checksum %.6g)\n",
      b, g, p, f, sink);
  return 0;
}
