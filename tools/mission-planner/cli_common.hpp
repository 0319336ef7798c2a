#pragma once
// Conventions shared by every mission-planner subcommand: exit codes, JSON and error output.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "riskplan/core/random.hpp"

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

  /// The seed to use: --seed when given, else `mission_seed`.
  std::uint64_t seed_or(std::uint64_t mission_seed) const { return seed.value_or(mission_seed); }
  /// Worker threads to use: --threads, or the machine's core count when 0 (at least 1).
  unsigned thread_count() const;
};

/// Adds --json, --quiet, --seed and --threads to a subcommand.
void add_common_options(CLI::App& command, CommonOptions& options);

/// Runs a subcommand body, turning riskplan::Error into exit code 2 with the message on stderr
/// (and {"valid": false, "error": ...} on stdout with --json).
int run_guarded(const CommonOptions& options, const std::function<int()>& body);

/// Prints one JSON object on stdout, nothing else.
void print_json(const nlohmann::json& object);

/// A finite double as JSON, or null for NaN/inf (JSON has no infinities).
nlohmann::json number_or_null(double value);

/// Parses a distribution written on the command line: "0.9" (fixed), "0.9,0.2" (normal with mean
/// and standard deviation) or "0:15" (uniform between the bounds). Throws InputError naming
/// `option` and the text when it is neither.
riskplan::Distribution parse_distribution(const std::string& text, const std::string& option);

/// Formats a number with `digits` significant digits for human output.
std::string format_number(double value, int digits = 4);

}  // namespace riskplan::cli
