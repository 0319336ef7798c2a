#pragma once
// The evaluator settings as a user writes them, by name (mission-planner's flags, Python's keyword
// arguments), turned into the risk module's options in one place, so that both front ends build
// the same evaluator from the same words and refuse bad words with the same message.

#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/memory_budget.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"

namespace riskplan::api {

/// One per-event value of the path POF as the user gave it.
struct PofEventValue {
  std::string event;       ///< ballistic, glide, parachute or flyaway
  double value_m = 0.0;    ///< [m]; must be finite and > 0 (NaN for text that is no number)
  std::string as_written;  ///< the user's words for messages, e.g. "glide=100"
};

/// Evaluator settings by name. Defaults are mission-planner's.
struct EvaluatorSettings {
  std::string method = "dla";                      ///< dla | sif | pof | map
  std::string fall = "parabolic";                  ///< corridors: parabolic | ballistic
  std::string failure_rate = "ballistic";          ///< corridors: ballistic | total
  std::string sheltering = "linear";               ///< none | linear | fatality_001
  SifOptions sif;                                  ///< SIF navigation errors and draws
  std::string tail = "spread";                     ///< SIF: spread | drop
  std::string weighting = "conserving";            ///< SIF: conserving | printed_000
  std::vector<PofEventValue> pof_spacing;          ///< POF path sample spacing per event [m]
  std::vector<PofEventValue> pof_kernel_cell;      ///< POF impact kernel cell per event [m]
  std::vector<PofEventValue> pof_population_cell;  ///< POF population resolution per event [m]
  bool keep_cells = false;  ///< POF: keep per-cell contributions (the planner's stencils)
  unsigned threads = 1;     ///< POF worker threads, >= 1
};

/// The corridor options (dla, and the corridor of sif). Throws InputError for an unknown fall,
/// failure-rate or sheltering name.
CorridorOptions corridor_options(const EvaluatorSettings& settings);

/// The SIF options: navigation errors and draws, the corridor, tail and weighting. Throws
/// InputError for an unknown name or an invalid value (SifOptions::validate).
SifOptions sif_options(const EvaluatorSettings& settings);

/// The path POF options (004 Table 4 defaults, the per-event values given, sheltering none: the
/// table's exposure factors, linear: 1 - S/10 from the layer). Throws InputError naming the flag
/// (--pof-spacing, --pof-cell, --pof-population-cell, --sheltering) and the words given.
PathPofOptions pof_options(const EvaluatorSettings& settings);

/// The risk map options of a mission's `risk_map:` settings (risk_map_options(mission)) with a
/// cell size `cell_m` given by the option named `cell_m_option` (absent: the mission's), the
/// threads and the memory budget.
RiskMapOptions risk_map_options(const Mission& mission, std::optional<double> cell_m,
                                const std::string& cell_m_option, unsigned threads,
                                const MemoryBudget& memory);

/// The memory budget of a mission: `max_memory_gb` (given by the option `option`) when set, else
/// the mission's memory.max_gb, else MemoryBudget::machine_default(). Throws InputError for a
/// value that is not > 0.
MemoryBudget memory_budget(const Mission& mission, std::optional<double> max_memory_gb = {},
                           const std::string& option = "--max-memory-gb");

}  // namespace riskplan::api
