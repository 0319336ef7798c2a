// `mpirun -np N mission-planner map` (issue 17 part 3): built and run when MPI is
// (RISKPLAN_MPI). The tiles are computed on N ranks and rank 0 writes the outputs; they must be
// the single-process files byte for byte.

#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

const char* const kCity = "missions/examples/city_center.yaml";
// Tiles of 120 cells: 4 x 3 tiles over the city's 405 x 352 cells, partial at the east and south.
const char* const kTiles = " --tile-cells 120 --json";

nlohmann::json run_map(const std::string& launcher, const TempDir& out) {
  const auto r = run_planner(
      std::string("map ") + kCity + " --out " + shell_quote(out.path().string()) + kTiles,
      launcher);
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
  const auto b = run_map(mpirun_prefix(2), two);
  const auto c = run_map(mpirun_prefix(1), single_rank);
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

}  // namespace
}  // namespace riskplan::test
