#pragma once
// The optional `risk_map:` and `planning:` sections of a mission (missions/README.md).

#include <yaml-cpp/yaml.h>

#include "riskplan/missions/mission.hpp"
#include "yaml_support.hpp"

namespace riskplan::missions_detail {

/// Reads `risk_map:`; refuses unknown keys and out-of-range values naming the key.
RiskMapSpec read_risk_map(const YamlValue& value);
/// Reads `planning:`; refuses unknown keys, a heading count other than 4, 8 or 16,
/// non-positive airspeeds and both risk budgets at once.
PlanningSpec read_planning(const YamlValue& value);

/// Writes the sections in the form the readers read; nothing when they hold the defaults.
void write_risk_map(YAML::Emitter& out, const RiskMapSpec& spec);
void write_planning(YAML::Emitter& out, const PlanningSpec& spec);

}  // namespace riskplan::missions_detail
