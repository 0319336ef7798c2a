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

/// copy_coastal_town with the example's terrain read as a DEM above mean sea level
/// (`vertical_datum: egm96`) and the reference 40 m above the ellipsoid (EGM96's N is about
/// 37.4 m there, so the example's routes keep their height above ground within 3 m).
inline std::filesystem::path copy_coastal_town_on_a_dem(const std::filesystem::path& dir) {
  const auto mission = copy_coastal_town(dir);
  std::string text = read_text(mission);
  text.replace(text.find("alt_m: 0}"), 9, "alt_m: 40}");
  const std::string terrain = "terrain: {file: data/terrain.asc}";
  text.replace(text.find(terrain), terrain.size(),
               "terrain: {file: data/terrain.asc, vertical_datum: egm96}");
  write_text(mission, text);
  return mission;
}

/// The coastal town planned on the lattice alone into `dir`/p1, then re-planned 10 s along that
/// route into `dir`/p2 (`--from-state planned@10 --json --out`): the re-plan's run (its stdout
/// is the JSON, with whole_flight). `dir`/p2/plan_mission.yaml is the saved mission, which holds
/// the 10 s flown as flown_before. An exit code other than 0 means a step failed (its stderr).
inline CommandResult replan_coastal_town_at_10_s(const std::filesystem::path& dir) {
  const CommandResult first =
      run_planner("plan missions/examples/coastal_town.yaml --solver none --quiet --out " +
                  shell_quote((dir / "p1").string()));
  if (first.exit_code != 0)
    return first;
  return run_planner("plan " + shell_quote((dir / "p1" / "plan_mission.yaml").string()) +
                     " --solver none --from-state planned@10 --json --out " +
                     shell_quote((dir / "p2").string()));
}

/// True when a command ended by itself (exit code < 128), not by a signal: the shell reports a
/// child killed by signal N as 128 + N, run_command a signal of the shell itself as -1.
inline bool exited_normally(const CommandResult& r) {
  return r.exit_code >= 0 && r.exit_code < 128;
}

}  // namespace riskplan::test
