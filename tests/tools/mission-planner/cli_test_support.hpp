#pragma once
// Runs the built mission-planner for the end-to-end tests of tests/tools/mission-planner/.

#include <string>

#include "riskplan_test/support.hpp"

namespace riskplan::test {

/// Runs `mission-planner ARGS` from the repository's top folder.
inline CommandResult run_planner(const std::string& args) {
  return run_command("cd " + shell_quote(source_dir().string()) + " && " +
                     shell_quote(MISSION_PLANNER_EXE) + " " + args);
}

}  // namespace riskplan::test
