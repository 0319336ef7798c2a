#pragma once
// Conventions shared by every mission-planner subcommand: exit codes, JSON and error output.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "riskplan/core/memory_budget.hpp"
#include "riskplan/core/physical_ranges.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan::cli {

/// Process exit codes (the same for every subcommand).
enum ExitCode : int {
  kOk = 0,             ///< done, result within limits
  kOutsideLimits = 1,  ///< done, but e.g. infeasible or above --max-risk
  kBadInput = 2,       ///< the input was refused (message on stderr)
  kNoSolution = 3,     ///< a search found no solution
};

/// Options every subcommand takes.
struct CommonOptions {
  bool json = false;
  bool quiet = false;
  /// --seed: overrides the mission's seed for every random draw; absent: the mission's (or 1).
  std::optional<std::uint64_t> seed;
  /// --threads: worker threads for parallel work; 0 means one per core.
  unsigned threads = 0;
  /// --max-memory-gb: the memory budget of the run [GB]; absent: the mission's memory.max_gb,
  /// else MemoryBudget::machine_default() (half the machine's memory or cgroup limit).
  std::optional<double> max_memory_gb;

  /// The budget: --max-memory-gb, else `mission`'s memory.max_gb, else the machine default.
  riskplan::MemoryBudget budget(const riskplan::Mission* mission = nullptr) const;
  /// The seed to use: --seed when given, else `mission_seed`.
  std::uint64_t seed_or(std::uint64_t mission_seed) const { return seed.value_or(mission_seed); }
  /// Worker threads to use: --threads, or the machine's core count when 0 (at least 1).
  unsigned thread_count() const;
};

/// Adds --json, --quiet, --seed, --threads and --max-memory-gb to a subcommand.
void add_common_options(CLI::App& command, CommonOptions& options);

/// Runs a subcommand body, turning riskplan::Error into exit code 2 with the message on stderr
/// (and {"valid": false, "error": ...} on stdout with --json).
int run_guarded(const CommonOptions& options, const std::function<int()>& body);

/// Prints one JSON object on stdout, nothing else. Throws riskplan::Error naming the key path
/// when the object holds a NaN or an infinity (require_finite_json), so no non-finite result ever
/// leaves a command with exit code 0; nothing is printed then.
void print_json(const nlohmann::json& object);

/// Throws riskplan::Error "<stage>: <key path> is <value>, not a finite number; ..." for the first
/// NaN or infinite number in `object`.
void require_finite_json(const nlohmann::json& object, const std::string& stage);

/// Throws riskplan::Error "<stage> is <value>, not a finite number; ..." for NaN or an infinity:
/// the check before a result is printed as text.
void require_finite_result(double value, const std::string& stage);

/// A double as JSON. A NaN or infinity stays one, so print_json refuses it by its key path
/// (it used to become null, which a reader takes for "absent").
nlohmann::json number_or_null(double value);

/// A CLI11 check refusing a number outside `range` at parse time ("--cell-m: 1e-300 is outside
/// the accepted range (0, 100000] m"), so the option never holds an unchecked value.
CLI::Validator in_range(const riskplan::PhysicalRange& range);

/// Throws InputError "<option> = <value> is outside the accepted range ..." unless `value` is in
/// `range` (missions/README.md, "Accepted ranges").
void require_option_in(double value, const riskplan::PhysicalRange& range,
                       const std::string& option);

/// Parses a distribution written on the command line: "0.9" (fixed), "0.9,0.2" (normal with mean
/// and standard deviation) or "0:15" (uniform between the bounds). Throws InputError naming
/// `option` and the text when it is neither.
riskplan::Distribution parse_distribution(const std::string& text, const std::string& option);

/// Throws InputError naming `option` unless the distribution's value, mean or bounds lie in
/// `range` and its standard deviation in [0, range width].
void require_distribution_in(const riskplan::Distribution& d, const riskplan::PhysicalRange& range,
                             const std::string& option);

/// Formats a number with `digits` significant digits for human output.
std::string format_number(double value, int digits = 4);

}  // namespace riskplan::cli
