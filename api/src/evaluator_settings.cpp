#include "riskplan/api/evaluator_settings.hpp"

#include <cmath>

#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/harm/impact_kernel.hpp"

namespace riskplan::api {
namespace {

void apply_event_values(const std::vector<PofEventValue>& items, const std::string& flag,
                        PathPofOptions& o, double PofEventOptions::*field) {
  for (const PofEventValue& item : items) {
    const DescentEvent event = parse_descent_event(item.event);
    if (!std::isfinite(item.value_m) || item.value_m <= 0.0)
      throw InputError(flag + ": '" + item.as_written + "': the value must be a number > 0");
    o.event(event).*field = item.value_m;
  }
}

PofSheltering pof_sheltering(const std::string& text) {
  if (text == "none")
    return PofSheltering::event_factor;
  if (text == "linear")
    return PofSheltering::layer;
  throw InputError("--sheltering " + text +
                   ": the path POF takes none (004 Table 4's exposure factors) or linear (1 - S/10 "
                   "from the sheltering layer)");
}

}  // namespace

CorridorOptions corridor_options(const EvaluatorSettings& s) {
  CorridorOptions o;
  o.fall_model = parse_fall_model(s.fall);
  o.failure_rate = parse_failure_rate_source(s.failure_rate);
  o.sheltering = parse_sheltering_model(s.sheltering);
  return o;
}

SifOptions sif_options(const EvaluatorSettings& s) {
  SifOptions o = s.sif;
  o.corridor = corridor_options(s);
  o.tail_mass = parse_sif_tail_mass(s.tail);
  o.weighting = parse_sif_weighting(s.weighting);
  o.validate();
  return o;
}

PathPofOptions pof_options(const EvaluatorSettings& s) {
  PathPofOptions o;
  apply_event_values(s.pof_spacing, "--pof-spacing", o, &PofEventOptions::sample_spacing_m);
  apply_event_values(s.pof_kernel_cell, "--pof-cell", o, &PofEventOptions::kernel_cell_m);
  apply_event_values(s.pof_population_cell, "--pof-population-cell", o,
                     &PofEventOptions::population_cell_m);
  o.sheltering = pof_sheltering(s.sheltering);
  o.keep_cells = s.keep_cells;
  o.threads = s.threads;
  o.validate();
  return o;
}

RiskMapOptions risk_map_options(const Mission& mission, std::optional<double> cell_m,
                                const std::string& cell_m_option, unsigned threads,
                                const MemoryBudget& memory) {
  RiskMapOptions o = risk_map_options(mission);
  o.cell_m = cell_m.value_or(o.cell_m);
  o.threads = threads;
  o.memory = memory;
  o.cell_m_source = cell_m                        ? cell_m_option
                    : mission.risk_map.cell_m > 0 ? "risk_map.cell_m"
                                                  : "the map cell (risk_map.cell_m absent)";
  return o;
}

MemoryBudget memory_budget(const Mission& mission, std::optional<double> max_memory_gb,
                           const std::string& option) {
  if (max_memory_gb)
    return MemoryBudget::from_gb(*max_memory_gb, option);
  if (mission.max_memory_gb)
    return MemoryBudget::from_gb(*mission.max_memory_gb, "memory.max_gb");
  return MemoryBudget::machine_default();
}

}  // namespace riskplan::api
