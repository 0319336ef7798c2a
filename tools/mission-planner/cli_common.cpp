#include "cli_common.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/parallel.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan::cli {

namespace fs = std::filesystem;

const char* exit_code_help() {
  return "Exit codes:\n"
         "  0   done, within every limit\n"
         "  1   done, but outside a limit (infeasible, above --max-risk, rows not evaluated)\n"
         "  2   input refused: bad option, key, value or file; output onto an input; not enough\n"
         "      memory for the requested size (the message names what)\n"
         "  3   a search found no solution (plan: no route, none within the risk budget)\n"
         "  70  internal error (a bug; please report the message)";
}

void RunState::set_stage(std::string stage) {
  std::lock_guard lock(mutex_);
  stage_ = std::move(stage);
}

std::string RunState::stage() const {
  std::lock_guard lock(mutex_);
  return stage_;
}

void RunState::add_input(const fs::path& file) {
  std::lock_guard lock(mutex_);
  inputs_.push_back(file);
}

std::vector<fs::path> RunState::inputs() const {
  std::lock_guard lock(mutex_);
  return inputs_;
}

void add_common_options(CLI::App& command, CommonOptions& options) {
  command.add_flag("--json", options.json, "Print one JSON object on stdout and nothing else");
  command.add_flag("--quiet", options.quiet, "Print nothing but errors (exit code tells)");
  add_whole_option(command, "--seed", options.seed,
                   "Seed of every random draw, 0 to 18446744073709551615 (default: the mission's "
                   "seed, else 1)",
                   0, UINT64_MAX);
  add_whole_option(command, "--threads", options.threads,
                   "Worker threads, 0 to 1024 (default 0: one per core)", 0, 1024);
  add_number_option(command, "--max-memory-gb", options.max_memory_gb,
                    "Memory budget of the run [GB] (default: the mission's memory.max_gb, else "
                    "half of the machine's memory); inputs that would need more are refused "
                    "before anything is allocated",
                    Domain::positive)
      ->check(in_range(riskplan::ranges::memory_gb));
}

CLI::Validator in_range(const riskplan::PhysicalRange& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size())
          return "'" + text + "' is not a number";
        if (!range.contains(value))
          return text + " is outside the accepted range " + range.describe();
        return {};
      },
      range.describe());
}

riskplan::MemoryBudget CommonOptions::budget(const riskplan::Mission* mission) const {
  if (max_memory_gb)
    return riskplan::MemoryBudget::from_gb(*max_memory_gb, "--max-memory-gb");
  if (mission && mission->max_memory_gb)
    return riskplan::MemoryBudget::from_gb(*mission->max_memory_gb, "memory.max_gb");
  return riskplan::MemoryBudget::machine_default();
}

void require_option_in(double value, const riskplan::PhysicalRange& range,
                       const std::string& option) {
  riskplan::require_in_range(value, range, option);
}

unsigned CommonOptions::thread_count() const {
  return riskplan::resolve_threads(threads);
}

std::vector<fs::path> inputs_of(const Mission& mission, const CommonOptions& options) {
  std::vector<fs::path> out = mission.input_files();
  for (const fs::path& f : options.run->inputs())
    out.push_back(f);
  return out;
}

int report_failure(const CommonOptions& options, int exit_code, const std::string& message) {
  std::cerr << "mission-planner: " << message << "\n";
  if (options.json)
    print_json({{"valid", false}, {"error", message}, {"exit_code", exit_code}});
  return exit_code;
}

int run_guarded(const CommonOptions& options, const std::function<int()>& body) {
  try {
    return body();
  } catch (const riskplan::Error& e) {
    return report_failure(options, kBadInput, e.what());
  } catch (const std::bad_alloc&) {
    return report_failure(options, kBadInput,
                          std::string("out of memory while ") + options.run->stage() +
                              " (ask for less: a coarser cell, fewer samples or a smaller area)");
  } catch (const std::length_error& e) {
    return report_failure(options, kBadInput,
                          std::string("out of memory while ") + options.run->stage() +
                              " (a size beyond " + "what can be allocated: " + e.what() + ")");
  } catch (const std::exception& e) {
    return report_failure(
        options, kInternalError,
        std::string("internal error while ") + options.run->stage() + ": " + e.what());
  } catch (...) {
    return report_failure(options, kInternalError,
                          std::string("internal error while ") + options.run->stage() +
                              ": an exception of unknown type");
  }
}

void print_json(const nlohmann::json& object) {
  require_finite_json(object, "the JSON result");
  std::cout << object.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

namespace {

struct NonFinite {
  std::string path;
  double value = 0.0;
};

// The path and value of the first non-finite number below `node`, or nothing.
std::optional<NonFinite> non_finite_path(const nlohmann::json& node, const std::string& path) {
  if (node.is_number_float() && !std::isfinite(node.get<double>()))
    return NonFinite{path, node.get<double>()};
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (auto bad = non_finite_path(value, path.empty() ? key : path + "." + key))
        return bad;
    }
  }
  if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (auto bad = non_finite_path(node[i], path + "[" + std::to_string(i) + "]"))
        return bad;
    }
  }
  return std::nullopt;
}

