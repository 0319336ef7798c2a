// pof_bench: the path POF of 004 (issue 5) for the whole Kolding-Aalborg flight (the original
// path of 004 Table 5, about 180 km), four events at the 004 Table 4 settings. Goal: under 1 s.
// Prints the median of repeated runs of all four events on one and on two threads, and of each
// event alone (one thread), on one line.
//
// Usage: pof_bench [repeats] [mission]   (default 5, missions/examples/kolding_aalborg.yaml, so
// run it from the repository's top folder)

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

/// CPU time of this thread [ms]: the machine is shared, so wall time would count other
/// processes (used for the one-thread runs).
double thread_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double wall_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double median_ms(int repeats, const std::function<void()>& run, bool cpu = true) {
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const double t0 = cpu ? thread_ms() : wall_ms();
    run();
    ms.push_back((cpu ? thread_ms() : wall_ms()) - t0);
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

static int run(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::string file =
      argc > 2 ? argv[2] : std::string("missions/examples/kolding_aalborg.yaml");
  const Mission m = load_mission(file);
  const NamedTrajectory* path = m.find_trajectory("original");
  if (!path) {
    std::fprintf(stderr, "pof_bench: %s has no trajectory 'original'\n", file.c_str());
    return 2;
  }
  PathPofOptions two_threads;
  two_threads.threads = 2;
  const PathPofEvaluator pof{PathPofOptions{}};
  const PathPofEvaluator pof2{two_threads};
  const char* names[] = {"ballistic", "glide", "parachute", "flyaway"};
  std::array<double, 4> event_ms{};
  std::array<std::size_t, 4> samples{}, kernels{};
  double sink = 0.0;
  for (std::size_t e = 0; e < 4; ++e) {
    const RiskScene scene{m.layers,
                          m.vehicle,
                          m.wind,
                          only_event(m.failure_rates, static_cast<DescentEvent>(e)),
                          m.reference.alt_m,
                          m.seed};
    event_ms[e] = median_ms(repeats, [&] {
      const PathPofResult r = pof.evaluate_detailed(path->trajectory, scene);
      samples[e] = r.events[e].samples;
      kernels[e] = r.events[e].kernels_built;
      sink += r.result.fatalities_per_flight_hour;
    });
  }
  const RiskScene scene{m.layers, m.vehicle, m.wind, m.failure_rates, m.reference.alt_m, m.seed};
  RiskResult all;
  const double all_ms = median_ms(repeats, [&] { all = pof.evaluate(path->trajectory, scene); });
  const double all2_ms = median_ms(
      repeats, [&] { sink += pof2.evaluate(path->trajectory, scene).lost_mass; }, false);
  std::printf(
      "pof_bench Kolding-Aalborg original path %.0f km, %.0f s of flight: all four events "
      "median %.0f ms CPU on 1 thread, %.0f ms wall on 2 (goal < 1000 ms); events alone:",
      path->trajectory.length_m() / 1000.0, path->trajectory.duration_s(), all_ms, all2_ms);
  for (std::size_t e = 0; e < 4; ++e)
    std::printf(" %s %.0f ms (%zu samples, %zu kernels)", names[e], event_ms[e], samples[e],
                kernels[e]);
  std::printf("; joint POF %.3g per flight hour\n", all.fatalities_per_flight_hour + 0.0 * sink);
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("pof_bench", [&] { return run(argc, argv); });
}
