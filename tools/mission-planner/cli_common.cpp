#include "cli_common.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "riskplan/core/error.hpp"

namespace riskplan::cli {

void add_common_options(CLI::App& command, CommonOptions& options) {
  command.add_flag("--json", options.json, "Print one JSON object on stdout and nothing else");
  command.add_flag("--quiet", options.quiet, "Print nothing but errors (exit code tells)");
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

std::string format_number(double value, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << (value == 0.0 ? 0.0 : value);  // prints -0 as 0
  return out.str();
}

}  // namespace riskplan::cli
