// `mpirun -np N mission-planner map` and `... study` (issue 17 part 3): built and run when MPI is
// (RISKPLAN_MPI). The tiles (or the study's combinations) are computed on N ranks and rank 0
// writes the outputs; they must be the single-process files byte for byte.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

const char* const kCity = "missions/examples/city_center.yaml";
// Tiles of 120 cells: 4 x 3 tiles over the city's 405 x 352 cells, partial at the east and south.
const char* const kTiles = " --tile-cells 120 --json";

nlohmann::json run_map(const std::string& launcher, const TempDir& out) {
  const auto r = run_command("cd " + shell_quote(source_dir().string()) + " && " + launcher +
                             shell_quote(MISSION_PLANNER_EXE) + " map " + kCity + " --out " +
                             shell_quote(out.path().string()) + kTiles);
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  return nlohmann::json::parse(r.stdout_text);
}

nlohmann::json without_run_facts(nlohmann::json j) {
  j.erase("seconds");
  j.erase("ranks");
  j.erase("files");
  return j;
}

TEST(MpiMap, TwoRanksWriteTheSingleProcessGeoTiffsByteForByte) {
  TempDir one, two, single_rank;
  const auto a = run_map("", one);
  // CI runs as root in a container with two cores: both flags are needed there.
  const std::string mpirun = "mpirun --oversubscribe --allow-run-as-root -np ";
  const auto b = run_map(mpirun + "2 ", two);
  const auto c = run_map(mpirun + "1 ", single_rank);
  EXPECT_EQ(b.at("ranks").get<int>(), 2);
  EXPECT_EQ(a.at("tiles").get<int>(), 12);
  EXPECT_EQ(without_run_facts(a), without_run_facts(b));
  EXPECT_EQ(without_run_facts(a), without_run_facts(c));
  for (const char* name : {"ballistic", "glide", "parachute", "flyaway", "final"}) {
    const std::string file = std::string(name) + ".tif";
    const std::string x = read_text(one / file);
    EXPECT_GT(x.size(), 1000u) << name;
    EXPECT_TRUE(x == read_text(two / file)) << name << ": 2 ranks differ";
    EXPECT_TRUE(x == read_text(single_rank / file)) << name << ": 1 rank differs";
  }
}

// Combinations of 2 vehicles x 4 altitudes x 2 airspeeds (16, shared out over 2 ranks by c mod 2)
// with the SIF's seeded Monte Carlo: study.csv is written by rank 0 from every rank's rows, in
// study order.
TEST(MpiStudy, TwoRanksWriteTheSingleProcessCsvByteForByte) {
  TempDir one, two, single_rank;
  const auto study = [](const std::string& launcher, const TempDir& out) {
    const auto r = run_command(
        "cd " + shell_quote(source_dir().string()) + " && " + launcher +
        shell_quote(MISSION_PLANNER_EXE) +
        " study missions/examples/coastal_town.yaml --vary altitude_m=40:100:20 --vary "
        "airspeed_mps=16,22 --vehicle Talon --vehicle Disco --method dla,sif --samples 200 "
        "--threads 1 --quiet --out " +
        shell_quote(out.path().string()));
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  };
  study("", one);
  const std::string mpirun = "mpirun --oversubscribe --allow-run-as-root -np ";
  study(mpirun + "2 ", two);
  study(mpirun + "1 ", single_rank);
  const std::string csv = read_text(one / "study.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 16 * 2) << csv;  // rows of both methods
  EXPECT_TRUE(csv == read_text(two / "study.csv")) << "2 ranks differ";
  EXPECT_TRUE(csv == read_text(single_rank / "study.csv")) << "1 rank differs";
}

}  // namespace
}  // namespace riskplan::test
