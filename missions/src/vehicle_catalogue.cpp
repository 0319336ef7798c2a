#include "riskplan/missions/vehicle_catalogue.hpp"

#include "riskplan/core/error.hpp"
#include "vehicle_catalogue_data.hpp"
#include "vehicle_yaml.hpp"
#include "yaml_support.hpp"

namespace riskplan {
namespace {

using missions_detail::YamlValue;

// The catalogue is parsed on each call: it is a few kilobytes, and keeping no parsed copy avoids
// any shared state between threads.
std::vector<YamlValue> catalogue_entries() {
  const std::string name(missions_detail::kVehicleCatalogueName);
  const YamlValue root(
      missions_detail::parse_yaml_text(std::string(missions_detail::kVehicleCatalogueYaml), name),
      name);
  root.expect_map({"format", "vehicles"});
  const YamlValue format = root.at("format");
  if (format.text() != "riskplan-vehicles/1") {
    format.fail("expected 'riskplan-vehicles/1', got '" + format.text() + "'");
  }
  return root.at("vehicles").items(true);
}

}  // namespace

std::vector<std::string> catalogue_vehicle_names() {
  std::vector<std::string> names;
  for (const YamlValue& entry : catalogue_entries())
    names.push_back(entry.text("name"));
  return names;
}

Vehicle catalogue_vehicle(const std::string& name) {
  std::vector<std::string> names;
  for (const YamlValue& entry : catalogue_entries()) {
    const std::string entry_name = entry.text("name");
    if (entry_name == name)
      return missions_detail::read_vehicle(entry);
    names.push_back(entry_name);
  }
  std::string message = "unknown vehicle '" + name + "'";
  if (auto guess = missions_detail::closest_match(name, names)) {
    message += " (did you mean '" + *guess + "'?)";
  }
  throw InputError(message + "; the catalogue has: " + missions_detail::join(names));
}

}  // namespace riskplan
