#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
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
  std::cout << object.dump(2) << "\n";
}

nlohmann::json number_or_null(double value) {
  if (!std::isfinite(value))
    return nullptr;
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

std::string format_number(double value, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << (value == 0.0 ? 0.0 : value);  // prints -0 as 0
  return out.str();
}

}  // namespace riskplan::cli
