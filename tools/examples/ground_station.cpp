// ground_station: what a ground station does with riskplan as a library. Loads a mission,
// evaluates each of its trajectories by a method (dla by default) and prints the risk of every
// primitive, using only the installed headers and the riskplan::riskplan target.
//
// Usage: ground_station MISSION.yaml [dla|sif|pof|map]
// Exit codes: 0 ok, 2 bad input (the message says what is wrong).

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: ground_station MISSION.yaml [dla|sif|pof|map]\n";
    return 2;
  }
  try {
    const riskplan::Mission mission = riskplan::api::load(argv[1]);
    riskplan::api::EvaluationOptions options;
    if (argc == 3)
      options.method = argv[2];
    std::cout << "Mission " << mission.name << " (" << mission.vehicle.name << "), method "
              << options.method << "\n";
    for (const auto& t : riskplan::api::evaluate_all(mission, options)) {
      std::printf("Trajectory %s: %.4g fatalities per flight hour, %.4g per mission, %.4g s\n",
                  t.trajectory.c_str(), t.result.fatalities_per_flight_hour,
                  t.result.fatalities_per_mission, t.result.duration_s);
      std::printf("  %9s %10s %20s %14s\n", "primitive", "dt s", "fatalities/mission",
                  "fatalities/h");
      for (const riskplan::PrimitiveRisk& p : t.result.primitives) {
        std::printf("  %9zu %10.4g %20.4g %14.4g\n", p.index, p.duration_s,
                    p.fatalities_per_mission, p.fatalities_per_flight_hour);
      }
    }
  } catch (const riskplan::Error& e) {
    std::cerr << "ground_station: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
