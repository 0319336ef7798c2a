#pragma once
// The evaluator options shared by every subcommand that scores trajectories (evaluate, plan,
// study): the command-line flags, the scene built from a mission, and the construction of the
// evaluator named by --method ("dla", "sif", "pof", "map"). The SIF's non-dimensional table is
// computed once per set of inputs and cached in a folder (--cache-dir, else
// $XDG_CACHE_HOME/riskplan, else ~/.cache/riskplan); the library itself reads and writes no files.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"

namespace riskplan::cli {

/// The evaluator flags of a subcommand, as parsed.
struct EvaluatorArgs {
  std::string method = "dla";              ///< --method: dla | sif | pof | map
  std::string fall = "parabolic";          ///< --fall (corridors): parabolic | ballistic
  std::string failure_rate = "ballistic";  ///< --failure-rate (corridors): ballistic | total
  std::string sheltering = "linear";       ///< --sheltering: none | linear | fatality_001
  SifOptions sif;                          ///< navigation errors and draws of the SIF
  std::string tail = "spread";             ///< --tail (SIF): spread | drop
  std::string weighting = "conserving";    ///< --weighting (SIF): conserving | printed_000
  std::string cache_dir;                   ///< --cache-dir; empty: the default folder
  bool no_cache = false;                   ///< --no-cache
  /// --pof-spacing EVENT=M (repeatable): path sample spacing per event [m] (004 Table 4).
  std::vector<std::string> pof_spacing;
  /// --pof-cell EVENT=M (repeatable): kernel cell per event [m] (004 Table 4).
  std::vector<std::string> pof_kernel_cell;
  /// --pof-population-cell EVENT=M (repeatable): population resolution per event [m].
  std::vector<std::string> pof_population_cell;
  /// Per-cell contributions from the POF (set by `plan`: its lattice stencils need them).
  bool keep_cells = false;
};

/// The method names make_evaluator accepts in this build.
std::vector<std::string> evaluator_methods();

/// Adds --method (default `args.method`), --fall, --failure-rate, --sheltering, the SIF flags
/// (--sigma-h, --sigma-v, --sigma-hdot, --sigma-s, --sigma-vs, --samples, --tail, --weighting),
/// --cache-dir, --no-cache and the POF flags (--pof-spacing, --pof-cell, --pof-population-cell)
/// to a subcommand.
void add_evaluator_options(CLI::App& command, EvaluatorArgs& args);

/// The scene of a mission: its layers, vehicle, wind and failure rates, the reference altitude,
/// and the seed from --seed, else the mission's. Holds references into `mission`.
RiskScene scene_for(const Mission& mission, const CommonOptions& common);

/// The corridor options of the flags. Throws InputError for an unknown name.
CorridorOptions corridor_options(const EvaluatorArgs& args);

/// The path POF options of the flags (--pof-*, --sheltering none|linear, --threads). Throws
/// InputError naming the flag and value.
PathPofOptions pof_options(const EvaluatorArgs& args, const CommonOptions& common);

/// The risk map options of a mission's `risk_map:` settings (altitude: the start altitude when
/// absent; cell: `cell_m` when given, e.g. from map --cell-m), with --threads.
RiskMapOptions risk_map_options(const Mission& mission, const CommonOptions& common,
                                std::optional<double> cell_m = std::nullopt);

/// The evaluator named by args.method for a mission and its scene (the SIF builds or reads its
/// cached table here, with a note on stderr unless --quiet; "map" computes the mission's risk map
/// of 001 here, once, and integrates it along each track). Throws InputError for an
/// unknown method or invalid flags, naming the flag and value.
std::unique_ptr<RiskEvaluator> make_evaluator(const EvaluatorArgs& args, const Mission& mission,
                                              const RiskScene& scene, const CommonOptions& common);

}  // namespace riskplan::cli
