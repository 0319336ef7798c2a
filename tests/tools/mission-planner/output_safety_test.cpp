// No run loses data (issue 13 parts 4 and 5): every command refuses to write onto a file it read
// (by device and inode, naming both), writes every output atomically and all or nothing, and a
// full disk (RLIMIT_FSIZE, SIGXFSZ ignored: write() fails with EFBIG as with ENOSPC) never
// damages an existing output. Every test works on a copy of the coastal example.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

namespace fs = std::filesystem;

// The content of every file under a folder, to prove that nothing changed.
std::map<fs::path, std::string> snapshot(const fs::path& dir) {
  std::map<fs::path, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[e.path()] = read_text(e.path());
  return out;
}

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
    ++n;
  return n;
}

// Runs a command that must be refused with exit 2 naming every fragment, and leave `dir` as it
// was.
void expect_refused_and_untouched(const fs::path& dir, const std::string& args,
                                  const std::vector<std::string>& fragments) {
  const auto before = snapshot(dir);
  const auto r = run_planner(args);
  EXPECT_TRUE(exited_normally(r)) << args << ": exit " << r.exit_code;
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.stdout_text << r.stderr_text;
  for (const std::string& f : fragments)
    EXPECT_NE(r.stderr_text.find(f), std::string::npos) << args << ": no '" << f << "' in\n"
                                                        << r.stderr_text;
  EXPECT_EQ(snapshot(dir), before) << args << ": a file changed, appeared or vanished";
}

std::string q(const fs::path& p) {
  return shell_quote(p.string());
}

TEST(OutputSafety, ExportOntoTheMissionIsRefusedNamingBoth) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  const auto r = run_planner("export " + q(mission) + " --trajectory C --to plan " + q(mission));
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  // "output '<mission>' is the input '<mission>' of this run"
  EXPECT_GE(count_of(r.stderr_text, "coastal.yaml"), 2u) << r.stderr_text;
  EXPECT_EQ(read_text(mission), read_text(source_dir() / "missions/examples/coastal_town.yaml"));
  // By inode, not by name: a hard link to the mission, and a layer through a symbolic link.
  fs::create_hard_link(mission, dir / "alias.yaml");
  fs::create_symlink(dir / "data" / "population.asc", dir / "people.asc");
  expect_refused_and_untouched(
      dir.path(), "export " + q(mission) + " --trajectory C --to plan " + q(dir / "alias.yaml"),
      {"alias.yaml", "coastal.yaml"});
  expect_refused_and_untouched(
      dir.path(), "export " + q(mission) + " --trajectory C --to kml " + q(dir / "people.asc"),
      {"people.asc", "population.asc"});
  // csv writes <stem>-samples.csv too: that one is checked as well.
  fs::create_hard_link(dir / "data" / "terrain.asc", dir / "t-samples.csv");
  expect_refused_and_untouched(
      dir.path(), "export " + q(mission) + " --trajectory C --to csv " + q(dir / "t.csv"),
      {"t-samples.csv", "terrain.asc"});
}

TEST(OutputSafety, EvaluateCsvOrPngOntoAnInputIsRefused) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  expect_refused_and_untouched(dir.path(),
                               "evaluate " + q(mission) + " --trajectory A --csv " + q(mission),
                               {"coastal.yaml", "refusing to overwrite"});
  expect_refused_and_untouched(
      dir.path(),
      "evaluate " + q(mission) + " --trajectory A --png " + q(dir / "data" / "sheltering.asc"),
      {"sheltering.asc"});
  expect_refused_and_untouched(
      dir.path(),
      "evaluate " + q(mission) + " --trajectory A --csv " + q(dir / "data" / "no_fly.geojson"),
      {"no_fly.geojson"});
}

// The case: the population layer is also `ballistic.tif` in the map's output folder
// (one file, two names), so `map --out` there would replace the population.
TEST(OutputSafety, MapIntoTheFolderOfALayerNamedBallisticTifIsRefused) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  fs::create_directory(dir / "maps");
  fs::create_hard_link(dir / "data" / "population.asc", dir / "maps" / "ballistic.tif");
  expect_refused_and_untouched(dir.path(),
                               "map " + q(mission) + " --out " + q(dir / "maps") + " --cell-m 50",
                               {"ballistic.tif", "population.asc"});
}

TEST(OutputSafety, PlanOutOverAMissionNamedPlanMissionYamlIsRefused) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path(), "plan_mission.yaml");
  expect_refused_and_untouched(dir.path(),
                               "plan " + q(mission) + " --solver none --out " + q(dir.path()),
                               {"plan_mission.yaml", "refusing to overwrite"});
}

TEST(OutputSafety, ImportOntoTheRouteOrTheMissionIsRefused) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  const auto route = dir / "b.plan";
  ASSERT_EQ(
      run_planner("export " + q(mission) + " --trajectory B --to plan " + q(route) + " --quiet")
          .exit_code,
      0);
  for (const fs::path& target : {route, mission, dir / "data" / "terrain.asc"}) {
    expect_refused_and_untouched(
        dir.path(), "import " + q(mission) + " " + q(route) + " --name B2 --out " + q(target),
        {target.filename().string(), "refusing to overwrite"});
  }
}

// --png names a file in a folder that does not exist: the CSV, staged first, is not written
// either, and an existing CSV keeps its content.
TEST(OutputSafety, EvaluateCsvAndPngAreAllOrNothing) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  write_text(dir / "a.csv", "previous a\n");
  expect_refused_and_untouched(dir.path(),
                               "evaluate " + q(mission) + " --trajectory A --csv " +
                                   q(dir / "a.csv") + " --png " + q(dir / "missing" / "b.png"),
                               {"b.png"});
  fs::create_directory(dir / "b.png");  // a folder where the PNG should go
  expect_refused_and_untouched(dir.path(),
                               "evaluate " + q(mission) + " --trajectory A --csv " +
                                   q(dir / "a.csv") + " --png " + q(dir / "b.png"),
                               {"b.png", "is a folder"});
}

