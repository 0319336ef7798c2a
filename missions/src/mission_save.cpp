// Writing missions in the `riskplan-mission/1` format. Numbers are written as the shortest text
// that reads back as the same double, and angles as the degree values that convert back to the
// same radians, so load(save(m)) equals m field for field.

#include <algorithm>
#include <fstream>

#include "mission_format.hpp"
#include "mission_settings.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "vehicle_yaml.hpp"
#include "yaml_support.hpp"

namespace riskplan {
namespace {

namespace fs = std::filesystem;
using missions_detail::emit_number;

void emit_degrees(YAML::Emitter& out, std::string_view key, double radians) {
  emit_number(out, key, missions_detail::degrees_for_radians(radians));
}

fs::path normalised_folder(const fs::path& folder) {
  fs::path base = fs::absolute(folder).lexically_normal();
  if (!base.has_filename() && base.has_relative_path())
    base = base.parent_path();
  return base;
}

// Relative to the output folder when both share a root, else absolute.
std::string path_for_file(const fs::path& file, const fs::path& base) {
  const fs::path absolute = fs::absolute(file).lexically_normal();
  const fs::path relative = absolute.lexically_relative(base);
  return (relative.empty() ? absolute : relative).generic_string();
}

bool from_catalogue(const Mission& m) {
  if (m.vehicle_source.empty())
    return false;
  const auto names = catalogue_vehicle_names();
  if (std::find(names.begin(), names.end(), m.vehicle_source) == names.end())
    return false;
  return catalogue_vehicle(m.vehicle_source) == m.vehicle;
}

void write_vehicle_spec(YAML::Emitter& out, const Mission& m) {
  out << YAML::Key << "vehicle" << YAML::Value;
  if (from_catalogue(m)) {
    out << m.vehicle_source;
  } else {
    missions_detail::write_vehicle(out, m.vehicle);
  }
}

bool layer_present(const Mission& m, std::string_view name) {
  const Layers& layers = m.layers;
  const auto unread = [&](const LayerSource& s) { return s.layer == name && s.by_window; };
  if (std::any_of(m.layer_sources.begin(), m.layer_sources.end(), unread))
    return true;  // its cells are read window by window
  if (name == "population")
    return !layers.population_ppm2.empty();
  if (name == "sheltering")
    return layers.sheltering.has_value();
  if (name == "obstacles")
    return layers.obstacle_height_m.has_value();
  if (name == "terrain")
    return layers.terrain_height_m.has_value();
  return layers.no_fly.has_value();
}

void check_sources(const Mission& m) {
  for (const std::string_view name : missions_detail::kLayerNames) {
    const bool present = layer_present(m, name);
    const bool sourced = m.layer_source(name) != nullptr;
    if (present != sourced) {
      throw InputError("cannot write mission '" + m.name + "': layer '" + std::string(name) +
                       (present ? "' has no entry in layer_sources (the file it is read from)"
                                : "' has a layer_sources entry but no data in layers"));
    }
  }
  for (const LayerSource& s : m.layer_sources) {
    const auto& names = missions_detail::kLayerNames;
    if (std::find(names.begin(), names.end(), s.layer) == names.end()) {
      throw InputError("cannot write mission '" + m.name + "': unknown layer_sources entry '" +
                       s.layer + "'");
    }
  }
}

void write_layers(YAML::Emitter& out, const Mission& m, const fs::path& base) {
  check_sources(m);
  out << YAML::Key << "layers" << YAML::Value << YAML::BeginMap;
  if (m.layers_crs_local)
    out << YAML::Key << "crs" << YAML::Value << "local";
  if (const LayerSource* population = m.layer_source("population");
      population && population->reprojected) {
    // The grid the population was reprojected onto, so that loading again gives the same map.
    const GridGeometry& g = m.map_geometry();
    out << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "cell_m" << YAML::Value << g.cell_m;
    out << YAML::Key << "west_m" << YAML::Value << g.west_m;
    out << YAML::Key << "south_m" << YAML::Value << g.south_m();
    out << YAML::Key << "east_m" << YAML::Value << g.east_m();
    out << YAML::Key << "north_m" << YAML::Value << g.north_m;
    out << YAML::EndMap;
  }
  for (const std::string_view name : missions_detail::kLayerNames) {
    const LayerSource* s = m.layer_source(name);
    if (s == nullptr)
      continue;
    out << YAML::Key << std::string(name) << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "file" << YAML::Value << path_for_file(s->file, base);
    if (name == "population")
      out << YAML::Key << "units" << YAML::Value << s->units;
    if (s->value_field)
      out << YAML::Key << "value_field" << YAML::Value << *s->value_field;
    if (s->nodata_fill)
      emit_number(out, "nodata_fill", *s->nodata_fill);
    if (name == "terrain" && s->vertical_datum != "reference")
      out << YAML::Key << "vertical_datum" << YAML::Value << s->vertical_datum;
    if (s->geoid_file)
      out << YAML::Key << "geoid_file" << YAML::Value << path_for_file(*s->geoid_file, base);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void write_position(YAML::Emitter& out, const Vec3& ned) {
  emit_number(out, "north_m", ned.x());
  emit_number(out, "east_m", ned.y());
  emit_number(out, "altitude_m", -ned.z());
}

void write_pose(YAML::Emitter& out, std::string_view key, const Pose& pose) {
  out << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginMap;
  write_position(out, pose.position_ned_m);
  emit_degrees(out, "heading_deg", pose.heading_rad);
  out << YAML::EndMap;
}

void write_goal(YAML::Emitter& out, const GoalSpec& goal) {
  out << YAML::Key << "goal" << YAML::Value << YAML::Flow << YAML::BeginMap;
  write_position(out, goal.pose.position_ned_m);
  if (goal.heading_tolerance_rad) {
    emit_degrees(out, "heading_deg", goal.pose.heading_rad);
    emit_degrees(out, "heading_tolerance_deg", *goal.heading_tolerance_rad);
  }
  emit_number(out, "position_tolerance_m", goal.position_tolerance_m);
  emit_number(out, "altitude_tolerance_m", goal.altitude_tolerance_m);
  out << YAML::EndMap;
}

void write_environment(YAML::Emitter& out, const Mission& m) {
  out << YAML::Key << "wind" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_degrees(out, "from_deg", m.wind.from_rad);
  emit_degrees(out, "from_std_deg", m.wind.from_std_rad);
  emit_number(out, "speed_mps", m.wind.speed_mps);
  emit_number(out, "speed_std_mps", m.wind.speed_std_mps);
  out << YAML::EndMap;
  out << YAML::Key << "failure_rates_per_h" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_number(out, "ballistic", m.failure_rates.ballistic_per_h);
  emit_number(out, "glide", m.failure_rates.glide_per_h);
  emit_number(out, "parachute", m.failure_rates.parachute_per_h);
  emit_number(out, "flyaway", m.failure_rates.flyaway_per_h);
  out << YAML::EndMap;
}

void write_primitives(YAML::Emitter& out, const Trajectory& trajectory) {
  write_pose(out, "start", trajectory.start());
  out << YAML::Key << "primitives" << YAML::Value << YAML::BeginSeq;
  for (const Primitive& p : trajectory.primitives()) {
    out << YAML::Flow << YAML::BeginMap;
    emit_number(out, "airspeed_mps", p.airspeed_mps);
    emit_number(out, "climb_rate_mps", p.climb_rate_mps);
    emit_degrees(out, "turn_rate_deg_s", p.turn_rate_radps);
    emit_number(out, "duration_s", p.duration_s);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void write_waypoints(YAML::Emitter& out, const NamedTrajectory& t) {
  if (t.waypoints_ned_m.size() < 2) {
    throw InputError("cannot write trajectory '" + t.name +
                     "': a waypoint route needs at least 2 waypoints, it has " +
                     std::to_string(t.waypoints_ned_m.size()));
  }
  out << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const Vec3& w : t.waypoints_ned_m) {
    out << YAML::Flow << YAML::BeginMap;
    write_position(out, w);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  emit_number(out, "airspeed_mps", t.waypoint_options.airspeed_mps);
  emit_degrees(out, "turn_rate_deg_s", t.waypoint_options.turn_rate_radps);
}

void write_trajectories(YAML::Emitter& out, const Mission& m) {
  if (m.trajectories.empty())
    return;
  out << YAML::Key << "trajectories" << YAML::Value << YAML::BeginSeq;
  for (const NamedTrajectory& t : m.trajectories) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << t.name;
    if (t.source == "waypoints") {
      write_waypoints(out, t);
    } else if (t.source == "primitives") {
      write_primitives(out, t.trajectory);
    } else {
      throw InputError("cannot write trajectory '" + t.name + "': unknown source '" + t.source +
                       "' (expected 'primitives' or 'waypoints')");
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

}  // namespace

std::string mission_to_yaml(const Mission& m, const fs::path& base_dir) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << std::string(missions_detail::kMissionFormat);
  out << YAML::Key << "name" << YAML::Value << m.name;
  out << YAML::Key << "reference" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_number(out, "lat_deg", m.reference.lat_deg);
  emit_number(out, "lon_deg", m.reference.lon_deg);
  emit_number(out, "alt_m", m.reference.alt_m);
  out << YAML::EndMap;
  write_vehicle_spec(out, m);
  write_layers(out, m, normalised_folder(base_dir));
  write_environment(out, m);
  write_pose(out, "start", m.start);
  if (m.goal)
    write_goal(out, *m.goal);
  out << YAML::Key << "altitude_limits" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_number(out, "min_agl_m", m.altitude_limits.min_agl_m);
  emit_number(out, "max_agl_m", m.altitude_limits.max_agl_m);
  out << YAML::EndMap;
  out << YAML::Key << "seed" << YAML::Value << m.seed;
  if (m.max_memory_gb) {
    out << YAML::Key << "memory" << YAML::Value << YAML::Flow << YAML::BeginMap;
    emit_number(out, "max_gb", *m.max_memory_gb);
    out << YAML::EndMap;
  }
  missions_detail::write_risk_map(out, m.risk_map);
  missions_detail::write_planning(out, m.planning);
  write_trajectories(out, m);
  if (m.flown_before) {
    out << YAML::Key << "flown_before" << YAML::Value << YAML::BeginMap;
    write_primitives(out, *m.flown_before);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (!out.good())
    throw InputError("cannot write mission '" + m.name + "': " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

void save_mission(const Mission& mission, const fs::path& file) {
  const fs::path absolute = fs::absolute(file).lexically_normal();
  // Atomic: a failed write (full disk) leaves the previous file as it was.
  write_file_atomically(absolute, mission_to_yaml(mission, absolute.parent_path()));
}

}  // namespace riskplan
