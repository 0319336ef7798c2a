#include "riskplan/core/error.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace riskplan {
namespace {

TEST(RequireFinite, RefusesNanAndInfinityNamingTheQuantity) {
  try {
    require_finite(std::numeric_limits<double>::quiet_NaN(), "wind.speed_mps");
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.speed_mps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(require_finite(std::numeric_limits<double>::infinity(), "x"), InputError);
  EXPECT_NO_THROW(require_finite(-3.0, "x"));
}

TEST(RequireNonNegative, AcceptsZeroRefusesNegative) {
  EXPECT_NO_THROW(require_non_negative(0.0, "duration_s"));
  EXPECT_THROW(require_non_negative(-1e-12, "duration_s"), InputError);
}

TEST(RequirePositive, RefusesZero) {
  EXPECT_THROW(require_positive(0.0, "cell_m"), InputError);
  EXPECT_NO_THROW(require_positive(1e-300, "cell_m"));
}

TEST(ErrorHierarchy, InputAndFileErrorsAreRiskplanErrors) {
  EXPECT_THROW(throw InputError("bad"), Error);
  EXPECT_THROW(throw FileError("bad"), Error);
}

}  // namespace
}  // namespace riskplan
