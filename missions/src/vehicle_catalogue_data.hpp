#pragma once
// Internal to the missions module: the text of missions/data/vehicles.yaml, embedded at build time
// (missions/CMakeLists.txt writes vehicle_catalogue_data.cpp from vehicle_catalogue_data.cpp.in)
// so that installed programs need no source tree.

#include <string_view>

namespace riskplan::missions_detail {

/// The YAML text of the built-in vehicle catalogue.
extern const std::string_view kVehicleCatalogueYaml;

/// The name messages give the catalogue file.
inline constexpr std::string_view kVehicleCatalogueName = "vehicles.yaml (built-in catalogue)";

}  // namespace riskplan::missions_detail
