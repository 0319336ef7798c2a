#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <thread>

#include "riskplan/core/error.hpp"

namespace riskplan::cli {

void add_common_options(CLI::App& command, CommonOptions& options) {
  command.add_flag("--json", options.json, "Print one JSON object on stdout and nothing else");
  command.add_flag("--quiet", options.quiet, "Print nothing but errors (exit code tells)");
  command.add_option("--seed", options.seed,
                     "Seed of every random draw (default: the mission's seed, else 1)");
  command.add_option("--threads", options.threads, "Worker threads (default 0: one per core)")
      ->check(CLI::Range(0u, 1024u));
  command
      .add_option("--max-memory-gb", options.max_memory_gb,
                  "Memory budget of the run [GB] (default: the mission's memory.max_gb, else half "
                  "of the machine's memory); inputs that would need more are refused before "
                  "anything is allocated")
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
  if (threads > 0)
    return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

int run_guarded(const CommonOptions& options, const std::function<int()>& body) {
  try {
    return body();
  } catch (const riskplan::Error& e) {
    std::cerr << "mission-planner: " << e.what() << "\n";
    if (options.json)
      print_json({{"valid", false}, {"error", e.what()}});
    return kBadInput;
  }
}

void print_json(const nlohmann::json& object) {
  require_finite_json(object, "the JSON result");
  std::cout << object.dump(2) << "\n";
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
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw riskplan::InputError(option + ": '" + whole +
                               "' is not a number, 'mean,std' (normal) or 'lo:hi' (uniform)");
  }
  return value;
}

}  // namespace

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