// Runs mission-planner with writes limited to `bytes` per file (SIGXFSZ ignored, so a write past
// the limit fails with EFBIG instead of killing the process).
CommandResult run_with_file_size_limit(std::size_t bytes, const std::string& args) {
  return run_command("cd " + q(source_dir()) + " && trap '' XFSZ && prlimit --fsize=" +
                     std::to_string(bytes) + " " + shell_quote(MISSION_PLANNER_EXE) + " " + args);
}

TEST(OutputSafety, AFullDiskLeavesTheExistingOutputsIntact) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  write_text(dir / "a.csv", "previous a\n");
  write_text(dir / "b.png", "previous b\n");
  const auto before = snapshot(dir.path());
  // 4 kB: the CSV (about 260 bytes) fits, the PNG (about 7.6 kB) does not.
  const auto r =
      run_with_file_size_limit(4096, "evaluate " + q(mission) + " --trajectory A --csv " +
                                         q(dir / "a.csv") + " --png " + q(dir / "b.png"));
  EXPECT_TRUE(exited_normally(r)) << r.exit_code;
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("b.png"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(snapshot(dir.path()), before);  // both old files, and no temporary left behind
  // Without the limit both are replaced.
  const auto ok = run_planner("evaluate " + q(mission) + " --trajectory A --csv " +
                              q(dir / "a.csv") + " --png " + q(dir / "b.png") + " --quiet");
  ASSERT_EQ(ok.exit_code, 0) << ok.stderr_text;
  EXPECT_EQ(read_text(dir / "a.csv").rfind("trajectory,method,", 0), 0u);
  EXPECT_EQ(read_text(dir / "b.png").substr(1, 3), "PNG");
}

// A map whose later files do not fit leaves every file of the previous map as it was: no new
// ballistic.tif beside a stale final.tif.
TEST(OutputSafety, AMapThatFailsOnALaterFileLeavesThePreviousMapWhole) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  const auto maps = dir / "maps";
  const std::string args = "map " + q(mission) + " --out " + q(maps) + " --cell-m 40 --quiet";
  ASSERT_EQ(run_planner(args).exit_code, 0);
  std::vector<std::uintmax_t> sizes;
  for (const auto& e : fs::directory_iterator(maps)) {
    sizes.push_back(fs::file_size(e.path()));
    write_text(e.path(), "previous " + e.path().filename().string() + "\n");
  }
  ASSERT_EQ(sizes.size(), 10u);  // 5 GeoTIFFs and 5 PNGs
  const auto [smallest, largest] = std::minmax_element(sizes.begin(), sizes.end());
  ASSERT_LT(*smallest, *largest);
  const auto before = snapshot(dir.path());
  // Between the smallest and the largest file: some outputs fit, at least one does not.
  const auto r = run_with_file_size_limit((*smallest + *largest) / 2, args);
  EXPECT_TRUE(exited_normally(r)) << r.exit_code;
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  EXPECT_EQ(snapshot(dir.path()), before);
  ASSERT_EQ(run_planner(args).exit_code, 0);
  for (const auto& e : fs::directory_iterator(maps))
    EXPECT_EQ(read_text(e.path()).rfind("previous", 0), std::string::npos) << e.path();
}

TEST(OutputSafety, ADamagedSifCacheIsRebuiltWithAWarning) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  const auto cache = dir / "cache";
  const std::string args = "evaluate " + q(mission) +
                           " --method sif --trajectory C --samples 200 --json --cache-dir " +
                           q(cache);
  const auto first = run_planner(args);
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache))
    files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  // One digit of the first node changed: well-formed, so only the checksum can tell.
  std::string table = read_text(files[0]);
  const auto node = table.find('\n', table.find("\nnodes ") + 1) + 1;
  const auto digit = table.find_first_of("123456789abcdef", table.find("0x", node) + 3);
  table[digit] = table[digit] == '1' ? '2' : '1';
  write_text(files[0], table);
  const auto second = run_planner(args);
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  EXPECT_NE(second.stderr_text.find("checksum mismatch"), std::string::npos) << second.stderr_text;
  EXPECT_NE(second.stderr_text.find("computing the SIF table"), std::string::npos);
  EXPECT_EQ(second.stdout_text, first.stdout_text);  // the rebuilt table gives the same risk
  const auto third = run_planner(args);
  ASSERT_EQ(third.exit_code, 0);
  EXPECT_EQ(third.stderr_text.find("computing the SIF table"), std::string::npos)
      << "the rebuilt cache was not written back";
}

TEST(OutputSafety, CsvFieldsWithCommasAndQuotesStayInTheirColumn) {
  TempDir dir;
  const auto mission = copy_coastal_town(dir.path());
  std::string yaml = read_text(mission);
  const auto at = yaml.find("- name: C");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 9, "- name: 'C, \"coast\"'");
  write_text(mission, yaml);
  const auto r = run_planner("evaluate " + q(mission) + " --trajectory 'C, \"coast\"' --csv " +
                             q(dir / "c.csv") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string csv = read_text(dir / "c.csv");
  EXPECT_NE(csv.find("\n\"C, \"\"coast\"\"\",dla,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n\"C, \"\"coast\"\"\",dla,total,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace riskplan::test
