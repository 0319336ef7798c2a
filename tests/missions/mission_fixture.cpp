#include "mission_fixture.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "riskplan/core/error.hpp"

namespace riskplan::test {

std::string base_mission_yaml() {
  return "format: riskplan-mission/1\n"                           // line 1
         "name: Fixture\n"                                        // 2
         "reference: {lat_deg: 44.4, lon_deg: 8.93, alt_m: 0}\n"  // 3
         "vehicle: Talon\n"                                       // 4
         // A flow mapping over two lines keeps every later line where it was before
         // `crs: local` became necessary for rasters that declare no CRS.
         "layers: {crs: local,\n"                                       // 5
         "  population: {file: pop.asc, units: people_per_hectare}}\n"  // 6
         "wind: {from_deg: 270, from_std_deg: 10, speed_mps: 5}\n"      // 7
         "failure_rates_per_h: {ballistic: 1e-4, glide: 1e-4, parachute: 1e-4, flyaway: 1e-5}\n"
         "start: {north_m: 100, east_m: 100, altitude_m: 50, heading_deg: 90}\n"  // 9
         "altitude_limits: {min_agl_m: 30, max_agl_m: 120}\n"                     // 10
         "seed: 7\n"                                                              // 11
         "trajectories:\n"                                                        // 12
         "  - name: T\n"                                                          // 13
         "    primitives:\n"                                                      // 14
         "      - {airspeed_mps: 20, turn_rate_deg_s: 0, duration_s: 10}\n";      // 15
}

std::string mission_with_dem_yaml(const MissionFolder& folder, const std::string& terrain_keys) {
  write_text(folder / "dem.asc", uniform_asc(10, 10, 100.0, 10.0));
  const std::string yaml = replaced(base_mission_yaml(), "alt_m: 0}", "alt_m: 45}");
  return replaced(yaml, "layers: {crs: local,\n",
                  "layers: {crs: local,\n  terrain: {file: dem.asc" + terrain_keys + "},\n");
}

std::string uniform_asc(std::size_t rows, std::size_t cols, double cell_m, double value) {
  std::ostringstream out;
  out << "ncols " << cols << "\nnrows " << rows << "\nxllcorner 0\nyllcorner 0\ncellsize " << cell_m
      << "\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c)
      out << (c > 0 ? " " : "") << value;
    out << "\n";
  }
  return out.str();
}

MissionFolder::MissionFolder() {
  write_text(dir_ / "pop.asc", uniform_asc(10, 10, 100.0, 10.0));
}

Mission MissionFolder::load(const std::string& yaml, const MissionLoadOptions& options) const {
  write_text(dir_ / "mission.yaml", yaml);
  return load_mission(dir_ / "mission.yaml", options);
}

std::string MissionFolder::error_of(const std::string& yaml,
                                    const MissionLoadOptions& options) const {
  try {
    load(yaml, options);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "the mission loaded, but an error was expected:\n" << yaml;
  return "";
}

namespace {

void expect_same_trajectory(const NamedTrajectory& a, const NamedTrajectory& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.source, b.source) << a.name;
  EXPECT_EQ(a.trajectory.start(), b.trajectory.start()) << a.name;
  EXPECT_EQ(a.trajectory.primitives(), b.trajectory.primitives()) << a.name;
  EXPECT_EQ(a.waypoints_ned_m, b.waypoints_ned_m) << a.name;
  EXPECT_EQ(a.waypoint_options.airspeed_mps, b.waypoint_options.airspeed_mps) << a.name;
  EXPECT_EQ(a.waypoint_options.turn_rate_radps, b.waypoint_options.turn_rate_radps) << a.name;
}

}  // namespace

void expect_same_mission(const Mission& a, const Mission& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.reference.lat_deg, b.reference.lat_deg);
  EXPECT_EQ(a.reference.lon_deg, b.reference.lon_deg);
  EXPECT_EQ(a.reference.alt_m, b.reference.alt_m);
  EXPECT_EQ(a.frame.reference().lat_deg, b.frame.reference().lat_deg);
  EXPECT_EQ(a.vehicle_source, b.vehicle_source);
  EXPECT_EQ(a.vehicle, b.vehicle);
  EXPECT_EQ(a.layers.population_ppm2, b.layers.population_ppm2);
  EXPECT_EQ(a.layers.sheltering, b.layers.sheltering);
  EXPECT_EQ(a.layers.obstacle_height_m, b.layers.obstacle_height_m);
  EXPECT_EQ(a.layers.terrain_height_m, b.layers.terrain_height_m);
  EXPECT_EQ(a.layers.no_fly, b.layers.no_fly);
  EXPECT_EQ(a.layer_sources, b.layer_sources);
  EXPECT_EQ(a.wind, b.wind);
  EXPECT_EQ(a.failure_rates, b.failure_rates);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.altitude_limits, b.altitude_limits);
  EXPECT_EQ(a.risk_map, b.risk_map);
  EXPECT_EQ(a.planning, b.planning);
  EXPECT_EQ(a.seed, b.seed);
  ASSERT_EQ(a.flown_before.has_value(), b.flown_before.has_value());
  if (a.flown_before) {
    EXPECT_EQ(a.flown_before->start(), b.flown_before->start());
    EXPECT_EQ(a.flown_before->primitives(), b.flown_before->primitives());
  }
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size());
  for (std::size_t i = 0; i < a.trajectories.size(); ++i) {
    expect_same_trajectory(a.trajectories[i], b.trajectories[i]);
  }
}

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' is not in the text";
    return text;
  }
  std::string out = text;
  out.replace(at, from.size(), to);
  return out;
}

std::string mission_flown_before_yaml(double duration_s) {
  std::ostringstream out;
  out << base_mission_yaml()
      << "flown_before:\n"
         "  start: {north_m: 100, east_m: 20, altitude_m: 50, heading_deg: 90}\n"
         "  primitives:\n"
         "    - {airspeed_mps: 20, turn_rate_deg_s: 0, duration_s: "
      << duration_s << "}\n";
  return out.str();
}

}  // namespace riskplan::test
