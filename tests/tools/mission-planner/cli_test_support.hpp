#pragma once
// Runs the built mission-planner for the end-to-end tests of tests/tools/mission-planner/.

#include <filesystem>
#include <string>

#include "riskplan_test/support.hpp"

namespace riskplan::test {

/// Runs `mission-planner ARGS` from the repository's top folder, after `launcher` (a command
/// prefix such as mpirun_prefix(2), or none).
inline CommandResult run_planner(const std::string& args, const std::string& launcher = "") {
  return run_command("cd " + shell_quote(source_dir().string()) + " && " + launcher +
                     shell_quote(MISSION_PLANNER_EXE) + " " + args);
}

}  // namespace riskplan::test

namespace riskplan::test {

/// Copies missions/examples/coastal_town.yaml (as `mission_name`) and its data/ folder into
/// `dir`, so a test can aim outputs at them without risking the repository's examples. Returns
/// the copied mission's path.
inline std::filesystem::path copy_coastal_town(const std::filesystem::path& dir,
                                               const std::string& mission_name = "coastal.yaml") {
  const auto examples = source_dir() / "missions" / "examples";
  std::filesystem::copy(examples / "data", dir / "data", std::filesystem::copy_options::recursive);
  std::filesystem::copy_file(examples / "coastal_town.yaml", dir / mission_name);
  return dir / mission_name;
}

/// True when a command ended by itself (exit code < 128), not by a signal: the shell reports a
/// child killed by signal N as 128 + N, run_command a signal of the shell itself as -1.
inline bool exited_normally(const CommandResult& r) {
  return r.exit_code >= 0 && r.exit_code < 128;
}

}  // namespace riskplan::test
