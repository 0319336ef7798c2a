// time_quality_study: the time/quality trade-off of the path POF settings, after 002 chapter 4
// (which varies sample count, cell width and integration step of a risk computation against a
// fine reference). For each descent event alone, it evaluates a stretch of a mission's
// trajectory with the 004 Table 4 settings and with one setting changed at a time (path sample
// spacing, kernel cell, population cell, quadrature nodes, kernel-cache steps), and prints CPU
// time and the relative error of that event's POF against a fine reference (spacing / 4, cells /
// 2, nodes + 3, cache steps / 2), so a user can pick settings.
//
// Usage: time_quality_study [mission] [trajectory] [from] [to]
//   default missions/examples/kolding_aalborg.yaml original 0.45 0.70: the stretch between 45%
//   and 70% of the flight time, which holds Silkeborg (004 waypoints 37-41). Run from the
//   repository's top folder.

#include <algorithm>
#include <array>
#include <cmath>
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

double thread_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// The primitives whose start time falls in [from, to] x duration, from the state they start in.
Trajectory stretch(const Trajectory& t, double from, double to) {
  std::vector<Primitive> p;
  std::size_t first = t.size();
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double s = t.primitive_start_time_s(k) / t.duration_s();
    if (s >= from && s <= to) {
      first = std::min(first, k);
      p.push_back(t.primitives()[k]);
    }
  }
  if (p.empty())
    return t;
  const State s0 = t.primitive_start(first);
  return Trajectory(Pose{s0.position_ned_m, s0.heading_rad}, p);
}

struct Run {
  double ms = 0.0;
  double pof = 0.0;
  std::size_t kernels = 0;
};

Run run(const PathPofOptions& o, const Trajectory& t, const RiskScene& scene, std::size_t e) {
  const PathPofEvaluator pof(o);
  const double t0 = thread_ms();
  const PathPofResult r = pof.evaluate_detailed(t, scene);
  return {thread_ms() - t0, r.events[e].fatalities_per_flight_hour, r.events[e].kernels_built};
}

struct Variant {
  std::string name;
  std::function<void(PathPofOptions&, PofEventOptions&)> change;
};

}  // namespace

