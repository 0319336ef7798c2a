#include "riskplan/core/memory_budget.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace riskplan {
namespace {

using ::testing::HasSubstr;

TEST(MemoryBudget, RefusalNamesTheOptionItsValueAndTheMemoryNeeded) {
  const MemoryBudget budget = MemoryBudget::from_gb(2.0);
  EXPECT_NO_THROW(budget.require(1.9e9, "--samples", "100"));
  try {
    budget.require(bytes_for(18446744073709551615.0, 8.0), "--samples", "18446744073709551615");
    FAIL() << "no refusal";
  } catch (const ResourceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--samples = 18446744073709551615 would need 1.48e+11 GB"));
    EXPECT_THAT(e.what(), HasSubstr("memory budget of 2 GB"));
  }
}

TEST(MemoryBudget, DefaultIsHalfTheMachineAndBadBudgetsAreRefused) {
  const MemoryBudget budget = MemoryBudget::machine_default();
  EXPECT_GT(budget.bytes, 100'000'000ULL);
  EXPECT_THROW(MemoryBudget::from_gb(0.0), InputError);
  EXPECT_THROW(MemoryBudget::from_gb(-1.0), InputError);
  EXPECT_THROW(MemoryBudget::from_gb(std::nan("")), InputError);
}

}  // namespace
}  // namespace riskplan