std::string non_finite_message(const std::string& what, double value) {
  return what + " is " + format_number(value) +
         ", not a finite number; the inputs are outside the range the models hold for "
         "(missions/README.md, \"Accepted ranges\")";
}

}  // namespace

void require_finite_json(const nlohmann::json& object, const std::string& stage) {
  if (const auto bad = non_finite_path(object, ""))
    throw riskplan::Error(non_finite_message(stage + ": '" + bad->path + "'", bad->value));
}

void require_finite_result(double value, const std::string& stage) {
  if (!std::isfinite(value))
    throw riskplan::Error(non_finite_message(stage, value));
}

nlohmann::json number_or_null(double value) {
  return value;
}

namespace {

double parse_number(const std::string& text, const std::string& option, const std::string& whole) {
  if (number_problem(text, Domain::any)) {
    throw riskplan::InputError(option + ": '" + whole +
                               "' is not a number, 'mean,std' (normal) or 'lo:hi' (uniform)");
  }
  return std::stod(text);
}

const char* domain_words(Domain domain) {
  switch (domain) {
    case Domain::any:
      return "a finite number";
    case Domain::non_negative:
      return "a finite number >= 0";
    case Domain::positive:
      return "a finite number > 0";
  }
  return "a number";
}

}  // namespace

std::optional<std::string> number_problem(const std::string& text, Domain domain) {
  const std::string quoted = "'" + text + "' is not " + domain_words(domain);
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+')
    ++begin;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
  if (begin == end || ec == std::errc::invalid_argument || ptr != end)
    return quoted;
  if (ec == std::errc::result_out_of_range)
    return quoted + " (beyond the range of a double)";
  if (!std::isfinite(value))
    return quoted;
  if ((domain == Domain::positive && !(value > 0.0)) ||
      (domain == Domain::non_negative && !(value >= 0.0)))
    return quoted;
  return std::nullopt;
}

std::optional<std::string> whole_problem(const std::string& text, std::uint64_t min,
                                         std::uint64_t max) {
  const std::string range =
      "a whole number from " + std::to_string(min) + " to " + std::to_string(max);
  if (text.empty() ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return "'" + text + "' is not " + range;
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value < min || value > max)
    return "'" + text + "' is not " + range;
  return std::nullopt;
}

CLI::Validator finite_number(Domain domain) {
  return CLI::Validator(
      [domain](std::string& text) { return number_problem(text, domain).value_or(""); }, "NUMBER");
}

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& text) { return whole_problem(text, min, max).value_or(""); },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

CLI::Option* add_limit_option(CLI::App& command, const std::string& name,
                              std::optional<Limit>& target, const std::string& help) {
  return command
      .add_option_function<std::string>(
          name,
          [&target](const std::string& text) {
            target = Limit{std::stod(text), text};
          },
          help)
      ->check(finite_number(Domain::positive));
}

void require_finite_result(double value, const std::string& what, const std::string& stage) {
  if (!std::isfinite(value)) {
    throw InputError(stage + ": " + what + " is " + format_exact(value) +
                     ", not a finite number; refusing to report it (an input is outside the "
                     "range the models handle)");
  }
}

bool within_limit(double risk, const Limit& limit, const std::string& option,
                  const std::string& stage) {
  if (!std::isfinite(risk)) {
    throw InputError(stage + ": the risk is " + format_exact(risk) + ", not a finite number, so " +
                     option + " " + limit.text + " cannot be checked (it never passes)");
  }
  return risk <= limit.value;
}

riskplan::Distribution parse_distribution(const std::string& text, const std::string& option) {
  const auto comma = text.find(',');
  const auto colon = text.find(':');
  riskplan::Distribution d;
  if (comma != std::string::npos) {
    d = riskplan::Distribution::normal(parse_number(text.substr(0, comma), option, text),
                                       parse_number(text.substr(comma + 1), option, text));
  } else if (colon != std::string::npos) {
    d = riskplan::Distribution::uniform(parse_number(text.substr(0, colon), option, text),
                                        parse_number(text.substr(colon + 1), option, text));
  } else {
    d = riskplan::Distribution::fixed(parse_number(text, option, text));
  }
  d.validate(option);
  return d;
}

void require_distribution_in(const riskplan::Distribution& d, const riskplan::PhysicalRange& range,
                             const std::string& option) {
  using Kind = riskplan::Distribution::Kind;
  require_option_in(d.a, range,
                    option + (d.kind == Kind::fixed    ? std::string()
                              : d.kind == Kind::normal ? std::string(" (mean)")
                                                       : std::string(" (low bound)")));
  if (d.kind == Kind::normal)
    require_option_in(d.b, {0.0, range.hi - range.lo, range.unit}, option + " (std)");
  if (d.kind == Kind::uniform)
    require_option_in(d.b, range, option + " (high bound)");
}

std::string format_number(double value, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << (value == 0.0 ? 0.0 : value);  // prints -0 as 0
  return out.str();
}

}  // namespace riskplan::cli
