#pragma once
// Internal to the missions module: the one YAML reader and writer of Vehicle, used for the
// built-in catalogue (missions/data/vehicles.yaml) and for vehicles written inline in missions.
// The keys are listed in missions/README.md ("Vehicle").

#include <yaml-cpp/yaml.h>

#include "riskplan/core/random.hpp"
#include "riskplan/core/vehicle.hpp"
#include "yaml_support.hpp"

namespace riskplan::missions_detail {

/// How much of a vehicle a mapping must give.
enum class VehicleKeys {
  complete,  ///< every field without a documented default (catalogue entries, inline vehicles)
  partial,   ///< only the keys present are applied (overrides of a catalogue vehicle)
};

/// Applies the keys of a vehicle mapping to `vehicle`. Refuses unknown keys, wrong types, NaN,
/// values outside their range, and the performance section of the other vehicle type, with the
/// file, line and key path; then runs Vehicle::validate and prefixes its message the same way.
void read_vehicle_into(const YamlValue& value, VehicleKeys keys, Vehicle& vehicle);

/// A complete vehicle mapping.
Vehicle read_vehicle(const YamlValue& value);

/// A distribution: a number (fixed), {mean, std} (normal) or {min, max} (uniform). The number,
/// mean, min and max must lie in `range`, the std in [0, range width].
Distribution read_distribution(const YamlValue& value, const PhysicalRange& range);

/// Writes a complete vehicle mapping that read_vehicle reads back to an equal Vehicle.
void write_vehicle(YAML::Emitter& out, const Vehicle& vehicle);

/// Writes a distribution in the form read_distribution reads.
void write_distribution(YAML::Emitter& out, const Distribution& distribution);

}  // namespace riskplan::missions_detail