static int run(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "missions/examples/kolding_aalborg.yaml";
  const std::string name = argc > 2 ? argv[2] : "original";
  const double from = argc > 3 ? std::atof(argv[3]) : 0.45;
  const double to = argc > 4 ? std::atof(argv[4]) : 0.70;
  const Mission m = load_mission(file);
  const NamedTrajectory* named = m.find_trajectory(name);
  if (!named) {
    std::fprintf(stderr, "time_quality_study: %s has no trajectory '%s'\n", file.c_str(),
                 name.c_str());
    return 2;
  }
  const Trajectory t = stretch(named->trajectory, from, to);
  std::printf(
      "time_quality_study: %s, trajectory %s from %.0f%% to %.0f%% of the flight: %.1f km, "
      "%.0f s\n",
      file.c_str(), name.c_str(), 100 * from, 100 * to, t.length_m() / 1000.0, t.duration_s());
  const std::vector<Variant> variants{
      {"Table 4 (default)", [](PathPofOptions&, PofEventOptions&) {}},
      {"spacing x 0.5", [](PathPofOptions&, PofEventOptions& e) { e.sample_spacing_m *= 0.5; }},
      {"spacing x 2", [](PathPofOptions&, PofEventOptions& e) { e.sample_spacing_m *= 2; }},
      {"spacing x 4", [](PathPofOptions&, PofEventOptions& e) { e.sample_spacing_m *= 4; }},
      {"kernel cell x 0.5", [](PathPofOptions&, PofEventOptions& e) { e.kernel_cell_m *= 0.5; }},
      {"kernel cell x 2", [](PathPofOptions&, PofEventOptions& e) { e.kernel_cell_m *= 2; }},
      {"population cell x 0.5",
       [](PathPofOptions&, PofEventOptions& e) { e.population_cell_m *= 0.5; }},
      {"population cell x 2",
       [](PathPofOptions&, PofEventOptions& e) { e.population_cell_m *= 2; }},
      {"population cell x 4",
       [](PathPofOptions&, PofEventOptions& e) { e.population_cell_m *= 4; }},
      {"nodes - 2",
       [](PathPofOptions&, PofEventOptions& e) {
         e.kernel_nodes = std::max<std::size_t>(1, e.kernel_nodes - 2);
       }},
      {"nodes + 2", [](PathPofOptions&, PofEventOptions& e) { e.kernel_nodes += 2; }},
      {"cache steps x 2",
       [](PathPofOptions& o, PofEventOptions&) {
         o.cache.altitude_m *= 2, o.cache.airspeed_mps *= 2, o.cache.heading_rad *= 2,
             o.cache.climb_rate_mps *= 2;
       }},
      {"cache steps x 0.5",
       [](PathPofOptions& o, PofEventOptions&) {
         o.cache.altitude_m *= 0.5, o.cache.airspeed_mps *= 0.5, o.cache.heading_rad *= 0.5,
             o.cache.climb_rate_mps *= 0.5;
       }},
  };
  const char* events[] = {"ballistic", "glide", "parachute", "flyaway"};
  std::printf("%-10s %-24s %10s %10s %8s %12s %9s\n", "event", "setting", "value", "CPU ms",
              "kernels", "POF per h", "error %");
  for (std::size_t e = 0; e < 4; ++e) {
    const RiskScene scene{m.layers,
                          m.vehicle,
                          m.wind,
                          only_event(m.failure_rates, static_cast<DescentEvent>(e)),
                          m.reference.alt_m,
                          m.seed};
    PathPofOptions reference;
    PofEventOptions& re = reference.events[e];
    re.sample_spacing_m /= 4, re.kernel_cell_m /= 2, re.population_cell_m /= 2;
    re.kernel_nodes += 3;
    reference.cache.altitude_m /= 2, reference.cache.airspeed_mps /= 2;
    reference.cache.heading_rad /= 2, reference.cache.climb_rate_mps /= 2;
    reference.keep_series = false;
    const Run ref = run(reference, t, scene, e);
    std::printf("%-10s %-24s %10s %10.0f %8zu %12.4g %9s\n", events[e], "fine reference", "",
                ref.ms, ref.kernels, ref.pof, "");
    for (const Variant& v : variants) {
      if (e == 3 && v.name.rfind("nodes", 0) == 0)
        continue;  // the flyaway has no quadrature nodes
      PathPofOptions o;
      o.keep_series = false;
      v.change(o, o.events[e]);
      const PofEventOptions& oe = o.events[e];
      char value[64];
      if (v.name.rfind("spacing", 0) == 0)
        std::snprintf(value, sizeof value, "%g m", oe.sample_spacing_m);
      else if (v.name.rfind("kernel", 0) == 0)
        std::snprintf(value, sizeof value, "%g m", oe.kernel_cell_m);
      else if (v.name.rfind("population", 0) == 0)
        std::snprintf(value, sizeof value, "%g m", oe.population_cell_m);
      else if (v.name.rfind("nodes", 0) == 0)
        std::snprintf(value, sizeof value, "%zu", oe.kernel_nodes);
      else if (v.name.rfind("cache", 0) == 0)
        std::snprintf(value, sizeof value, "%.3g deg",
                      o.cache.heading_rad * 180.0 / 3.14159265358979);
      else
        std::snprintf(value, sizeof value, "%g/%g/%g", oe.sample_spacing_m, oe.kernel_cell_m,
                      oe.population_cell_m);
      const Run r = run(o, t, scene, e);
      const double err = ref.pof > 0.0 ? 100.0 * (r.pof / ref.pof - 1.0) : 0.0;
      std::printf("%-10s %-24s %10s %10.0f %8zu %12.4g %+9.2f\n", events[e], v.name.c_str(), value,
                  r.ms, r.kernels, r.pof, err);
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("time_quality_study", [&] { return run(argc, argv); });
}
