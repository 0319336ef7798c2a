// Batched against scalar ballistic descents per second on one core (issue 16): the accurate
// (tabulated exact ODE) model through ballistic_descent_batch over SoA arrays, and through
// BallisticDescent::descend one sample at a time (virtual call, per-sample validation), on the
// same inputs as descent_bench (64 vehicles over the issue-3 grid: masses 0.5-25 kg, areas
// 0.02-0.2 m^2, C_D 0.5-1.2, altitudes 10-400 m, speeds 0-30 m/s, v_y -5..5 m/s). Prints medians
// of repeated timed runs (thread CPU time) on one line; asserted nowhere.

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan/risk/descent/ballistic_batch.hpp"

namespace {

using namespace riskplan;

double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

template <typename F>
double median_rate(std::size_t n, int repeats, F&& run) {
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_seconds();
    run();
    rates.push_back(static_cast<double>(n) / (thread_seconds() - t0));
  }
  std::nth_element(rates.begin(), rates.begin() + repeats / 2, rates.end());
  return rates[repeats / 2];
}

}  // namespace

int main() {
  const std::size_t n = 1 << 20;
  Rng rng(2024);
  std::vector<double> vm, va;
  for (int i = 0; i < 64; ++i) {
    vm.push_back(rng.uniform(0.5, 25.0));
    va.push_back(rng.uniform(0.02, 0.2));
  }
  std::vector<double> mass(n), area(n), cd(n), h(n), vx(n), vy(n);
  std::vector<std::size_t> vehicle(n);
  for (std::size_t i = 0; i < n; ++i) {
    cd[i] = rng.uniform(0.5, 1.2);
    h[i] = rng.uniform(10.0, 400.0);
    vx[i] = rng.uniform(0.0, 30.0);
    vy[i] = rng.uniform(-5.0, 5.0);
    vehicle[i] = static_cast<std::size_t>(rng.uniform(0.0, 64.0));
    mass[i] = vm[vehicle[i]];
    area[i] = va[vehicle[i]];
  }
  const double rho = 1.225, g = 9.81;
  const auto table = default_ballistic_table();
  std::vector<std::unique_ptr<BallisticDescent>> models;
  for (int i = 0; i < 64; ++i)
    models.push_back(std::make_unique<BallisticDescent>(BallisticParams{vm[i], va[i], rho, g}));

  BallisticBatchInput in;
  in.count = n;
  in.mass_kg = {mass.data(), 1};
  in.frontal_area_m2 = {area.data(), 1};
  in.drag_coef = {cd.data(), 1};
  in.altitude_m = {h.data(), 1};
  in.vx_mps = {vx.data(), 1};
  in.vy_mps = {vy.data(), 1};
  in.air_density_kgpm3 = {&rho, 0};
  in.gravity_mps2 = {&g, 0};
  std::vector<double> distance(n), time(n), speed(n);
  const BallisticBatchOutput out{distance.data(), time.data(), speed.data()};
  std::size_t integrated = 0;
  const double batched = median_rate(n, 9, [&] { integrated = ballistic_descent_batch(in, out); });

  double sink = 0.0;
  const double scalar = median_rate(n, 5, [&] {
    DescentInput d;
    for (std::size_t i = 0; i < n; ++i) {
      d.drag_coef = cd[i];
      d.altitude_m = h[i];
      d.airspeed_mps = vx[i];
      d.vertical_speed_mps = vy[i];
      sink += models[vehicle[i]]->descend(d).distance_m;
    }
  });
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < n; i += 97) {
    DescentInput d;
    d.drag_coef = cd[i];
    d.altitude_m = h[i];
    d.airspeed_mps = vx[i];
    d.vertical_speed_mps = vy[i];
    mismatches += models[vehicle[i]]->descend(d).distance_m != distance[i];
  }
  std::printf(
      "ballistic_batch_bench: %zu descents, accurate model: batched %.1f M/s, scalar %.1f M/s, "
      "ratio %.2fx (one core, CPU time, median; %zu integrated off the table; %zu mismatches "
      "batched vs scalar in a 1/97 sample; checksum %.6g)\n",
      n, batched / 1e6, scalar / 1e6, batched / scalar, integrated, mismatches, sink);
  return 0;
}
