// `mpirun -np N mission-planner study` (issue 17 part 3): built and run when MPI is
// (RISKPLAN_MPI). The study's combinations are computed on N ranks and rank 0 writes study.csv;
// it must be the single-process file byte for byte.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

void run_study(const std::string& launcher, const TempDir& out) {
  const auto r = run_planner(
      "study missions/examples/coastal_town.yaml --vary altitude_m=40:100:20 --vary "
      "airspeed_mps=16,22 --vehicle Talon --vehicle Disco --method dla,sif --samples 200 "
      "--threads 1 --quiet --out " +
          shell_quote(out.path().string()),
      launcher);
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
}

// Combinations of 2 vehicles x 4 altitudes x 2 airspeeds (16, shared out over 2 ranks by c mod 2)
// with the SIF's seeded Monte Carlo: study.csv is written by rank 0 from every rank's rows, in
// study order.
TEST(MpiStudy, TwoRanksWriteTheSingleProcessCsvByteForByte) {
  TempDir one, two, single_rank;
  run_study("", one);
  run_study(mpirun_prefix(2), two);
  run_study(mpirun_prefix(1), single_rank);
  const std::string csv = read_text(one / "study.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 16 * 2) << csv;  // rows of both methods
  EXPECT_TRUE(csv == read_text(two / "study.csv")) << "2 ranks differ";
  EXPECT_TRUE(csv == read_text(single_rank / "study.csv")) << "1 rank differs";
}

}  // namespace
}  // namespace riskplan::test
