#pragma once
// The vehicle catalogue shipped with riskplan (missions/data/vehicles.yaml, embedded at build
// time): the aircraft of 001 Table 2, 003 Table I and 004 Table 2.

#include <string>
#include <vector>

#include "riskplan/core/vehicle.hpp"

namespace riskplan {

/// Names in the catalogue, in file order.
std::vector<std::string> catalogue_vehicle_names();

/// A catalogue vehicle by name (case-sensitive). Throws InputError listing the known names when
/// the name is unknown.
Vehicle catalogue_vehicle(const std::string& name);

}  // namespace riskplan
