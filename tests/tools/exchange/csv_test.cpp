#include <sstream>

#include "exchange_fixture.hpp"

namespace riskplan::test {
namespace {

std::vector<std::vector<std::string>> rows_of(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string cell; std::getline(cs, cell, ',');)
      cells.push_back(cell);
    if (!line.empty() && line.back() == ',')
      cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

TEST(Csv, OneRowPerPrimitiveWithItsRisk) {
  auto t = sample_track_export();
  t.risk = sample_risk(t.trajectory);
  const auto rows = rows_of(exchange::to_primitive_csv(t));
  ASSERT_EQ(rows.size(), 1 + t.trajectory.size());
  const auto& header = rows[0];
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (std::size_t k = 0; k < t.trajectory.size(); ++k) {
    const auto& row = rows[k + 1];
    ASSERT_EQ(row.size(), header.size());
    EXPECT_EQ(row[col("primitive")], std::to_string(k));
    EXPECT_EQ(std::stod(row[col("fatalities_per_mission")]),
              t.risk->primitives[k].fatalities_per_mission);
    EXPECT_EQ(std::stod(row[col("airspeed_mps")]), t.trajectory.primitives()[k].airspeed_mps);
    EXPECT_EQ(std::stod(row[col("end_altitude_m")]),
              t.trajectory.primitive_start(k + 1).altitude_m());
  }
}

TEST(Csv, RiskColumnsStayEmptyWithoutARiskResult) {
  const auto rows = rows_of(exchange::to_primitive_csv(sample_track_export()));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size());
    EXPECT_EQ(rows[i].back(), "");
  }
}

TEST(Csv, SamplesAreAtMostOneStepApartAndEndAtTheEnd) {
  auto t = sample_track_export();
  t.sample_step_m = 7.0;
  const auto rows = rows_of(exchange::to_sample_csv(t));
  ASSERT_GT(rows.size(), 3u);
  const std::size_t distance = 2;
  ASSERT_EQ(rows[0][distance], "distance_m");
  for (std::size_t i = 2; i < rows.size(); ++i) {
    const double step = std::stod(rows[i][distance]) - std::stod(rows[i - 1][distance]);
    EXPECT_GT(step, 0.0);
    EXPECT_LE(step, 7.0 + 1e-9);  // rounding of the distance sums only
  }
  EXPECT_DOUBLE_EQ(std::stod(rows.back()[distance]), t.trajectory.length_m());
}

TEST(Csv, QuotesNamesThatHoldSeparators) {
  auto t = sample_track_export();
  t.trajectory_name = "a,\"b\"";
  const std::string csv = exchange::to_primitive_csv(t);
  EXPECT_NE(csv.find("\n\"a,\"\"b\"\"\",0,"), std::string::npos) << csv;
}

TEST(Csv, SampleTableQuotesTheNameAndKeepsEveryRowAsWideAsTheHeader) {
  auto t = sample_track_export();
  t.trajectory_name = "north, then \"east\"\nloop";
  const std::string csv = exchange::to_sample_csv(t);
  const std::string quoted = "\"north, then \"\"east\"\"\nloop\"";
  std::size_t rows = 0;
  for (std::size_t at = csv.find(quoted); at != std::string::npos; at = csv.find(quoted, at + 1))
    ++rows;
  EXPECT_EQ(rows, exchange::track_samples(t).size());
  // Outside the quoted name no row holds more than the header's 12 separators.
  std::string plain = csv;
  for (std::size_t at; (at = plain.find(quoted)) != std::string::npos;)
    plain.replace(at, quoted.size(), "NAME");
  for (const auto& row : rows_of(plain))
    EXPECT_EQ(row.size(), 13u);
}

}  // namespace
}  // namespace riskplan::test
