#pragma once
// Conventions shared by every mission-planner subcommand: exit codes, the error boundary,
// numeric option parsing, JSON and error output, and the files a run read (which its outputs
// must never replace).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "riskplan/core/memory_budget.hpp"
#include "riskplan/core/physical_ranges.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan {
struct Mission;
}

namespace riskplan::cli {

/// Process exit codes (the same for every subcommand; README.md "Exit codes").
enum ExitCode : int {
  kOk = 0,              ///< done, result within limits
  kOutsideLimits = 1,   ///< done, but e.g. infeasible or above --max-risk
  kBadInput = 2,        ///< the input was refused, or too large for memory (message on stderr)
  kNoSolution = 3,      ///< a search found no solution
  kInternalError = 70,  ///< a bug: an exception riskplan does not expect (EX_SOFTWARE)
};

/// The exit-code table of --help (the same words as README.md).
const char* exit_code_help();

/// What a run has done so far, shared by every copy of a command's CommonOptions: the stage it
/// is in (named when it runs out of memory or fails unexpectedly) and the files it read besides
/// the mission's own (e.g. a cached SIF table), which its outputs must not replace. Thread-safe.
class RunState {
 public:
  /// Names what the command does now, as a phrase after "while": "computing the risk map".
  void set_stage(std::string stage);
  std::string stage() const;
  /// Records a file the run read.
  void add_input(const std::filesystem::path& file);
  std::vector<std::filesystem::path> inputs() const;

 private:
  mutable std::mutex mutex_;
  std::string stage_ = "starting";
  std::vector<std::filesystem::path> inputs_;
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
  /// The run's stage and inputs (shared by copies, so a study's per-worker copies report too).
  std::shared_ptr<RunState> run = std::make_shared<RunState>();

  /// The budget: --max-memory-gb, else `mission`'s memory.max_gb, else the machine default.
  riskplan::MemoryBudget budget(const riskplan::Mission* mission = nullptr) const;
  /// The seed to use: --seed when given, else `mission_seed`.
  std::uint64_t seed_or(std::uint64_t mission_seed) const { return seed.value_or(mission_seed); }
  /// Worker threads to use: --threads, or the machine's core count when 0 (at least 1).
  unsigned thread_count() const;
  /// Shorthand for run->set_stage.
  void stage(std::string what) const { run->set_stage(std::move(what)); }
};

/// Adds --json, --quiet, --seed, --threads and --max-memory-gb to a subcommand.
void add_common_options(CLI::App& command, CommonOptions& options);

/// Every file a command must not write onto: the mission file, its layer files (with a
/// shapefile's companions) and every input recorded in `options.run`.
std::vector<std::filesystem::path> inputs_of(const Mission& mission, const CommonOptions& options);

/// The error boundary of a subcommand body: riskplan::Error -> exit 2 with its message;
/// std::bad_alloc or std::length_error -> exit 2 "out of memory while <stage>"; any other
/// exception -> exit 70 "internal error while <stage>: <message>". The message goes to stderr
/// (and {"valid": false, "error": ..., "exit_code": ...} to stdout with --json); nothing aborts.
int run_guarded(const CommonOptions& options, const std::function<int()>& body);

/// Prints a message for `exit_code` as run_guarded does and returns the code.
int report_failure(const CommonOptions& options, int exit_code, const std::string& message);

/// Prints one JSON object on stdout, nothing else (invalid UTF-8 in names is replaced, never
/// thrown). Throws riskplan::Error naming the key path when the object holds a NaN or an
/// infinity (require_finite_json), so no non-finite result ever leaves a command with exit code
/// 0; nothing is printed then.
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

// ---- numeric options -------------------------------------------------------------------------

/// Which values a floating option takes; every one refuses NaN, infinities, values beyond the
/// range of a double, hex and trailing text.
enum class Domain { any, non_negative, positive };

/// Parses a decimal number as an option value ("1e-6", "+3", "-0.5"). Returns the reason it is
/// refused (for CLI11's "--option: reason" message), or nothing when it is fine.
std::optional<std::string> number_problem(const std::string& text, Domain domain);
/// Parses a whole number in [min, max] (digits only: "-1", "1e3", "0x10" are refused).
std::optional<std::string> whole_problem(const std::string& text, std::uint64_t min,
                                         std::uint64_t max);

/// CLI11 check for a finite decimal number in `domain`.
CLI::Validator finite_number(Domain domain = Domain::any);
/// CLI11 check for a whole number in [min, max].
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max);

/// Adds a floating option (double or std::optional<double>) checked by finite_number.
template <class T>
CLI::Option* add_number_option(CLI::App& command, const std::string& name, T& target,
                               const std::string& help, Domain domain = Domain::any) {
  return command.add_option(name, target, help)->check(finite_number(domain));
}

/// Adds an integer option (unsigned, int or std::optional of them) checked by whole_number.
template <class T>
CLI::Option* add_whole_option(CLI::App& command, const std::string& name, T& target,
                              const std::string& help, std::uint64_t min, std::uint64_t max) {
  return command.add_option(name, target, help)->check(whole_number(min, max));
}

/// A limit from the command line (--max-risk): its value and the text it was written as, so
/// messages echo "1e-6" and never a reformatted "1e-06" or "1.79769e+308".
struct Limit {
  double value = 0.0;
  std::string text;
};

/// Adds a positive, finite limit option.
CLI::Option* add_limit_option(CLI::App& command, const std::string& name,
                              std::optional<Limit>& target, const std::string& help);

/// A risk gate that fails safe: true when `risk` is at most the limit. Throws InputError naming
/// `stage` and the option when `risk` is NaN or infinite (a non-finite risk never passes).
bool within_limit(double risk, const Limit& limit, const std::string& option,
                  const std::string& stage);

/// Throws InputError "<stage>: <what> is <value>, not a finite number" for a non-finite result,
/// so no NaN or infinity leaves a command with exit 0.
void require_finite_result(double value, const std::string& what, const std::string& stage);

}  // namespace riskplan::cli
